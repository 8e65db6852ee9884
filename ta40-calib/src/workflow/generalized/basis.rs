//! The basis of the generalized errors: functions `φ(q, w)` of the configuration `q` and the
//! load `w`, each placed on one error of the full vector `ε` (a frame's small rotation or
//! translation, as in the error model of docs/design.md).
//!
//! Families ([`Family`]), evaluated on the nominal chain (`R::frames(q)`, world z up, gravity
//! along −z):
//!
//! * **gravity** — the gravity moment of the arm's own weight about each joint: for joint i
//!   (frame i−1, origin `o_{i−1}`) and each rotation error `εp, εs, εr` of frame i−1 (axis `a` =
//!   its x, y or z), `φ = a·((o_j − o_{i−1}) × ĝ)` for a unit weight (`ĝ = (0, 0, −1)`) at each
//!   outboard frame origin `o_j`, j = i…n, and at the tool point (m). A link whose centre of mass
//!   lies on the segment between two frame origins weighs on these terms only. With the joint's
//!   axis horizontal these are the "cosines of the cumulative angles from the vertical" times
//!   lever arms.
//! * **load** — the same moment for the sample's measured load ([`crate::io::data::Load`]: payload
//!   weight and wrench at the tool): `φ = a·((p_tool − o_{i−1}) × F + T)` (N·m); zero for a
//!   sample without load.
//! * **com** — centres of mass off those segments: `φ = a·((R_j e_k) × ĝ)`, j = i…n, k = x, y, z.
//! * **trig** — `cos q_i`, `sin q_i` on each of frame i−1's six errors (cyclic errors of joint
//!   i; many duplicate geometric errors of frame i and are removed by the rank test).
//! * **poly** — `q_i`, `q_i²` on joint i's offset (`εr` or `εz` of frame i−1).
//!
//! A term's contribution to `ε*` is `c·φ(q, w)·M·e_t` (`M`: the generated reduction, `e_t` the
//! unit vector of its error), so each kept error is `ε*_k = c_k0 + Σ_j c_kj·φ_j(q, w)`.

use crate::io::data::{Load, Sample};
use crate::Error;
use nalgebra::{Isometry3, Vector3};
use std::fmt;
use ta40_model::{ErrorComponent, ErrorId, ErrorModel, JointKind, Robot};

/// A family of basis functions (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Self-weight moments: unit weights at the outboard frame origins and the tool point.
    Gravity,
    /// The measured load's moment about each joint.
    Load,
    /// Self-weight moments of centres of mass off the frame-origin segments.
    Com,
    /// `cos q_i`, `sin q_i` on frame i−1's six errors.
    Trig,
    /// `q_i`, `q_i²` on joint i's offset.
    Poly,
}

impl Family {
    /// All families, in the order candidates are generated.
    pub const ALL: [Family; 5] = [
        Family::Gravity,
        Family::Load,
        Family::Com,
        Family::Trig,
        Family::Poly,
    ];

    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Family::Gravity => "gravity",
            Family::Load => "load",
            Family::Com => "com",
            Family::Trig => "trig",
            Family::Poly => "poly",
        }
    }

    /// Parses a comma-separated list such as `gravity,load` (an error names the unknown entry).
    pub fn parse_list(text: &str) -> Result<Vec<Family>, Error> {
        let mut out = Vec::new();
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let f = Family::ALL
                .into_iter()
                .find(|f| f.name() == part)
                .ok_or_else(|| {
                    Error::invalid(
                        "basis",
                        format!(
                            "`{}` is not a basis family (gravity, load, com, trig, poly)",
                            crate::io::message::echo(part)
                        ),
                    )
                })?;
            if !out.contains(&f) {
                out.push(f);
            }
        }
        if out.is_empty() {
            return Err(Error::invalid("basis", "no basis family given"));
        }
        Ok(out)
    }
}

/// Where a unit weight of the [`Family::Gravity`] terms sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Point {
    /// The origin of DH frame j.
    Frame(usize),
    /// The tool point.
    Tool,
}

/// One basis function `φ(q, w)`; evaluated for the error it is placed on (its frame's origin and
/// axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// Moment of a unit weight at the point about the error's frame origin, along its axis (m).
    Weight(Point),
    /// Moment of the sample's load about the error's frame origin, along its axis (N·m).
    Load,
    /// `a·((R_frame e_axis) × ĝ)`: a centre of mass displaced along frame `frame`'s axis `axis`.
    Com {
        /// The DH frame j.
        frame: usize,
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// `cos q_j` (j 0-based).
    Cos(usize),
    /// `sin q_j`.
    Sin(usize),
    /// `q_j^k`.
    Power(usize, u32),
}

