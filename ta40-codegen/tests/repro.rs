//! The reproductions of `tests/fixtures/repro/` (vendor-style files that once broke the compiler): what each
//! one does now.

mod common;
use common::*;

/// Compiles, the model (its generated `fk`: the DH table with the rows' constant `K_i`) equals
/// the independent URDF chain to 1e-10 m / rad, and both counts equal the independent rank.
fn compiles_exactly(name: &str, base: &str, tip: &str) -> ta40_codegen::load::Loaded {
    let (file, text) = fixture(name);
    let (l, v) = compile(&file, &text, None, None).unwrap_or_else(|e| panic!("{name}: {e}"));
    let oracle = Oracle::new(&text, base, tip);
    assert_eq!(oracle.dof, l.model.dof());
    let m = &l.model;
    let exact = max_diff(m, |q| oracle.fk(q), |q| m.fk(q));
    assert!(
        exact.0 <= 1e-10 && exact.1 <= 1e-10,
        "{name}: model off by {exact:?}"
    );
    let zero = vec![0.0; 6 * (m.dof() + 1)];
    assert_eq!(v.pose.count(), fd_rank(m, &zero, 6), "{name}: pose count");
    assert_eq!(
        v.position.count(),
        fd_rank(m, &zero, 3),
        "{name}: position count"
    );
    l
}

#[test]
fn near_antiparallel_1e9_compiles_with_the_residual_after_row_2() {
    let l = compiles_exactly("near_antiparallel_1e-9.urdf", "base", "tool");
    assert_eq!(l.snapped.len(), 1, "{:?}", l.snapped);
    let s = &l.snapped[0];
    assert_eq!(s.joints, ("j2".to_owned(), "j3".to_owned()));
    assert!((s.angle - 1e-9).abs() < 1e-15, "angle {}", s.angle);
    // Nominal table: axes 2 and 3 exactly anti-parallel, no far-away common normal.
    let j2 = &l.model.joints[1];
    assert_eq!(j2.alpha.abs(), std::f64::consts::PI);
    assert!(j2.d.abs() < 1.0 && j2.a.abs() < 1.0, "{j2:?}");
    // The residual K_2 is a rotation of 1e-9 rad about y (and a tiny translation).
    let k = j2.post.expect("row 2 carries K_2");
    let w = k.rotation.scaled_axis();
    assert!((w.y.abs() - 1e-9).abs() < 1e-15, "{w:?}");
    assert!(k.translation.vector.norm() < 1e-15, "{k:?}");
    assert!(l.model.joints.iter().filter(|j| j.post.is_some()).count() == 1);
}

#[test]
fn near_parallel_1e10_compiles_with_the_residual_after_row_2() {
    let l = compiles_exactly("near_parallel_1e-10.urdf", "base", "tool");
    assert!(l.model.joints[1].post.is_some());
    assert_eq!(l.snapped.len(), 1);
    assert_eq!(l.model.joints[1].alpha, 0.0);
    assert!(l
        .model
        .joints
        .iter()
        .all(|j| j.d.abs() < 1.0 && j.a.abs() < 1.0));
}

#[test]
fn near_intersecting_skew_compiles_exactly_without_snapping() {
    // Nothing is nearly parallel here: the table itself is exact.
    let l = compiles_exactly("near_intersecting_skew.urdf", "base", "tool");
    assert!(l.snapped.is_empty());
    assert!(l.model.joints.iter().all(|j| j.post.is_none()));
}

#[test]
fn texture_without_filename_compiles() {
    let (file, text) = fixture("texture_without_filename.urdf");
    let (l, _) = compile(&file, &text, None, None).unwrap();
    // Oracle: the same file without the texture, which urdf-rs then reads.
    let oracle = Oracle::new(&text.replace("<texture/>", ""), "base_link", "tool0");
    let m = &l.model;
    let d = max_diff(m, |q| oracle.fk(q), |q| m.fk(q));
    assert!(d.0 <= 1e-12 && d.1 <= 1e-12, "{d:?}");
    assert_eq!(l.model.dof(), 2);
}

#[test]
fn limit_without_effort_is_accepted_and_keeps_its_limits() {
    let (file, text) = fixture("limit_without_effort.urdf");
    let (l, _) = compile(&file, &text, None, None).unwrap();
    assert_eq!(l.model.joints[1].limits, Some((-2.0, 2.0)));
    let fixed = text.replace(
        r#"<limit lower="-2" upper="2"/>"#,
        r#"<limit lower="-2" upper="2" effort="1" velocity="1"/>"#,
    );
    let oracle = Oracle::new(&fixed, "base_link", "tool0");
    let m = &l.model;
    let d = max_diff(m, |q| oracle.fk(q), |q| m.fk(q));
    assert!(d.0 <= 1e-12 && d.1 <= 1e-12, "{d:?}");
}

#[test]
fn cycle_beside_root_is_an_immediate_error_naming_the_links() {
    let (file, text) = fixture("cycle_beside_root.urdf");
    let t = std::time::Instant::now();
    for tip in [Some("c"), Some("b"), None] {
        let e = load_urdf(&file, &text, None, tip).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("cycle"), "{msg}");
        assert!(
            msg.contains("b → c → b") || msg.contains("c → b → c"),
            "{msg}"
        );
        assert!(e.line == Some(14) || e.line == Some(21), "{msg}");
    }
    assert!(t.elapsed().as_secs_f64() < 1.0);
}
