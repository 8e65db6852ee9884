//! Progress display on standard error: indicatif bars and spinners, hidden with `--quiet` or when
//! standard error is not a terminal (pipes, CI logs, tests).

use crate::solve::identify::IterationRecord;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// Creates progress indicators, or hidden ones.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    visible: bool,
}

impl Progress {
    /// Visible unless `quiet` or standard error is not a terminal.
    pub fn new(quiet: bool) -> Self {
        Progress {
            visible: !quiet && std::io::stderr().is_terminal(),
        }
    }

    /// Whether anything is drawn.
    pub fn visible(&self) -> bool {
        self.visible
    }

    /// A spinner with a message, for work of unknown length (a simulation).
    pub fn spinner(&self, message: impl Into<String>) -> ProgressBar {
        if !self.visible {
            return ProgressBar::hidden();
        }
        let pb = ProgressBar::new_spinner().with_style(
            ProgressStyle::with_template("{spinner} {msg} [{elapsed}]").expect("valid template"),
        );
        pb.set_message(message.into());
        pb.enable_steady_tick(Duration::from_millis(100));
        pb
    }

    /// A bar over the iterations of an identification (at most `max` steps).
    pub fn iterations(&self, max: usize) -> ProgressBar {
        if !self.visible {
            return ProgressBar::hidden();
        }
        let pb = ProgressBar::new(max as u64).with_style(
            ProgressStyle::with_template(
                "{spinner} identifying: iteration {pos} (at most {len}), {msg} [{elapsed}]",
            )
            .expect("valid template"),
        );
        pb.set_message("assembling");
        pb.enable_steady_tick(Duration::from_millis(100));
        pb
    }
}

/// Updates an iteration bar from an identification's history entry.
pub fn show_iteration(pb: &ProgressBar, r: &IterationRecord) {
    pb.set_position(r.iteration as u64);
    let o = r
        .rms_orientation
        .map(|o| format!(", {:.1} µrad", o * 1e6))
        .unwrap_or_default();
    pb.set_message(format!("RMS {:.1} µm{o}", r.rms_position * 1e6));
}
