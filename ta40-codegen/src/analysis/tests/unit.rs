//! Deterministic tests on the hand-built models and the description files.

use super::models::{self, table};
use super::*;
use crate::dh::DhModel;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};

/// Central finite differences of `fk_with_errors` at `eps`: `[Δp; δφ]` per unit error, with
/// `δφ = log(R(ε + h e_j)·R(ε − h e_j)ᵀ) / 2h` (world frame, `R_real = exp([δφ]×)·R`).
pub(super) fn fd_jacobian(model: &DhModel, q: &[f64], eps: &[f64], h: f64) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(6, eps.len());
    for c in 0..eps.len() {
        let (mut plus, mut minus) = (eps.to_vec(), eps.to_vec());
        plus[c] += h;
        minus[c] -= h;
        let (tp, tm) = (
            fk_with_errors(model, q, &plus),
            fk_with_errors(model, q, &minus),
        );
        let dp = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
        let dphi = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
        j.set_column(c, &Vector6::new(dp.x, dp.y, dp.z, dphi.x, dphi.y, dphi.z));
    }
    j
}

/// The hand-built models plus a base transform and a tilted tool, to exercise B and T_tool.
fn fd_models() -> Vec<DhModel> {
    let mut out: Vec<DhModel> = table().into_iter().map(|(m, _, _)| m).collect();
    let mut skew = models::stanford();
    skew.base = Isometry3::from_parts(
        Translation3::new(0.3, -0.2, 0.5),
        UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1),
    );
    skew.tool = Isometry3::from_parts(
        Translation3::new(0.02, -0.05, 0.12),
        UnitQuaternion::from_euler_angles(-0.4, 0.2, 0.9),
    );
    out.push(skew);
    out
}

#[test]
fn jacobian_matches_finite_differences_nominal_and_perturbed() {
    for model in fd_models() {
        let n = model.dof();
        for k in 0..4u64 {
            let q = model.sample_q(100 + k);
            let zero = vec![0.0; 6 * (n + 1)];
            // Nominal, and at ε of a few cm / tens of mrad, where J_l(ω) ≠ I matters.
            for (eps, label) in [
                (zero, "nominal"),
                (random_eps(n, false, 0.05, k), "perturbed"),
            ] {
                let analytic = if label == "nominal" {
                    error_jacobian(&model, &q, None)
                } else {
                    error_jacobian(&model, &q, Some(&eps))
                };
                let fd = fd_jacobian(&model, &q, &eps, 1e-6);
                let d = rel_diff(&analytic, &fd);
                assert!(d < 1e-6, "{} {label} q#{k}: relative {d:e}", model.name);
            }
        }
    }
}

#[test]
fn nominal_jacobian_equals_jacobian_at_zero_error() {
    let m = models::ta40();
    let q = m.sample_q(7);
    let z = vec![0.0; 42];
    assert_eq!(
        error_jacobian(&m, &q, None),
        error_jacobian(&m, &q, Some(&z))
    );
    assert!(
        (fk_with_errors(&m, &q, &z).to_homogeneous() - m.fk(&q).to_homogeneous()).amax() < 1e-15
    );
}

#[test]
fn error_transform_is_translation_then_rotation_and_first_order_eq_2_4_2() {
    // (x, y, z, s, r, p)
    let e = [0.1, -0.2, 0.3, 0.02, -0.03, 0.04];
    let t = error_transform(&e);
    assert_eq!(t.translation.vector, Vector3::new(0.1, -0.2, 0.3));
    let w = t.rotation.scaled_axis();
    assert!((w - Vector3::new(0.04, 0.02, -0.03)).norm() < 1e-15);
    // First order: [[1, −r, s], [r, 1, −p], [−s, p, 1]].
    let h = 1e-8;
    let small = error_transform(&[0.0, 0.0, 0.0, 2.0 * h, 3.0 * h, 5.0 * h]);
    let m = small.rotation.to_rotation_matrix().into_inner();
    let (s, r, p) = (2.0 * h, 3.0 * h, 5.0 * h);
    let expected = nalgebra::Matrix3::new(1.0, -r, s, r, 1.0, -p, -s, p, 1.0);
    assert!((m - expected).amax() < 1e-13);
}