/// One term: a basis function on one error of the full vector. Written and read as its name
/// (`εr1·w(o3)`, `εp4·load`, `εs2·com(3x)`, `εx0·cos(q1)`, `εr1·q2^2`; `e` for `ε` and `*` for
/// `·` are accepted).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Term {
    /// The error the function multiplies.
    pub error: ErrorId,
    /// The function.
    pub function: Function,
}

impl Term {
    /// Parses a term's name (see [`Term`]).
    pub fn parse(text: &str) -> Option<Term> {
        let text = text.trim();
        let (e, f) = text.split_once('·').or_else(|| text.split_once('*'))?;
        let error = ErrorId::parse(e.trim())?;
        let f = f.trim();
        let joint = |s: &str| -> Option<usize> {
            let k: usize = s.strip_prefix('q')?.parse().ok()?;
            k.checked_sub(1)
        };
        let inner = |name: &str| f.strip_prefix(name)?.strip_prefix('(')?.strip_suffix(')');
        let function = if f == "load" {
            Function::Load
        } else if let Some(p) = inner("w") {
            match p {
                "tool" => Function::Weight(Point::Tool),
                _ => Function::Weight(Point::Frame(p.strip_prefix('o')?.parse().ok()?)),
            }
        } else if let Some(p) = inner("com") {
            let axis = match p.chars().last()? {
                'x' => 0,
                'y' => 1,
                'z' => 2,
                _ => return None,
            };
            Function::Com {
                frame: p[..p.len() - 1].parse().ok()?,
                axis,
            }
        } else if let Some(p) = inner("cos") {
            Function::Cos(joint(p)?)
        } else if let Some(p) = inner("sin") {
            Function::Sin(joint(p)?)
        } else {
            let (q, k) = f.split_once('^').unwrap_or((f, "1"));
            Function::Power(joint(q)?, k.parse().ok()?)
        };
        Some(Term { error, function })
    }
}

impl serde::Serialize for Term {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> serde::Deserialize<'de> for Term {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Term, D::Error> {
        let text: String = serde::Deserialize::deserialize(d)?;
        Term::parse(&text).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "`{}` is not a generalized term (e.g. εr1·w(o3), εp4·load)",
                crate::io::message::echo(&text)
            ))
        })
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const AXES: [char; 3] = ['x', 'y', 'z'];
        write!(f, "{}·", self.error)?;
        match self.function {
            Function::Weight(Point::Frame(j)) => write!(f, "w(o{j})"),
            Function::Weight(Point::Tool) => write!(f, "w(tool)"),
            Function::Load => write!(f, "load"),
            Function::Com { frame, axis } => write!(f, "com({frame}{})", AXES[axis % 3]),
            Function::Cos(j) => write!(f, "cos(q{})", j + 1),
            Function::Sin(j) => write!(f, "sin(q{})", j + 1),
            Function::Power(j, 1) => write!(f, "q{}", j + 1),
            Function::Power(j, k) => write!(f, "q{}^{k}", j + 1),
        }
    }
}

/// What the basis functions of one sample need: the nominal frames, the tool point, the load.
pub struct Context<R: Robot> {
    frames: R::Frames,
    tool: Vector3<f64>,
    force: Vector3<f64>,
    moment: Vector3<f64>,
    q: R::Joints,
}

/// Unit weight direction (world −z).
const DOWN: Vector3<f64> = Vector3::new(0.0, 0.0, -1.0);

impl<R: Robot> Context<R> {
    /// The context of a configuration and a load.
    pub fn new(q: &R::Joints, load: Option<&Load>) -> Self {
        let (force, moment) = load.map(Load::force_moment).unwrap_or_default();
        Context {
            frames: R::frames(q),
            tool: R::fk(q).translation.vector,
            force,
            moment,
            q: *q,
        }
    }

    /// The context of a sample.
    pub fn of(sample: &Sample<R>) -> Self {
        Self::new(&sample.q, sample.load.as_ref())
    }

    fn frame(&self, j: usize) -> &Isometry3<f64> {
        &self.frames.as_ref()[j]
    }

    /// `φ` of `term` here.
    pub fn value(&self, term: &Term) -> f64 {
        let f = self.frame(term.error.frame as usize);
        let origin = f.translation.vector;
        let axis_index = match term.error.component {
            ErrorComponent::P | ErrorComponent::X => 0,
            ErrorComponent::S | ErrorComponent::Y => 1,
            ErrorComponent::R | ErrorComponent::Z => 2,
        };
        let axis = f.rotation * Vector3::ith(axis_index, 1.0);
        let q = self.q.as_ref();
        match term.function {
            Function::Weight(p) => {
                let at = match p {
                    Point::Frame(j) => self.frame(j).translation.vector,
                    Point::Tool => self.tool,
                };
                axis.dot(&(at - origin).cross(&DOWN))
            }
            Function::Load => axis.dot(&((self.tool - origin).cross(&self.force) + self.moment)),
            Function::Com { frame, axis: k } => {
                let d = self.frame(frame).rotation * Vector3::ith(k % 3, 1.0);
                axis.dot(&d.cross(&DOWN))
            }
            Function::Cos(j) => q[j].cos(),
            Function::Sin(j) => q[j].sin(),
            Function::Power(j, k) => q[j].powi(k as i32),
        }
    }
}

