//! The measurement CSV: line-numbered errors, limit warnings, exact round trip, no panics.

use proptest::prelude::*;
use ta40_calib::data::{DataErrorKind, Location, MeasurementSet, Sample};
use ta40_calib::{Error, Overwrite};
use ta40_model::nalgebra::{Quaternion, Vector3};
use ta40_model::{Measurement, Ta40};

type Set = MeasurementSet<Ta40>;

const HEAD: &str = "q1,q2,q3,q4,q5,q6,x,y,z";
const HEAD_POSE: &str = "q1,q2,q3,q4,q5,q6,x,y,z,qw,qx,qy,qz";

fn err(text: &str) -> (Location, DataErrorKind) {
    let e = Set::from_reader(text.as_bytes()).unwrap_err();
    (e.location, e.kind)
}

#[test]
fn wrong_field_count_names_the_line() {
    let text = format!("{HEAD}\n0,0,0,0,0,0,1,2,3\n0,0,0,0,0,0,1,2\n");
    let (loc, kind) = err(&text);
    assert_eq!(loc, Location::Line(3));
    assert_eq!(
        kind,
        DataErrorKind::WrongFieldCount {
            expected: 9,
            found: 8
        }
    );
}

#[test]
fn comments_and_blank_lines_keep_line_numbers() {
    let text = format!("# campaign 3\n{HEAD}\n\n0,0,0,0,0,0,1,2,3\n# pause\n0,0,0,0,0,0,1,x,3\n");
    let e = Set::from_reader(text.as_bytes()).unwrap_err();
    assert_eq!(e.to_string(), "line 6: column `y`: `x` is not a number");
}

#[test]
fn non_numbers_nan_and_infinity_are_errors() {
    for (cell, nan) in [
        ("abc", false),
        ("1,5", false),
        ("NaN", true),
        ("inf", true),
        ("-infinity", true),
        ("", false),
    ] {
        let text = format!("{HEAD}\n0,0,0,0,0,0,1,{cell},3\n");
        let (loc, kind) = err(&text);
        if cell == "1,5" {
            // An unquoted comma is an extra field.
            assert!(matches!(
                kind,
                DataErrorKind::WrongFieldCount { found: 10, .. }
            ));
            continue;
        }
        assert_eq!(loc, Location::Line(2), "{cell}");
        match kind {
            DataErrorKind::NonFinite { column, .. } => assert!(nan && column == "y"),
            DataErrorKind::NotANumber { column, text } => {
                assert!(!nan && column == "y" && text == cell)
            }
            other => panic!("{cell}: {other:?}"),
        }
    }
}

#[test]
fn header_errors() {
    let cases = [
        (
            "q1,q2,q3,q4,q5,q6,x,y,z,x",
            DataErrorKind::DuplicateColumn("x".into()),
        ),
        (
            "q1,q2,q3,q4,q5,q6,x,y,z,w",
            DataErrorKind::UnknownColumn {
                column: "w".into(),
                joints: ta40_calib::data::joint_columns::<Ta40>(),
            },
        ),
        (
            "q1,q2,q3,q4,q5,q6,x,y",
            DataErrorKind::MissingColumn("z".into()),
        ),
        (
            "q1,q2,q3,q4,q5,q6,x,y,z,qw,qx",
            DataErrorKind::IncompleteQuaternion,
        ),
        (
            "q1,q2,q3,q4,q5,q6,x,y,z,sigma_r",
            DataErrorKind::SigmaWithoutOrientation,
        ),
        (
            "q1,q2,q3,q4,q5,x,y,z",
            DataErrorKind::WrongJointCount {
                robot: Ta40::NAME,
                expected: 6,
                found: 5,
                highest: 5,
            },
        ),
        (
            "q1,q2,q3,q4,q5,q6,q7,x,y,z",
            DataErrorKind::WrongJointCount {
                robot: Ta40::NAME,
                expected: 6,
                found: 7,
                highest: 7,
            },
        ),
    ];
    for (head, want) in cases {
        let (loc, kind) = err(&format!("{head}\n"));
        assert_eq!((loc, kind), (Location::Line(1), want), "{head}");
    }
    assert_eq!(err("").1, DataErrorKind::NoHeader);
    assert_eq!(err("# only a comment\n").1, DataErrorKind::NoHeader);
}

