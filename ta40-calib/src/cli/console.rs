//! Printing that never panics: a closed pipe (`ta40-calib calibrate … | head -1`) or a full
//! device on standard output or error is remembered, not a panic, and the command finishes
//! its work (its files are written before anything is printed).
//!
//! Exit statuses ([`super::run_from`]): 0 success (also when the reader of standard output went
//! away: a broken pipe is not an error); 1 the command failed (nothing written); 2 usage error;
//! 3 the command succeeded and wrote its files, but standard output could not be written for
//! another reason (for example a full disk), so the printed summary is incomplete.

use std::fmt;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};

/// 0: fine; 1: broken pipe; 2: another write error.
static STDOUT_STATE: AtomicU8 = AtomicU8::new(0);

fn record(e: &io::Error) {
    let state = if e.kind() == io::ErrorKind::BrokenPipe {
        1
    } else {
        2
    };
    STDOUT_STATE.fetch_max(state, Ordering::Relaxed);
}

/// `--quiet`: warnings that only inform (joint limits) are not printed.
static QUIET: AtomicBool = AtomicBool::new(false);

/// Sets `--quiet` for this process.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether `--quiet` was given.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// Writes to standard output; a failure is recorded (see [`stdout_failure`]).
pub fn out(args: fmt::Arguments<'_>) {
    if STDOUT_STATE.load(Ordering::Relaxed) != 0 {
        return;
    }
    let mut o = io::stdout().lock();
    if let Err(e) = o.write_fmt(args) {
        record(&e);
    }
}

/// Writes to standard error; failures are ignored (there is nowhere left to report them).
pub fn err(args: fmt::Arguments<'_>) {
    let _ = io::stderr().lock().write_fmt(args);
}

/// Flushes standard output and returns a write failure other than a broken pipe.
pub fn stdout_failure() -> Option<&'static str> {
    if STDOUT_STATE.load(Ordering::Relaxed) == 0 {
        if let Err(e) = io::stdout().lock().flush() {
            record(&e);
        }
    }
    match STDOUT_STATE.load(Ordering::Relaxed) {
        2 => Some("standard output could not be written"),
        _ => None,
    }
}

/// `println!` that never panics.
macro_rules! say {
    ($($t:tt)*) => {
        $crate::cli::console::out(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// `eprintln!` that never panics.
macro_rules! tell {
    ($($t:tt)*) => {
        $crate::cli::console::err(format_args!("{}\n", format_args!($($t)*)))
    };
}

pub(crate) use {say, tell};
