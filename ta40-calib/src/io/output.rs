//! Output files: created new, never silently overwritten, and written all or nothing; YAML
//! input read with bounded size and nesting.
//!
//! Every writer of this crate takes an [`Overwrite`] and writes through [`write_with`]: the
//! file is written under a temporary name beside the target and renamed into place when it is
//! complete ([`crate::io::atomic`]). With [`Overwrite::Never`] (the default) an existing path is an
//! [`Error::OutputExists`] and the file on disk is left untouched, so a calibration run cannot
//! destroy its own inputs; a failure mid-way (full disk) leaves no partial file.

/// Whether a writer may replace an existing file (defined beside the atomic writes).
pub use crate::io::atomic::Overwrite;
use crate::io::message::{echo, one_line};
use crate::Error;
use std::fs::File;
use std::io::{BufWriter, Read};
use std::path::Path;

/// Writes `path` all or nothing (see [`crate::io::atomic::write_file`]): `write` fills a buffered
/// writer on a temporary file, which is renamed to `path` when complete.
pub fn write_with(
    path: &Path,
    overwrite: Overwrite,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    crate::io::atomic::write_file(path, overwrite, write)
}

/// Writes `value` as YAML to a new file.
pub(crate) fn write_yaml<T: serde::Serialize>(
    path: &Path,
    value: &T,
    overwrite: Overwrite,
) -> Result<(), Error> {
    let text = to_yaml(value);
    write_with(path, overwrite, |w| {
        std::io::Write::write_all(w, text.as_bytes())
    })
}

/// `value` as YAML text.
pub(crate) fn to_yaml<T: serde::Serialize>(value: &T) -> String {
    serde_yaml::to_string(value).expect("plain data serialises to YAML")
}

/// Largest YAML file read (a calibrated model of a 100-joint arm is well under 1 MB).
pub const MAX_YAML_BYTES: u64 = 16 << 20;

/// Deepest flow (`[`, `{`) or block (`- - -`, indentation) nesting accepted in a YAML file; the
/// files of this crate nest 4 deep. Checked on the text before parsing: the parser takes time
/// quadratic in the depth (100,000 levels: about a minute).
pub const MAX_YAML_NESTING: usize = 64;

/// Largest indentation (columns) accepted in a YAML file (block nesting).
pub const MAX_YAML_INDENT: usize = 256;

/// Checks the nesting of YAML `text` (see [`MAX_YAML_NESTING`]) in one linear pass: open flow
/// brackets outside quotes and comments, and per line the indentation and the `- ` / `? `
/// indicators that open nested block collections on one line. Returns the 1-based line and
/// what is too deep.
pub fn check_yaml_nesting(text: &str) -> Result<(), (u64, String)> {
    let (mut flow, mut single, mut double, mut escaped) = (0usize, false, false, false);
    for (i, line) in text.split('\n').enumerate() {
        let lineno = i as u64 + 1;
        if !single && !double && flow == 0 {
            let indent = line.len() - line.trim_start_matches([' ', '\t']).len();
            if indent > MAX_YAML_INDENT {
                return Err((
                    lineno,
                    format!("indented {indent} columns (at most {MAX_YAML_INDENT})"),
                ));
            }
            let mut rest = &line[indent..];
            let mut levels = 0usize;
            while let Some(r) = rest
                .strip_prefix("- ")
                .or_else(|| rest.strip_prefix("? "))
                .or_else(|| rest.strip_prefix("-\t"))
            {
                levels += 1;
                rest = r.trim_start_matches([' ', '\t']);
                if levels > MAX_YAML_NESTING {
                    return Err((
                        lineno,
                        format!("nested more than {MAX_YAML_NESTING} levels deep"),
                    ));
                }
            }
        }
        let mut prev_blank = true;
        for c in line.chars() {
            if double {
                match (escaped, c) {
                    (true, _) => escaped = false,
                    (false, '\\') => escaped = true,
                    (false, '"') => double = false,
                    _ => {}
                }
            } else if single {
                if c == '\'' {
                    single = false;
                }
            } else {
                match c {
                    '#' if prev_blank => break,
                    // A quote opens a quoted scalar only where a scalar starts; inside a plain
                    // scalar (`a"b`, `[a'b]`) it is a literal and must not hide what follows.
                    '"' if prev_blank => double = true,
                    '\'' if prev_blank => single = true,
                    '[' | '{' => {
                        flow += 1;
                        if flow > MAX_YAML_NESTING {
                            return Err((
                                lineno,
                                format!("nested more than {MAX_YAML_NESTING} levels deep"),
                            ));
                        }
                    }
                    ']' | '}' => flow = flow.saturating_sub(1),
                    _ => {}
                }
            }
            prev_blank = c == ' ' || c == '\t' || (flow > 0 && matches!(c, '[' | '{' | ','));
        }
    }
    Ok(())
}

