//! The generated error model of every description, against independent oracles:
//! an errored DH product written here, central finite differences of `fk_with_errors`, the
//! identity `J_e ε = G_e ε*` (Eq. 2.5.6) and the numerical rank of stacked Jacobians.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix4, Rotation3, Vector3};
use rand::{Rng, RngExt};
use ta40_model::{ErrorModel, FixedMatrix, FixedVector, Measurement};
use ta40_tests::oracle::mat::dh_link;
use ta40_tests::sample::{random_q, rng};
use ta40_tests::{for_each_model, Model};

/// Poses sampled per model and check.
const POSES: usize = 20;

fn random_eps<M: ErrorModel>(r: &mut impl Rng, sigma_t: f64, sigma_r: f64) -> M::Errors {
    let mut e = M::Errors::zeros();
    for (v, id) in e.as_mut().iter_mut().zip(M::error_ids()) {
        let s = if id.component.is_rotation() {
            sigma_r
        } else {
            sigma_t
        };
        *v = s * r.random_range(-1.0..1.0);
    }
    e
}

/// `ΔX = [Δp; δφ]` with `R_a = exp([δφ]×)·R_b` (the error model's convention).
fn delta(a: &Isometry3<f64>, b: &Isometry3<f64>) -> DVector<f64> {
    let dp = a.translation.vector - b.translation.vector;
    let w = (a.rotation * b.rotation.inverse()).scaled_axis();
    DVector::from_column_slice(&[dp.x, dp.y, dp.z, w.x, w.y, w.z])
}

/// `B·E_0·A_1·E_1⋯A_n·E_n·T_tool` with `E = Trans(x, y, z)·exp([(p, s, r)]×)`, written with the
/// tests' own DH matrices and nalgebra's exponential map — independent of the generated code.
fn oracle_fk_with_errors<M: ErrorModel>(q: &[f64], eps: &[f64]) -> Matrix4<f64> {
    let e = |k: usize| -> Matrix4<f64> {
        if !M::BASE_ERRORS && k == 0 {
            return Matrix4::identity();
        }
        let b = 6 * if M::BASE_ERRORS { k } else { k - 1 };
        let w = Vector3::new(eps[b + 5], eps[b + 3], eps[b + 4]);
        let mut m = Rotation3::new(w).to_homogeneous();
        m[(0, 3)] = eps[b];
        m[(1, 3)] = eps[b + 1];
        m[(2, 3)] = eps[b + 2];
        m
    };
    let mut t = M::base().to_homogeneous() * e(0);
    // One value per DH row (a `<mimic>` row follows its leader).
    let q = ta40_model::row_values(M::row_joints(), q);
    for (i, row) in M::dh().iter().enumerate() {
        let (theta, d) = row.theta_d(q[i]);
        t *= dh_link(theta, d, row.a, row.alpha);
        if let Some(k) = &row.post {
            t *= k.to_homogeneous(); // K_i of a nearly parallel pair
        }
        t *= e(i + 1);
    }
    t * M::tool().to_homogeneous()
}

fn fk_with_errors_matches_oracle<M: Model + ErrorModel>() {
    let mut r = rng(11);
    for _ in 0..POSES {
        let q = random_q::<M>(&mut r);
        let eps = random_eps::<M>(&mut r, 0.05, 0.05);
        let a = M::fk_with_errors(&q, &eps).to_homogeneous();
        let b = oracle_fk_with_errors::<M>(q.as_ref(), eps.as_ref());
        ta40_tests::compare::assert_pose_eq(&a, &b, 1e-12, 1e-12, M::RUST_NAME);
        let nominal = M::fk_with_errors(&q, &M::Errors::zeros()).to_homogeneous();
        ta40_tests::compare::assert_pose_eq(
            &nominal,
            &M::fk(&q).to_homogeneous(),
            1e-12,
            1e-12,
            M::RUST_NAME,
        );
    }
}

/// Central differences of `fk_with_errors` at `eps`.
fn fd_jacobian<M: ErrorModel>(q: &M::Joints, eps: &M::Errors) -> DMatrix<f64> {
    let h = 1e-6;
    let base = M::fk_with_errors(q, eps);
    let mut j = DMatrix::zeros(6, M::N_ERRORS);
    for c in 0..M::N_ERRORS {
        let (mut p, mut m) = (*eps, *eps);
        p.as_mut()[c] += h;
        m.as_mut()[c] -= h;
        let d = (delta(&M::fk_with_errors(q, &p), &base) - delta(&M::fk_with_errors(q, &m), &base))
            / (2.0 * h);
        j.set_column(c, &d);
    }
    j
}

