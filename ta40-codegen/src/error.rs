//! Description errors: every message names the file and the joint, link or field concerned.

use std::fmt;

/// A problem with a robot description, reported as a compile error at the attribute's span.
#[derive(Debug, Clone, PartialEq)]
pub struct DescError {
    /// The description file as the user wrote it in the attribute (empty for attribute errors).
    pub file: String,
    /// 1-based line in the file, when known.
    pub line: Option<usize>,
    pub message: String,
}

impl DescError {
    pub fn new(file: &str, message: impl Into<String>) -> Self {
        DescError {
            file: file.to_owned(),
            line: None,
            message: message.into(),
        }
    }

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
