//! Serial chain (joint axes as lines) → standard DH table + base transform B + tool transform.
//!
//! Frame choices (source §2.3, standard DH):
//! - `z_{i−1}` lies on joint i's axis and points along the URDF `<axis>`, so q keeps the URDF's sign.
//! - Frame 0: origin at the point of joint 1's axis nearest the base link's origin; `x_0` is the
//!   base link's x axis projected onto the plane normal to `z_0` (its y axis if x is along `z_0`).
//!   `B` is whatever remains, so a base link already on joint 1's axis gives `B = I`.
//! - Frame i (0 < i < n), from axis i to axis i+1:
//!   skew → the unique common normal; intersecting → origin at the intersection, `x_i = ±z_{i−1}×z_i`
//!   with the sign that keeps |θ⁰_i| ≤ 90°; parallel or anti-parallel → the common normal through
//!   `o_{i−1}`, i.e. `d_i = 0` as the source prescribes; coincident → `x_i = x_{i−1}`, `a_i = d_i = 0`.
//! - Frame n: `z_n = z_{n−1}` (`a_n = α_n = 0`), origin at the point of axis n nearest the tool
//!   origin, `x_n` the tool's x axis projected onto the plane normal to `z_n` (else `x_{n−1}`).
//!   So a tool frame aligned with axis n gives a pure-translation `T_tool`.

use crate::chain::{AxisLine, Chain};
use crate::dh::{DhJoint, DhModel};
use crate::error::DescError;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

/// Below this sine two axes are parallel; below this distance (m) two lines meet.
const PARALLEL_TOL: f64 = 1e-12;
const MEET_TOL: f64 = 1e-12;
/// DH constants this close to 0 or a multiple of 90° are snapped so the generator can fold them.
const SNAP_TOL: f64 = 1e-13;
/// Largest admissible difference between the URDF chain and the DH model (m, rad).
const CHECK_TOL: f64 = 1e-10;

/// An orthonormal frame during the conversion.
#[derive(Debug, Clone, Copy)]
struct Frame {
    o: Vector3<f64>,
    x: Vector3<f64>,
    z: Vector3<f64>,
}

impl Frame {
    fn iso(&self) -> Isometry3<f64> {
        let y = self.z.cross(&self.x);
        let m = Matrix3::from_columns(&[self.x, y, self.z]);
        let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
        Isometry3::from_parts(Translation3::from(self.o), r)
    }
}

/// Converts a chain into a DH model whose FK equals the chain's for every q, then checks it.
pub fn chain_to_dh(file: &str, chain: &Chain) -> Result<DhModel, DescError> {
    let (lines, tip) = chain.zero_lines();
    let n = lines.len();

    let z0 = lines[0].dir.into_inner();
    let o0 = foot(&lines[0], &Vector3::zeros());
    let x0 = project(&Vector3::x(), &z0)
        .or_else(|| project(&Vector3::y(), &z0))
        .expect("x and y cannot both be parallel to a unit z");
    let mut frames = vec![Frame {
        o: o0,
        x: x0,
        z: z0,
    }];

    for i in 1..n {
        let prev = frames[i - 1];
        let next = &lines[i];
        let w = next.dir.into_inner();
        let cross = prev.z.cross(&w);
        let frame = if cross.norm() > PARALLEL_TOL {
            let (t, s) = closest_params(&prev.o, &prev.z, &next.point, &w);
            let c1 = prev.o + prev.z * t;
            let c2 = next.point + w * s;
            let gap = c2 - c1;
            if gap.norm() > MEET_TOL {
                Frame {
                    o: c2,
                    x: gap.normalize(),
                    z: w,
                }
            } else {
                let mut x = cross.normalize();
                if x.dot(&prev.x) < 0.0 {
                    x = -x;
                }
                Frame { o: c1, x, z: w }
            }
        } else {
            let r = next.point - prev.o;
            let perp = r - prev.z * r.dot(&prev.z);
            if perp.norm() > MEET_TOL {
                Frame {
                    o: prev.o + perp,
                    x: perp.normalize(),
                    z: w,
                }
            } else {
                Frame {
                    o: prev.o,
                    x: prev.x,
                    z: w,
                }
            }
        };
        frames.push(frame);
    }

    let last = frames[n - 1];
    let tip_o = tip.translation.vector;
    let dn = (tip_o - last.o).dot(&last.z);
    let xn = project(&(tip.rotation * Vector3::x()), &last.z).unwrap_or(last.x);
    frames.push(Frame {
        o: last.o + last.z * dn,
        x: xn,
        z: last.z,
    });

    let mut joints = Vec::with_capacity(n);
    for (i, cj) in chain.joints.iter().enumerate() {
        let (f0, f1) = (frames[i], frames[i + 1]);
        let theta = snap_angle(f0.x.cross(&f1.x).dot(&f0.z).atan2(f0.x.dot(&f1.x)));
        let alpha = snap_angle(f0.z.cross(&f1.z).dot(&f1.x).atan2(f0.z.dot(&f1.z)));
        let delta = f1.o - f0.o;
        let d = snap_len(delta.dot(&f0.z));
        let a = snap_len(delta.dot(&f1.x));
        joints.push(DhJoint {
            name: cj.name.clone(),
            kind: cj.kind,
            theta,
            d,
            a,
            alpha,
            limits: cj.limits,
        });
    }
    let base = frames[0].iso();
    let tool = frames[n].iso().inverse() * tip;
    let model = DhModel {
        name: chain.name.clone(),
        joints,
        base,
        tool,
    };
    check_equivalence(file, chain, &model)?;
    Ok(model)
}

