//! Where the PUMA 560's generated IK misses the configuration a target came from: many random
//! configurations, each miss printed with the distance from the three singularities of a
//! spherical-wrist arm (wrist: |sin θ5|; elbow: the wrist centre's distance from the elbow's
//! reach boundary, |sin θ3'|; shoulder: the wrist centre's distance from axis 1) and σ_min of
//! the geometric Jacobian. Run with
//! `cargo test --release -p ta40-tests --test ik puma_misses -- --ignored --nocapture`.

use super::completeness::round_trip_oracle;
use super::*;
use ta40_tests::models::{Puma560, Puma560OffsetTool, Puma560Tool};
use ta40_tests::oracle::Oracle;

#[test]
#[ignore = "100,000 configurations: run in release (see the module docs)"]
fn puma_misses() {
    // The tool variants (d6 = 0.1; a tool off the axis) — no miss either (measured).
    for (name, s) in [
        ("PUMA 560 + tool", {
            let o = Oracle::for_model::<Puma560Tool>();
            round_trip_oracle::<Puma560Tool>(&|q| o.fk(q), 100_000, 62)
        }),
        ("PUMA 560 + offset tool", {
            let o = Oracle::for_model::<Puma560OffsetTool>();
            round_trip_oracle::<Puma560OffsetTool>(&|q| o.fk(q), 100_000, 63)
        }),
    ] {
        println!("{name}: {} poses, {} misses", s.poses, s.misses.len());
        assert!(s.misses.is_empty(), "{name}: {:?}", s.misses);
    }
    let o = Oracle::for_model::<Puma560>();
    let s = round_trip_oracle::<Puma560>(&|q| o.fk(q), 100_000, 61);
    println!(
        "PUMA 560: {} poses, {:.3} solutions, worst {:.2e}, {} misses",
        s.poses,
        s.solutions as f64 / s.poses as f64,
        s.worst,
        s.misses.len()
    );
    let mut rng = Rng::new(61);
    let qs: Vec<[f64; 6]> = (0..s.poses)
        .map(|_| random_q::<Puma560>(&mut rng))
        .collect();
    for &(k, sm) in &s.misses {
        let q = qs[k];
        let f = Puma560::frames(&q);
        // Wrist centre = origin of DH frame 4; axis 1 = z of frame 0.
        let w = f[4].translation.vector - f[0].translation.vector;
        let z0 = f[0].rotation * Vector3::z();
        let shoulder = (w - z0 * w.dot(&z0)).norm();
        println!(
            "  #{k}: σ_min {sm:.2e}, |sin q5| {:.2e}, |sin q3| {:.2e}, wrist from axis 1 {:.2e} m, q = {q:?}",
            q[4].sin().abs(),
            q[2].sin().abs(),
            shoulder
        );
    }
}