/// The candidate terms of `families` for `R`, in a fixed order (frame by frame within each
/// family), errors the model does not have (frame 0 without base errors) left out.
pub fn candidates<R: ErrorModel>(families: &[Family]) -> Vec<Term> {
    // Frames per DH row; a row's joint functions read its joint value's source in q (a coupled
    // `<mimic>` row reads its leader).
    let n = R::DH_ROWS;
    let has = |e: &ErrorId| e.index(R::BASE_ERRORS).is_some();
    let tool_offset = R::tool().translation.vector.norm() > 1e-9;
    let rotations = [ErrorComponent::P, ErrorComponent::S, ErrorComponent::R];
    let mut out = Vec::new();
    for &family in families {
        for i in 1..=n {
            let f = (i - 1) as u16;
            let row = R::row_joints()[i - 1];
            let mut push = |error: ErrorId, function: Function| {
                if has(&error) {
                    out.push(Term { error, function });
                }
            };
            match family {
                Family::Gravity => {
                    for c in rotations {
                        for j in i..=n {
                            push(ErrorId::new(f, c), Function::Weight(Point::Frame(j)));
                        }
                        if tool_offset {
                            push(ErrorId::new(f, c), Function::Weight(Point::Tool));
                        }
                    }
                }
                Family::Load => {
                    for c in rotations {
                        push(ErrorId::new(f, c), Function::Load);
                    }
                }
                Family::Com => {
                    for c in rotations {
                        for j in i..=n {
                            for axis in 0..3 {
                                push(ErrorId::new(f, c), Function::Com { frame: j, axis });
                            }
                        }
                    }
                }
                Family::Trig => {
                    for c in ErrorComponent::ALL {
                        push(ErrorId::new(f, c), Function::Cos(row.joint));
                        push(ErrorId::new(f, c), Function::Sin(row.joint));
                    }
                }
                Family::Poly => {
                    let c = match row.kind {
                        JointKind::Revolute => ErrorComponent::R,
                        JointKind::Prismatic => ErrorComponent::Z,
                    };
                    push(ErrorId::new(f, c), Function::Power(row.joint, 1));
                    push(ErrorId::new(f, c), Function::Power(row.joint, 2));
                }
            }
        }
    }
    out
}

/// Checks that a term fits `R` (frame and joint indices in range, the error in the model).
pub fn check_term<R: ErrorModel>(t: &Term) -> Result<(), Error> {
    let n = R::DH_ROWS;
    let bad = |why: String| Err(Error::invalid("generalized term", format!("{t}: {why}")));
    if t.error.index(R::BASE_ERRORS).is_none() || t.error.frame as usize > n {
        return bad(format!("{} has no error {}", R::NAME, t.error));
    }
    match t.function {
        Function::Weight(Point::Frame(j)) | Function::Com { frame: j, .. } if j > n => {
            bad(format!("frame {j} beyond {n}"))
        }
        Function::Com { axis, .. } if axis > 2 => bad("axis beyond z".into()),
        Function::Cos(j) | Function::Sin(j) | Function::Power(j, _) if j >= R::DOF => {
            bad(format!("joint {} beyond {}", j + 1, R::DOF))
        }
        Function::Power(_, k) if !(1..=4).contains(&k) => bad("power beyond 1…4".into()),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ta40_model::Ta40;

    #[test]
    fn every_candidate_name_parses_back() {
        let all = candidates::<Ta40>(&Family::ALL);
        assert!(all.len() > 300);
        for t in &all {
            assert_eq!(Term::parse(&t.to_string()), Some(*t), "{t}");
        }
        assert_eq!(
            Term::parse("er1*w(o3)"),
            Some(Term {
                error: ErrorId::new(1, ErrorComponent::R),
                function: Function::Weight(Point::Frame(3))
            })
        );
        for bad in [
            "",
            "εr1",
            "εr1·w(3)",
            "εr1·cos(q0)",
            "εq1·load",
            "εr1·com(3w)",
            "εr1·q2^x",
        ] {
            assert_eq!(Term::parse(bad), None, "{bad}");
        }
    }
}
