//! Echoing user input in messages: capped and escaped, so that a 10 MB column name, a binary
//! file given as a model or a stray NUL/CR byte never floods or garbles the terminal, and every
//! error stays on one line.
//!
//! ```
//! use ta40_calib::message::{echo, one_line, ECHO_LIMIT};
//! assert_eq!(echo("x\0y\r"), "x\\0y\\r");
//! let long = "a".repeat(1000);
//! assert_eq!(echo(&long).chars().count(), ECHO_LIMIT + 1);
//! assert!(echo(&long).ends_with('…'));
//! assert_eq!(one_line("two\nlines"), "two\\nlines");
//! ```

use std::fmt::Write as _;

/// At most this many characters of an input value are echoed (then `…`).
pub const ECHO_LIMIT: usize = 80;

/// At most this many characters of a whole message are printed (then `…`).
pub const MESSAGE_LIMIT: usize = 4000;

/// Appends `c` with control characters escaped (`\0`, `\r`, `\n`, `\t`, `\u{1b}`…).
fn push_escaped(out: &mut String, c: char) {
    match c {
        '\0' => out.push_str("\\0"),
        '\r' => out.push_str("\\r"),
        '\n' => out.push_str("\\n"),
        '\t' => out.push_str("\\t"),
        c if c.is_control() => {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
        c => out.push(c),
    }
}

/// `text` escaped and cut to `limit` characters (counted before escaping) plus `…`.
pub fn capped(text: &str, limit: usize) -> String {
    let mut out = String::with_capacity(text.len().min(limit * 2) + 4);
    let mut chars = text.chars();
    for c in chars.by_ref().take(limit) {
        push_escaped(&mut out, c);
    }
    if chars.next().is_some() {
        out.push('…');
    }
    out
}

/// An input value as it may appear in a message: at most [`ECHO_LIMIT`] characters, control
/// characters escaped.
pub fn echo(text: &str) -> String {
    capped(text, ECHO_LIMIT)
}

/// Bytes of an input (not necessarily UTF-8) as [`echo`] shows them; invalid UTF-8 becomes `�`.
pub fn echo_bytes(bytes: &[u8]) -> String {
    // Never decode more than the limit needs (4 bytes per character at most).
    let head = &bytes[..bytes.len().min(4 * ECHO_LIMIT + 4)];
    let text = String::from_utf8_lossy(head);
    let mut out = echo(&text);
    if head.len() < bytes.len() && !out.ends_with('…') {
        out.push('…');
    }
    out
}

/// A whole message on one line: control characters (newlines too) escaped, at most
/// [`MESSAGE_LIMIT`] characters.
pub fn one_line(text: &str) -> String {
    capped(text, MESSAGE_LIMIT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caps_and_escapes() {
        assert_eq!(echo("plain"), "plain");
        assert_eq!(echo("\u{1b}[31m"), "\\u{1b}[31m");
        let s = "é".repeat(ECHO_LIMIT);
        assert_eq!(echo(&s), s);
        let s2 = format!("{s}é");
        assert_eq!(echo(&s2), format!("{s}…"));
        let b = vec![b'x'; 10_000_000];
        let e = echo_bytes(&b);
        assert_eq!(e.chars().count(), ECHO_LIMIT + 1);
        assert_eq!(echo_bytes(b"a\xffb"), "a\u{fffd}b");
        assert!(!one_line(&"z\n".repeat(10_000)).contains('\n'));
    }
}
