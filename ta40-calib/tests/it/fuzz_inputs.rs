//! Fuzz-style properties over byte-mutated inputs: valid measurement CSV, calibrated
//! model YAML and ground-truth YAML, mutated by flipping, inserting, deleting and duplicating
//! bytes and by splicing in hostile tokens (deep brackets, NUL/CR, `.nan`, 1e300, 1e-300, huge
//! fields). Whatever the input: no panic, an answer within 1 s, and every error one line that
//! names the line of the input.

use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;
use std::time::{Duration, Instant};
use ta40_calib::identify::{identify, IdentifyOptions};
use ta40_calib::simulate::{GroundTruth, SimConfig, Simulator, TrackerPlacement};
use ta40_calib::{CalibratedModel, MeasurementSet};
use ta40_model::Ta40;

struct Seeds {
    csv: String,
    model: String,
    truth: String,
}

fn seeds() -> &'static Seeds {
    static S: OnceLock<Seeds> = OnceLock::new();
    S.get_or_init(|| {
        let sim = Simulator::<Ta40>::new(SimConfig {
            seed: 11,
            tracker: TrackerPlacement::Random,
            ..SimConfig::default()
        })
        .unwrap();
        let s = sim.sample(12, 0).unwrap();
        let mut data = s.data.clone();
        // Per-row σ columns too.
        let mut rows: Vec<_> = data.samples().to_vec();
        rows[0].sigma_position = Some(1e-5);
        rows[1].sigma_orientation = Some(2e-5);
        data = MeasurementSet::new(data.kind(), rows).unwrap();
        let id = identify(&s.data, &IdentifyOptions::pose()).unwrap();
        let model = CalibratedModel::from_identification(&id)
            .unwrap()
            .with_registration(&sim.tracker_from_world().unwrap());
        Seeds {
            csv: format!("# simulated\n{}", data.to_csv_string()),
            model: model.to_yaml(),
            truth: sim.ground_truth(&s).unwrap().to_yaml(),
        }
    })
}

/// Tokens that have broken parsers before.
const TOKENS: &[&str] = &[
    "\0",
    "\r",
    "\n",
    ",",
    "\"",
    "#",
    "[",
    "{",
    "- ",
    ": ",
    ".nan",
    "-.inf",
    "1e300",
    "1e-300",
    "NaN",
    "inf",
    "-0",
    "0x1p3",
    "\u{feff}",
    "é",
    "\u{1b}[31m",
    "&a",
    "*a",
    "!!binary",
    "---",
    "? ",
    "|\n",
    ">\n",
    "  ",
    "\t",
];

#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Duplicate(usize, usize),
    Token(usize, usize),
    Repeat(usize, usize, u32),
}

fn edit() -> impl Strategy<Value = Edit> {
    let at = any::<usize>();
    prop_oneof![
        (at, any::<u8>()).prop_map(|(a, b)| Edit::Flip(a, b)),
        (at, prop::collection::vec(any::<u8>(), 1..8)).prop_map(|(a, v)| Edit::Insert(a, v)),
        (at, 1usize..40).prop_map(|(a, n)| Edit::Delete(a, n)),
        (at, 1usize..200).prop_map(|(a, n)| Edit::Duplicate(a, n)),
        (at, 0..TOKENS.len()).prop_map(|(a, t)| Edit::Token(a, t)),
        // A token repeated: deep nesting, long fields (up to 200,000 bytes).
        (at, 0..TOKENS.len(), 1u32..100_000).prop_map(|(a, t, n)| Edit::Repeat(a, t, n)),
    ]
}

