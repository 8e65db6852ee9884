//! Serial chain (joint axes as lines) → standard DH table + base transform B + tool transform.
//!
//! Frame choices (source §2.3, standard DH):
//! - `z_{i−1}` lies on joint i's axis and points along the URDF `<axis>`, so q keeps the URDF's sign.
//! - Frame 0: origin at the point of joint 1's axis nearest the base link's origin; `x_0` is the
//!   base link's x axis projected onto the plane normal to `z_0` (its y axis if x is along `z_0`).
//!   `B` is whatever remains, so a base link already on joint 1's axis gives `B = I`.
//! - Frame i (0 < i < n), from axis i to axis i+1:
//!   skew → the common normal; intersecting (within [`MEET_RTOL`]·L) → origin at the
//!   intersection, `x_i = ±z_{i−1}×z_i` with the sign that keeps |θ⁰_i| ≤ 90°; parallel or
//!   anti-parallel → the common normal through `o_{i−1}`, i.e. `d_i = 0` as the source
//!   prescribes; coincident → `x_i = x_{i−1}`, `a_i = d_i = 0`.
//! - Frame n: `z_n = z_{n−1}` (`a_n = α_n = 0`), origin at the point of axis n nearest the tool
//!   origin, `x_n` the tool's x axis projected onto the plane normal to `z_n` (else `x_{n−1}`).
//!   So a tool frame aligned with axis n gives a pure-translation `T_tool`.
//!
//! # Numerics
//! Each pair is computed in the coordinates of frame i−1, where `z_{i−1} = e_z` exactly: the
//! common-normal direction is `(−w_y, w_x, 0)/|w_xy|` (no cancellation, however small the gap or
//! the angle), `a_i` is the offset along it, and the feet follow from one division by `|w_xy|`.
//! The lines are taken relative to joint 1's frame (its `<origin>` goes into `B`), so a base
//! placed 1e6 m away costs nothing in the arm's own geometry.
//!
//! # Nearly parallel axes
//! Consecutive axes at a small angle β whose common normal lies far away — farther than
//! [`FAR_RTOL`]·L from frame i−1 (in standard DH `d_i ≈ offset/β`: a vendor's π written with 9
//! digits puts it 1e9 m away and the FK then rounds to 1e-7 m) — are *snapped*: the DH row takes
//! them as exactly parallel (anti-parallel), with the common normal through `o_{i−1}`
//! (`d_i = 0`, `α_i = 0` or π), and the residual — the constant rigid displacement `K_i` from the
//! snapped frame i to the frame on the true axis i+1, a rotation by β plus a translation of order
//! β²·L — is kept in the row as [`DhJoint::post`]: `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)·K_i`
//! (Hayati's extra rotation for nearly parallel axes, generalised to the exact rigid residual).
//! DH frame i is the frame *after* `K_i` (on axis i+1, so `A_{i+1}` is a plain DH step from it),
//! and `E_i` sits there. So the generated `fk`, `frames`, `fk_with_errors` and `J_e` equal the
//! URDF chain to rounding for any β (checked at [`CHECK_RTOL`]); the elimination carries frame
//! i−1's folded errors through `K_i` (`crate::analysis::eliminate`) and the rank proof checks
//! the result. A `K_i` equal to the identity to rounding (β below 1e-15) is dropped.
//!
//! Tolerances are relative to the chain's length scale L ([`chain_scale`]): a TA-40 scaled by 3e5
//! or 1e-9 converts to the same table, scaled.

use crate::chain::{AxisLine, Chain};
use crate::dh::{DhJoint, DhModel};
use crate::error::{show, DescError};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

/// Two lines closer than this fraction of L meet (the sign of `x_i` then follows `x_{i−1}`).
pub const MEET_RTOL: f64 = 1e-12;
/// A common normal farther than this multiple of L from frame i−1 makes the pair "nearly
/// parallel" and snapped (see the module docs). At 1e4·L the DH rounding is ~1e-11·L, ten times
/// below [`CHECK_RTOL`]; no built arm has a common normal 10,000 arm lengths away.
pub const FAR_RTOL: f64 = 1e4;
/// DH lengths below this fraction of L are snapped to 0 (angles: [`SNAP_ANGLE`] rad).
pub const SNAP_RTOL: f64 = 1e-13;
/// DH angles this close to a multiple of 90° are snapped so the generator can fold them.
pub const SNAP_ANGLE: f64 = 1e-13;
/// Largest admissible difference between the URDF chain and the converted model: this fraction
/// of L in position (plus the rounding of the base offset), and this many radians.
pub const CHECK_RTOL: f64 = 1e-10;

