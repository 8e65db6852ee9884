//! `simulate`: a simulated measurement CSV and its ground truth.

use super::commands::{ground_truth, simulate_set};
use super::console::say;
use super::{sim_setup, CliError, ElasticArgs, Progress, SimArgs};
use crate::io::output::Overwrite;
use crate::workflow::simulate::Simulator;
use crate::Error;
use clap::Args;
use std::path::PathBuf;
use ta40_model::ErrorModel;

/// `simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// Number of measured poses
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub poses: usize,
    /// Data-set number: another stream of the same simulated arm (0: identification, 1: held-out…)
    #[arg(long, default_value_t = 0)]
    pub stream: u64,
    /// The measurement CSV to write (a new file)
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// The ground truth YAML to write (default: the CSV's name with .truth.yaml)
    #[arg(long, value_name = "FILE")]
    pub truth: Option<PathBuf>,
    /// Simulation options.
    #[command(flatten)]
    pub sim: SimArgs,
    /// Elastic arm and payloads.
    #[command(flatten)]
    pub elastic: ElasticArgs,
    /// Run-time targets, a ballbar or contact planes.
    #[command(flatten)]
    pub setup: sim_setup::SimSetupArgs,
}

pub(super) fn simulate<R: ErrorModel>(
    a: &SimulateArgs,
    progress: Progress,
) -> Result<(), CliError> {
    if a.poses == 0 {
        return Err(CliError::Usage("--poses must be at least 1".into()));
    }
    let truth_path = a.truth.clone().unwrap_or_else(|| {
        let stem = a
            .out
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "measurements".into());
        a.out.with_file_name(format!("{stem}.truth.yaml"))
    });
    if truth_path == a.out {
        return Err(CliError::Usage(
            "--truth must differ from --out".to_string(),
        ));
    }
    // Refuse before any work.
    for p in [&a.out, &truth_path] {
        if p.exists() {
            return Err(Error::OutputExists(p.clone()).into());
        }
    }
    let setup = a.setup.true_setup(a.sim.seed)?;
    if setup.is_some() && !a.elastic.payload.is_empty() {
        return Err(CliError::Usage(
            "--payload is simulated for poses and positions of the tool point, not with a campaign"
                .into(),
        ));
    }
    let (sim, payloads) =
        super::generalized::simulator(Simulator::<R>::new(a.sim.config())?, &a.elastic)?;
    let s = if let Some(setup) = &setup {
        let pb = progress.spinner(format!("simulating {} poses of the campaign", a.poses));
        let s = sim.sample_setup(setup, a.poses, a.stream);
        pb.finish_and_clear();
        s?
    } else if a.elastic.elastic || !payloads.is_empty() {
        super::generalized::sample(&sim, a.poses, a.stream, &payloads)?
    } else {
        simulate_set(&sim, a.poses, a.stream, "", progress)?
    };
    let mut truth = ground_truth(&sim, &s, progress)?;
    truth.setup = setup;
    // Each file is written atomically and refuses an existing one; the ground truth first, so
    // that the CSV never appears without it (a kill in between leaves only the truth file) and a
    // concurrent run into the same names fails at the truth before it writes anything.
    truth.write_yaml(&truth_path, Overwrite::Never)?;
    crate::io::atomic::test_delay();
    if let Err(e) = s.data.write_csv(&a.out, Overwrite::Never) {
        let _ = std::fs::remove_file(&truth_path);
        return Err(e.into());
    }
    say!(
        "wrote {} ({} rows of {}, {} data, seed {}, stream {}) and {} (ground truth)",
        a.out.display(),
        s.data.len(),
        R::NAME,
        s.data.reading().name(),
        a.sim.seed,
        a.stream,
        truth_path.display()
    );
    Ok(())
}
