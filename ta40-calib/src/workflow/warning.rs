//! What makes a calibration doubtful, as a sentence and the settings it names: the library says
//! "a fixed parameter", an application shows its own control for it (the command line a flag).

use crate::error::Setting;
use std::fmt;

/// One doubt about a calibration ([`crate::calibrate::Calibration::warnings`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// The sentence, naming each of [`Warning::settings`] in the library's words.
    pub message: String,
    /// The settings the sentence suggests looking at, in the order they are mentioned.
    pub settings: Vec<Setting>,
}

impl Warning {
    /// `message` suggesting `settings`.
    pub(crate) fn naming(message: String, settings: &[Setting]) -> Self {
        debug_assert!(settings.iter().all(|s| message.contains(s.name())));
        Warning {
            message,
            settings: settings.to_vec(),
        }
    }

    /// The message with the first mention of each setting followed by `(label)`.
    pub fn labelled(&self, label: impl Fn(Setting) -> String) -> String {
        let mut text = self.message.clone();
        let mut from = 0;
        for &s in &self.settings {
            if let Some(k) = text[from..].find(s.name()) {
                let end = from + k + s.name().len();
                let tag = format!(" ({})", label(s));
                text.insert_str(end, &tag);
                from = end + tag.len();
            }
        }
        text
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_setting_is_labelled_once_in_order() {
        let w = Warning::naming(
            "raise the iteration limit, or a fixed parameter or a prior; a prior again".into(),
            &[
                Setting::IterationLimit,
                Setting::FixedParameter,
                Setting::Prior,
            ],
        );
        assert_eq!(
            w.labelled(|s| format!("<{s}>")),
            "raise the iteration limit (<iteration limit>), or a fixed parameter \
             (<fixed parameter>) or a prior (<prior>); a prior again"
        );
        assert_eq!(w.to_string(), w.message);
    }
}
