//! The settings a library error names as the thing to change, typed, so that an application can
//! name its own control for each (the command line shows its flag).

use std::fmt;

/// A setting of the calibration that an error names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Setting {
    /// Which error parameters are unknowns (`ParamSet`, `ParamSpec::set`).
    Parametrisation,
    /// A parameter held at a given value (`ParamSpec::fixed`).
    FixedParameter,
    /// A Gaussian prior on a parameter (`ParamSpec::priors`).
    Prior,
    /// The joint margins of the planning candidates (`Constraints::margin`).
    JointMargin,
    /// The planning workspace box (`Constraints::workspace`).
    WorkspaceBox,
    /// The tracker's range limit (`Sight::max_range`).
    TrackerRange,
    /// The tracker's incidence limit on the SMR (`Sight::max_incidence`).
    Incidence,
    /// The smallest joint-space distance between planned poses (`Constraints::min_distance`).
    MinDistance,
    /// The working configurations of the test-pose criterion.
    Working,
    /// A target's offset on the tool (`TargetSpec`).
    Target,
    /// The registration of a tracker frame (`CalibrateOptions::register`).
    Register,
    /// The angle unit of the data's revolute joint values and σ.
    AngleUnit,
    /// The length unit of the data's positions, prismatic joint values and σ.
    LengthUnit,
    /// The iteration limit of the identification (`IdentifyOptions::max_iterations`).
    IterationLimit,
    /// The manufacturing tolerance of the model selection's prior (`SelectionOptions`).
    Tolerance,
}

impl Setting {
    /// Every setting.
    pub const ALL: [Setting; 15] = [
        Setting::Parametrisation,
        Setting::FixedParameter,
        Setting::Prior,
        Setting::JointMargin,
        Setting::WorkspaceBox,
        Setting::TrackerRange,
        Setting::Incidence,
        Setting::MinDistance,
        Setting::Working,
        Setting::Target,
        Setting::Register,
        Setting::AngleUnit,
        Setting::LengthUnit,
        Setting::IterationLimit,
        Setting::Tolerance,
    ];

    /// The setting in the library's words (as messages name it).
    pub const fn name(self) -> &'static str {
        match self {
            Setting::Parametrisation => "parametrisation",
            Setting::FixedParameter => "fixed parameter",
            Setting::Prior => "prior",
            Setting::JointMargin => "joint margins",
            Setting::WorkspaceBox => "workspace box",
            Setting::TrackerRange => "tracker range",
            Setting::Incidence => "SMR incidence",
            Setting::MinDistance => "minimum joint distance",
            Setting::Working => "working configurations",
            Setting::Target => "target",
            Setting::Register => "registration",
            Setting::AngleUnit => "angle unit",
            Setting::LengthUnit => "length unit",
            Setting::IterationLimit => "iteration limit",
            Setting::Tolerance => "tolerance",
        }
    }

    /// The text of an [`crate::Error::Setting`] with the setting shown as `label` (the
    /// library's name, or an application's control): the reason alone when it mentions the
    /// setting by name (the first mention labelled), else `invalid LABEL: reason`.
    pub fn message(self, reason: &str, label: &str) -> String {
        match reason.find(self.name()) {
            Some(k) => {
                let end = k + self.name().len();
                let shown = if label == self.name() {
                    self.name().to_string()
                } else {
                    format!("{} ({label})", self.name())
                };
                format!("{}{shown}{}", &reason[..k], &reason[end..])
            }
            None => format!("invalid {label}: {reason}"),
        }
    }
}

impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What would make implausible data plausible: a setting and, when it takes one, its value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fix {
    /// The setting to change.
    pub setting: Setting,
    /// Its value (`"mm"`, `"deg"`), or `None` for a switch (the registration).
    pub value: Option<&'static str>,
}
