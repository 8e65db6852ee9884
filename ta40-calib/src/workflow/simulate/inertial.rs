//! Link masses and centres of mass from the URDF's `<inertial>` elements, for the elastic
//! simulator ([`super::elastic`]): `<link name><inertial><origin xyz rpy/><mass value/>`.
//! The centre of mass of the link carrying DH frame k is mapped into that frame with the
//! compiled `G_k` ([`ta40_model::UrdfFrame::link_in_dh`]). Links between DH frames (children of
//! fixed joints) are not counted.

use super::elastic::LinkMass;
use crate::Error;
use nalgebra::{Point3, Vector3};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::HashMap;
use ta40_model::{DescriptionKind, ErrorModel};

/// Mass and origin xyz of one link's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Inertial {
    mass: f64,
    xyz: [f64; 3],
}

fn attr(e: &BytesStart<'_>, name: &[u8]) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == name)
        .map(|a| String::from_utf8_lossy(&a.value).into_owned())
}

fn numbers(text: &str) -> Option<[f64; 3]> {
    let v: Vec<f64> = text
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .ok()?;
    (v.len() == 3 && v.iter().all(|x| x.is_finite())).then(|| [v[0], v[1], v[2]])
}

/// The `<inertial>` of every link that has one (an error names a malformed mass or origin).
fn inertials(urdf: &str) -> Result<HashMap<String, Inertial>, Error> {
    let bad = |what: String| Error::invalid("URDF inertial", what);
    let mut reader = Reader::from_str(urdf);
    let mut out = HashMap::new();
    let (mut link, mut inside, mut cur): (Option<String>, bool, Inertial) = (
        None,
        false,
        Inertial {
            mass: 0.0,
            xyz: [0.0; 3],
        },
    );
    loop {
        let ev = reader
            .read_event()
            .map_err(|e| bad(format!("the description does not parse: {e}")))?;
        match &ev {
            Event::Start(e) | Event::Empty(e) => {
                let empty = matches!(ev, Event::Empty(_));
                match e.name().as_ref() {
                    b"link" if !empty => link = attr(e, b"name"),
                    b"inertial" if !empty && link.is_some() => {
                        inside = true;
                        cur = Inertial {
                            mass: 0.0,
                            xyz: [0.0; 3],
                        };
                    }
                    b"origin" if inside => {
                        if let Some(xyz) = attr(e, b"xyz") {
                            cur.xyz = numbers(&xyz).ok_or_else(|| {
                                bad(format!(
                                    "link {:?}: origin xyz `{xyz}`",
                                    link.as_deref().unwrap_or("")
                                ))
                            })?;
                        }
                        // Its rpy turns the inertia tensor only, not the centre of mass.
                    }
                    b"mass" if inside => {
                        let v = attr(e, b"value").unwrap_or_default();
                        cur.mass = v
                            .trim()
                            .parse::<f64>()
                            .ok()
                            .filter(|m| m.is_finite() && *m >= 0.0)
                            .ok_or_else(|| {
                                bad(format!(
                                    "link {:?}: mass `{v}`",
                                    link.as_deref().unwrap_or("")
                                ))
                            })?;
                    }
                    _ => {}
                }
            }
            Event::End(e) => match e.name().as_ref() {
                b"inertial" if inside => {
                    inside = false;
                    if let Some(l) = &link {
                        out.insert(l.clone(), cur);
                    }
                }
                b"link" => link = None,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

/// The masses and centres of mass (in DH frames 1…n) of `R`'s links from its URDF, when it was
/// compiled from a URDF and at least one moving link has an `<inertial>`; links without one
/// weigh nothing.
pub fn link_masses<R: ErrorModel>() -> Result<Option<Vec<LinkMass>>, Error> {
    if R::DESCRIPTION_KIND != DescriptionKind::Urdf {
        return Ok(None);
    }
    let table = inertials(R::DESCRIPTION)?;
    let frames = R::urdf_frames();
    if frames.len() != R::DH_ROWS + 1 {
        return Ok(None);
    }
    let masses: Vec<LinkMass> = frames[1..]
        .iter()
        .map(|f| match table.get(f.link) {
            Some(i) => {
                let c = f.link_in_dh * Point3::from(Vector3::from(i.xyz));
                LinkMass {
                    mass: i.mass,
                    com: c.coords.into(),
                }
            }
            None => LinkMass {
                mass: 0.0,
                com: [0.0; 3],
            },
        })
        .collect();
    Ok(masses.iter().any(|m| m.mass > 0.0).then_some(masses))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_masses_and_origins() {
        let t = inertials(
            "<robot name=\"r\"><link name=\"a\"><inertial><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/>\
             <mass value=\"4.0\"/></inertial></link><link name=\"b\"/>\
             <link name=\"c\"><inertial><mass value=\"2\"/></inertial></link></robot>",
        )
        .unwrap();
        assert_eq!(
            t["a"],
            Inertial {
                mass: 4.0,
                xyz: [0.0, 0.0, 0.05]
            }
        );
        assert_eq!(
            t["c"],
            Inertial {
                mass: 2.0,
                xyz: [0.0; 3]
            }
        );
        assert!(!t.contains_key("b"));
        let e = inertials(
            "<robot><link name=\"a\"><inertial><mass value=\"-1\"/></inertial></link></robot>",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("link \"a\": mass `-1`"), "{e}");
    }

    #[test]
    fn the_ta40_urdf_has_none() {
        assert_eq!(link_masses::<ta40_model::Ta40>().unwrap(), None);
    }
}
