//! Error values with their names, as they are written in YAML files (`εy3: 1.2e-4`).

use crate::Error;
use serde::{Deserialize, Serialize};
use ta40_model::{ErrorId, Robot};

/// One named value (`name` as [`ErrorId`]'s display, e.g. `εy3`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedValue {
    /// The error's name (`εy3`).
    pub name: String,
    #[serde(deserialize_with = "finite")]
    /// Its value (m or rad).
    pub value: f64,
}

/// A finite `f64` (optionally ≥ 0) checked while the scalar is read, so that a parser error
/// names the scalar's own line.
struct FiniteVisitor {
    non_negative: bool,
}

impl serde::de::Visitor<'_> for FiniteVisitor {
    type Value = f64;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.non_negative {
            "a finite number ≥ 0"
        } else {
            "a finite number"
        })
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<f64, E> {
        if !v.is_finite() {
            Err(E::custom(format!("{v} is not a finite number")))
        } else if self.non_negative && v < 0.0 {
            Err(E::custom(format!("{v} is negative (a standard deviation)")))
        } else {
            Ok(v)
        }
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }
}

/// Deserializes a finite `f64` (`.nan`, `.inf` are errors, with the file's line).
pub(crate) fn finite<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(FiniteVisitor {
        non_negative: false,
    })
}

/// Deserializes a finite `f64` that is not negative (a standard deviation).
pub(crate) fn finite_non_negative<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(FiniteVisitor { non_negative: true })
}

/// One element of [`finite_array`].
pub(crate) struct Finite(f64);

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        finite(d).map(Finite)
    }
}

/// Deserializes an array of finite `f64`.
pub(crate) fn finite_array<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<[f64; N], D::Error>
where
    [Finite; N]: Deserialize<'de>,
{
    let v = <[Finite; N]>::deserialize(d)?;
    Ok(v.map(|f| f.0))
}

/// Pairs ids with values.
pub fn named_values(ids: &[ErrorId], values: &[f64]) -> Vec<NamedValue> {
    ids.iter()
        .zip(values)
        .map(|(id, &value)| NamedValue {
            name: id.name(),
            value,
        })
        .collect()
}

/// The values of `named`, checked to carry exactly the names of `ids` in order and to be finite.
pub(crate) fn values_for<R: Robot>(
    what: &'static str,
    ids: &[ErrorId],
    named: &[NamedValue],
) -> Result<Vec<f64>, Error> {
    // The first entry that differs (names echoed capped: the file may hold anything).
    let first_bad = named
        .iter()
        .zip(ids)
        .position(|(n, id)| ErrorId::parse(&n.name) != Some(*id));
    let mismatch = match first_bad {
        Some(k) => Some((
            format!("{} at entry {}", ids[k].name(), k + 1),
            format!(
                "`{}` at entry {}",
                crate::io::message::echo(&named[k].name),
                k + 1
            ),
        )),
        None if named.len() != ids.len() => Some((
            format!(
                "{} entries{}",
                ids.len(),
                match (ids.first(), ids.last()) {
                    (Some(a), Some(b)) => format!(" ({} … {})", a.name(), b.name()),
                    _ => String::new(),
                }
            ),
            format!("{} entries", named.len()),
        )),
        None => None,
    };
    if let Some((expected, found)) = mismatch {
        return Err(Error::ModelMismatch {
            robot: R::NAME,
            what,
            expected,
            found,
        });
    }
    if let Some(n) = named.iter().find(|n| !n.value.is_finite()) {
        return Err(Error::ModelMismatch {
            robot: R::NAME,
            what,
            expected: "finite values".into(),
            found: format!("{} = {}", crate::io::message::echo(&n.name), n.value),
        });
    }
    Ok(named.iter().map(|n| n.value).collect())
}

/// The robot name stored in a file must be `R`'s.
pub(crate) fn check_robot<R: Robot>(found: &str) -> Result<(), Error> {
    if found == R::NAME {
        return Ok(());
    }
    Err(Error::ModelMismatch {
        robot: R::NAME,
        what: "robot",
        expected: R::NAME.into(),
        found: crate::io::message::echo(found),
    })
}

/// One identified parameter in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterRecord {
    /// The error's name (`εy3`).
    pub name: String,
    #[serde(deserialize_with = "finite")]
    /// Estimate (m or rad).
    pub value: f64,
    #[serde(deserialize_with = "finite_non_negative")]
    /// Standard deviation (m or rad).
    pub sigma: f64,
}