/// Caps every quoted span (`"…"`, `` `…` ``) of a parser message to [`crate::io::message::ECHO_LIMIT`]
/// characters: serde quotes the offending input, which may be a whole file.
pub(crate) fn cap_quoted(message: &str) -> String {
    let mut out = String::new();
    let mut rest = message;
    while let Some(start) = rest.find(['"', '`']) {
        let quote = rest.as_bytes()[start] as char;
        out.push_str(&rest[..=start]);
        let body = &rest[start + 1..];
        // The closing quote (skipping backslash escapes inside "…").
        let (mut end, mut esc) = (None, false);
        for (k, c) in body.char_indices() {
            match (esc, c) {
                (true, _) => esc = false,
                (false, '\\') if quote == '"' => esc = true,
                (false, c) if c == quote => {
                    end = Some(k);
                    break;
                }
                _ => {}
            }
        }
        match end {
            Some(k) => {
                out.push_str(&echo(&body[..k]));
                out.push(quote);
                rest = &body[k + 1..];
            }
            None => {
                out.push_str(&echo(body));
                rest = "";
            }
        }
    }
    out.push_str(rest);
    one_line(&out)
}

/// The 1-based line where `key:` is set in `text`: the first line that starts (after
/// indentation) with it, else the first that contains it (flow style), else line 1 (the field
/// is missing: the document as a whole).
pub(crate) fn line_of_key(text: &str, key: &str) -> u64 {
    let pat = format!("{key}:");
    let find = |f: &dyn Fn(&str) -> bool| text.split('\n').position(f).map(|i| i as u64 + 1);
    find(&|l| l.trim_start().starts_with(&pat))
        .or_else(|| find(&|l| l.contains(&pat)))
        .unwrap_or(1)
}

/// Parses YAML `text` read from `path` (named in the error): nesting checked first
/// ([`check_yaml_nesting`]); errors say `line L column C: …` with echoed input capped.
pub(crate) fn parse_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
) -> Result<T, Error> {
    if let Err((line, what)) = check_yaml_nesting(text) {
        return Err(Error::Yaml {
            path: path.to_path_buf(),
            message: format!("line {line}: {what}; not a file this program wrote"),
        });
    }
    serde_yaml::from_str(text).map_err(|e| {
        let full = e.to_string();
        let (message, line) = match e.location() {
            Some(l) => {
                let suffix = format!(" at line {} column {}", l.line(), l.column());
                let m = full.strip_suffix(&suffix).unwrap_or(&full);
                (m.to_string(), (l.line(), l.column()))
            }
            // No position (end of input, several documents): the last line.
            None => (full.clone(), (text.lines().count().max(1), 0)),
        };
        let at = match line {
            (l, 0) => format!("line {l}"),
            (l, c) => format!("line {l} column {c}"),
        };
        Error::Yaml {
            path: path.to_path_buf(),
            message: format!("{at}: {}", cap_quoted(&message)),
        }
    })
}

/// Reads a YAML file (at most [`MAX_YAML_BYTES`], UTF-8).
pub(crate) fn read_yaml_text(path: &Path) -> Result<String, Error> {
    let file = File::open(path).map_err(|e| Error::io(path, e))?;
    let mut bytes = Vec::new();
    file.take(MAX_YAML_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    let yaml = |message: String| Error::Yaml {
        path: path.to_path_buf(),
        message,
    };
    if bytes.len() as u64 > MAX_YAML_BYTES {
        return Err(yaml(format!(
            "larger than {} MiB: not a model or ground-truth file",
            MAX_YAML_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        yaml(format!("line {line}: not UTF-8 text"))
    })
}

/// Reads a YAML file.
pub(crate) fn read_yaml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, Error> {
    let text = read_yaml_text(path)?;
    parse_yaml(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_bounded_before_parsing() {
        assert!(check_yaml_nesting("a:\n  - b: [1, {c: 2}]\n  - 'x[' # [[[\n").is_ok());
        let deep = "[".repeat(100_000);
        assert_eq!(check_yaml_nesting(&deep).unwrap_err().0, 1);
        let dashes = "- ".repeat(100_000);
        assert!(check_yaml_nesting(&format!("a: 1\n{dashes}x\n")).is_err());
        let mut indented = String::new();
        for i in 0..1000 {
            indented.push_str(&format!("{}k{i}:\n", " ".repeat(i)));
        }
        assert!(check_yaml_nesting(&indented).is_err());
        // Quoted brackets do not count.
        assert!(check_yaml_nesting(&format!("a: \"{deep}\"\n")).is_ok());
    }

    #[test]
    fn quoted_input_is_capped() {
        let m = format!(
            "invalid type: string \"{}\", expected a map",
            "q1,".repeat(1000)
        );
        let c = cap_quoted(&m);
        assert!(c.len() < 200, "{c}");
        assert!(c.ends_with("…\", expected a map"), "{c}");
        assert_eq!(cap_quoted("unknown field `x`"), "unknown field `x`");
    }
}
