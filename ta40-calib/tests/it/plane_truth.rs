//! Plane contacts against a truth the model did not make (the TA-40's URDF chain with every
//! joint origin rigidly perturbed, tests/it/common/truth.rs): 150 contacts of the true probe
//! tip with one plane, found by Newton along joint 2 on the true arm, σ 1 µm along the normal,
//! 150 held-out contacts. What the elimination keeps is checked against an independent
//! numerical rank: the SVD of a central-difference Jacobian of the contact residuals over the
//! URDF chain's own complete error parametrisation (a rigid displacement inside every joint,
//! after the base and at the tip; `UrdfOracle::fk_err`), the probe tip's offset and the plane.

use crate::common;

use common::truth::{configurations, Joints, TrueArm};
use nalgebra::{DMatrix, Matrix4, Vector3, Vector4};
use ta40_calib::eliminate::{identify_eliminating, Eliminated, Reason};
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::param::{Geometric, Linear, Parametrisation};
use ta40_calib::setup::{Contact, PlaneContacts, PlaneGuess, TargetSet};
use ta40_calib::solve::scale::uniform_scale;
use ta40_calib::system::Weights;
use ta40_calib::MeasurementSet;
use ta40_model::{ErrorModel, Measurement, Ta40};

const SIGMA: f64 = 1e-6;
const HEIGHT: f64 = 0.45;

fn options() -> IdentifyOptions {
    IdentifyOptions {
        weights: Weights {
            position: SIGMA,
            orientation: SIGMA,
        },
        ..IdentifyOptions::pose()
    }
}

/// The probe tip, 30 mm off the last joint's axis.
fn tool() -> TargetSet {
    TargetSet::new(vec![Vector3::new(0.03, 0.0, 0.05)]).unwrap()
}

/// `count` contacts of the true tip with the plane `z = HEIGHT`, from configurations `seed`.
fn contacts(truth: &TrueArm, seed: u64, count: usize, sigma: f64) -> MeasurementSet<Ta40> {
    let set = truth.contacts(
        &configurations(seed, 2 * count),
        0,
        &Vector3::z(),
        HEIGHT,
        1,
        sigma,
    );
    assert!(set.len() >= count, "{} contacts", set.len());
    set.subset(&(0..count).collect::<Vec<_>>())
}

fn kind(set: &MeasurementSet<Ta40>) -> PlaneContacts {
    PlaneContacts {
        targets: tool(),
        planes: vec![PlaneGuess::fit::<Ta40>(set, &tool(), 0).unwrap()],
        contact: Contact::Point,
    }
}

/// RMS distance of the held-out contacts from the calibrated plane, through the calibrated
/// model and tip (m).
fn held_out(out: &Eliminated<Ta40>, kind: &PlaneContacts, held: &MeasurementSet<Ta40>) -> f64 {
    let eps = out.identification.errors().unwrap();
    let plane = kind.plane_at(0, &out.setup);
    let tip = tool().offset(0, &out.setup);
    let ss: f64 = held
        .iter()
        .map(|s| {
            let x = Ta40::fk_with_errors(&s.q, &eps).transform_point(&tip.into());
            (plane.normal.dot(&x.coords) - plane.offset).powi(2)
        })
        .sum();
    (ss / held.len() as f64).sqrt()
}

