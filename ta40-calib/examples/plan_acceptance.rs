//! The planning acceptance figures: planned against random poses on the TA-40 (true errors σ
//! 1 mm / 1 mrad, laser-tracker noise), accuracy = RMS tool-position error of the calibrated
//! model against the simulated truth over 1,000 fresh noise-free poses, mean over seeds.
//!
//! `cargo run --release -p ta40-calib --example plan_acceptance -- [seeds] [position|pose] [planned] [candidates]
//! `[criterion]` (defaults: 20 seeds, position, 30 planned poses, 10,000 candidates, d).
//!
//! It also prints the certified bound of `plan::bound`: the best predicted accuracy any set of
//! that many poses from the same candidates can have (the continuous test-pose optimum), and
//! how many random poses reach it — the largest pose-count ratio any planner could show here.

use ta40_calib::plan::{self, bound, check, CandidateRows, Criterion, PlanOptions, TestWeights};
use ta40_calib::simulate::{SimConfig, Simulator};
use ta40_model::{Measurement, Ta40};

fn main() -> Result<(), ta40_calib::Error> {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).map_or(20, |s| s.parse().expect("seeds"));
    let kind = args.get(2).map_or(Measurement::Position, |s| {
        Measurement::parse(s).expect("kind")
    });
    let planned: usize = args
        .get(3)
        .map_or(30, |s| s.parse().expect("planned poses"));
    let m: usize = args
        .get(4)
        .map_or(10_000, |s| s.parse().expect("candidates"));
    let criterion = match args.get(5).map_or("d", |s| s.as_str()) {
        "d" => Criterion::D,
        "e" => Criterion::E,
        "o4" => Criterion::O4,
        "test-pose" => Criterion::TestPose,
        c => panic!("criterion {c}"),
    };
    let randoms = [30usize, 50, 75, 100, 150, 200, 300, 400, 600];
    let mut acc_plan = 0.0;
    let mut best = 0.0;
    let mut gap = 0.0f64;
    let mut pred_plan = 0.0;
    let mut ho_plan = (0.0, 0.0);
    let mut acc_rand = vec![0.0; randoms.len()];
    let mut pred_rand = vec![0.0; randoms.len()];
    let mut ho_rand = vec![(0.0, 0.0); randoms.len()];
    let t0 = std::time::Instant::now();
    for seed in 1..=seeds {
        let sim = Simulator::<Ta40>::new(SimConfig {
            seed,
            kind,
            ..SimConfig::default()
        })?;
        let fresh = check::fresh::<Ta40>(1000, seed);
        let heldout = sim.sample(1000, 1)?.data;
        let cands = plan::candidates::random::<Ta40>(m, 0.0, seed)?;
        let options = PlanOptions {
            poses: planned,
            seed,
            criterion,
            ..PlanOptions::default()
        };
        // Test-pose: the working poses are random ones (not the evaluation poses).
        let working = check::fresh::<Ta40>(1000, seed + 1_000_000);
        let w = (criterion == Criterion::TestPose).then_some(working.as_slice());
        // The bound over the same candidates, for the random working poses.
        let rows = CandidateRows::build::<Ta40>(&cands, &kind, &options.noise)?;
        let test = TestWeights::build::<Ta40>(&working, kind, rows.scale());
        let b = bound::test_pose_bound(&rows, &test, 1e-3, 2000)?;
        best += b.best_rms(planned) / seeds as f64;
        gap = gap.max(b.gap());
        let p = plan::plan::<Ta40>(cands, &kind, w, &options)?;
        let eps = check::calibrate_at(&sim, &p.configurations, 0, kind)?;
        let a = check::model_error(&sim, &eps, &fresh);
        let h = holdout_rms(&heldout, &eps, kind)?;
        acc_plan += a / seeds as f64;
        pred_plan += p.prediction.random_rms / seeds as f64;
        ho_plan.0 += h / seeds as f64;
        ho_plan.1 += p.prediction.holdout_position / seeds as f64;
        for (i, &n) in randoms.iter().enumerate() {
            let data = sim.sample(n, 0)?.data;
            let qs: Vec<_> = data.samples().iter().map(|s| s.q).collect();
            let eps = check::calibrate_data(&data, kind)?;
            acc_rand[i] += check::model_error(&sim, &eps, &fresh) / seeds as f64;
            ho_rand[i].0 += holdout_rms(&heldout, &eps, kind)? / seeds as f64;
            let rows = CandidateRows::build::<Ta40>(&qs, &kind, &options.noise)?;
            let all: Vec<usize> = (0..qs.len()).collect();
            let cov = plan::covariance(&rows, &rows.information(&all))?;
            let pr = plan::predict::predict::<Ta40>(&cov, kind, &options.noise, None, &fresh);
            pred_rand[i] += pr.random_rms / seeds as f64;
            ho_rand[i].1 += pr.holdout_position / seeds as f64;
        }
        eprintln!(
            "seed {seed}: planned {:.2} µm (predicted {:.2}), {:.1} s",
            a * 1e6,
            p.prediction.random_rms * 1e6,
            t0.elapsed().as_secs_f64()
        );
    }
    println!("TA-40, {} kind, {seeds} seeds, true errors σ 1 mm / 1 mrad, laser-tracker noise; accuracy = RMS model error over 1,000 fresh noise-free poses (mean over seeds)", kind.name());
    println!("set                 accuracy µm  predicted µm  pred/sim  held-out µm  predicted µm  pred/sim");
    println!(
        "planned {planned:4} {:9}  {:10.2}  {:12.2}  {:8.3}  {:11.2}  {:12.2}  {:8.3}",
        criterion.name(),
        acc_plan * 1e6,
        pred_plan * 1e6,
        pred_plan / acc_plan,
        ho_plan.0 * 1e6,
        ho_plan.1 * 1e6,
        ho_plan.1 / ho_plan.0
    );
    for (i, &n) in randoms.iter().enumerate() {
        println!(
            "random  {n:4}        {:10.2}  {:12.2}  {:8.3}  {:11.2}  {:12.2}  {:8.3}",
            acc_rand[i] * 1e6,
            pred_rand[i] * 1e6,
            pred_rand[i] / acc_rand[i],
            ho_rand[i].0 * 1e6,
            ho_rand[i].1 * 1e6,
            ho_rand[i].1 / ho_rand[i].0
        );
    }
    let report = |what: &str, target: f64, curve: &[f64]| match needed(&randoms, curve, target) {
        Some(n) => println!(
            "random poses for {what}: {n:.0} (ratio {:.2}×)",
            n / planned as f64
        ),
        None => println!("{what} is outside the random sizes measured"),
    };
    report("the planned accuracy", acc_plan, &acc_rand);
    println!(
        "bound: no {planned} poses from these candidates predict better than {:.2} µm \
         (certified, largest gap to the continuous optimum {:.2} %)",
        best * 1e6,
        100.0 * gap
    );
    report("the bound (predicted random curve)", best, &pred_rand);
    report("the bound (simulated random curve)", best, &acc_rand);
    Ok(())
}

/// Random poses needed for accuracy `target`: log-log interpolation between the random sizes
/// that bracket it.
fn needed(randoms: &[usize], acc: &[f64], target: f64) -> Option<f64> {
    randoms.windows(2).zip(acc.windows(2)).find_map(|(n, a)| {
        (a[0] >= target && a[1] <= target).then(|| {
            let t = (target.ln() - a[0].ln()) / (a[1].ln() - a[0].ln());
            ((n[0] as f64).ln() + t * ((n[1] as f64).ln() - (n[0] as f64).ln())).exp()
        })
    })
}

fn holdout_rms(
    heldout: &ta40_calib::MeasurementSet<Ta40>,
    eps: &<Ta40 as ta40_model::ErrorModel>::Errors,
    kind: Measurement,
) -> Result<f64, ta40_calib::Error> {
    let _ = kind;
    let e = ta40_calib::validate::evaluate(heldout, Measurement::Position, eps)?;
    Ok(e.stats.position.rms)
}
