//! Property tests over random DH tables (n = 1…8, random mix of revolute and prismatic joints,
//! special values drawn often).

use super::*;
use crate::dh::{DhJoint, DhModel, JointKind};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// One random DH row.
#[derive(Debug, Clone)]
struct Row {
    kind: JointKind,
    theta: f64,
    d: f64,
    a: f64,
    alpha: f64,
}

fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => Just(0.0),
        2 => Just(FRAC_PI_2),
        2 => Just(-FRAC_PI_2),
        1 => Just(PI),
        4 => -PI..PI,
    ]
}

fn length() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(0.0),
        3 => (0.02f64..1.0, any::<bool>()).prop_map(|(v, neg)| if neg { -v } else { v }),
    ]
}

fn row() -> impl Strategy<Value = Row> {
    (
        prop_oneof![3 => Just(JointKind::Revolute), 1 => Just(JointKind::Prismatic)],
        angle(),
        length(),
        length(),
        angle(),
    )
        .prop_map(|(kind, theta, d, a, alpha)| Row {
            kind,
            theta,
            d,
            a,
            alpha,
        })
}

/// Tool offset: none, on the last joint's axis (frame n's z, where joint n+1 would be — the
/// source's d_n-like offset), or anywhere.
fn tool() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        1 => Just(Vector3::zeros()),
        1 => length().prop_map(|z| Vector3::new(0.0, 0.0, z)),
        2 => (length(), length(), length()).prop_map(|(x, y, z)| Vector3::new(x, y, z)),
    ]
}

fn base() -> impl Strategy<Value = Isometry3<f64>> {
    (
        -1.0f64..1.0,
        -1.0f64..1.0,
        -1.0f64..1.0,
        -PI..PI,
        -1.5f64..1.5,
        -PI..PI,
    )
        .prop_map(|(x, y, z, r, p, w)| {
            Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(r, p, w),
            )
        })
}

fn build(rows: &[Row], tool: Vector3<f64>, base: Isometry3<f64>) -> DhModel {
    DhModel {
        name: "random".into(),
        joints: rows
            .iter()
            .enumerate()
            .map(|(i, r)| DhJoint {
                name: format!("j{}", i + 1),
                kind: r.kind,
                theta: r.theta,
                d: r.d,
                a: r.a,
                alpha: r.alpha,
                limits: None,
                post: None,
                mimic: None,
            })
            .collect(),
        base,
        tool: Isometry3::translation(tool.x, tool.y, tool.z),
    }
}

fn random_model() -> impl Strategy<Value = DhModel> {
    (prop::collection::vec(row(), 1..=8), tool(), base())
        .prop_map(|(rows, tool, base)| build(&rows, tool, base))
}

/// One line per joint, for failure reports.
fn describe(m: &DhModel) -> String {
    let mut s = String::new();
    for (i, j) in m.joints.iter().enumerate() {
        s += &format!(
            "  {} {:?} θ⁰={:.6} d={:.6} a={:.6} α={:.6}\n",
            i + 1,
            j.kind,
            j.theta,
            j.d,
            j.a,
            j.alpha
        );
    }
    s += &format!("  tool {:?}\n", m.tool.translation.vector.as_slice());
    s
}

/// The properties for one model: J_e matches finite differences at a non-zero ε (one
/// configuration), and for both kinds the identity J_e ε = G_e ε* holds at random q and ε and the
/// numerical rank equals the analytic count and the rank of G_e.
fn check_model(m: &DhModel, relative_to_base: bool, seed: u64) -> Result<(), TestCaseError> {
    let n = m.dof();
    let q = m.sample_q(seed);
    let eps = random_eps(n, relative_to_base, 0.02, seed);
    let fd = super::unit::fd_jacobian(m, &q, &eps, 1e-6);
    let d = rel_diff(&error_jacobian(m, &q, Some(&eps)), &fd);
    prop_assert!(
        d < 1e-6,
        "finite differences: relative {d:e}\n{}",
        describe(m)
    );
    for kind in [Measurement::Pose, Measurement::Position] {
        let red = eliminate(m, kind, relative_to_base);
        for k in 0..3u64 {
            let q = m.sample_q(seed.wrapping_add(1 + k));
            let eps = random_eps(n, relative_to_base, 1e-3, seed ^ (k + 17));
            let e = identity_error(m, &red, &q, &eps);
            prop_assert!(e < 1e-12, "{kind:?}: J ε vs G ε*: {e:e}\n{}", describe(m));
        }
        let chk = check_identifiability(m, &red, relative_to_base, 30);
        prop_assert!(
            chk.numerical_rank == chk.analytic && chk.g_rank == chk.analytic && chk.is_ok(),
            "{}\n{}",
            chk.message(&format!("random (relative_to_base = {relative_to_base})")),
            describe(m)
        );
    }
    Ok(())
}

