//! Calibrations meant for real arms: the registration inside the fit.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use ta40_calib::calibrate::{calibrate, CalibrationOptions};
use ta40_calib::data::{MeasurementSet, Sample};
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::param::{LinearSpec, ParamSet};
use ta40_calib::prepare::ParamSpec;
use ta40_calib::system::Weights;
use ta40_model::{Measurement, Robot, SplitMix64, Ta40};

const NOISE: f64 = 5e-6;
const OFFSETS: [f64; 6] = [1.2e-3, -0.8e-3, 0.5e-3, 2.0e-3, -1.5e-3, 0.7e-3];

/// `n` poses of the TA-40 whose joint i is really at `q_i + OFFSETS[i]`, with noise, measured
/// in the frame `tracker` (`p_tracker = tracker·p_world`).
fn offset_arm(n: usize, seed: u64, tracker: &Isometry3<f64>) -> MeasurementSet<Ta40> {
    let mut g = SplitMix64::new(seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, NOISE).unwrap();
    let samples = (0..n)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(Ta40::joints()) {
                *v = g.uniform(j.sample_range());
            }
            let mut real = q;
            for (r, d) in real.iter_mut().zip(OFFSETS) {
                *r += d;
            }
            let t = tracker * Ta40::fk(&real);
            let dp = Vector3::from_fn(|_, _| noise.sample(&mut rng));
            let dr = Vector3::from_fn(|_, _| noise.sample(&mut rng));
            let measured = Translation3::from(dp) * t;
            let measured = Isometry3::from_parts(
                measured.translation,
                UnitQuaternion::from_scaled_axis(dr) * measured.rotation,
            );
            Sample::pose(q, &measured)
        })
        .collect();
    MeasurementSet::new(Measurement::Pose, samples).unwrap()
}

fn registered_offsets() -> CalibrationOptions {
    CalibrationOptions {
        identify: IdentifyOptions {
            weights: Weights {
                position: NOISE,
                orientation: NOISE,
            },
            ..IdentifyOptions::pose()
        },
        register: true,
        params: ParamSpec::Linear(LinearSpec {
            set: ParamSet::JointOffsets,
            ..LinearSpec::default()
        }),
        ..CalibrationOptions::default()
    }
}

/// `--register --params joint-offsets`: joint 1's offset moves the data like a rotation of the
/// measurement frame about axis 1, so it is never reported; rotating the data about that axis
/// by 5 mrad changes nothing else, and the held-out poses reach the noise.
#[test]
fn register_with_joint_offsets_drops_what_the_frame_explains() {
    let tracker = Isometry3::new(Vector3::new(2.0, -0.5, 0.4), Vector3::new(0.1, -0.3, 2.0));
    let turned = tracker * Isometry3::rotation(Vector3::z() * 5e-3);
    let mut offsets = Vec::new();
    for frame in [tracker, turned] {
        let (train, test) = (offset_arm(40, 3, &frame), offset_arm(30, 4, &frame));
        let c = calibrate(&train, Some(&test), &registered_offsets(), &mut |_| {}).unwrap();
        let names: Vec<&str> = c
            .identification
            .unknowns
            .iter()
            .map(|u| u.name.as_str())
            .collect();
        assert!(!names.contains(&"δq1"), "{names:?}");
        assert_eq!(names, ["δq2", "δq3", "δq4", "δq5", "δq6"]);
        let frame = c.frame.as_ref().expect("the frame was fitted");
        assert_eq!(frame.dropped.len(), 1, "{:?}", frame.dropped);
        assert_eq!(frame.dropped[0].name, "δq1");
        assert!(frame.dropped[0].like.iter().any(|(n, _)| n == "frame_r"));
        let summary = c.summary_table();
        assert!(summary.contains("δq1 ≈"), "{summary}");
        // The others are the truth within a few σ, and the held-out poses fit to the noise.
        for (u, truth) in c.identification.unknowns.iter().zip(&OFFSETS[1..]) {
            assert!(
                (u.value - truth).abs() < 5.0 * u.sigma + 1e-9,
                "{} = {} ± {} vs {truth}",
                u.name,
                u.value,
                u.sigma
            );
        }
        let h = c.holdout.as_ref().unwrap();
        assert!(h.after.stats.position.rms < 3.0 * NOISE, "{summary}");
        offsets.push(
            c.identification
                .unknowns
                .iter()
                .map(|u| u.value)
                .collect::<Vec<_>>(),
        );
    }
    for (a, b) in offsets[0].iter().zip(&offsets[1]) {
        assert!((a - b).abs() < 1e-8, "{:?} vs {:?}", offsets[0], offsets[1]);
    }
}