/// A pair of consecutive axes taken as parallel.
#[derive(Debug, Clone, PartialEq)]
pub struct SnappedPair {
    /// The two joints, in chain order.
    pub joints: (String, String),
    /// The DH frame (1…n−1) whose row (joint `frame`, 1-based) carries `K_i` as its `post`.
    pub frame: usize,
    /// Angle between the axes (from parallel, or from anti-parallel), radians.
    pub angle: f64,
    /// `K_i`: the snapped frame i → the frame on the true axis i+1.
    pub residual: Isometry3<f64>,
}

/// The converted model and the pairs of axes the conversion took as parallel.
#[derive(Debug, Clone)]
pub struct Conversion {
    /// The DH model (rows of snapped pairs carry their `K_i` in [`DhJoint::post`]); its FK
    /// equals the URDF chain to [`CHECK_RTOL`].
    pub model: DhModel,
    /// Pairs of axes taken as parallel.
    pub snapped: Vec<SnappedPair>,
    /// The chain's length scale L (m) the tolerances refer to.
    pub scale: f64,
}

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

    fn y(&self) -> Vector3<f64> {
        self.z.cross(&self.x)
    }

    /// World coordinates of a point given in this frame.
    fn point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.o + self.vector(p)
    }

    /// World coordinates of a vector given in this frame.
    fn vector(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.x * v.x + self.y() * v.y + self.z * v.z
    }

    /// This frame's coordinates of a world vector.
    fn local(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.dot(&self.x), v.dot(&self.y()), v.dot(&self.z))
    }
}

/// The length scale L of a chain: the sum of its joint offsets after the first joint plus the
/// tip offset (the first `<origin>` only places the arm; it goes into `B`), or 1 m when all are 0.
pub fn chain_scale(chain: &Chain) -> f64 {
    let l: f64 = chain
        .joints
        .iter()
        .skip(1)
        .map(|j| j.origin.translation.vector.norm())
        .sum::<f64>()
        + chain.tip.translation.vector.norm();
    if l > 0.0 && l.is_finite() {
        l
    } else {
        1.0
    }
}

/// Converts a chain into a DH model whose FK equals the chain's for every q, then checks it.
/// Nearly parallel pairs are snapped (module docs); [`chain_to_dh_exact`] also lists them.
pub fn chain_to_dh(file: &str, chain: &Chain) -> Result<DhModel, DescError> {
    chain_to_dh_exact(file, chain).map(|c| c.model)
}

/// [`chain_to_dh`] with the pairs of axes that were snapped.
pub fn chain_to_dh_exact(file: &str, chain: &Chain) -> Result<Conversion, DescError> {
    let n = chain.joints.len();
    if n == 0 {
        return Err(DescError::new(file, "the chain has no moving joints"));
    }
    let scale = chain_scale(chain);
    // Lines relative to joint 1's frame; the first origin goes into B.
    let head = chain.joints[0].origin;
    let mut local = chain.clone();
    local.joints[0].origin = Isometry3::identity();
    let (lines, tip) = local.zero_lines();
    let base_link = head.inverse();

    let z0 = lines[0].dir.into_inner();
    let o0 = foot(&lines[0], &base_link.translation.vector);
    let x0 = project(&(base_link.rotation * Vector3::x()), &z0)
        .or_else(|| project(&(base_link.rotation * Vector3::y()), &z0))
        .unwrap_or_else(|| any_normal(&z0));
    let first = Frame {
        o: o0,
        x: x0,
        z: z0,
    };
    // Frame k where A_k ends (`arrive`) and where A_{k+1} starts (`depart`): the same frame
    // unless the pair (k, k+1) was snapped, then depart = arrive · K_k.
    let mut arrive = vec![first];
    let mut depart = vec![first];
    let mut snapped = Vec::new();
    for i in 1..n {
        let prev = depart[i - 1];
        let (a, d, residual) = pair_frames(&prev, &lines[i], scale);
        if let Some((angle, k)) = residual {
            snapped.push(SnappedPair {
                joints: (
                    chain.joints[i - 1].name.clone(),
                    chain.joints[i].name.clone(),
                ),
                frame: i,
                angle,
                residual: k,
            });
        }
        arrive.push(a);
        depart.push(d);
    }
    let last = depart[n - 1];
    let tip_o = tip.translation.vector;
    let dn = (tip_o - last.o).dot(&last.z);
    let xn = project(&(tip.rotation * Vector3::x()), &last.z).unwrap_or(last.x);
    arrive.push(Frame {
        o: last.o + last.z * dn,
        x: xn,
        z: last.z,
    });

    let mut joints = Vec::with_capacity(n);
    for (i, cj) in chain.joints.iter().enumerate() {
        let (f0, f1) = (depart[i], arrive[i + 1]);
        let post = snapped
            .iter()
            .find(|s| s.frame == i + 1)
            .map(|s| s.residual)
            .filter(|k| !is_rounding_identity(k, scale));
        let theta = snap_angle(f0.x.cross(&f1.x).dot(&f0.z).atan2(f0.x.dot(&f1.x)));
        let alpha = snap_angle(f0.z.cross(&f1.z).dot(&f1.x).atan2(f0.z.dot(&f1.z)));
        let delta = f1.o - f0.o;
        let d = snap_len(delta.dot(&f0.z), scale);
        let a = snap_len(delta.dot(&f1.x), scale);
        joints.push(DhJoint {
            name: cj.name.clone(),
            kind: cj.kind,
            theta,
            d,
            a,
            alpha,
            limits: cj.limits,
            post,
            mimic: cj.mimic,
        });
    }
    let base = head * first.iso();
    let tool = arrive[n].iso().inverse() * tip;
    let model = DhModel {
        name: chain.name.clone(),
        joints,
        base,
        tool,
    };
    check_finite(file, &model)?;
    check_equivalence(file, chain, &model, scale)?;
    Ok(Conversion {
        model,
        snapped,
        scale,
    })
}