fn jacobian_matches_finite_differences<M: Model + ErrorModel>() {
    let mut r = rng(12);
    for k in 0..POSES {
        let q = random_q::<M>(&mut r);
        let nominal = M::Errors::zeros();
        let at = if k % 2 == 0 {
            nominal
        } else {
            random_eps::<M>(&mut r, 0.01, 0.01)
        };
        let j = if k % 2 == 0 {
            M::error_jacobian(&q).to_dmatrix()
        } else {
            M::error_jacobian_at(&q, &at).to_dmatrix()
        };
        let fd = fd_jacobian::<M>(&q, &at);
        let rel = (&j - &fd).norm() / j.norm();
        assert!(
            rel <= 1e-6,
            "{}: J_e vs finite differences, relative {rel:.2e}",
            M::RUST_NAME
        );
    }
}

fn linearisation_error_is_second_order<M: Model + ErrorModel>() {
    let mut r = rng(13);
    for _ in 0..POSES {
        let q = random_q::<M>(&mut r);
        let eps = random_eps::<M>(&mut r, 1e-3, 1e-3);
        let j = M::error_jacobian(&q).to_dmatrix();
        let nominal = M::fk(&q);
        let residual = |s: f64| {
            let mut e = eps;
            e.as_mut().iter_mut().for_each(|v| *v *= s);
            let lin = &j * DVector::from_column_slice(e.as_ref());
            (delta(&M::fk_with_errors(&q, &e), &nominal) - lin).norm()
        };
        let (r1, r2) = (residual(1.0), residual(0.5));
        let ratio = r1 / r2;
        assert!(
            (3.6..=4.4).contains(&ratio),
            "{}: halving ε should quarter the linearisation error: {r1:.3e} → {r2:.3e} (ratio {ratio:.3})",
            M::RUST_NAME
        );
    }
}

fn reduced_identity_holds<M: Model + ErrorModel>() {
    let mut r = rng(14);
    for _ in 0..POSES {
        let q = random_q::<M>(&mut r);
        let eps = random_eps::<M>(&mut r, 1.0, 1.0);
        let full = M::error_jacobian(&q).to_dmatrix() * DVector::from_column_slice(eps.as_ref());
        let gp = M::independent_jacobian_pose(&q).to_dmatrix()
            * DVector::from_column_slice(M::reduce_pose(&eps).as_ref());
        let rel = (&full - &gp).norm() / full.norm();
        assert!(
            rel <= 1e-12,
            "{}: J_e ε vs G_e ε* (pose), relative {rel:.2e}",
            M::RUST_NAME
        );
        let gq = M::independent_jacobian_position(&q).to_dmatrix()
            * DVector::from_column_slice(M::reduce_position(&eps).as_ref());
        let top = full.rows(0, 3).into_owned();
        let rel = (&top - &gq).norm() / top.norm();
        assert!(
            rel <= 1e-12,
            "{}: J_e ε vs G_e ε* (position), relative {rel:.2e}",
            M::RUST_NAME
        );
        // G_e is exactly the kept columns of J_e, at the nominal and at an errored chain.
        let at = random_eps::<M>(&mut r, 0.01, 0.01);
        for kind in [Measurement::Pose, Measurement::Position] {
            let je = M::error_jacobian_at(&q, &at).to_dmatrix();
            let picked = je
                .rows(0, kind.rows())
                .select_columns(M::kept_indices(kind).iter());
            let g = M::independent_jacobian_dyn(kind, &q, &at);
            assert!(
                (picked - g).norm() <= 1e-14 * je.norm(),
                "{}: G_e columns",
                M::RUST_NAME
            );
        }
    }
}

/// Numerical rank of `m` after scaling every column to unit norm (columns that are zero up to
/// rounding, e.g. a rotation about the measured point, stay zero).
fn rank_scaled(mut m: DMatrix<f64>) -> usize {
    let largest = m.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    for mut c in m.column_iter_mut() {
        let n = c.norm();
        if n > 1e-9 * largest {
            c /= n;
        } else {
            c.fill(0.0);
        }
    }
    let sv = m.svd(false, false).singular_values;
    let tol = sv.max() * 1e-9;
    sv.iter().filter(|&&s| s > tol).count()
}

