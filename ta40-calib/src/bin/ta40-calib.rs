//! `ta40-calib`: the calibration command line for the TA-40 (assumed geometry, see docs/design.md).
//! `ta40-calib --help` lists the commands; `ta40-calib demo` runs the whole pipeline.

fn main() -> std::process::ExitCode {
    ta40_calib::cli::run::<ta40_model::Ta40>()
}
