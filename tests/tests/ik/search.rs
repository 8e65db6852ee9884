//! The generated 1D-search IK (IK-Geo's 1D search over θ6, Pieper's position sub-problem for
//! joints 1–3) on the offset-wrist 6R of urdf/offset_wrist6.urdf (IRB 140 layout, axis 6 2 cm
//! from the intersection of axes 4 and 5), checked against the URDF oracle (urdf-rs, the file's
//! own joints). 1,000 configurations in CI (debug build); the 10,000 of the acceptance
//! run with `cargo test --release -p ta40-tests --test ik search -- --ignored --nocapture`.

use super::completeness::round_trip_oracle;
use super::families::report_within;
use ta40_model::ik::IkFamily;
use ta40_tests::models::OffsetWrist6;
use ta40_tests::oracle::Oracle;

fn offset_wrist(count: usize, max_missed: f64, sigma: f64) {
    let o = Oracle::for_model::<OffsetWrist6>();
    let s = round_trip_oracle::<OffsetWrist6>(&|q| o.fk(q), count, 51);
    // Measured (seed 51, 256 samples + adaptive refinement): 1,000 → no miss. The 10,000
    // run: offset_wrist_10k.
    report_within::<OffsetWrist6>(&s, max_missed, sigma);
}

#[test]
fn offset_wrist_is_solved_by_the_1d_search() {
    const {
        assert!(matches!(OffsetWrist6::IK_FAMILY, IkFamily::TwoParallel));
        assert!(OffsetWrist6::HAS_ANALYTIC_IK);
    };
    offset_wrist(1_000, 0.002, 1e-3);
}

#[test]
#[ignore = "10,000 configurations: run in release (see the module docs)"]
fn offset_wrist_10k() {
    // Measured (release, 256 samples with the adaptive refinement, ~0.15 s per 1,000 IK calls):
    // 5.002 solutions on average, worst FK(IK) 8.5e-12, 99.95 % found — 5 misses, σ_min
    // 2.2e-4 … 6.4e-3 (near singular: close root pairs next to the stretched elbow or fast
    // branch crossings the refinement does not resolve).
    offset_wrist(10_000, 0.001, 0.01);
}

/// The other description in `urdf/` that gets the 1D search (continuous6: two parallel axes,
/// axes 4 and 5 meeting, continuous joints 1, 4, 6), against its URDF oracle.
#[test]
fn continuous6_is_solved_by_the_1d_search() {
    use ta40_tests::models::{Continuous6, SkewTilted};
    const {
        assert!(Continuous6::HAS_ANALYTIC_IK);
        // The general 6R (no special consecutive axes) gets the elimination (general.rs).
        assert!(SkewTilted::HAS_ANALYTIC_IK);
    };
    let o = Oracle::for_model::<Continuous6>();
    let s = round_trip_oracle::<Continuous6>(&|q| o.fk(q), 300, 52);
    report_within::<Continuous6>(&s, 0.01, 1e-3);
}