#[test]
fn identity_holds_on_table_models_both_kinds_with_and_without_base() {
    for (model, _, _) in table() {
        let n = model.dof();
        for rel in [false, true] {
            for kind in [Measurement::Pose, Measurement::Position] {
                let red = eliminate(&model, kind, rel);
                for k in 0..8u64 {
                    let q = model.sample_q(1000 + k);
                    let eps = random_eps(n, rel, 1e-3, k);
                    let e = identity_error(&model, &red, &q, &eps);
                    assert!(e < 1e-12, "{} {kind:?} rel={rel}: {e:e}", model.name);
                }
            }
        }
    }
}

#[test]
fn counts_of_the_design_table_and_relative_to_base() {
    for (model, (pose, pos), (rpose, rpos)) in table() {
        for (rel, want) in [(false, (pose, pos)), (true, (rpose, rpos))] {
            for (kind, count) in [(Measurement::Pose, want.0), (Measurement::Position, want.1)] {
                let red = eliminate(&model, kind, rel);
                assert_eq!(red.count(), count, "{} {kind:?} rel={rel}", model.name);
                let chk = check_identifiability(&model, &red, rel, 30);
                assert!(chk.is_ok(), "{}", chk.message(&model.name));
                assert!(chk.suspects.is_empty());
                assert_eq!(chk.numerical_rank, count);
            }
        }
    }
}

#[test]
fn kept_names_and_rows_of_the_ta40() {
    let m = models::ta40();
    let red = eliminate(&m, Measurement::Position, false);
    let names = red.names().join(" ");
    // Frames 0…4 keep x, y, s, p; frame 5 loses s, p (walk back, h = d6 = 0.2);
    // frame 6 keeps its translations (its rotations act through p_tool = 0, i.e. not at all).
    assert_eq!(
        names,
        "εx0 εy0 εs0 εp0 εx1 εy1 εs1 εp1 εx2 εy2 εs2 εp2 εx3 εy3 εs3 εp3 εx4 εy4 εs4 εp4 \
         εx5 εy5 εx6 εy6 εz6"
    );
    for (j, row) in red.rows.iter().enumerate() {
        assert!(
            row.contains(&(red.kept[j], 1.0)),
            "row {j} lacks its own entry"
        );
        assert!(
            row.windows(2).all(|w| w[0].0 < w[1].0),
            "row {j} not sorted"
        );
    }
    // ε*x5 = εx5 + 0.2·εs5 (Eq. 2.6.2 with h = d6).
    let x5 = red
        .kept
        .iter()
        .position(|&i| i == ErrorComponent::X.at(5))
        .unwrap();
    assert!(red.rows[x5]
        .iter()
        .any(|&(i, c)| i == ErrorComponent::S.at(5) && (c - 0.2).abs() < 1e-15));
    assert_eq!(error_name(0), "εx0");
    assert_eq!(error_name(6 * 3 + 3), "εs3");
    assert_eq!(error_name(6 * 6 + 5), "εp6");
}

#[test]
fn relative_to_base_never_mentions_frame_0() {
    for (model, _, _) in table() {
        for kind in [Measurement::Pose, Measurement::Position] {
            let red = eliminate(&model, kind, true);
            assert!(red.kept.iter().all(|&i| i >= 6));
            assert!(red.rows.iter().flatten().all(|&(i, _)| i >= 6));
        }
    }
}