/// Frames i (arriving, departing) for the pair (axis i = `prev.z` through `prev.o`, `next`), and
/// for a snapped pair its angle and `K_i`.
#[allow(clippy::type_complexity)]
fn pair_frames(
    prev: &Frame,
    next: &AxisLine,
    scale: f64,
) -> (Frame, Frame, Option<(f64, Isometry3<f64>)>) {
    // Frame i−1 coordinates: axis i is the z axis through the origin.
    let w = prev.local(&next.dir.into_inner());
    let p = prev.local(&(next.point - prev.o));
    let h = w.x.hypot(w.y); // sin of the angle between the axes
    let meet = MEET_RTOL * scale;
    if h > 0.0 {
        let nrm = Vector3::new(-w.y, w.x, 0.0) / h; // common-normal direction
        let m = Vector3::new(-w.x, -w.y, 0.0) / h; // z × nrm
        let s = p.dot(&m) / h; // foot of the common normal on axis i+1: p + s·w
        let foot2 = p + w * s;
        let far = FAR_RTOL * scale;
        if s.is_finite() && foot2.iter().all(|v| v.is_finite()) && s.abs().max(foot2.z.abs()) <= far
        {
            let a = foot2.dot(&nrm);
            let x = if a.abs() > meet {
                nrm * a.signum()
            } else if nrm.x < 0.0 {
                -nrm // keep x_i on the side of x_{i−1}: |θ⁰_i| ≤ 90°
            } else {
                nrm
            };
            let f = Frame {
                o: prev.point(&foot2),
                x: prev.vector(&x),
                z: next.dir.into_inner(),
            };
            return (f, f, None);
        }
    }
    // Parallel, anti-parallel, or nearly so with the common normal far away: snap.
    let sign = if w.z < 0.0 { -1.0 } else { 1.0 };
    let pivot = p - w * p.dot(&w); // point of axis i+1 nearest o_{i−1}
    let perp = Vector3::new(pivot.x, pivot.y, 0.0);
    let x_loc = if perp.norm() > meet {
        perp.normalize()
    } else {
        Vector3::x()
    };
    let arrive = Frame {
        o: prev.point(&perp),
        x: prev.vector(&x_loc),
        z: prev.z * sign,
    };
    if h == 0.0 {
        // Exactly parallel: the snapped line is axis i+1 itself, nothing to move.
        return (arrive, arrive, None);
    }
    // The frame on the true axis nearest the snapped one: origin = foot of the snapped origin on
    // axis i+1, z = the true direction, x = x_i turned by the smallest rotation taking z_i to it.
    let z_loc = Vector3::new(0.0, 0.0, sign);
    let turn =
        UnitQuaternion::rotation_between(&z_loc, &w).unwrap_or_else(UnitQuaternion::identity);
    let xt = turn * x_loc;
    let xt = (xt - w * xt.dot(&w)).normalize();
    let ot = p + w * (perp - p).dot(&w);
    let true_frame = Frame {
        o: prev.point(&ot),
        x: prev.vector(&xt),
        z: next.dir.into_inner(),
    };
    let k = arrive.iso().inverse() * true_frame.iso();
    let angle = h.atan2(w.z.abs());
    (arrive, true_frame, Some((angle, k)))
}

