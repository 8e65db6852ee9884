//! The calibrated model as a URDF: any URDF consumer (ROS, Pinocchio, the project's own macro)
//! that loads the exported file reproduces the calibrated forward kinematics
//! `fk_with_errors(q, ε)` between the base link and the tip link.
//!
//! # Method (URDF robots)
//!
//! DH frame k sits in link k of the source URDF ([`ta40_model::UrdfFrame`]): the link's frame is
//! `G_k` in DH frame k, for every q. Inserting `G_k·G_k⁻¹` around every error transform,
//!
//! ```text
//! T(q, ε) = B·E_0·A_1·E_1 ⋯ A_n·E_n·T_tool
//!         = C_0·U_1(q_1)·C_1 ⋯ U_n(q_n)·C_n·U_tool,   C_k = G_k⁻¹·E_k·G_k   (G_0 = B⁻¹)
//! ```
//!
//! where `U_k = G_{k−1}⁻¹·A_k·G_k` is the URDF's own chain from link k−1 to link k (its joint
//! origins and the motion of joint k) and `U_tool = G_n⁻¹·T_tool` the fixed joints from link n to
//! the tip. So the error of frame k is the correction `C_k` of the first chain joint that leaves
//! link k (moving or fixed, [`ta40_model::UrdfFrame::outgoing_joint`]): its `<origin>` becomes
//! `C_k·origin`. When the tip link is link n itself (no joint leaves it) and `E_n ≠ 0`, a fixed
//! joint and a link `<tip>_calibrated` are added; that link is then the calibrated tool frame
//! ([`CalibratedUrdf::added_tip`]).
//!
//! The file is the source URDF's text ([`ta40_model::Robot::DESCRIPTION`]) edited in place:
//! comments, other elements and formatting are kept, only the `<origin …/>` of the corrected
//! joints is replaced (inserted where a joint had none), with full-precision values (`xyz`, and
//! `rpy` as URDF reads it: `R = Rz(yaw)·Ry(pitch)·Rx(roll)`). A comment at the top says that ta40
//! calibrated it and lists the parameters and the corrected joints. Joints of other branches of
//! the tree (fingers, sensors) are left as they are: the calibration saw only the chain.
//!
//! A chain that runs up the URDF tree (a base below some of its joints, e.g. a humanoid's sole:
//! [`ta40_model::UrdfFrame::outgoing_up`]) is refused with an error: the correction of such a
//! frame acts after the joint's motion, on its URDF child link, which no `<origin>` edit
//! expresses.
//!
//! # DH-table robots
//!
//! A model compiled from a DH table has no URDF to edit: the export writes a new URDF of its DH
//! chain — fixed joint `base_link → dh_frame_0` (origin `B`), per joint i a moving joint
//! `dh_frame_{i−1} → <joint>_link` (origin `E_{i−1}·Rz(θ⁰_i)·Tz(d⁰_i)`, axis z) and a fixed joint
//! `<joint>_link → dh_frame_i` (origin `Tx(a_i)·Rx(α_i)`), and a fixed joint
//! `dh_frame_n → tool0` (origin `E_n·T_tool`). Link `dh_frame_k` is the nominal-shape frame k
//! (the error `E_k` is on the joint that leaves it). Joint limits come from the table; effort and
//! velocity, which a DH table does not have, are written as 0.
//!
//! ```
//! use ta40_calib::export_urdf::calibrated_urdf;
//! use ta40_model::{ErrorModel, Ta40};
//! let mut eps = [0.0; 42];
//! eps[3] = 1e-3; // εs0: the base tilted by 1 mrad about y
//! let urdf = calibrated_urdf::<Ta40>(&eps, "example")?;
//! assert!(urdf.text.contains("Calibrated by ta40"));
//! assert_eq!(urdf.changed, ["joint_1"]);
//! assert_eq!(urdf.added_tip, None);
//! # Ok::<(), ta40_calib::Error>(())
//! ```

//!
//! The module's files: `origins.rs` (URDF `<origin>` ⇄ isometry), `text_edit.rs` (editing the
//! source URDF's text in place), `dh_export.rs` (a new URDF for a DH-table model).

mod dh_export;
mod origins;
mod text_edit;

pub use origins::{origin_isometry, origin_xyz_rpy};

use crate::io::output::{self, Overwrite};
use crate::workflow::model_io::CalibratedModel;
use crate::Error;
use dh_export::dh_urdf;
use nalgebra::Isometry3;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use ta40_model::{error_transform, DescriptionKind, ErrorComponent, ErrorId, ErrorModel, Robot};
use text_edit::edit_urdf;

