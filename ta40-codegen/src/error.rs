//! Description errors: every message names the file and the joint, link or field concerned.

use std::fmt;

/// A problem with a robot description, reported as a compile error at the attribute's span.
#[derive(Debug, Clone, PartialEq)]
pub struct DescError {
    /// The description file as the user wrote it in the attribute (empty for attribute errors).
    pub file: String,
    /// 1-based line in the file, when known.
    pub line: Option<usize>,
    /// What is wrong and what was expected.
    pub message: String,
}

/// Longest text echoed from the input in a message (names, values), in characters.
pub const ECHO_MAX: usize = 80;
/// Most items of a list (links, roots, leaves) echoed in a message.
pub const LIST_MAX: usize = 10;
/// Longest message kept (a safety net: the parts taken from the input are capped already).
pub const MESSAGE_MAX: usize = 4000;

impl DescError {
    /// An error about `file`; the message is capped at [`MESSAGE_MAX`] characters.
    pub fn new(file: &str, message: impl Into<String>) -> Self {
        let mut message: String = message.into();
        if message.chars().count() > MESSAGE_MAX {
            message = message.chars().take(MESSAGE_MAX).collect::<String>() + "…";
        }
        DescError {
            file: show(file),
            line: None,
            message,
        }
    }

    /// The same error at 1-based line `line` (when known).
    pub fn at_line(mut self, line: Option<usize>) -> Self {
        self.line = line;
        self
    }
}

impl fmt::Display for DescError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.file.is_empty(), self.line) {
            (true, _) => write!(f, "{}", self.message),
            (false, Some(l)) => write!(f, "{}:{}: {}", self.file, l, self.message),
            (false, None) => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for DescError {}

/// Input text as it may appear in a message: control characters escaped (`\n`, `\u{1b}`), at
/// most [`ECHO_MAX`] characters, then `…` — a 10 MB name must not become a 10 MB compile error.
pub fn show(text: &str) -> String {
    let mut out = String::new();
    for (k, c) in text.chars().enumerate() {
        if k == ECHO_MAX {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A comma-separated list of input names, each through [`show`], at most [`LIST_MAX`] of them
/// followed by `… and N more`.
pub fn show_list<'a>(items: impl IntoIterator<Item = &'a str>) -> String {
    let mut out = Vec::new();
    let mut more = 0usize;
    for it in items {
        if out.len() < LIST_MAX {
            out.push(show(it));
        } else {
            more += 1;
        }
    }
    let mut s = out.join(", ");
    if more > 0 {
        s += &format!(", … and {more} more");
    }
    s
}

/// The 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle)
        .map(|pos| text[..pos].bytes().filter(|&b| b == b'\n').count() + 1)
}

/// The 1-based line of the `nth` (0-based) `<element ... name="name" ...>` tag in XML text.
pub fn element_line(text: &str, element: &str, name: &str, nth: usize) -> Option<usize> {
    let open = format!("<{element}");
    let wanted = [format!("name=\"{name}\""), format!("name='{name}'")];
    let mut seen = 0;
    let mut from = 0;
    while let Some(rel) = text[from..].find(&open) {
        let start = from + rel;
        from = start + open.len();
        // `<joint` must not be the prefix of a longer tag name (`<jointx`).
        if !text[from..].starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/') {
            continue;
        }
        let tag = &text[start..text[start..].find('>').map_or(text.len(), |e| start + e)];
        if wanted.iter().any(|w| tag.contains(w.as_str())) {
            if seen == nth {
                return Some(line_at(text, start));
            }
            seen += 1;
        }
    }
    None
}

/// The 1-based line of the `nth` (0-based) YAML `name:` entry whose value is exactly `name`.
pub fn yaml_name_line(text: &str, name: &str, nth: usize) -> Option<usize> {
    let mut seen = 0;
    let mut from = 0;
    while let Some(rel) = text[from..].find("name:") {
        let start = from + rel;
        from = start + "name:".len();
        let before_ok =
            start == 0 || !text[..start].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        let value: String = text[from..]
            .chars()
            .take_while(|&c| !matches!(c, '\n' | ',' | '}' | '#'))
            .collect();
        let value = value.trim().trim_matches(|c| c == '"' || c == '\'');
        if before_ok && value == name {
            if seen == nth {
                return Some(line_at(text, start));
            }
            seen += 1;
        }
    }
    None
}

fn line_at(text: &str, pos: usize) -> usize {
    text[..pos].bytes().filter(|&b| b == b'\n').count() + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoed_input_is_capped_and_escaped() {
        let long = "x".repeat(10_000_000);
        let s = show(&long);
        assert_eq!(s.chars().count(), ECHO_MAX + 1);
        assert!(s.ends_with('…'));
        assert_eq!(show("a\nb\u{1b}[31m"), "a\\nb\\u{1b}[31m");
        let many: Vec<String> = (0..100_000).map(|i| format!("root{i}")).collect();
        let l = show_list(many.iter().map(String::as_str));
        assert!(l.len() < 200, "{l}");
        assert!(l.ends_with("… and 99990 more"), "{l}");
        let e = DescError::new("f.urdf", "y".repeat(1_000_000));
        assert!(e.to_string().len() < 5 * MESSAGE_MAX);
    }

    #[test]
    fn element_and_yaml_lines_are_exact() {
        let xml = "<robot>\n<link name=\"j2\"/>\n<joint name=\"j2\" type=\"fixed\">\n</joint>\n<joint name=\"j2\">\n";
        assert_eq!(element_line(xml, "joint", "j2", 0), Some(3));
        assert_eq!(element_line(xml, "joint", "j2", 1), Some(5));
        assert_eq!(element_line(xml, "link", "j2", 0), Some(2));
        let yaml =
            "joints:\n  - name: wrist_roll\n  - { name: wrist, d: 1 }\n  - name: \"wrist\"\n";
        assert_eq!(yaml_name_line(yaml, "wrist", 0), Some(3));
        assert_eq!(yaml_name_line(yaml, "wrist", 1), Some(4));
        assert_eq!(yaml_name_line(yaml, "wrist_roll", 0), Some(2));
    }
}
