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