/// An exported URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibratedUrdf {
    /// The URDF text.
    pub text: String,
    /// The joints whose `<origin>` was corrected (or, for a DH table, that carry an error).
    pub changed: Vec<String>,
    /// The link added after the tip to carry `E_n` (the calibrated tool frame), if any.
    pub added_tip: Option<String>,
}

/// Writes `model` (checked against `R`) as a calibrated URDF to a new file.
pub fn write_urdf<R: ErrorModel>(
    model: &CalibratedModel,
    path: impl AsRef<Path>,
    overwrite: Overwrite,
) -> Result<CalibratedUrdf, Error> {
    let urdf = export_urdf::<R>(model)?;
    output::write_with(path.as_ref(), overwrite, |w| {
        w.write_all(urdf.text.as_bytes())
    })?;
    Ok(urdf)
}

/// The calibrated URDF of a stored model (checked against `R`); the comment at the top lists
/// its parameters.
pub fn export_urdf<R: ErrorModel>(model: &CalibratedModel) -> Result<CalibratedUrdf, Error> {
    let eps = model.full_errors::<R>()?;
    let mut note = format!(
        "{} identification ({:?}) from {} poses, {}, a-posteriori sigma0 = {:?}.\n  \
         Identified parameters (m, rad), value +- sigma:",
        crate::io::kind::kind_name(model.kind),
        model.method,
        model.poses,
        if model.converged {
            "converged"
        } else {
            "NOT converged"
        },
        model.sigma0
    );
    for p in &model.parameters {
        let _ = write!(note, "\n    {} = {:?} +- {:?}", p.name, p.value, p.sigma);
    }
    let mut urdf = calibrated_urdf::<R>(&eps, &note)?;
    if let Some(setup) = &model.setup {
        let offsets = setup.calibrated.target_offsets()?;
        add_targets::<R>(&mut urdf, &eps, &offsets)?;
    }
    Ok(urdf)
}

/// Adds a fixed joint and a link `ta40_target_K` per calibrated target (offsets in the tool
/// frame, from a campaign: [`crate::workflow::campaign`]) to an exported URDF, on the link of the last
/// DH frame: origin `G_n⁻¹·E_n·T_tool·Trans(r_K)`, so that the chain from the base link to
/// `ta40_target_K` ends at the calibrated target. Returns the links' names.
pub fn add_targets<R: ErrorModel>(
    urdf: &mut CalibratedUrdf,
    eps: &R::Errors,
    offsets: &[nalgebra::Vector3<f64>],
) -> Result<Vec<String>, Error> {
    let n = R::DH_ROWS;
    let (link, g) = match R::DESCRIPTION_KIND {
        DescriptionKind::Urdf => {
            let f = R::urdf_frames().get(n).ok_or_else(|| {
                Error::Urdf("the model has no URDF frame of its last joint".into())
            })?;
            (f.link.to_string(), f.link_in_dh)
        }
        DescriptionKind::DhYaml => (format!("dh_frame_{n}"), Isometry3::identity()),
    };
    let e = frame_error::<R>(eps, n).unwrap_or_else(Isometry3::identity);
    let at = urdf
        .text
        .rfind("</robot>")
        .ok_or_else(|| Error::Urdf("the exported text has no </robot>".into()))?;
    let mut block = String::new();
    let mut names = Vec::new();
    for (k, r) in offsets.iter().enumerate() {
        let mut name = format!("ta40_target_{}", k + 1);
        while urdf.text.contains(&format!("\"{name}\"")) {
            name.push('_');
        }
        let origin = g.inverse() * e * R::tool() * nalgebra::Translation3::from(*r);
        let _ = write!(
            block,
            "  <!-- ta40: calibrated target {} (offset {:?} m in the tool frame) -->\n  \
             <link name=\"{name}\"/>\n  <joint name=\"{name}_joint\" type=\"fixed\">\n    {}\n    \
             <parent link=\"{}\"/>\n    <child link=\"{name}\"/>\n  </joint>\n",
            k + 1,
            [r.x, r.y, r.z],
            origins::origin_tag(&origin),
            text_edit::xml_escape(&link),
        );
        names.push(name);
    }
    urdf.text.insert_str(at, &block);
    urdf.changed
        .extend(names.iter().map(|n| format!("{n}_joint")));
    Ok(names)
}

