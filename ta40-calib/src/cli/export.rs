//! `export`: a calibrated model as URDF.

use super::commands::read_model;
use super::console::say;
use super::CliError;
use crate::io::output::Overwrite;
use crate::workflow::export_urdf::write_urdf;
use clap::Args;
use std::path::PathBuf;
use ta40_model::ErrorModel;

/// `export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    /// Calibrated model YAML (written by calibrate or demo)
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// The URDF to write (a new file)
    #[arg(long, value_name = "FILE")]
    pub urdf_out: PathBuf,
    /// Use a model calibrated for another version of the arm's description (warn, not refuse)
    #[arg(long)]
    pub force: bool,
}

pub(super) fn export<R: ErrorModel>(a: &ExportArgs) -> Result<(), CliError> {
    let model = read_model::<R>(&a.model, a.force)?;
    let u = write_urdf::<R>(&model, &a.urdf_out, Overwrite::Never)?;
    say!(
        "wrote {} (corrected: {})",
        a.urdf_out.display(),
        if u.changed.is_empty() {
            "nothing".to_string()
        } else {
            u.changed.join(", ")
        }
    );
    if let Some(t) = &u.added_tip {
        say!("the calibrated tool frame is the added link {t}");
    }
    if let Some(g) = &model.generalized {
        say!(
            "the model's {} configuration- and load-dependent terms are not in the URDF (it holds \
             the geometric part only); evaluate them from the YAML",
            g.terms.len()
        );
    }
    Ok(())
}
