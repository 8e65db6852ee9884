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

use crate::model_io::CalibratedModel;
use crate::output::{self, Overwrite};
use crate::Error;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use ta40_model::{error_transform, DescriptionKind, ErrorModel, JointKind, Robot};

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
        crate::kind::kind_name(model.kind),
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
    calibrated_urdf::<R>(&eps, &note)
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
    match R::DESCRIPTION_KIND {
        DescriptionKind::Urdf => edit_urdf::<R>(eps, note),
        DescriptionKind::DhYaml => Ok(dh_urdf::<R>(eps, note)),
    }
}

/// `E_k` of frame k (identity for frame 0 of a model without base errors).
fn frame_error<R: ErrorModel>(eps: &R::Errors, k: usize) -> Option<Isometry3<f64>> {
    let first = if R::BASE_ERRORS { 0 } else { 1 };
    if k < first {
        return None;
    }
    let e: [f64; 6] = eps.as_ref()[6 * (k - first)..6 * (k - first + 1)]
        .try_into()
        .expect("six errors per frame");
    (e != [0.0; 6]).then(|| error_transform(&e))
}

/// `xyz` and `rpy` of a URDF `<origin>` for `t` (`R = Rz(yaw)·Ry(pitch)·Rx(roll)`).
pub fn origin_xyz_rpy(t: &Isometry3<f64>) -> ([f64; 3], [f64; 3]) {
    let v = t.translation.vector;
    (
        [v.x, v.y, v.z],
        rpy(t.rotation.to_rotation_matrix().matrix()),
    )
}