#[test]
fn wrong_reduction_is_caught_with_suspects() {
    // Keep εz0 (redundant by Eq. 2.5.2): rank of G falls short and the check names εz0's family.
    let m = models::ta40();
    let mut red = eliminate(&m, Measurement::Pose, false);
    red.kept.insert(2, 2);
    red.rows.insert(2, vec![(2, 1.0)]);
    let chk = check_identifiability(&m, &red, false, 30);
    assert!(!chk.is_ok());
    assert_eq!((chk.analytic, chk.numerical_rank, chk.g_rank), (31, 30, 30));
    assert!(chk.suspects.contains(&2), "{:?}", chk.suspects);
    let msg = chk.message("ta40");
    assert!(
        msg.contains("εz0") && msg.contains("31") && msg.contains("30"),
        "{msg}"
    );

    // Remove εx6 without folding it anywhere: the rank exceeds the count and εx6 is named.
    let mut red = eliminate(&m, Measurement::Pose, false);
    let at = red
        .kept
        .iter()
        .position(|&i| i == ErrorComponent::X.at(6))
        .unwrap();
    red.kept.remove(at);
    red.rows.remove(at);
    let chk = check_identifiability(&m, &red, false, 30);
    assert!(!chk.is_ok());
    assert_eq!((chk.analytic, chk.numerical_rank, chk.g_rank), (29, 30, 29));
    assert!(
        chk.suspects.contains(&ErrorComponent::X.at(6)),
        "{:?}",
        chk.suspects
    );
}

/// Every description in urdf/ that loads without a chain selection: rules = numerical rank.
#[test]
fn description_files_agree_with_the_numerical_rank() {
    use crate::attr::Source;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).expect("urdf/ directory") {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let source = if name.ends_with(".dh.yaml") {
            Source::Dh { path: name.clone() }
        } else if name.ends_with(".urdf") {
            Source::Urdf {
                path: name.clone(),
                base: None,
                tip: None,
            }
        } else {
            continue;
        };
        let text = std::fs::read_to_string(&path).unwrap();
        let Ok(loaded) = crate::load::load_text(&source, &text, path.clone()) else {
            continue; // needs a base/tip selection, or is a negative fixture
        };
        seen += 1;
        for rel in [false, true] {
            for kind in [Measurement::Pose, Measurement::Position] {
                let red = eliminate(&loaded.model, kind, rel);
                let chk = check_identifiability(&loaded.model, &red, rel, 30);
                assert!(chk.is_ok(), "{}", chk.message(&name));
                let q = loaded.model.sample_q(3);
                let eps = random_eps(loaded.model.dof(), rel, 1e-3, 9);
                assert!(identity_error(&loaded.model, &red, &q, &eps) < 1e-12);
            }
        }
    }
    assert!(seen >= 4, "only {seen} descriptions loaded");
}

/// Prints the counts of every description file and the table models (run with --nocapture).
#[test]
#[ignore]
fn print_counts() {
    for (model, _, _) in table() {
        let tool = model.tool.translation.vector;
        for rel in [false, true] {
            let c: Vec<String> = [Measurement::Pose, Measurement::Position]
                .iter()
                .map(|&k| {
                    let red = eliminate(&model, k, rel);
                    let chk = check_identifiability(&model, &red, rel, 30);
                    format!(
                        "{}: {} (rank {}, G rank {}, σmin {:.2e})",
                        k.name(),
                        chk.analytic,
                        chk.numerical_rank,
                        chk.g_rank,
                        chk.smallest_singular_value_g
                    )
                })
                .collect();
            println!(
                "{} tool {:?} rel={rel}: {}",
                model.name,
                tool.as_slice(),
                c.join("; ")
            );
        }
    }
}

/// `cargo test [--release] -p ta40-codegen timing_ta40 -- --ignored --nocapture --test-threads 1`
/// (best and median of 30 runs: the machine may be shared).
#[test]
#[ignore]
fn timing_ta40_eliminate_and_check() {
    let m = models::ta40();
    let one = |kind| {
        let t = std::time::Instant::now();
        let red = eliminate(&m, kind, false);
        let chk = check_identifiability(&m, &red, false, 30);
        assert!(chk.is_ok());
        t.elapsed()
    };
    for kind in [Measurement::Pose, Measurement::Position] {
        let mut v: Vec<_> = (0..30).map(|_| one(kind)).collect();
        v.sort();
        println!(
            "TA-40 {kind:?}: eliminate + check (30 configs): best {:?}, median {:?}",
            v[0], v[15]
        );
    }
    let mut v: Vec<_> = (0..30)
        .map(|_| one(Measurement::Pose) + one(Measurement::Position))
        .collect();
    v.sort();
    println!("TA-40 both kinds: best {:?}, median {:?}", v[0], v[15]);
}
