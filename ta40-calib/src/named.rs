//! Error values with their names, as they are written in YAML files (`εy3: 1.2e-4`).

use crate::Error;
use serde::{Deserialize, Serialize};
use ta40_model::{ErrorId, Robot};

/// One named value (`name` as [`ErrorId`]'s display, e.g. `εy3`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedValue {
    pub name: String,
    pub value: f64,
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
    let names = |it: &mut dyn Iterator<Item = String>| it.collect::<Vec<_>>().join(", ");
    let ok = named.len() == ids.len()
        && named
            .iter()
            .zip(ids)
            .all(|(n, id)| ErrorId::parse(&n.name) == Some(*id));
    if !ok {
        return Err(Error::ModelMismatch {
            robot: R::NAME,
            what,
            expected: names(&mut ids.iter().map(|i| i.name())),
            found: names(&mut named.iter().map(|n| n.name.clone())),
        });
    }
    if let Some(n) = named.iter().find(|n| !n.value.is_finite()) {
        return Err(Error::ModelMismatch {
            robot: R::NAME,
            what,
            expected: "finite values".into(),
            found: format!("{} = {}", n.name, n.value),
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
        found: found.into(),
    })
}