/// The contact residuals `n·x − h` of the true chain displaced by `p` (the chain's
/// `6·(steps + 2)` displacements, then the tip's offset change, then the plane's tilt about x
/// and y and its height change), at the contacts' joints; with `face`, a flush contact's two
/// tilt components `(n × R·face)_x, _y` follow each distance, in units of `sigma_r` per σ of
/// the distance (whitened alike).
fn residuals(truth: &TrueArm, qs: &[Joints], p: &[f64], face: Option<f64>) -> Vec<f64> {
    let c = 6 * (truth.chain.steps.len() + 2);
    let tip = truth.targets[0] + Vector3::new(p[c], p[c + 1], p[c + 2]);
    let n = Vector3::new(p[c + 4], -p[c + 3], 1.0).normalize();
    let h = HEIGHT + p[c + 5];
    let mut out = Vec::new();
    for q in qs {
        let t: Matrix4<f64> = truth.chain.fk_err(q.as_ref(), Some(&p[..c]));
        let x = t * Vector4::new(tip.x, tip.y, tip.z, 1.0);
        out.push(n.dot(&x.xyz()) - h);
        if let Some(ratio) = face {
            let g = n.cross(&(t.fixed_view::<3, 3>(0, 0) * FACE));
            out.extend([g.x / ratio, g.y / ratio]);
        }
    }
    out
}