#[test]
fn quaternion_and_sigma_checks() {
    let text = format!("{HEAD_POSE}\n0,0,0,0,0,0,1,2,3,1,0,0,0\n0,0,0,0,0,0,1,2,3,0.9,0,0,0\n");
    let (loc, kind) = err(&text);
    assert_eq!(loc, Location::Line(3));
    assert!(matches!(kind, DataErrorKind::NotUnitQuaternion { .. }));
    let text = format!("{HEAD},sigma_p\n0,0,0,0,0,0,1,2,3,-1e-5\n");
    assert!(matches!(
        err(&text).1,
        DataErrorKind::NonPositiveSigma { .. }
    ));
}

#[test]
fn columns_in_any_order_and_case_optional_sigma() {
    let text =
        "Z,y,X,q6,q5,q4,q3,q2,q1,sigma_p\n3,2,1,0.6,0.5,0.4,0.3,0.2,0.1,\n3,2,1,0,0,0,0,0,0,2e-5\n";
    let set = Set::from_reader(text.as_bytes()).unwrap().set;
    assert_eq!(set.kind(), Measurement::Position);
    let s = set.samples()[0];
    assert_eq!(s.q, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    assert_eq!(s.position, Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(s.sigma_position, None);
    assert_eq!(set.samples()[1].sigma_position, Some(2e-5));
}

#[test]
fn joints_outside_limits_are_warnings() {
    // Joint 1 limit ±120°, joint 6 continuous.
    let text = format!("{HEAD}\n2.5,0,0,0,0,100,1,2,3\n0,0,0,0,0,0,1,2,3\n");
    let loaded = Set::from_reader(text.as_bytes()).unwrap();
    assert_eq!(loaded.set.len(), 2);
    assert_eq!(loaded.warnings.len(), 1);
    let w = &loaded.warnings[0];
    assert_eq!((w.line, w.sample, w.value), (Some(2), 0, 2.5));
    assert!(w.to_string().starts_with("line 2: joint "), "{w}");
}

#[test]
fn file_errors_name_the_path_and_line() {
    let dir = tempdir();
    let path = dir.join("m.csv");
    std::fs::write(&path, format!("{HEAD}\n0,0,0,0,0,0,1,2,NaN\n")).unwrap();
    let e = Set::read_csv(&path).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("m.csv: line 2: column `z`"), "{msg}");
    assert!(matches!(
        Set::read_csv(dir.join("none.csv")),
        Err(Error::Io { .. })
    ));
}

fn tempdir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!(
        "ta40-calib-csv-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sample_strategy() -> impl Strategy<Value = Sample<Ta40>> {
    // Any finite bit pattern within the accepted magnitude (larger ones folded into it).
    let f = any::<f64>()
        .prop_filter("finite", |v| v.is_finite())
        .prop_map(|v| {
            if v.abs() > ta40_calib::data::MAX_ABS_VALUE {
                v % ta40_calib::data::MAX_ABS_VALUE
            } else {
                v
            }
        });
    (
        proptest::array::uniform6(f.clone()),
        proptest::array::uniform3(f),
        proptest::array::uniform4(-1.0f64..1.0),
        proptest::option::of(1e-9f64..1.0),
        proptest::option::of(1e-9f64..1.0),
    )
        .prop_filter_map("non-zero quaternion", |(q, p, c, sp, sr)| {
            let qt = Quaternion::new(c[0], c[1], c[2], c[3]);
            let n = qt.norm();
            (n > 1e-3).then(|| Sample {
                orientation: Some(qt / n),
                sigma_position: sp,
                sigma_orientation: sr,
                ..Sample::position(q, Vector3::from(p))
            })
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Whatever the bytes, the loader returns; it never panics.
    #[test]
    fn loader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = Set::from_reader(&bytes[..]);
    }

    /// CSV-like text reaches the field parsers.
    #[test]
    fn loader_never_panics_on_csv_like_text(
        head in prop::sample::select(vec![HEAD, HEAD_POSE, "q1,q2,q3,q4,q5,q6,x,y,z,sigma_p", "x,y"]),
        body in "([-0-9.eE,\"naif# \\r\\n]|NaN|inf|q1){0,200}",
    ) {
        let _ = Set::from_reader(format!("{head}\n{body}").as_bytes());
    }

    /// Writing then reading gives the same set, bit for bit (full pose with per-row σ).
    #[test]
    fn round_trip_is_exact(samples in proptest::collection::vec(sample_strategy(), 0..8), pose in any::<bool>()) {
        let set = Set::new(Measurement::Pose, samples).unwrap();
        let set = if pose { set } else { set.positions_only() };
        let text = set.to_csv_string();
        let back = Set::from_reader(text.as_bytes()).unwrap().set;
        prop_assert_eq!(&back, &set);
        // Bitwise (PartialEq would accept 0.0 == -0.0).
        for (a, b) in back.iter().zip(set.iter()) {
            for (x, y) in a.q.iter().zip(&b.q) {
                prop_assert_eq!(x.to_bits(), y.to_bits());
            }
        }
    }
}

#[test]
fn writer_refuses_to_overwrite_unless_asked() {
    let dir = tempdir();
    let path = dir.join("out.csv");
    let _ = std::fs::remove_file(&path);
    let text = format!("{HEAD}\n0.1,0,0,0,0,0,1,2,3\n");
    let set = Set::from_reader(text.as_bytes()).unwrap().set;
    set.write_csv(&path, Overwrite::Never).unwrap();
    let before = std::fs::read_to_string(&path).unwrap();
    assert!(matches!(
        set.positions_only().write_csv(&path, Overwrite::Never),
        Err(Error::OutputExists(_))
    ));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
    set.write_csv(&path, Overwrite::Allow).unwrap();
    assert_eq!(Set::read_csv(&path).unwrap().set, set);
}

/// A streamed file that changes between passes — same row count, even the same size and
/// modification time — is an error naming the file, never a calibration of one file with the
/// statistics of another.
#[test]
fn a_streamed_file_that_changes_between_passes_is_an_error() {
    use ta40_calib::data::{CsvSource, Samples};
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("m.csv");
    let row = |x: &str| format!("0.1,0.2,0.3,0.4,0.5,0.6,{x},0.2,0.9\n");
    std::fs::write(&p, format!("{HEAD}\n{}{}", row("0.5"), row("0.6"))).unwrap();
    let src = CsvSource::<Ta40>::open(&p, 1.0, 1.0).unwrap();
    let count = |s: &CsvSource<Ta40>| {
        let mut n = 0;
        s.for_each(&mut |_, _, _| {
            n += 1;
            Ok(())
        })
        .map(|_| n)
    };
    assert_eq!(count(&src).unwrap(), 2);
    // Rewritten in place: same length, same row count, modification time put back.
    let modified = std::fs::metadata(&p).unwrap().modified().unwrap();
    std::fs::write(&p, format!("{HEAD}\n{}{}", row("0.5"), row("0.7"))).unwrap();
    std::fs::File::options()
        .write(true)
        .open(&p)
        .unwrap()
        .set_modified(modified)
        .unwrap();
    let e = count(&src).unwrap_err().to_string();
    assert!(
        e.contains("m.csv: the file changed while it was being read"),
        "{e}"
    );
    // A new modification time alone (the first content back) is caught before the pass.
    std::fs::write(&p, format!("{HEAD}\n{}{}", row("0.5"), row("0.6"))).unwrap();
    std::fs::File::options()
        .write(true)
        .open(&p)
        .unwrap()
        .set_modified(modified + std::time::Duration::from_secs(1))
        .unwrap();
    let e = count(&src).unwrap_err().to_string();
    assert!(e.contains("the file changed"), "{e}");
}
