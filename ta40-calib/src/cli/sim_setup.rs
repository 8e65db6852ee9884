//! `simulate --campaign FILE` / `--target X,Y,Z`: data of a simulated cell with run-time
//! targets, a ballbar or contact planes ([`crate::workflow::simulate::setup`]).

use super::CliError;
use crate::workflow::campaign::Campaign;
use crate::workflow::simulate::setup::{SetupReading, TrueSetup};
use clap::Args;
use std::path::PathBuf;

/// `simulate`: the cell's run-time setup.
#[derive(Debug, Clone, Default, Args)]
pub struct SimSetupArgs {
    /// The cell's nominal setup (the campaign file `calibrate --campaign` reads): the simulated
    /// truth is it moved by --setup-sigma
    #[arg(long, value_name = "FILE", conflicts_with = "targets")]
    pub campaign: Option<PathBuf>,
    /// A target on the tool at this nominal offset from the tool frame, x,y,z in m
    /// (repeatable): every pose measures every target
    #[arg(long = "target", value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub targets: Vec<String>,
    /// What the campaign measures (default: a ballbar when it has pivots, contacts when it has
    /// planes, else the targets' positions)
    #[arg(long, value_enum, value_name = "WHAT")]
    pub measure: Option<SetupReading>,
    /// σ of the true setup's difference from the nominal one: targets, pivots, plane offsets
    /// (m), plane tilt (rad), an identified bar's reading offset (m)
    #[arg(long, default_value_t = 1e-3, value_name = "M")]
    pub setup_sigma: f64,
    /// σ of a ballbar reading or of a contact along the plane's normal (m)
    #[arg(long, default_value_t = 1e-6, value_name = "M")]
    pub reading_sigma: f64,
}

impl SimSetupArgs {
    /// The true setup asked for, or `None` for the compiled observation.
    pub fn true_setup(&self, seed: u64) -> Result<Option<TrueSetup>, CliError> {
        if self.campaign.is_none() && self.targets.is_empty() {
            if self.measure.is_some() {
                return Err(CliError::Usage(
                    "--measure needs --campaign or --target".into(),
                ));
            }
            return Ok(None);
        }
        let campaign = Campaign::from_options(self.campaign.as_deref(), &self.targets)?;
        let choice = self.measure;
        let reading = SetupReading::of(&campaign, choice)?;
        Ok(Some(TrueSetup::draw(
            &campaign,
            reading,
            self.setup_sigma,
            self.reading_sigma,
            seed,
        )?))
    }
}