/// Singular values (largest first) of the central-difference Jacobian of [`residuals`] at the
/// truth, lengths in m and angles in rad scaled by 1 m.
fn independent_spectrum(truth: &TrueArm, qs: &[Joints], face: Option<f64>) -> Vec<f64> {
    let cols = 6 * (truth.chain.steps.len() + 2) + 6;
    let h = 1e-6;
    let rows = residuals(truth, qs, &vec![0.0; cols], face).len();
    let mut j = DMatrix::zeros(rows, cols);
    for c in 0..cols {
        let (mut up, mut down) = (vec![0.0; cols], vec![0.0; cols]);
        up[c] = h;
        down[c] = -h;
        let (a, b) = (
            residuals(truth, qs, &up, face),
            residuals(truth, qs, &down, face),
        );
        for i in 0..rows {
            j[(i, c)] = (a[i] - b[i]) / (2.0 * h);
        }
    }
    let mut s: Vec<f64> = j
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// A relative singular value above this is a determined combination; the FD Jacobian's floor
/// is ~1e-11, the weakest combination the contacts determine ~6e-5 (`-- --nocapture`).
const RANK_TOLERANCE: f64 = 1e-7;

fn geometric() -> Geometric {
    Geometric {
        observation: Measurement::Pose,
    }
}

fn calibrate(
    set: &MeasurementSet<Ta40>,
    kind: &PlaneContacts,
    params: &dyn Parametrisation<Ta40>,
) -> Eliminated<Ta40> {
    identify_eliminating(set, kind, params, &options(), &mut |_| {}).unwrap()
}

/// Every kept unknown (the arm's, then the setup's) with its value and σ.
fn kept(out: &Eliminated<Ta40>) -> Vec<(String, f64, f64)> {
    let id = &out.identification;
    id.unknowns
        .iter()
        .chain(&id.setup)
        .map(|u| (u.name.clone(), u.value, u.sigma))
        .collect()
}

/// The general arm (every joint origin moved, σ 1 mm / 1 mrad), the full geometric model:
/// held-out contacts at the noise, the number kept equal to the independent rank, the scale
/// named, every estimate within 4σ of the equivalent truth — the same unknowns fitted to the
/// true arm's noise-free contacts (which that fit reproduces to < 1% of σ).
#[test]
fn general_arm_at_the_independent_rank() {
    let truth = TrueArm::new(4, 1e-3, 1e-3, tool().offsets(), 0.0);
    let set = contacts(&truth, 52, 150, SIGMA);
    let held = contacts(&truth, 53, 150, SIGMA);
    let kind = kind(&set);
    let out = calibrate(&set, &kind, &geometric());
    let rms = held_out(&out, &kind, &held);
    let e = &out.elimination;
    assert!(rms <= 1.2 * SIGMA, "held-out {rms:e}");
    assert_eq!(e.dropped[0].reason, Reason::UniformScale, "{:?}", e.dropped);
    assert!(e.dropped[1..]
        .iter()
        .all(|d| d.reason == Reason::Combination));
    // The independent rank, at the true arm and the exact contacts.
    let exact = contacts(&truth, 52, 150, 1e-9);
    let qs: Vec<Joints> = exact.iter().map(|s| s.q).collect();
    let spectrum = independent_spectrum(&truth, &qs, None);
    let strong = spectrum
        .iter()
        .filter(|&&v| v > RANK_TOLERANCE * spectrum[0])
        .count();
    assert_eq!(
        e.count(),
        strong,
        "kept {:?}; spectrum {spectrum:?}",
        e.kept
    );
    // The equivalent truth: the same gauge, fitted to the exact contacts.
    let kind0 = self::kind(&exact);
    let eq = calibrate(&exact, &kind0, &geometric());
    let rms0 = held_out(&eq, &kind0, &exact);
    assert!(rms0 < 0.01 * SIGMA, "the noise-free fit leaves {rms0:e}");
    assert_eq!(eq.elimination.kept, e.kept);
    let mut worst: f64 = 0.0;
    for ((name, v, s), (_, t, _)) in kept(&out).iter().zip(kept(&eq)) {
        let z = (v - t) / s;
        assert!(z.abs() <= 4.0, "{name}: {v:e} vs {t:e} (σ {s:e})");
        worst = worst.max(z.abs());
    }
    // A first guess exactly along joint 1's nominal axis (a campaign file's `[0, 0, 1]`): at the
    // nominal geometry the two weakest combinations (joint 1's frame moved along the plane,
    // seen only through the real axis's tilt) have no effect and are held; the prediction
    // stays at the noise.
    let mut along = kind.clone();
    along.planes[0] = PlaneGuess {
        normal: Vector3::z(),
        offset: HEIGHT,
    };
    let exact_normal = calibrate(&set, &along, &geometric());
    let rms_along = held_out(&exact_normal, &along, &held);
    assert!(rms_along <= 1.2 * SIGMA, "held-out {rms_along:e}");
    eprintln!(
        "plane, general arm, first guess along joint 1's axis: {} unknowns, held-out {:.3} µm",
        exact_normal.elimination.count(),
        rms_along * 1e6
    );
    eprintln!(
        "plane, general arm, 150 contacts σ 1 µm: {} unknowns (independent rank {strong}; weakest kept {:.1e}, next {:.1e} of the largest), held-out {:.3} µm, σ̂ {:.3}, largest |z| {worst:.2} vs the equivalent truth (noise-free fit {:.4} µm); dropped: {}",
        e.count(),
        spectrum[strong - 1] / spectrum[0],
        spectrum[strong] / spectrum[0],
        rms * 1e6,
        out.identification.sigma0,
        rms0 * 1e6,
        e.dropped.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("; ")
    );
}

/// Rotation-only errors of the URDF joint origins (σ 1 mrad, no translation): they move the
/// DH lengths too, so the angular subset does not span them (documented: its held-out error is
/// far above the noise); the default, all of `ε*`, predicts the held-out contacts at the noise.
#[test]
fn rotation_only_errors_need_the_default() {
    let truth = TrueArm::new(6, 0.0, 1e-3, tool().offsets(), 0.0);
    let set = contacts(&truth, 54, 150, SIGMA);
    let held = contacts(&truth, 55, 150, SIGMA);
    let kind = kind(&set);
    let all = held_out(&calibrate(&set, &kind, &geometric()), &kind, &held);
    let angular = Linear::angular::<Ta40>(Measurement::Pose).unwrap();
    let sub = calibrate(&set, &kind, &angular);
    let ang = held_out(&sub, &kind, &held);
    eprintln!(
        "plane, rotation-only joint-origin errors, 150 contacts σ 1 µm: held-out {:.3} µm (all), {:.1} µm (angular, σ̂ {:.1})",
        all * 1e6,
        ang * 1e6,
        sub.identification.sigma0
    );
    assert!(all <= 1.2 * SIGMA, "held-out {all:e}");
    assert!(
        ang > 3.0 * SIGMA,
        "the angular subset now spans them: {ang:e}; update docs/setups.md"
    );
}

/// The scale direction found from the Jacobian is the uniform scale: moving the unknowns by
/// `s·v` scales every model contact point (the nominal chain's `fk_with_errors`, the tip's
/// offset) and the plane's distance by `1 + s`, to second order; the joint offsets cannot scale
/// the arm (no direction).
#[test]
fn the_scale_direction_scales_the_cell() {
    let truth = TrueArm::new(4, 1e-3, 1e-3, tool().offsets(), 0.0);
    let set = contacts(&truth, 52, 150, SIGMA);
    let kind = kind(&set);
    let params = geometric();
    let m = <Geometric as Parametrisation<Ta40>>::len(&params);
    let x0 = vec![0.0; m + 6];
    let v = uniform_scale(&set, &kind, &params, &x0)
        .unwrap()
        .expect("a direction");
    let s = 1e-4;
    let eps = Ta40::expand_dyn(Measurement::Pose, (v.rows(0, m) * s).as_slice()).unwrap();
    let setup: Vec<f64> = v.rows(m, 6).iter().map(|x| x * s).collect();
    let tip0 = tool().offset(0, &[0.0; 3]);
    let tip = tool().offset(0, &setup);
    let mut worst: f64 = 0.0;
    for q in set.iter().map(|x| x.q) {
        let x0 = Ta40::fk(&q).transform_point(&tip0.into()).coords;
        let x = Ta40::fk_with_errors(&q, &eps)
            .transform_point(&tip.into())
            .coords;
        worst = worst.max((x - x0 * (1.0 + s)).norm());
    }
    let h = kind.plane_at(0, &setup).offset;
    assert!(worst < 1e-9, "{worst:e} m off the scaled point");
    assert!((h - kind.planes[0].offset * (1.0 + s)).abs() < 1e-12);
    let offsets = Linear::joint_offsets::<Ta40>(Measurement::Pose).unwrap();
    let x0 = vec![0.0; offsets.names().len() + 6];
    assert!(uniform_scale(&set, &kind, &offsets, &x0).unwrap().is_none());
}

/// The flat tool's face: its normal is the tool frame's z axis, the tip on it.
const FACE: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// Flush contacts of the true tool's face with the plane `z = HEIGHT`: from each configuration
/// of `seed`, Newton on joints 2, 4 and 5 (a central-difference Jacobian, nalgebra's LU) until
/// the tip is on the plane and the face's normal along the plane's, each met to the trigger's
/// noise (σ `sigma` along the normal, `sigma_r` per tilt component); failures and
/// configurations beyond the limits are skipped.
fn flush(
    truth: &TrueArm,
    seed: u64,
    count: usize,
    sigma: f64,
    sigma_r: f64,
) -> MeasurementSet<Ta40> {
    use nalgebra::{Matrix3, Vector3 as V};
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed + 1000);
    let joints = [1, 3, 4];
    let mut samples = Vec::new();
    for q0 in configurations(seed, 4 * count) {
        let noise = V::new(
            sigma * common::truth::normal(&mut rng),
            sigma_r * common::truth::normal(&mut rng),
            sigma_r * common::truth::normal(&mut rng),
        );
        let f = |q: &Joints| {
            let u = truth.pose(q).rotation * FACE;
            let g = Vector3::z().cross(&u);
            V::new(truth.point(q, 0).z - HEIGHT, g.x, g.y) - noise
        };
        let mut q = q0;
        let mut ok = false;
        for _ in 0..40 {
            let v = f(&q);
            if v.norm() < 1e-13 {
                ok = true;
                break;
            }
            let mut jac = Matrix3::zeros();
            for (c, &j) in joints.iter().enumerate() {
                let (mut up, mut down) = (q, q);
                up.as_mut()[j] += 1e-7;
                down.as_mut()[j] -= 1e-7;
                jac.set_column(c, &((f(&up) - f(&down)) / 2e-7));
            }
            let Some(step) = jac.lu().solve(&v) else {
                break;
            };
            for (c, &j) in joints.iter().enumerate() {
                q.as_mut()[j] -= step[c].clamp(-0.3, 0.3);
            }
        }
        let within = <Ta40 as ta40_model::Robot>::joints()
            .iter()
            .zip(q.as_ref())
            .all(|(j, &v)| j.within_limits(v));
        if ok && within {
            let mut s = ta40_calib::data::Sample::contact(q);
            s.sigma_position = Some(sigma);
            samples.push(s);
            if samples.len() == count {
                break;
            }
        }
    }
    assert_eq!(samples.len(), count, "flush contacts found");
    MeasurementSet::with_reading(ta40_calib::data::Reading::Contact, samples).unwrap()
}

