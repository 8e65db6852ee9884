//! The measurement seam, exercised by a kind that exists only here: the tool point seen along
//! fixed beams (an interferometer-like instrument measuring the point's coordinate along each
//! beam direction). It is written against `ta40_calib::measure` alone, in this one file, and
//! identified end to end on simulated data.

use nalgebra::{Isometry3, Vector3};
use ta40_calib::data::{MeasurementSet, Sample, Samples};
use ta40_calib::identify::{identify, identify_kind, IdentifyOptions};
use ta40_calib::measure::{MeasurementKind, SampleRows};
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator};
use ta40_calib::system::Weights;
use ta40_calib::Error;
use ta40_model::{ErrorModel, Measurement, Ta40};

/// The point's coordinate along each (unit) beam direction: one row per beam.
struct Beams {
    directions: Vec<Vector3<f64>>,
}

impl<R: ErrorModel> MeasurementKind<R> for Beams {
    fn name(&self) -> &str {
        "beams"
    }

    fn observation(&self) -> Measurement {
        Measurement::Position
    }

    fn rows(&self) -> usize {
        self.directions.len()
    }

    fn accepts(&self, _set: &dyn Samples<R>) -> Result<(), Error> {
        Ok(())
    }

    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        _setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        let mut out = SampleRows {
            rows: self.directions.len(),
            map: Some([[0.0; 6]; 6]),
            ..SampleRows::EMPTY
        };
        let dp = sample.position - model.translation.vector;
        let w = 1.0 / sample.sigma_position.unwrap_or(weights.position);
        for (r, u) in self.directions.iter().enumerate() {
            out.residual[r] = u.dot(&dp);
            out.weight[r] = w;
            if let Some(map) = out.map.as_mut() {
                map[r][..3].copy_from_slice(u.as_slice());
            }
        }
        out
    }
}

const NOISE: f64 = 5e-6;

fn campaign(seed: u64) -> (Simulator<Ta40>, MeasurementSet<Ta40>) {
    let cfg = SimConfig {
        seed,
        kind: Measurement::Position,
        noise: NoiseModel::Gaussian {
            position: NOISE,
            orientation: NOISE,
        },
        write_sigma: false,
        ..SimConfig::default()
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let data = sim.sample(200, 0).unwrap().data;
    (sim, data)
}

fn options() -> IdentifyOptions {
    IdentifyOptions {
        weights: Weights {
            position: NOISE,
            orientation: NOISE,
        },
        ..IdentifyOptions::position()
    }
}

#[test]
fn three_skewed_beams_identify_the_position_model() {
    let (sim, data) = campaign(31);
    let beams = Beams {
        directions: vec![
            Vector3::new(1.0, 0.2, 0.1).normalize(),
            Vector3::new(-0.3, 1.0, 0.2).normalize(),
            Vector3::new(0.2, 0.4, 1.0).normalize(),
        ],
    };
    let id = identify_kind(&data, &beams, &options()).unwrap();
    assert!(id.converged);
    assert_eq!(id.estimate.len(), 25);
    let truth = sim.equivalent_reduced(Measurement::Position).unwrap();
    let mut worst: f64 = 0.0;
    for (p, t) in id.parameters().iter().zip(&truth) {
        worst = worst.max(((p.value - t) / p.sigma).abs());
    }
    assert!(worst <= 4.5, "largest |estimate − truth| = {worst} σ");
    // The beams see the noise only: σ̂ ≈ 1.
    assert!((0.8..1.25).contains(&id.sigma0), "σ̂ = {}", id.sigma0);
}

#[test]
fn one_beam_cannot_see_the_base_along_the_others() {
    let (_, data) = campaign(32);
    let beams = Beams {
        directions: vec![Vector3::new(0.0, 0.0, 1.0)],
    };
    match identify_kind(&data, &beams, &options()) {
        Err(Error::RankDeficient(d)) => {
            let names: Vec<String> = d.unidentifiable.iter().map(|u| u.name.clone()).collect();
            // A vertical beam never sees the base moving horizontally.
            assert!(names.contains(&"εx0".to_string()), "{names:?}");
            assert!(names.contains(&"εy0".to_string()), "{names:?}");
            assert!(!names.contains(&"εz0".to_string()), "{names:?}");
        }
        other => panic!("expected a rank deficiency, got {other:?}"),
    }
}

#[test]
fn the_built_in_kinds_go_through_the_same_seam() {
    let (_, data) = campaign(33);
    let direct = identify(&data, &options()).unwrap();
    let seam = identify_kind(&data, &Measurement::Position, &options()).unwrap();
    assert_eq!(direct.estimate, seam.estimate);
    assert_eq!(direct.sigma, seam.sigma);
}

#[test]
fn an_identification_made_inconsistent_is_an_error_not_a_panic() {
    let (_, data) = campaign(34);
    let mut id = identify(&data, &options()).unwrap();
    id.estimate.pop();
    let e = id.errors().unwrap_err();
    assert!(
        e.to_string()
            .contains("24 estimates for the 25 position parameters"),
        "{e}"
    );
    assert!(ta40_calib::CalibratedModel::from_identification(&id).is_err());
}