/// A `K_i` that is the identity to rounding (β ≲ 1e-15 rad, translation ≲ 1e-15·L): dropped,
/// so that such a row is a plain DH row (the FK changes by less than the rounding).
fn is_rounding_identity(k: &Isometry3<f64>, scale: f64) -> bool {
    k.rotation.angle() <= 4.0 * f64::EPSILON
        && k.translation.vector.norm() <= 4.0 * f64::EPSILON * scale
}

/// Every number of the model must be finite; a non-finite one names the joint (or B / T_tool).
fn check_finite(file: &str, model: &DhModel) -> Result<(), DescError> {
    let iso_ok = |t: &Isometry3<f64>| {
        t.translation.vector.iter().all(|v| v.is_finite())
            && t.rotation.coords.iter().all(|v| v.is_finite())
    };
    for (i, j) in model.joints.iter().enumerate() {
        let vals = [j.theta, j.d, j.a, j.alpha];
        if !vals.iter().all(|v| v.is_finite()) || !j.post.as_ref().is_none_or(iso_ok) {
            let next = model
                .joints
                .get(i + 1)
                .map(|n| format!(" and `{}`", show(&n.name)))
                .unwrap_or_default();
            return Err(DescError::new(
                file,
                format!(
                    "converting the axes of joints `{}`{next} gave a non-finite DH value (θ = {}, d = {}, a = {}, α = {}); please report this description",
                    show(&j.name), j.theta, j.d, j.a, j.alpha
                ),
            ));
        }
    }
    for (what, t) in [
        ("base transform B", &model.base),
        ("tool transform", &model.tool),
    ] {
        if !iso_ok(t) {
            return Err(DescError::new(
                file,
                format!(
                    "converting the chain gave a non-finite {what}; please report this description"
                ),
            ));
        }
    }
    Ok(())
}

/// The model must equal the URDF chain (a mismatch is reported, never emitted; `NaN` fails
/// too).
fn check_equivalence(
    file: &str,
    chain: &Chain,
    model: &DhModel,
    scale: f64,
) -> Result<(), DescError> {
    let reach = scale + chain.joints[0].origin.translation.vector.norm();
    let tol_p = CHECK_RTOL * scale + 64.0 * f64::EPSILON * reach;
    for k in 0..64 {
        let q = model.sample_q(k);
        let a = chain.fk(&q);
        let b = model.fk(&q);
        let dp = (a.translation.vector - b.translation.vector).norm();
        let dr = a.rotation.angle_to(&b.rotation);
        if !(dp <= tol_p && dr <= CHECK_RTOL) {
            let names: Vec<String> = model.joints.iter().map(|j| show(&j.name)).collect();
            return Err(DescError::new(
                file,
                format!(
                    "the standard-DH form of the chain ({}) differs from the URDF by {dp:.3e} m / {dr:.3e} rad (tolerance {tol_p:.1e} m / {CHECK_RTOL:.0e} rad); please report this description",
                    crate::error::show_list(names.iter().map(String::as_str))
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

/// Some unit vector normal to unit `z`.
fn any_normal(z: &Vector3<f64>) -> Vector3<f64> {
    let e = if z.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (e - z * e.dot(z)).normalize()
}

/// Lengths within `SNAP_RTOL·scale` of 0, or within rounding of a decimal with at most 12 places
/// (0.08499999999999996 → 0.085), are snapped: the table then reads as the file was written.
fn snap_len(v: f64, scale: f64) -> f64 {
    if v.abs() < SNAP_RTOL * scale {
        return 0.0;
    }
    let decimal = (v * 1e12).round() / 1e12;
    if (decimal - v).abs() <= 4.0 * f64::EPSILON * v.abs() {
        decimal
    } else {
        v
    }
}

/// Snaps angles within [`SNAP_ANGLE`] of a multiple of 90° to that multiple.
pub fn snap_angle(v: f64) -> f64 {
    let quarter = std::f64::consts::FRAC_PI_2;
    let k = (v / quarter).round();
    if (v - k * quarter).abs() < SNAP_ANGLE {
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
