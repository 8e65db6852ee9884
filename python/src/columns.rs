//! Columns of numbers ↔ the measurement CSV text.
//!
//! Python data enters the library through its CSV reader, so a mapping of columns is checked
//! exactly as a file is (header names, joint count, quaternion norms, σ, …) and its errors are
//! the same messages (they name the column set and the line). Every `f64` is written in its shortest round-trip form (`{:?}`), so no
//! digit is lost on the way; a NaN is written as an empty cell (the CSV's "not given").

use crate::ops::OpResult;

/// Columns that hold indices (written without a fraction).
const INDEX_COLUMNS: [&str; 3] = ["target", "pivot", "plane"];

/// The CSV text of `columns` (name, values); all columns must have the same length.
pub fn to_csv(columns: &[(String, Vec<f64>)]) -> OpResult<String> {
    let Some((_, first)) = columns.first() else {
        return Err("no columns".into());
    };
    let rows = first.len();
    for (name, values) in columns {
        if name.contains([',', '"', '\n', '\r']) {
            return Err(format!(
                "column name {name:?} contains a comma, quote or line break"
            ));
        }
        if values.len() != rows {
            return Err(format!(
                "column `{name}` has {} values, column `{}` has {rows}: every column needs one value per row",
                values.len(),
                columns[0].0
            ));
        }
    }
    let mut text = String::with_capacity(rows * columns.len() * 20 + 64);
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    text.push_str(&names.join(","));
    text.push('\n');
    for r in 0..rows {
        for (c, (name, values)) in columns.iter().enumerate() {
            if c > 0 {
                text.push(',');
            }
            let v = values[r];
            if v.is_nan() {
                continue;
            }
            let index = INDEX_COLUMNS.contains(&name.to_ascii_lowercase().as_str());
            if index && v.fract() == 0.0 && v.abs() < 1e15 {
                text.push_str(&format!("{}", v as i64));
            } else {
                text.push_str(&format!("{v:?}"));
            }
        }
        text.push('\n');
    }
    Ok(text)
}

/// The columns of a CSV text the library wrote (header, then numbers or empty cells: NaN).
pub fn from_csv(text: &str) -> OpResult<Vec<(String, Vec<f64>)>> {
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header = lines.next().ok_or("the CSV text has no header")?;
    let mut columns: Vec<(String, Vec<f64>)> = header
        .split(',')
        .map(|n| (n.trim().to_string(), Vec::new()))
        .collect();
    for (i, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != columns.len() {
            return Err(format!(
                "row {}: {} fields, the header has {}",
                i + 1,
                fields.len(),
                columns.len()
            ));
        }
        for ((_, values), f) in columns.iter_mut().zip(fields) {
            let f = f.trim();
            values.push(if f.is_empty() {
                f64::NAN
            } else {
                f.parse()
                    .map_err(|_| format!("row {}: `{f}` is not a number", i + 1))?
            });
        }
    }
    Ok(columns)
}
