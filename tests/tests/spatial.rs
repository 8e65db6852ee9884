//! The §2.2 helpers of `ta40_model::spatial` against nalgebra and against each other.

use nalgebra::{Matrix4, Rotation3, Unit, Vector3};
use rand::RngExt;
use std::f64::consts::PI;
use ta40_model::spatial::{
    dh_matrix, homogeneous, rodrigues_point, rot, rot3, rot_x, rot_y, rot_z, trans, transform_point,
};
use ta40_model::{DhRow, JointKind};
use ta40_tests::sample;

const N: usize = 1000;

fn axis(rng: &mut impl rand::Rng) -> Unit<Vector3<f64>> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm() > 1e-3 {
            return Unit::new_normalize(v);
        }
    }
}

fn vec3(rng: &mut impl rand::Rng) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-2.0..2.0),
        rng.random_range(-2.0..2.0),
        rng.random_range(-2.0..2.0),
    )
}

fn angle(rng: &mut impl rand::Rng) -> f64 {
    rng.random_range(-2.0 * PI..2.0 * PI)
}

#[test]
fn rodrigues_rot_equals_nalgebra_axis_angle() {
    let mut rng = sample::rng(1);
    for _ in 0..N {
        let (k, phi) = (axis(&mut rng), angle(&mut rng));
        let expected = Rotation3::from_axis_angle(&k, phi).into_inner();
        let e = (rot3(&k, phi) - expected).abs().max();
        assert!(e <= 1e-14, "k = {k:?}, φ = {phi}: {e:e}");
        let h = rot(&k, phi);
        assert_eq!(h.fixed_view::<3, 3>(0, 0), rot3(&k, phi));
        assert_eq!(h.fixed_view::<4, 1>(0, 3), Vector3::zeros().push(1.0));
        assert_eq!(h.fixed_view::<1, 3>(3, 0).norm(), 0.0);
    }
}

#[test]
fn rodrigues_point_is_rotation_about_a_line_plus_slide() {
    let mut rng = sample::rng(2);
    for _ in 0..N {
        let (r_p, r_s, k) = (vec3(&mut rng), vec3(&mut rng), axis(&mut rng));
        let (d, phi) = (rng.random_range(-1.0..1.0), angle(&mut rng));
        // Rotate about the line through r_s along k, then slide d along k (Eq. 2.2.1).
        let expected = r_s + Rotation3::from_axis_angle(&k, phi) * (r_p - r_s) + k.into_inner() * d;
        let got = rodrigues_point(&r_p, &r_s, &k, d, phi);
        assert!((got - expected).norm() <= 1e-14, "{got} vs {expected}");
        // The same screw motion as a homogeneous transform: Trans(r_s + d k)·Rot(k, φ)·Trans(−r_s).
        let s = r_s + k.into_inner() * d;
        let t = trans(s.x, s.y, s.z) * rot(&k, phi) * trans(-r_s.x, -r_s.y, -r_s.z);
        assert!((transform_point(&t, &r_p) - expected).norm() <= 1e-14);
        // Points on the axis only slide.
        let on_axis = r_s + k.into_inner() * 0.7;
        let moved = rodrigues_point(&on_axis, &r_s, &k, d, phi);
        assert!((moved - on_axis - k.into_inner() * d).norm() <= 1e-14);
    }
}

#[test]
fn rot_about_coordinate_axes_equals_rot_of_that_axis() {
    let mut rng = sample::rng(3);
    for _ in 0..N {
        let a = angle(&mut rng);
        for (m, k) in [
            (rot_x(a), Vector3::x_axis()),
            (rot_y(a), Vector3::y_axis()),
            (rot_z(a), Vector3::z_axis()),
        ] {
            assert!(
                (m - rot(&k, a)).abs().max() <= 1e-15,
                "axis {k:?}, angle {a}"
            );
        }
        // Right-handed: Rot(z, 90°) takes x to y, Rot(x, 90°) takes y to z, Rot(y, 90°) z to x.
    }
    let q = PI / 2.0;
    let p = |m: Matrix4<f64>, v: Vector3<f64>| transform_point(&m, &v);
    assert!((p(rot_z(q), Vector3::x()) - Vector3::y()).norm() < 1e-15);
    assert!((p(rot_x(q), Vector3::y()) - Vector3::z()).norm() < 1e-15);
    assert!((p(rot_y(q), Vector3::z()) - Vector3::x()).norm() < 1e-15);
}

#[test]
fn dh_matrix_is_the_product_of_eq_2_3_2() {
    let mut rng = sample::rng(4);
    for _ in 0..N {
        let (theta, alpha) = (angle(&mut rng), angle(&mut rng));
        let (d, a) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let product = rot_z(theta) * trans(0.0, 0.0, d) * trans(a, 0.0, 0.0) * rot_x(alpha);
        let e = (dh_matrix(theta, d, a, alpha) - product).abs().max();
        assert!(e <= 1e-15, "θ {theta} d {d} a {a} α {alpha}: {e:e}");
        // DhRow::matrix puts q where the joint kind says (θ for R, d for P).
        let q = rng.random_range(-1.0..1.0);
        let row = |kind| DhRow {
            kind,
            theta,
            d,
            a,
            alpha,
            post: None,
        };
        assert_eq!(
            row(JointKind::Revolute).matrix(q),
            dh_matrix(theta + q, d, a, alpha)
        );
        assert_eq!(
            row(JointKind::Prismatic).matrix(q),
            dh_matrix(theta, d + q, a, alpha)
        );
    }
}

#[test]
fn homogeneous_transforms_compose_as_the_source_says() {
    let mut rng = sample::rng(5);
    for _ in 0..N {
        let (r1, p1) = (rot3(&axis(&mut rng), angle(&mut rng)), vec3(&mut rng));
        let (r2, p2) = (rot3(&axis(&mut rng), angle(&mut rng)), vec3(&mut rng));
        let (t1, t2) = (homogeneous(&r1, &p1), homogeneous(&r2, &p2));
        let r = vec3(&mut rng);
        // T = [R p; 0 1] applied to r is R r + p (Eq. 2.2.4–2.2.5).
        assert!((transform_point(&t1, &r) - (r1 * r + p1)).norm() <= 1e-14);
        // T1·T2 applied = T1 applied after T2.
        let composed = transform_point(&(t1 * t2), &r);
        let sequential = transform_point(&t1, &transform_point(&t2, &r));
        assert!((composed - sequential).norm() <= 1e-14);
        // The product is again [R1 R2, R1 p2 + p1; 0 1].
        assert!(
            (t1 * t2 - homogeneous(&(r1 * r2), &(r1 * p2 + p1)))
                .abs()
                .max()
                <= 1e-14
        );
        // Trans moves a point, rotations about one axis add up.
        assert!((transform_point(&trans(p1.x, p1.y, p1.z), &r) - (r + p1)).norm() <= 1e-15);
        let (a, b) = (angle(&mut rng), angle(&mut rng));
        assert!((rot_z(a) * rot_z(b) - rot_z(a + b)).abs().max() <= 1e-14);
    }
}