/// A CSV whose joint columns carry the description's joint names, in any order, reads as the
/// same measurements (and so gives the same calibration) as one with q1…qn.
#[test]
fn joint_columns_by_description_name_in_any_order() {
    let frame = Isometry3::identity();
    let data = offset_arm(30, 5, &frame);
    let csv = data.to_csv_string();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..6], ["q1", "q2", "q3", "q4", "q5", "q6"]);
    // Columns reordered: the position first, then the joints backwards under their names.
    let order: Vec<usize> = (6..header.len()).chain((0..6).rev()).collect();
    let named: Vec<String> = order
        .iter()
        .map(|&c| match c {
            0..=5 => Ta40::joints()[c].name.to_string(),
            _ => header[c].to_string(),
        })
        .collect();
    let mut text = named.join(",") + "\n";
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let row: Vec<&str> = order.iter().map(|&c| cells[c]).collect();
        text += &(row.join(",") + "\n");
    }
    let by_name = MeasurementSet::<Ta40>::from_reader(text.as_bytes())
        .unwrap()
        .set;
    let by_number = MeasurementSet::<Ta40>::from_reader(csv.as_bytes())
        .unwrap()
        .set;
    assert_eq!(by_name.to_csv_string(), csv);
    assert_eq!(by_number.to_csv_string(), csv);
    let options = CalibrationOptions {
        identify: registered_offsets().identify,
        ..CalibrationOptions::default()
    };
    let a = calibrate(&by_name, None, &options, &mut |_| {}).unwrap();
    let b = calibrate(&by_number, None, &options, &mut |_| {}).unwrap();
    assert_eq!(a.identification.estimate, b.identification.estimate);
    // An unknown column names the mapping.
    let bad = text.replacen(Ta40::joints()[0].name, "foo", 1);
    let err = MeasurementSet::<Ta40>::from_reader(bad.as_bytes())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("unknown column `foo`"), "{err}");
    assert!(
        err.contains(&format!(
            "q1..q6 or the joint names {} (q1)",
            Ta40::joints()[0].name
        )),
        "{err}"
    );
}

/// A marker 7 cm from the compiled tool point: the misfit error says that an unknown tool
/// offset explains it (with the offset) and names the unknown target (`--target unknown` on the
/// command line), registered or not.
#[test]
fn misfit_explained_by_a_tool_offset_suggests_target_unknown() {
    let r = Vector3::new(0.04, -0.03, 0.05);
    let tracker = Isometry3::new(Vector3::new(2.0, -0.5, 0.4), Vector3::new(0.1, -0.3, 2.0));
    for register in [false, true] {
        let frame = if register {
            tracker
        } else {
            Isometry3::identity()
        };
        let poses = offset_arm(60, 9, &frame);
        let samples = poses
            .iter()
            .map(|s| Sample::<Ta40>::position(s.q, s.position + s.rotation().unwrap() * r))
            .collect();
        let data = MeasurementSet::new(Measurement::Position, samples).unwrap();
        let options = CalibrationOptions {
            identify: IdentifyOptions::position(),
            register,
            ..CalibrationOptions::default()
        };
        let e = calibrate(&data, None, &options, &mut |_| {})
            .err()
            .expect("the misfit is refused");
        let err = e.to_string();
        // The library names the setting; the command line shows it as its flag.
        assert!(err.contains("the target is unknown"), "{err}");
        assert!(err.contains("a point at (0.040"), "{err}");
        assert!(
            matches!(
                e.root(),
                ta40_calib::Error::Implausible {
                    fix: Some(ta40_calib::Fix {
                        setting: ta40_calib::Setting::Target,
                        value: Some("unknown")
                    }),
                    ..
                }
            ),
            "{e:?}"
        );
        #[cfg(feature = "cli")]
        {
            let shown = ta40_calib::cli::hint::error_message(&e);
            assert!(shown.contains("(pass --target unknown)"), "{shown}");
        }
    }
}

/// On the rigid simulated TA-40 (geometric errors only) the cross-validated choice is the
/// full model, and its calibration is the one `--params all` gives.
#[test]
fn selection_keeps_the_full_model_on_a_rigid_arm() {
    use ta40_calib::model_selection::{calibrate_selected, SelectionOptions};
    use ta40_calib::simulate::Simulator;
    let sim = Simulator::<Ta40>::new(ta40_calib::simulate::SimConfig::default()).unwrap();
    let (train, test) = (
        sim.sample(60, 0).unwrap().data,
        sim.sample(40, 1).unwrap().data,
    );
    let options = CalibrationOptions::default();
    let selection = SelectionOptions {
        tolerance: Some((1e-3, 1e-3)),
    };
    let (c, s) =
        calibrate_selected(&train, Some(&test), &options, &selection, &mut |_| {}).unwrap();
    let s = s.expect("60 poses are enough to select");
    let table = s.table();
    assert_eq!(s.candidates[s.chosen].name, "all identifiable", "{table}");
    assert_eq!(s.candidates.len(), 4, "{table}");
    // Nested: the simpler candidates generalise worse on a rigid arm with 1 mm errors.
    assert!(
        s.candidates[0].score > 10.0 * s.candidates[2].score,
        "{table}"
    );
    assert!(table.contains("← chosen"), "{table}");
    let full = calibrate(&train, Some(&test), &options, &mut |_| {}).unwrap();
    assert_eq!(c.identification.estimate, full.identification.estimate);
}