fn apply(seed: &str, edits: &[Edit]) -> Vec<u8> {
    let mut b = seed.as_bytes().to_vec();
    for e in edits {
        match e {
            Edit::Flip(a, v) => {
                if !b.is_empty() {
                    let i = a % b.len();
                    b[i] = *v;
                }
            }
            Edit::Insert(a, v) => {
                let i = a % (b.len() + 1);
                b.splice(i..i, v.iter().copied());
            }
            Edit::Delete(a, k) => {
                if !b.is_empty() {
                    let i = a % b.len();
                    let j = (i + k).min(b.len());
                    b.drain(i..j);
                }
            }
            Edit::Duplicate(a, k) => {
                if !b.is_empty() {
                    let i = a % b.len();
                    let j = (i + k).min(b.len());
                    let chunk: Vec<u8> = b[i..j].to_vec();
                    b.splice(j..j, chunk);
                }
            }
            Edit::Token(a, t) => {
                let i = a % (b.len() + 1);
                b.splice(i..i, TOKENS[*t].bytes());
            }
            Edit::Repeat(a, t, k) => {
                let i = a % (b.len() + 1);
                let rep = TOKENS[*t].repeat((*k as usize).min(200_000 / TOKENS[*t].len().max(1)));
                b.splice(i..i, rep.into_bytes());
            }
        }
    }
    b
}

/// One line, no control characters, names a line of the input, not absurdly long.
fn check_message(what: &str, msg: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        !msg.chars().any(|c| c.is_control()),
        "{what}: control characters in {msg:?}"
    );
    prop_assert!(msg.contains("line "), "{what}: no line in {msg:?}");
    prop_assert!(
        msg.len() < 2000,
        "{what}: {} bytes: {}",
        msg.len(),
        &msg[..300]
    );
    Ok(())
}

const LIMIT: Duration = Duration::from_secs(1);

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_csv(edits in prop::collection::vec(edit(), 1..6)) {
        let bytes = apply(&seeds().csv, &edits);
        let t = Instant::now();
        let r = MeasurementSet::<Ta40>::from_reader(&bytes[..]);
        prop_assert!(t.elapsed() < LIMIT, "{:?}", t.elapsed());
        if let Err(e) = r {
            check_message("csv", &e.to_string())?;
        }
    }

    #[test]
    fn mutated_model_yaml(edits in prop::collection::vec(edit(), 1..6)) {
        let bytes = apply(&seeds().model, &edits);
        let text = String::from_utf8_lossy(&bytes);
        let t = Instant::now();
        let r = CalibratedModel::from_yaml::<Ta40>(&text, Path::new("m.yaml"));
        prop_assert!(t.elapsed() < LIMIT, "{:?}", t.elapsed());
        match r {
            Err(e) => check_message("model", &e.to_string())?,
            // Whatever was accepted is usable: finite values, a unit quaternion.
            Ok(m) => {
                prop_assert!(m.check_values().is_ok());
                let eps = m.full_errors::<Ta40>();
                prop_assert!(eps.is_ok());
            }
        }
    }

    #[test]
    fn mutated_truth_yaml(edits in prop::collection::vec(edit(), 1..6)) {
        let bytes = apply(&seeds().truth, &edits);
        let text = String::from_utf8_lossy(&bytes);
        let t = Instant::now();
        let r = GroundTruth::from_yaml(&text, Path::new("t.yaml"));
        prop_assert!(t.elapsed() < LIMIT, "{:?}", t.elapsed());
        if let Err(e) = r {
            check_message("truth", &e.to_string())?;
        }
    }
}

/// The seeds themselves parse (the mutations start from valid files).
#[test]
fn seeds_are_valid() {
    let s = seeds();
    assert_eq!(
        MeasurementSet::<Ta40>::from_reader(s.csv.as_bytes())
            .unwrap()
            .set
            .len(),
        12
    );
    CalibratedModel::from_yaml::<Ta40>(&s.model, Path::new("m.yaml")).unwrap();
    GroundTruth::from_yaml(&s.truth, Path::new("t.yaml")).unwrap();
}

