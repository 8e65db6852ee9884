//! The one CSV tokenizer of ta40-calib (measurements and `compensate` targets): exact 1-based
//! line numbers counting every line, `#` comments and blank lines skipped, fields trimmed.

use super::DataErrorKind;
use crate::io::message::echo_bytes;

/// The data lines of CSV text: `(1-based line number, fields)`, skipping blank lines and `#`
/// comments. Fields are split at commas and trimmed; a field wrapped in double quotes loses
/// them (numbers and column names need no quoting, so quoted commas are not supported).
pub(crate) fn csv_lines(bytes: &[u8]) -> impl Iterator<Item = (u64, Vec<&[u8]>)> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter_map(|(i, line)| csv_fields(line).map(|f| (i as u64 + 1, f)))
}

/// The fields of one line (see [`csv_lines`]); `None` for a blank or comment line.
pub(crate) fn csv_fields(line: &[u8]) -> Option<Vec<&[u8]>> {
    let line = line.trim_ascii();
    if line.is_empty() || line[0] == b'#' {
        return None;
    }
    Some(
        line.split(|&b| b == b',')
            .map(|f| {
                let f = f.trim_ascii();
                match f {
                    [b'"', inner @ .., b'"'] => inner.trim_ascii(),
                    _ => f,
                }
            })
            .collect(),
    )
}

/// A finite number from a field, or the error naming the column and (capped) text.
pub(crate) fn parse_number(field: &[u8], column: &str) -> Result<f64, DataErrorKind> {
    let text = || echo_bytes(field);
    let v: f64 = std::str::from_utf8(field)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| DataErrorKind::NotANumber {
            column: column.into(),
            text: text(),
        })?;
    if !v.is_finite() {
        return Err(DataErrorKind::NonFinite {
            column: column.into(),
            text: text(),
        });
    }
    Ok(v)
}