/// A flat tool pressed on the plane (one position and two orientation rows per contact), the
/// general arm: more of the arm is determined than from point contacts (the face's tilt sees
/// the wrist's and the tool's rotations), the scale is named as for points, and the held-out
/// flush contacts are predicted at the trigger's noise in distance and in tilt.
#[test]
fn flush_contacts_identify_more() {
    let truth = TrueArm::new(4, 1e-3, 1e-3, tool().offsets(), 0.0);
    let sigma_r = 10e-6;
    let set = flush(&truth, 56, 150, SIGMA, sigma_r);
    let held = flush(&truth, 57, 150, SIGMA, sigma_r);
    let points = PlaneContacts {
        contact: Contact::Point,
        ..kind(&set)
    };
    let kind = PlaneContacts {
        contact: Contact::Flush { face: FACE },
        ..points.clone()
    };
    let options = IdentifyOptions {
        weights: Weights {
            position: SIGMA,
            orientation: sigma_r,
        },
        ..IdentifyOptions::pose()
    };
    let out = identify_eliminating(&set, &kind, &geometric(), &options, &mut |_| {}).unwrap();
    let point = identify_eliminating(&set, &points, &geometric(), &options, &mut |_| {}).unwrap();
    let e = &out.elimination;
    assert_eq!(e.dropped[0].reason, Reason::UniformScale, "{:?}", e.dropped);
    assert!(e.count() > point.elimination.count());
    // The independent ranks at the true arm and the exact contacts: the tilt rows add to what
    // the distances of the same (tool-vertical) postures determine.
    let exact = flush(&truth, 56, 150, 1e-9, 1e-11);
    let qs: Vec<Joints> = exact.iter().map(|s| s.q).collect();
    let rank = |face| {
        let s = independent_spectrum(&truth, &qs, face);
        s.iter().filter(|&&v| v > RANK_TOLERANCE * s[0]).count()
    };
    let (strong, distances) = (rank(Some(sigma_r / SIGMA)), rank(None));
    assert!(strong > distances, "{strong} vs {distances}");
    let eps = out.identification.errors().unwrap();
    let plane = kind.plane_at(0, &out.setup);
    let tip = tool().offset(0, &out.setup);
    let (mut d2, mut t2) = (0.0, 0.0);
    for s in held.iter() {
        let pose = Ta40::fk_with_errors(&s.q, &eps);
        let x = pose.transform_point(&tip.into()).coords;
        d2 += (plane.normal.dot(&x) - plane.offset).powi(2);
        t2 += plane.normal.cross(&(pose.rotation * FACE)).norm_squared() / 2.0;
    }
    let n = held.len() as f64;
    let (d, t) = ((d2 / n).sqrt(), (t2 / n).sqrt());
    eprintln!(
        "plane, flush contacts, general arm, 150 contacts σ 1 µm / 10 µrad: {} unknowns, independent rank {strong} (point contacts of the same postures: {}, independent rank {distances}), held-out {:.3} µm and {:.2} µrad per tilt component, σ̂ {:.3}; dropped {:?}",
        e.count(),
        point.elimination.count(),
        d * 1e6,
        t * 1e6,
        out.identification.sigma0,
        e.dropped_names()
    );
    assert!(d <= 1.2 * SIGMA, "held-out distance {d:e}");
    assert!(t <= 1.2 * sigma_r, "held-out tilt {t:e}");
}