/// The command line: joint-limit warnings are one line per file and `--quiet` hides them;
/// `--params auto` prints the candidates' table and the predicted against the measured
/// held-out error.
#[test]
fn cli_limit_summary_quiet_and_auto() {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path();
    let frame = Isometry3::identity();
    let (lo, hi) = Ta40::joints()[1].limits.unwrap();
    // Every fourth posture with joint 2 a little beyond its upper limit.
    let mut g = SplitMix64::new(3);
    let samples = offset_arm(40, 11, &frame)
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut q = s.q;
            if i % 4 == 0 {
                q[1] = hi + 0.01 + 0.01 * g.uniform((0.0, 1.0));
            }
            let real = {
                let mut r = q;
                for (r, d) in r.iter_mut().zip(OFFSETS) {
                    *r += d;
                }
                r
            };
            Sample::<Ta40>::pose(q, &Ta40::fk(&real))
        })
        .collect();
    assert!(lo < hi);
    let data = MeasurementSet::new(Measurement::Pose, samples).unwrap();
    std::fs::write(cwd.join("d.csv"), data.to_csv_string()).unwrap();
    std::fs::write(
        cwd.join("h.csv"),
        offset_arm(20, 12, &frame).to_csv_string(),
    )
    .unwrap();
    let run = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_ta40-calib"))
            .args(args)
            .current_dir(cwd)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        (
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (_, err) = run(&["calibrate", "--data", "d.csv", "--out", "a"]);
    let lines: Vec<&str> = err.lines().filter(|l| l.contains("limits")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains("10 joint values outside their limits"),
        "{err}"
    );
    assert!(
        lines[0].contains(&format!("{} on 10 rows", Ta40::joints()[1].name)),
        "{err}"
    );
    let (_, err) = run(&["-q", "calibrate", "--data", "d.csv", "--out", "b"]);
    assert!(!err.contains("limits"), "{err}");
    let (out, _) = run(&[
        "-q",
        "calibrate",
        "--data",
        "d.csv",
        "--holdout",
        "h.csv",
        "--params",
        "auto",
        "--out",
        "c",
    ]);
    assert!(out.contains("← chosen"), "{out}");
    assert!(out.contains("predicted held-out position RMS"), "{out}");
    assert!(out.contains("measured on the held-out set"), "{out}");
    assert!(out.contains("unmodelled floor"), "{out}");
    assert!(
        out.contains("held-out postures inside the identification range"),
        "{out}"
    );
}

/// The extrapolation strata: held-out postures beyond the training set's range of a joint are
/// counted outside (on that joint), the others inside, each stratum with its own RMS.
#[test]
fn holdout_strata_by_identification_range() {
    use ta40_calib::extrapolation::strata;
    use ta40_calib::residual::Residual;
    let frame = Isometry3::identity();
    let train = offset_arm(30, 13, &frame);
    let range = ta40_calib::extrapolation::JointRange::of(&train);
    let (lo, hi) = (range.lo[0], range.hi[0]);
    let mut samples: Vec<_> = offset_arm(4, 14, &frame).iter().cloned().collect();
    // Two postures inside on every joint, one beyond joint 1's range.
    for s in samples.iter_mut().take(2) {
        s.q = train.samples()[0].q;
    }
    samples[2].q = train.samples()[1].q;
    samples[2].q[0] = hi + 0.5 * (hi - lo);
    samples[3].q = train.samples()[2].q;
    let holdout = MeasurementSet::new(Measurement::Pose, samples).unwrap();
    let residual = |e: f64| Residual {
        position: Vector3::new(e, 0.0, 0.0),
        orientation: None,
    };
    let after = [
        residual(1e-6),
        residual(1e-6),
        residual(5e-6),
        residual(1e-6),
    ];
    let s = strata(&train, &holdout, &after);
    assert_eq!(s.inside.0, 3);
    assert_eq!(s.outside.0, 1);
    assert!((s.inside.1 - 1e-6).abs() < 1e-15 && (s.outside.1 - 5e-6).abs() < 1e-15);
    assert_eq!(s.joints, vec![(Ta40::joints()[0].name, 1)]);
    assert!(s.to_string().contains("outside: 1"), "{s}");
}