/// The URDF of the arm with errors `eps` (`fk_with_errors(q, eps)`), with `note` in the comment
/// at the top (see the [module documentation](self)).
pub fn calibrated_urdf<R: ErrorModel>(
    eps: &R::Errors,
    note: &str,
) -> Result<CalibratedUrdf, Error> {
    if !eps.as_ref().iter().all(|v| v.is_finite()) {
        return Err(Error::Urdf("the errors are not finite".into()));
    }
    // A chain that runs up the tree (base below a joint, e.g. a humanoid's sole) would need the
    // correction after a joint's motion, on its child link: editing `<origin>`s cannot say that.
    if let Some(up) = R::urdf_frames().iter().find(|f| f.outgoing_up) {
        return Err(Error::Urdf(format!(
            "cannot export a calibrated URDF of a chain that runs up the URDF tree (joint `{}` leaves link `{}` towards its parent): only chains from a link down to a descendant can be exported; store the calibrated model instead",
            up.outgoing_joint.unwrap_or("?"),
            up.link
        )));
    }
    match R::DESCRIPTION_KIND {
        DescriptionKind::Urdf => edit_urdf::<R>(eps, note),
        DescriptionKind::DhYaml => Ok(dh_urdf::<R>(eps, note)),
    }
}

/// `E_k` of frame k (`None` for zero errors and for frame 0 of a model without base errors).
fn frame_error<R: ErrorModel>(eps: &R::Errors, k: usize) -> Option<Isometry3<f64>> {
    let first = ErrorId::new(k as u16, ErrorComponent::X).index(R::BASE_ERRORS)?;
    let e: &[f64; 6] = eps.as_ref().get(first..first + 6)?.try_into().ok()?;
    (*e != [0.0; 6]).then(|| error_transform(e))
}

/// The text of the calibration comment (no `--` inside, as XML requires).
pub(super) fn header_comment<R: Robot>(note: &str, changed: &str) -> String {
    let text = format!(
        "<!--\n  Calibrated by ta40 (ta40-calib {}): robot {}, nominal description {}.\n  \
         Joint origins corrected so that this file reproduces the calibrated forward kinematics\n  \
         fk_with_errors(q, eps) of the error model T = B*E_0*A_1*E_1*...*A_n*E_n*T_tool.\n  \
         {changed}\n  {note}\n-->\n",
        env!("CARGO_PKG_VERSION"),
        R::NAME,
        R::DESCRIPTION_FILE,
    );
    let mut body = text[4..text.len() - 4].to_string();
    while body.contains("--") {
        body = body.replace("--", "- -");
    }
    format!("<!--{body}-->\n")
}

#[cfg(test)]
mod tests {
    use super::text_edit::{indent_at, scan};
    use super::*;
    use ta40_model::Ta40;

    #[test]
    fn rpy_round_trips_also_at_gimbal_lock() {
        let cases = [
            [0.1, 0.2, 0.3],
            [0.0, -std::f64::consts::FRAC_PI_2, std::f64::consts::PI],
            [0.3, std::f64::consts::FRAC_PI_2, -0.7],
            [0.3, std::f64::consts::FRAC_PI_2 - 1e-9, -0.7],
            [-2.9, -1.4, 3.1],
            [1.0, 1e-12, -1.0],
        ];
        for c in cases {
            let t = origin_isometry([0.0; 3], c);
            let (_, r) = origin_xyz_rpy(&t);
            let back = origin_isometry([0.0; 3], r);
            let d = (back.rotation.to_rotation_matrix().matrix()
                - t.rotation.to_rotation_matrix().matrix())
            .norm();
            assert!(d < 1e-14, "{c:?} -> {r:?}: {d:e}");
            assert!(r[1].abs() <= std::f64::consts::FRAC_PI_2);
        }
    }

    #[test]
    fn zero_errors_change_only_the_header() {
        let u = calibrated_urdf::<Ta40>(&[0.0; 42], "nothing").unwrap();
        assert!(u.changed.is_empty());
        let header_end = u.text.find("-->").unwrap() + 3;
        let decl_end = Ta40::DESCRIPTION.find("?>").unwrap() + 2;
        assert_eq!(&u.text[..decl_end], &Ta40::DESCRIPTION[..decl_end]);
        assert_eq!(&u.text[header_end..], &Ta40::DESCRIPTION[decl_end..]);
    }

    #[test]
    fn missing_origin_is_inserted_and_comments_survive() {
        let text = "<robot name=\"r\">\n  <!-- <joint name=\"j\"> in a comment -->\n  \
                    <joint name=\"j\" type=\"fixed\">\n    <parent link=\"a\"/>\n  </joint>\n</robot>\n";
        let s = scan(text).unwrap();
        assert_eq!(s.joints.len(), 1);
        assert!(s.joints[0].origin.is_none());
        assert_eq!(indent_at(text, s.joints[0].start_tag.0), "  ");
        assert_eq!(&text[s.robot_end..], "</robot>\n");
    }

    #[test]
    fn comment_never_contains_double_hyphens() {
        let c = header_comment::<Ta40>("a -- b --- c", "x");
        let body = &c[4..c.len() - 4];
        assert!(!body.contains("--"), "{c}");
    }
}