proptest! {
    // 192 + 64 = 256 cases in all; ~10 s in a debug build.
    #![proptest_config(ProptestConfig::with_cases(192))]
    #[test]
    fn rules_match_numerical_rank_on_random_tables(
        m in random_model(),
        relative_to_base in any::<bool>(),
        seed in any::<u64>(),
    ) {
        check_model(&m, relative_to_base, seed)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn rules_match_numerical_rank_on_special_value_tables(
        m in special_model(),
        relative_to_base in any::<bool>(),
        seed in any::<u64>(),
    ) {
        check_model(&m, relative_to_base, seed)?;
    }
}

/// Only special values: lengths in {0, 0.3, −0.5}, angles in {0, ±π/2, π}, half prismatic.
fn special_model() -> impl Strategy<Value = DhModel> {
    let len = || prop_oneof![3 => Just(0.0), 1 => Just(0.3), 1 => Just(-0.5)];
    let ang = || {
        prop_oneof![
            3 => Just(0.0),
            1 => Just(FRAC_PI_2),
            1 => Just(-FRAC_PI_2),
            1 => Just(PI)
        ]
    };
    let row = (
        prop_oneof![Just(JointKind::Revolute), Just(JointKind::Prismatic)],
        ang(),
        len(),
        len(),
        ang(),
    )
        .prop_map(|(kind, theta, d, a, alpha)| Row {
            kind,
            theta,
            d,
            a,
            alpha,
        });
    let tool = (len(), len(), len()).prop_map(|(x, y, z)| Vector3::new(x, y, z));
    (prop::collection::vec(row, 1..=6), tool)
        .prop_map(|(rows, tool)| build(&rows, tool, Isometry3::identity()))
}

/// Draws `count` models from `strategy` and prints every disagreement between the rules and the
/// numerical rank, both kinds (none found so far: 4000 random and 4000 special-value tables,
/// i.e. 16000 checks).
fn explore(strategy: impl Strategy<Value = DhModel>, count: usize) {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new(Config::default());
    let (mut total, mut bad) = (0, 0);
    for _ in 0..count {
        let m = strategy.new_tree(&mut runner).unwrap().current();
        for kind in [Measurement::Pose, Measurement::Position] {
            total += 1;
            let red = eliminate(&m, kind, false);
            let chk = check_identifiability(&m, &red, false, 30);
            if !chk.is_ok() {
                bad += 1;
                println!("{}\n{}", chk.message("random"), describe(&m));
            }
        }
    }
    println!("{bad} of {total} disagree");
}

/// `cargo test -p ta40-codegen explore_ -- --ignored --nocapture` (a few minutes in debug).
#[test]
#[ignore]
fn explore_random_tables() {
    explore(random_model(), 4000);
}

#[test]
#[ignore]
fn explore_special_value_tables() {
    explore(special_model(), 4000);
}

/// Gap statistics: log10 of σ_min(G)/σ_max (kept) and of σ_{k+1}/σ_max of the full stack (the
/// largest discarded one), over random and special models.
#[test]
#[ignore]
fn explore_singular_value_gap() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new(Config::default());
    let mut kept_hist = std::collections::BTreeMap::<i32, usize>::new();
    let mut drop_hist = std::collections::BTreeMap::<i32, usize>::new();
    let mut worst_kept = (1.0f64, String::new());
    for it in 0..1500 {
        let m = if it % 2 == 0 {
            random_model().new_tree(&mut runner).unwrap().current()
        } else {
            special_model().new_tree(&mut runner).unwrap().current()
        };
        let len = characteristic_length(&m);
        for kind in [Measurement::Pose, Measurement::Position] {
            let red = eliminate(&m, kind, false);
            let rows = kind.rows();
            let mut stack = DMatrix::zeros(rows * 30, 6 * (m.dof() + 1));
            for k in 0..30 {
                let mut j = error_jacobian(&m, &m.sample_q(k as u64), None);
                if kind == Measurement::Pose {
                    j.rows_mut(3, 3).scale_mut(len);
                }
                stack
                    .view_mut((rows * k, 0), (rows, j.ncols()))
                    .copy_from(&j.rows(0, rows));
            }
            for mut c in stack.column_iter_mut() {
                let n = c.norm();
                if n > 1e-12 {
                    c /= n;
                } else {
                    c.fill(0.0);
                }
            }
            let mut sv: Vec<f64> = stack.clone().singular_values().iter().cloned().collect();
            sv.sort_by(|a, b| b.partial_cmp(a).unwrap());
            let k = red.count();
            let g = red.select_columns(&stack);
            let gs = g.singular_values();
            let gmin = gs.iter().cloned().fold(f64::INFINITY, f64::min) / sv[0];
            *kept_hist.entry(gmin.log10().floor() as i32).or_default() += 1;
            if gmin < worst_kept.0 {
                worst_kept = (gmin, format!("{kind:?}\n{}", describe(&m)));
            }
            if k < sv.len() {
                let d = (sv[k] / sv[0]).max(1e-300);
                *drop_hist.entry(d.log10().floor() as i32).or_default() += 1;
            }
        }
    }
    println!("log10 σmin(G)/σmax histogram: {kept_hist:?}");
    println!("log10 σ_(k+1)/σmax histogram: {drop_hist:?}");
    println!("worst kept {:e}:\n{}", worst_kept.0, worst_kept.1);
}
