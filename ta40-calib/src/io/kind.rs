//! Names of the measurement kinds in files: `pose` and `position`.

use crate::Error;
use ta40_model::Measurement;

/// The file name of a measurement kind: `"pose"` or `"position"`.
pub fn kind_name(kind: Measurement) -> &'static str {
    kind.name()
}

/// Parses [`kind_name`]'s output (also accepts `position-only`).
pub fn parse_kind(s: &str) -> Result<Measurement, Error> {
    Measurement::parse(s).ok_or_else(|| Error::InvalidOption {
        option: "measurement kind",
        reason: format!("`{}` is neither `pose` nor `position`", s.trim()),
    })
}

/// `#[serde(with = "crate::io::kind::serde_kind")]` for a [`Measurement`] field.
pub(crate) mod serde_kind {
    use super::*;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(k: &Measurement, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(kind_name(*k))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Measurement, D::Error> {
        let s = String::deserialize(d)?;
        parse_kind(&s).map_err(serde::de::Error::custom)
    }
}
