//! Planning time: 50 position poses from 100,000 random TA-40 candidates — the whole
//! `plan::plan` (candidate rows, the D-optimal search, criteria and predictions) with one start
//! and with the default four — and the exchange alone against the naive exchange that
//! recomputes every determinant from scratch (`plan::naive`), same start, same run.
//!
//! `cargo bench -p ta40-calib --bench plan`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use ta40_calib::plan::{self, detmax, naive, CandidateRows, NoiseSpec, PlanOptions};
use ta40_model::{Measurement, Ta40};

fn bench(c: &mut Criterion) {
    let kind = Measurement::Position;
    let candidates = plan::candidates::random::<Ta40>(100_000, 0.0, 1).unwrap();
    let mut g = c.benchmark_group("plan_ta40_position_50_of_100000");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    for starts in [1usize, 4] {
        let o = PlanOptions {
            poses: 50,
            starts,
            ..PlanOptions::default()
        };
        g.bench_function(format!("plan_starts_{starts}"), |b| {
            b.iter(|| plan::plan::<Ta40>(black_box(candidates.clone()), &kind, None, &o).unwrap())
        });
    }
    g.finish();

    // Same start, same exchanges (ta40-calib/tests/it/plan.rs checks they agree), on 2,000 candidates.
    let qs = &candidates[..2000];
    let rows = CandidateRows::build::<Ta40>(qs, &kind, &NoiseSpec::tracker_default()).unwrap();
    let start = detmax::random_start(&rows, 30, 1, 7, None).unwrap();
    let fast = detmax::exchange(&rows, &start, None, 1000).unwrap();
    let slow = naive::exchange(&rows, &start, 1000);
    assert_eq!(fast, slow);
    let mut g = c.benchmark_group("exchange_30_of_2000_from_a_random_start");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    g.bench_function("rank_k_updates", |b| {
        b.iter(|| detmax::exchange(black_box(&rows), &start, None, 1000).unwrap())
    });
    g.bench_function("naive_recompute", |b| {
        b.iter(|| naive::exchange(black_box(&rows), &start, 1000))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
