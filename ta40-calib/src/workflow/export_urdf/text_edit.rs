//! The calibrated URDF of a URDF-compiled model: the source text edited in place (only the
//! `<origin>` of the corrected joints changes; see the module documentation of `export_urdf`).

use super::origins::{origin_isometry, origin_tag};
use super::{frame_error, header_comment, CalibratedUrdf};
use crate::Error;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use ta40_model::ErrorModel;

/// Escapes the XML special characters of an attribute value.
pub(super) fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A `<joint>` of the text: where it is and where its `<origin>` is.
pub(super) struct JointSpan {
    name: String,
    /// Byte range of the start tag `<joint …>`.
    pub(super) start_tag: (usize, usize),
    /// Byte range of the `<origin …/>` (or `<origin …>…</origin>`) child.
    pub(super) origin: Option<(usize, usize)>,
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
        Some(a) => {
            // Attribute-value normalisation (XML 1.0 §3.3.3, as the compiler's parser does):
            // a literal tab, newline or carriage return (CR LF as one) is a space; a character
            // reference (`&#9;`) keeps its character.
            let raw = reader
                .decoder()
                .decode(&a.value)
                .map_err(|x| xml_error(x, pos))?;
            let normalised = raw.replace("\r\n", " ").replace(['\t', '\n', '\r'], " ");
            Ok(Some(
                quick_xml::escape::unescape(&normalised)
                    .map_err(|x| xml_error(x, pos))?
                    .into_owned(),
            ))
        }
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
/// What the scan of a URDF text found.
pub(super) struct Scan {
    pub(super) joints: Vec<JointSpan>,
    after_decl: usize,
    pub(super) robot_end: usize,
    links: Vec<String>,
}

pub(super) fn scan(text: &str) -> Result<Scan, Error> {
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
pub(super) fn indent_at(text: &str, at: usize) -> &str {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[line_start..at];
    &line[..line.len() - line.trim_start().len()]
}

pub(super) fn edit_urdf<R: ErrorModel>(
    eps: &R::Errors,
    note: &str,
) -> Result<CalibratedUrdf, Error> {
    let text = R::DESCRIPTION;
    let frames = R::urdf_frames();
    // One frame per DH row (coupled `<mimic>` joints included: their tags stay as written).
    if frames.len() != R::DH_ROWS + 1 {
        return Err(Error::Urdf(format!(
            "the model has {} URDF frames for {} DH rows",
            frames.len(),
            R::DH_ROWS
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Joint and link names are read as XML normalises attributes (as the compiler's parser
    /// does): a tab, newline or CR LF in a name is a space, `&#9;` stays a tab.
    #[test]
    fn names_are_normalised_like_the_compilers() {
        let text = "<robot name=\"r\">\n<link name=\"a\tb\"/>\n<link name=\"c\"/>\n\
                    <joint name=\"j\t1\r\nx\" type=\"revolute\"><parent link=\"a\tb\"/>\
                    <child link=\"c\"/><origin xyz=\"0\t0 1\" rpy=\"0 0 0\"/></joint>\n\
                    <joint name=\"k&#9;2\" type=\"fixed\"><parent link=\"c\"/><child link=\"d\"/>\
                    </joint>\n</robot>\n";
        let s = scan(text).unwrap();
        let names: Vec<&str> = s.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["j 1 x", "k\t2"]);
        assert!(s.links.contains(&"a b".to_string()), "{:?}", s.links);
    }
}