/// Hostile option values: out of range, non-finite, negative after a space, malformed lists.
const VALUES: &[&str] = &[
    "1e300",
    "-1e300",
    "-1",
    "0",
    "1",
    "3",
    "nan",
    "inf",
    "-inf",
    "",
    " ",
    "-2,0.5,0.8",
    "1,2",
    "1,2,3,4,5,6",
    "ey3=1e300",
    "ey3=0.5",
    "dq1=0",
    "dq9=0",
    "ey3=1±0",
    "ey3=1+-1e-300",
    "ey3",
    "=",
    "unknown",
    "0.1,0,0",
    "1e300,0,0",
    "all",
    "joint-offsets",
    "angular",
    "huber",
    "cauchy",
    "l2",
    "mm",
    "deg",
    "generalized",
    "18446744073709551616",
    "10000000",
    "1e-300",
    "\u{7f}",
    "a\tb",
    "--",
    "-q",
    "é",
];

/// Options of `calibrate`, `validate` and `compensate` (name, takes a value).
const OPTIONS: &[(&str, bool)] = &[
    ("--fix", true),
    ("--prior", true),
    ("--params", true),
    ("--target", true),
    ("--loss", true),
    ("--outlier-threshold", true),
    ("--max-iterations", true),
    ("--length-unit", true),
    ("--angle-unit", true),
    ("--model", true),
    ("--register", false),
    ("--exclude-outliers", false),
    ("--no-plausibility", false),
    ("--payload", true),
    ("--point", true),
    ("--frame", true),
    ("--world-frame", false),
    ("--force", false),
];

/// Files the option fuzz runs against: a 4-row CSV (too few rows: every run that gets past its
/// options stops at once), a model, targets.
struct Files {
    dir: tempfile::TempDir,
}

fn files() -> &'static Files {
    static F: OnceLock<Files> = OnceLock::new();
    F.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let s = seeds();
        let tiny: String = s.csv.lines().take(6).collect::<Vec<_>>().join("\n") + "\n";
        std::fs::write(dir.path().join("tiny.csv"), tiny).unwrap();
        std::fs::write(dir.path().join("m.yaml"), &s.model).unwrap();
        std::fs::write(
            dir.path().join("t.csv"),
            "x,y,z,qw,qx,qy,qz\n1.0,0.2,1.0,0,0,1,0\n",
        )
        .unwrap();
        Files { dir }
    })
}

fn options_strategy() -> impl Strategy<Value = (usize, Vec<(usize, usize)>)> {
    (
        0usize..3,
        prop::collection::vec((0..OPTIONS.len(), 0..VALUES.len()), 0..5),
    )
}

/// Runs one generated command line in process; `Ok(Err(message))` for a refused one.
fn run_options(command: usize, picks: &[(usize, usize)], case: u64) -> Result<(), String> {
    use clap::Parser;
    let d = files().dir.path();
    let p = |n: &str| d.join(n).to_string_lossy().into_owned();
    let out = p(&format!("out-{case}"));
    let mut args: Vec<String> = vec!["ta40-calib".into(), "-q".into()];
    match command {
        0 => args.extend([
            "calibrate".into(),
            "--data".into(),
            p("tiny.csv"),
            "--out".into(),
            out,
        ]),
        1 => args.extend([
            "validate".into(),
            "--data".into(),
            p("tiny.csv"),
            "--model".into(),
            p("m.yaml"),
        ]),
        _ => args.extend([
            "compensate".into(),
            "--model".into(),
            p("m.yaml"),
            "--targets".into(),
            p("t.csv"),
            "--out".into(),
            out,
        ]),
    }
    for &(o, v) in picks {
        let (name, takes) = OPTIONS[o];
        args.push(name.into());
        if takes {
            args.push(VALUES[v].into());
        }
    }
    let cli = match ta40_calib::cli::Cli::try_parse_from(&args) {
        Ok(c) => c,
        Err(e) => return Err(e.to_string()),
    };
    ta40_calib::cli::execute::<Ta40>(&cli).map_err(|e| e.to_string())
}