fn rank_equals_generated_count<M: Model + ErrorModel>() {
    let mut r = rng(15);
    for kind in [Measurement::Pose, Measurement::Position] {
        let rows = kind.rows();
        let qs: Vec<_> = (0..40).map(|_| random_q::<M>(&mut r)).collect();
        let mut full = DMatrix::zeros(rows * qs.len(), M::N_ERRORS);
        let count = M::independent_count(kind);
        let mut g = DMatrix::zeros(rows * qs.len(), count);
        for (k, q) in qs.iter().enumerate() {
            let j = M::error_jacobian(q).to_dmatrix();
            full.view_mut((rows * k, 0), (rows, M::N_ERRORS))
                .copy_from(&j.rows(0, rows));
            let gk = M::independent_jacobian_dyn(kind, q, &M::Errors::zeros());
            g.view_mut((rows * k, 0), (rows, count)).copy_from(&gk);
        }
        assert_eq!(
            rank_scaled(full),
            count,
            "{} {kind:?}: rank of stacked J_e",
            M::RUST_NAME
        );
        assert_eq!(
            rank_scaled(g),
            count,
            "{} {kind:?}: G_e must have full column rank",
            M::RUST_NAME
        );
    }
}

#[test]
fn fk_with_errors_equals_an_independent_errored_chain() {
    for_each_model!(fk_with_errors_matches_oracle);
}

#[test]
fn error_jacobian_equals_finite_differences() {
    for_each_model!(jacobian_matches_finite_differences);
}

#[test]
fn linearisation_error_is_second_order_in_eps() {
    for_each_model!(linearisation_error_is_second_order);
}

#[test]
fn independent_jacobian_reproduces_the_full_one() {
    for_each_model!(reduced_identity_holds);
}

#[test]
fn numerical_rank_equals_generated_count() {
    for_each_model!(rank_equals_generated_count);
}

/// TA-40 calibrated relative to its own base: no E_0.
#[derive(ta40_model::Robot)]
#[robot(urdf = "../urdf/ta40.urdf", tip = "tool0", relative_to_base)]
struct Ta40RelativeToBase;

impl Model for Ta40RelativeToBase {
    const RUST_NAME: &'static str = "Ta40RelativeToBase";
    const SOURCE: ta40_tests::Description = ta40_tests::Description::Urdf {
        path: "../urdf/ta40.urdf",
        base: None,
        tip: Some("tool0"),
    };
}

#[test]
fn relative_to_base_drops_e0() {
    type R = Ta40RelativeToBase;
    const { assert!(!R::BASE_ERRORS) };
    assert_eq!(R::N_ERRORS, 36);
    assert!(R::error_ids().iter().all(|id| id.frame >= 1));
    fk_with_errors_matches_oracle::<R>();
    jacobian_matches_finite_differences::<R>();
    reduced_identity_holds::<R>();
    rank_equals_generated_count::<R>();
}

/// The elimination's counts table (docs/design.md).
#[test]
fn counts_of_the_design_table() {
    use ta40_tests::*;
    fn counts<M: ErrorModel>() -> (usize, usize) {
        (
            M::independent_count(Measurement::Pose),
            M::independent_count(Measurement::Position),
        )
    }
    assert_eq!(counts::<Ta40Urdf>(), (30, 25));
    assert_eq!(counts::<Ta40Dh>(), (30, 25));
    assert_eq!(counts::<Puma560Tool>(), (30, 25));
    assert_eq!(counts::<Ur5>(), (30, 25));
    assert_eq!(counts::<Puma560OffsetTool>(), (30, 27));
    assert_eq!(counts::<Puma560>(), (30, 21));
    assert_eq!(counts::<Stanford>(), (28, 23));
    assert_eq!(counts::<Scara>(), (20, 15));
    // Names read like the source.
    let names: Vec<String> = Ta40Urdf::kept(Measurement::Pose)
        .iter()
        .take(4)
        .map(|i| i.name())
        .collect();
    assert_eq!(names, ["εx0", "εy0", "εs0", "εp0"]);
}
