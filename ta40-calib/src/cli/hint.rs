//! The library's typed errors as the command line shows them: a [`Setting`] the error names
//! becomes its flag, a [`Fix`] a hint `(pass FLAG VALUE)`.

use crate::error::{Fix, Setting};
use crate::workflow::warning::Warning;
use crate::Error;

/// The command-line flag of a setting.
pub fn flag(setting: Setting) -> &'static str {
    match setting {
        Setting::Parametrisation => "--params",
        Setting::FixedParameter => "--fix",
        Setting::Prior => "--prior",
        Setting::JointMargin => "--margin",
        Setting::WorkspaceBox => "--box",
        Setting::TrackerRange => "--max-range",
        Setting::Incidence => "--max-incidence",
        Setting::MinDistance => "--min-distance",
        Setting::Working => "--working",
        Setting::Target => "--target",
        Setting::Register => "--register",
        Setting::AngleUnit => "--angle-unit",
        Setting::LengthUnit => "--length-unit",
        Setting::IterationLimit => "--max-iterations",
        Setting::Tolerance => "--tolerance",
    }
}

/// ` (pass FLAG VALUE)`; a unit the command line reads by default means its flag was wrong.
fn hint(fix: &Fix) -> String {
    match (fix.setting, fix.value) {
        (Setting::AngleUnit, Some("rad")) => " (do not pass --angle-unit deg)".into(),
        (Setting::LengthUnit, Some("m")) => " (drop --length-unit)".into(),
        (s, Some(v)) => format!(" (pass {} {v})", flag(s)),
        (s, None) => format!(" (pass {})", flag(s)),
    }
}

/// A calibration's warning with the settings it names shown as flags.
pub fn warning_message(w: &Warning) -> String {
    w.labelled(|s| flag(s).to_string())
}

/// `e`'s message with the settings it names shown as flags.
pub fn error_message(e: &Error) -> String {
    match e {
        Error::Setting { setting, reason } => setting.message(reason, flag(*setting)),
        Error::Implausible { message, fix } => format!(
            "implausible data: {message}{}",
            fix.as_ref().map(hint).unwrap_or_default()
        ),
        Error::InFile { path, line, source } => format!(
            "{}: {}{}",
            path.display(),
            line.map(|l| format!("line {l}: ")).unwrap_or_default(),
            error_message(source)
        ),
        e => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn every_setting_has_its_own_flag() {
        let flags: BTreeSet<&str> = Setting::ALL.iter().map(|s| flag(*s)).collect();
        assert_eq!(flags.len(), Setting::ALL.len());
        assert!(flags.iter().all(|f| f.starts_with("--")));
    }

    #[test]
    fn the_library_names_settings_and_the_command_line_its_flags() {
        let mention = Error::setting(
            Setting::TrackerRange,
            "tracker range removed every remaining candidate",
        );
        assert_eq!(
            mention.to_string(),
            "tracker range removed every remaining candidate"
        );
        assert_eq!(
            error_message(&mention),
            "tracker range (--max-range) removed every remaining candidate"
        );
        let prefix = Error::setting(Setting::Parametrisation, "`x`: expected `all`");
        assert_eq!(
            prefix.to_string(),
            "invalid parametrisation: `x`: expected `all`"
        );
        assert_eq!(
            error_message(&prefix),
            "invalid --params: `x`: expected `all`"
        );
        let implausible = Error::Implausible {
            message: "positions look like millimetres; the length unit is mm".into(),
            fix: Some(Fix {
                setting: Setting::LengthUnit,
                value: Some("mm"),
            }),
        };
        assert!(!implausible.to_string().contains("--"));
        let nested = Error::InFile {
            path: "a.csv".into(),
            line: Some(3),
            source: Box::new(implausible),
        };
        assert_eq!(
            error_message(&nested),
            "a.csv: line 3: implausible data: positions look like millimetres; the length unit \
             is mm (pass --length-unit mm)"
        );
    }

    #[test]
    fn library_settings_errors_show_their_flags() {
        let tolerance = crate::workflow::model_selection::parse_tolerance("1e-3").unwrap_err();
        assert!(!tolerance.to_string().contains("--"), "{tolerance}");
        assert!(
            error_message(&tolerance).starts_with("invalid tolerance (--tolerance): `1e-3`"),
            "{}",
            error_message(&tolerance)
        );
        let fixed = crate::model::param::Linear::with_fixed::<ta40_model::Ta40>(
            ta40_model::Measurement::Pose,
            &[("ey3", 1e300)],
        )
        .unwrap_err();
        assert!(!fixed.to_string().contains("--"), "{fixed}");
        assert!(
            error_message(&fixed).starts_with("invalid fixed parameter (--fix): ey3 = 1e300"),
            "{}",
            error_message(&fixed)
        );
    }
}