/// The isometry of a URDF `<origin xyz rpy>`.
pub fn origin_isometry(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Roll, pitch, yaw of `R = Rz(y)·Ry(p)·Rx(r)`, accurate also near pitch = ±90°: yaw from the
/// first column, then roll and pitch from `Rz(y)ᵀ·R = Ry(p)·Rx(r)`, so that an error of yaw
/// (ill-determined at the singularity) is compensated by roll and the rotation is exact.
fn rpy(m: &Matrix3<f64>) -> [f64; 3] {
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    let (sy, cy) = yaw.sin_cos();
    let pitch = (-m[(2, 0)]).atan2(cy * m[(0, 0)] + sy * m[(1, 0)]);
    let roll = (sy * m[(0, 2)] - cy * m[(1, 2)]).atan2(cy * m[(1, 1)] - sy * m[(0, 1)]);
    [roll, pitch, yaw]
}

/// `<origin xyz="…" rpy="…"/>` with shortest round-trip values.
fn origin_tag(t: &Isometry3<f64>) -> String {
    let (p, r) = origin_xyz_rpy(t);
    // `+ 0.0` turns −0 into 0.
    let (p, r) = (p.map(|v| v + 0.0), r.map(|v| v + 0.0));
    format!(
        "<origin xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"/>",
        p[0], p[1], p[2], r[0], r[1], r[2]
    )
}

/// The text of the calibration comment (no `--` inside, as XML requires).
fn header_comment<R: Robot>(note: &str, changed: &str) -> String {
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

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A `<joint>` of the text: where it is and where its `<origin>` is.
struct JointSpan {
    name: String,
    /// Byte range of the start tag `<joint …>`.
    start_tag: (usize, usize),
    /// Byte range of the `<origin …/>` (or `<origin …>…</origin>`) child.
    origin: Option<(usize, usize)>,
    xyz: [f64; 3],
    rpy: [f64; 3],
}

fn xml_error(e: impl std::fmt::Display, at: u64) -> Error {
    Error::Urdf(format!("the description does not parse at byte {at}: {e}"))
}

fn attribute(
    e: &BytesStart<'_>,
    name: &str,
    reader: &Reader<&[u8]>,
) -> Result<Option<String>, Error> {
    let pos = reader.buffer_position();
    match e.try_get_attribute(name).map_err(|x| xml_error(x, pos))? {
        Some(a) => Ok(Some(
            a.decode_and_unescape_value(reader.decoder())
                .map_err(|x| xml_error(x, pos))?
                .into_owned(),
        )),
        None => Ok(None),
    }
}

fn triple(s: Option<String>, what: &str, joint: &str) -> Result<[f64; 3], Error> {
    let Some(s) = s else {
        return Ok([0.0; 3]);
    };
    let v: Vec<f64> = s
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|_| {
            Error::Urdf(format!(
                "joint {joint}: {what}=\"{s}\" is not three numbers"
            ))
        })?;
    v.try_into().map_err(|_| {
        Error::Urdf(format!(
            "joint {joint}: {what}=\"{s}\" is not three numbers"
        ))
    })
}

/// The joints that are direct children of `<robot>`, the end of the XML declaration (if any),
/// the position of `</robot>` and the link names.
struct Scan {
    joints: Vec<JointSpan>,
    after_decl: usize,
    robot_end: usize,
    links: Vec<String>,
}

fn scan(text: &str) -> Result<Scan, Error> {
    let mut reader = Reader::from_str(text);
    let mut depth = 0usize;
    let mut out = Scan {
        joints: Vec::new(),
        after_decl: 0,
        robot_end: 0,
        links: Vec::new(),
    };
    // The joint being read (depth 2 = its children).
    let mut current: Option<JointSpan> = None;
    let mut origin_start: Option<usize> = None;
    loop {
        let before = reader.buffer_position() as usize;
        let event = reader
            .read_event()
            .map_err(|e| xml_error(e, reader.error_position()))?;
        let after = reader.buffer_position() as usize;
        match event {
            Event::Decl(_) => out.after_decl = after,
            Event::Start(e) | Event::Empty(e) => {
                let empty = matches!(
                    text.as_bytes().get(after.saturating_sub(2)..after),
                    Some(b"/>")
                );
                let name = e.name();
                match (depth, name.as_ref()) {
                    (1, b"joint") => {
                        let jname = attribute(&e, "name", &reader)?.unwrap_or_default();
                        let span = JointSpan {
                            name: jname,
                            start_tag: (before, after),
                            origin: None,
                            xyz: [0.0; 3],
                            rpy: [0.0; 3],
                        };
                        if empty {
                            out.joints.push(span);
                        } else {
                            current = Some(span);
                        }
                    }
                    (1, b"link") => {
                        if let Some(l) = attribute(&e, "name", &reader)? {
                            out.links.push(l);
                        }
                    }
                    (2, b"origin") => {
                        if let Some(j) = current.as_mut() {
                            let jn = j.name.clone();
                            j.xyz = triple(attribute(&e, "xyz", &reader)?, "xyz", &jn)?;
                            j.rpy = triple(attribute(&e, "rpy", &reader)?, "rpy", &jn)?;
                            if empty {
                                j.origin = Some((before, after));
                            } else {
                                origin_start = Some(before);
                            }
                        }
                    }
                    _ => {}
                }
                if !empty {
                    depth += 1;
                }
            }
            Event::End(e) => {
                depth = depth.saturating_sub(1);
                match (depth, e.name().as_ref()) {
                    (0, b"robot") => out.robot_end = before,
                    (1, b"joint") => {
                        if let Some(j) = current.take() {
                            out.joints.push(j);
                        }
                    }
                    (2, b"origin") => {
                        if let (Some(j), Some(s)) = (current.as_mut(), origin_start.take()) {
                            j.origin = Some((s, after));
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if out.robot_end == 0 {
        return Err(Error::Urdf(
            "the description has no closing </robot>".into(),
        ));
    }
    Ok(out)
}

/// The indentation of the line that contains byte `at`.
fn indent_at(text: &str, at: usize) -> &str {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[line_start..at];
    &line[..line.len() - line.trim_start().len()]
}

fn edit_urdf<R: ErrorModel>(eps: &R::Errors, note: &str) -> Result<CalibratedUrdf, Error> {
    let text = R::DESCRIPTION;
    let frames = R::urdf_frames();
    if frames.len() != R::DOF + 1 {
        return Err(Error::Urdf(format!(
            "the model has {} URDF frames for {} joints",
            frames.len(),
            R::DOF
        )));
    }
    let scanned = scan(text)?;
    // (byte range to replace, replacement), applied from the end.
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    let mut changed = Vec::new();
    let mut lines = Vec::new();
    let mut added_tip = None;
    for (k, f) in frames.iter().enumerate() {
        let Some(e) = frame_error::<R>(eps, k) else {
            continue;
        };
        let c = f.link_in_dh.inverse() * e * f.link_in_dh;
        match f.outgoing_joint {
            Some(jname) => {
                let j = scanned
                    .joints
                    .iter()
                    .find(|j| j.name == jname)
                    .ok_or_else(|| {
                        Error::Urdf(format!("joint {jname} is not in the description's text"))
                    })?;
                let old = origin_isometry(j.xyz, j.rpy);
                let tag = origin_tag(&(c * old));
                match j.origin {
                    Some((s, t)) => edits.push((s, t, tag)),
                    None => {
                        let ind = indent_at(text, j.start_tag.0);
                        let at = j.start_tag.1;
                        edits.push((at, at, format!("\n{ind}  {tag}")));
                    }
                }
                lines.push(format!(
                    "{jname} (frame {k}, leaves link {}): was xyz {:?} rpy {:?}",
                    f.link, j.xyz, j.rpy
                ));
                changed.push(jname.to_string());
            }
            None => {
                let mut tip = format!("{}_calibrated", f.link);
                while scanned.links.contains(&tip) || scanned.joints.iter().any(|j| j.name == tip) {
                    tip.push('_');
                }
                let joint = format!("{tip}_joint");
                let ind = indent_at(text, scanned.robot_end);
                let inner = if ind.is_empty() { "  " } else { ind };
                let block = format!(
                    "{inner}<!-- ta40: frame {k}'s calibrated error at the tip: {tip} is the \
                     calibrated tool frame (use it as the tip of the chain) -->\n\
                     {inner}<link name=\"{tipx}\"/>\n\
                     {inner}<joint name=\"{jx}\" type=\"fixed\">\n\
                     {inner}  {tag}\n\
                     {inner}  <parent link=\"{linkx}\"/>\n\
                     {inner}  <child link=\"{tipx}\"/>\n\
                     {inner}</joint>\n{ind}",
                    tipx = xml_escape(&tip),
                    jx = xml_escape(&joint),
                    linkx = xml_escape(f.link),
                    tag = origin_tag(&c),
                );
                let at = scanned.robot_end;
                // Insert at the start of the `</robot>` line, keeping its indentation.
                let line_start = at - ind.len();
                edits.push((line_start, at, block));
                lines.push(format!(
                    "added fixed joint {joint} and link {tip} after the tip link {} (frame {k})",
                    f.link
                ));
                changed.push(joint);
                added_tip = Some(tip);
            }
        }
    }
    let changed_text = if lines.is_empty() {
        "No joint origin changed (all errors are zero).".to_string()
    } else {
        format!("Corrected:\n    {}", lines.join("\n    "))
    };
    let header = header_comment::<R>(note, &changed_text);
    let at = scanned.after_decl;
    // After an XML declaration (which must stay first) or at the very top.
    let header = if at > 0 {
        format!("\n{}", header.trim_end_matches('\n'))
    } else {
        header
    };
    edits.push((at, at, header));
    // Apply from the end so that earlier ranges stay valid (ranges never overlap).
    edits.sort_by_key(|e| std::cmp::Reverse((e.0, e.1)));
    let mut out = text.to_string();
    for (s, t, r) in edits {
        out.replace_range(s..t, &r);
    }
    Ok(CalibratedUrdf {
        text: out,
        changed,
        added_tip,
    })
}

fn dh_urdf<R: ErrorModel>(eps: &R::Errors, note: &str) -> CalibratedUrdf {
    let n = R::DOF;
    let ident = Isometry3::identity();
    let err = |k: usize| frame_error::<R>(eps, k);
    let mut changed = Vec::new();
    let mut body = String::new();
    let _ = writeln!(body, "<robot name=\"{}\">", xml_escape(R::NAME));
    let _ = writeln!(body, "  <link name=\"base_link\"/>");
    for k in 0..=n {
        let _ = writeln!(body, "  <link name=\"dh_frame_{k}\"/>");
    }
    for j in R::joints() {
        let _ = writeln!(body, "  <link name=\"{}_link\"/>", xml_escape(j.name));
    }
    let _ = writeln!(body, "  <link name=\"tool0\"/>");
    let fixed = |body: &mut String, name: &str, parent: &str, child: &str, t: &Isometry3<f64>| {
        let _ = write!(
            body,
            "  <joint name=\"{}\" type=\"fixed\">\n    {}\n    <parent link=\"{}\"/>\n    \
             <child link=\"{}\"/>\n  </joint>\n",
            xml_escape(name),
            origin_tag(t),
            xml_escape(parent),
            xml_escape(child)
        );
    };
    fixed(
        &mut body,
        "base_to_dh_frame_0",
        "base_link",
        "dh_frame_0",
        &R::base(),
    );
    for (i, (row, spec)) in R::dh().iter().zip(R::joints()).enumerate() {
        let e = err(i);
        if e.is_some() {
            changed.push(spec.name.to_string());
        }
        let rz_tz = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, row.d),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), row.theta),
        );
        let origin = e.unwrap_or(ident) * rz_tz;
        let (kind, limit) = match (row.kind, spec.limits) {
            (JointKind::Revolute, None) => ("continuous", String::new()),
            (JointKind::Revolute, Some((lo, hi))) | (JointKind::Prismatic, Some((lo, hi))) => (
                if row.kind == JointKind::Revolute {
                    "revolute"
                } else {
                    "prismatic"
                },
                format!(
                    "\n    <limit lower=\"{lo:?}\" upper=\"{hi:?}\" effort=\"0\" velocity=\"0\"/>"
                ),
            ),
            (JointKind::Prismatic, None) => (
                "prismatic",
                "\n    <!-- no limits in the DH table -->\n    \
                 <limit lower=\"-1e9\" upper=\"1e9\" effort=\"0\" velocity=\"0\"/>"
                    .to_string(),
            ),
        };
        let name = xml_escape(spec.name);
        let _ = write!(
            body,
            "  <!-- joint {} (theta0 = {:?}, d0 = {:?}, a = {:?}, alpha = {:?}){} -->\n  \
             <joint name=\"{name}\" type=\"{kind}\">\n    {}\n    \
             <parent link=\"dh_frame_{i}\"/>\n    <child link=\"{name}_link\"/>\n    \
             <axis xyz=\"0 0 1\"/>{limit}\n  </joint>\n",
            i + 1,
            row.theta,
            row.d,
            row.a,
            row.alpha,
            if e.is_some() {
                format!("; origin includes E_{i}")
            } else {
                String::new()
            },
            origin_tag(&origin),
        );
        let tx_rx = Isometry3::from_parts(
            Translation3::new(row.a, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), row.alpha),
        );
        fixed(
            &mut body,
            &format!("{}_dh", spec.name),
            &format!("{}_link", spec.name),
            &format!("dh_frame_{}", i + 1),
            &tx_rx,
        );
    }
    let en = err(n);
    if en.is_some() {
        changed.push(format!("dh_frame_{n}_to_tool0"));
    }
    fixed(
        &mut body,
        &format!("dh_frame_{n}_to_tool0"),
        &format!("dh_frame_{n}"),
        "tool0",
        &(en.unwrap_or(ident) * R::tool()),
    );
    body.push_str("</robot>\n");
    let changed_text = format!(
        "Written from the DH table (the description is not a URDF): links dh_frame_k carry the \
         nominal DH frames, E_k is on the joint leaving dh_frame_k, tool0 is the tool.\n  \
         Joints carrying an error: {}",
        if changed.is_empty() {
            "none".to_string()
        } else {
            changed.join(", ")
        }
    );
    let text = format!(
        "<?xml version=\"1.0\"?>\n{}{body}",
        header_comment::<R>(note, &changed_text)
    );
    CalibratedUrdf {
        text,
        changed,
        added_tip: None,
    }
}

#[cfg(test)]
mod tests {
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