/// The FK of the DH model must equal the URDF chain's; a mismatch is reported, never emitted.
fn check_equivalence(file: &str, chain: &Chain, model: &DhModel) -> Result<(), DescError> {
    for k in 0..64 {
        let q = model.sample_q(k);
        let a = chain.fk(&q);
        let b = model.fk(&q);
        let dp = (a.translation.vector - b.translation.vector).norm();
        let dr = a.rotation.angle_to(&b.rotation);
        if dp > CHECK_TOL || dr > CHECK_TOL {
            let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
            return Err(DescError::new(
                file,
                format!(
                    "the standard-DH form of the chain ({}) differs from the URDF by {dp:.3e} m / {dr:.3e} rad; \
                     this happens when consecutive axes are nearly but not exactly parallel — make them parallel or clearly not",
                    names.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// Foot of the perpendicular from `p` onto the line.
fn foot(line: &AxisLine, p: &Vector3<f64>) -> Vector3<f64> {
    let u = line.dir.into_inner();
    line.point + u * (p - line.point).dot(&u)
}

/// Unit component of `v` normal to unit `z`, if it is not (nearly) along `z`.
fn project(v: &Vector3<f64>, z: &Vector3<f64>) -> Option<Vector3<f64>> {
    let p = v - z * v.dot(z);
    (p.norm() > 1e-9).then(|| Unit::new_normalize(p).into_inner())
}

/// Parameters (t, s) of the closest points `o + t·z` and `p + s·w` of two non-parallel lines.
fn closest_params(
    o: &Vector3<f64>,
    z: &Vector3<f64>,
    p: &Vector3<f64>,
    w: &Vector3<f64>,
) -> (f64, f64) {
    let r = p - o;
    let c = z.dot(w);
    let denom = 1.0 - c * c;
    let (rz, rw) = (r.dot(z), r.dot(w));
    ((rz - rw * c) / denom, (rz * c - rw) / denom)
}

/// Lengths within rounding of 0, or of a decimal with at most 12 places (0.08499999999999996 →
/// 0.085), are snapped: the table then reads as the file was written.
fn snap_len(v: f64) -> f64 {
    if v.abs() < SNAP_TOL {
        return 0.0;
    }
    let decimal = (v * 1e12).round() / 1e12;
    if (decimal - v).abs() <= 4.0 * f64::EPSILON * v.abs() {
        decimal
    } else {
        v
    }
}

/// Snaps angles within [`SNAP_TOL`] of a multiple of 90° to that multiple.
pub fn snap_angle(v: f64) -> f64 {
    let quarter = std::f64::consts::FRAC_PI_2;
    let k = (v / quarter).round();
    if (v - k * quarter).abs() < SNAP_TOL {
        match k as i64 {
            0 => 0.0,
            1 => quarter,
            -1 => -quarter,
            2 | -2 => std::f64::consts::PI * k.signum(),
            _ => v,
        }
    } else {
        v
    }
}
