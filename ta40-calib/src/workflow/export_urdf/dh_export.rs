//! The calibrated URDF of a DH-table model: a new URDF of its DH chain (see the module
//! documentation of `export_urdf`).

use super::origins::origin_tag;
use super::text_edit::xml_escape;
use super::{frame_error, header_comment, CalibratedUrdf};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::fmt::Write as _;
use ta40_model::{ErrorModel, JointKind};

pub(super) fn dh_urdf<R: ErrorModel>(eps: &R::Errors, note: &str) -> CalibratedUrdf {
    // A DH table has no coupled rows: DH_ROWS = DOF, one row per joint.
    let n = R::DH_ROWS;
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
            (kind, Some((lo, hi))) => (
                kind.name(),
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
        // Tx(a)·Rx(α)·K_i (K_i: the row's constant residual, identity in a DH table).
        let tx_rx = Isometry3::from_parts(
            Translation3::new(row.a, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), row.alpha),
        ) * row.post.unwrap_or(ident);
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