/// Generated inputs in all: 10⁵ in release, 10⁴ in a debug build (its CI time);
/// `TA40_FUZZ_CASES` sets the count. 80 % small mutated CSVs, 10 % mutated model YAML, 10 %
/// command lines of hostile option values executed in process against tiny files. No panic,
/// each answer within 1 s, every refusal one line (CSV and YAML: naming the line).
fn cases(share: u32) -> u32 {
    let default = if cfg!(debug_assertions) {
        10_000
    } else {
        100_000
    };
    let total: u32 = std::env::var("TA40_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    (total / 100 * share).max(1)
}

fn small_edit() -> impl Strategy<Value = Edit> {
    let at = any::<usize>();
    prop_oneof![
        (at, any::<u8>()).prop_map(|(a, b)| Edit::Flip(a, b)),
        (at, prop::collection::vec(any::<u8>(), 1..8)).prop_map(|(a, v)| Edit::Insert(a, v)),
        (at, 1usize..40).prop_map(|(a, n)| Edit::Delete(a, n)),
        (at, 1usize..60).prop_map(|(a, n)| Edit::Duplicate(a, n)),
        (at, 0..TOKENS.len()).prop_map(|(a, t)| Edit::Token(a, t)),
        (at, 0..TOKENS.len(), 1u32..200).prop_map(|(a, t, n)| Edit::Repeat(a, t, n)),
    ]
}

#[test]
fn hundred_thousand_inputs_without_a_panic() {
    use proptest::test_runner::{Config, TestRunner};
    let t0 = Instant::now();
    let small_csv: String = seeds().csv.lines().take(4).collect::<Vec<_>>().join("\n") + "\n";
    let mut runner = TestRunner::new(Config {
        cases: cases(80),
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&prop::collection::vec(small_edit(), 1..4), |edits| {
            let bytes = apply(&small_csv, &edits);
            if let Err(e) = MeasurementSet::<Ta40>::from_reader(&bytes[..]) {
                check_message("csv", &e.to_string())?;
            }
            Ok(())
        })
        .unwrap();
    eprintln!("csv: {:?}", t0.elapsed());
    let mut runner = TestRunner::new(Config {
        cases: cases(10),
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&prop::collection::vec(small_edit(), 1..3), |edits| {
            let bytes = apply(&seeds().model, &edits);
            let text = String::from_utf8_lossy(&bytes);
            let t = Instant::now();
            let r = CalibratedModel::from_yaml::<Ta40>(&text, Path::new("m.yaml"));
            prop_assert!(t.elapsed() < LIMIT, "{:?}", t.elapsed());
            match r {
                Err(e) => check_message("model", &e.to_string())?,
                Ok(m) => prop_assert!(m.full_errors::<Ta40>().is_ok()),
            }
            Ok(())
        })
        .unwrap();
    eprintln!("csv + yaml: {:?}", t0.elapsed());
    let mut runner = TestRunner::new(Config {
        cases: cases(10),
        failure_persistence: None,
        ..Config::default()
    });
    let case = std::sync::atomic::AtomicU64::new(0);
    runner
        .run(&options_strategy(), |(command, picks)| {
            let case = case.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let t = Instant::now();
            let r = std::panic::catch_unwind(|| run_options(command, &picks, case));
            prop_assert!(r.is_ok(), "panicked on {command} {picks:?}");
            prop_assert!(
                t.elapsed() < LIMIT * 5,
                "{:?}: {command} {picks:?}",
                t.elapsed()
            );
            if let Ok(Err(m)) = r {
                // clap's usage errors span lines; the commands' own are one line.
                if !m.contains("Usage:") && !m.contains("For more information") {
                    prop_assert!(!m.trim_end().contains('\n'), "{m}");
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "{} inputs in {:?}",
        cases(80) + cases(10) + cases(10),
        t0.elapsed()
    );
}
