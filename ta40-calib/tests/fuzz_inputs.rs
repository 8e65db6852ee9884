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
