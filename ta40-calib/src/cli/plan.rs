//! `plan`: choose the configurations to measure (see [`crate::workflow::plan`]), write them as the
//! measurement CSV's joint columns and a report page, and print the criteria and predictions.

use super::console::say;
use super::CliError;
use crate::io::output::{self, Overwrite};
use crate::workflow::plan::report::{self, ReportInfo};
use crate::workflow::plan::{self, Constraints, Criterion, NoiseSpec, PlanOptions, Sight};
use crate::workflow::simulate::NoiseModel;
use crate::Error;
use clap::ValueEnum;
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use ta40_model::{ErrorModel, Measurement};

/// `--kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum KindArg {
    /// Full tool pose (position and orientation: 6 rows per pose)
    Pose,
    /// Tool position only (3 rows per pose)
    Position,
}

/// `plan`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlanArgs {
    /// Number of configurations to choose
    #[arg(long, default_value_t = 30, value_name = "N")]
    pub poses: usize,
    /// Random candidate configurations within the joint limits (less --margin)
    #[arg(
        long,
        default_value_t = 10_000,
        value_name = "M",
        conflicts_with = "candidates_csv"
    )]
    pub candidates: usize,
    /// Candidates from a CSV of allowed configurations (header q1..qn; measurement columns ignored)
    #[arg(long, value_name = "FILE")]
    pub candidates_csv: Option<PathBuf>,
    /// What will be measured
    #[arg(long, value_enum, default_value_t = KindArg::Position)]
    pub kind: KindArg,
    /// The design criterion
    #[arg(long, value_enum, default_value_t = Criterion::D)]
    pub criterion: Criterion,
    /// CSV of the working configurations (header q1..qn): needed by --criterion test-pose; the
    /// predicted model error over them is reported for every criterion
    #[arg(long, value_name = "FILE")]
    pub working: Option<PathBuf>,
    /// Seed of the random candidates, the random starts and the prediction's random poses
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Starts of the exchange (the greedy design, then random ones)
    #[arg(long, default_value_t = 4, value_name = "N")]
    pub starts: usize,
    /// Distance kept from every joint limit (rad for revolute, m for prismatic joints)
    #[arg(long, default_value_t = 0.0, value_name = "RAD")]
    pub margin: f64,
    /// Tool workspace box in the world frame (m)
    #[arg(
        long = "box",
        value_name = "XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub workspace: Option<Vec<f64>>,
    /// The tracker's position in the world (m): noise model, range and incidence
    #[arg(long, value_name = "X,Y,Z", value_delimiter = ',', default_values_t = [2.5, 0.0, 0.5], allow_hyphen_values = true)]
    pub tracker: Vec<f64>,
    /// Largest tracker-to-tool distance (m)
    #[arg(long, value_name = "M")]
    pub max_range: Option<f64>,
    /// Largest angle between the SMR normal (--smr-axis) and the line to the tracker (rad; 0.52 ≈ 30°)
    #[arg(long, value_name = "RAD")]
    pub max_incidence: Option<f64>,
    /// The SMR normal in the tool frame (normalised)
    #[arg(long, value_name = "X,Y,Z", value_delimiter = ',', default_values_t = [0.0, 0.0, 1.0], allow_hyphen_values = true)]
    pub smr_axis: Vec<f64>,
    /// Smallest joint-space (Euclidean) distance between two chosen configurations (rad)
    #[arg(long, default_value_t = 0.0, value_name = "RAD")]
    pub min_distance: f64,
    /// σ of each orientation component of the tracker measurement (rad), for --kind pose
    #[arg(long, default_value_t = 1e-5, value_name = "RAD")]
    pub noise_orientation: f64,
    /// The configurations CSV to write (a new file): q1..qn, the measurement CSV's joint columns
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// The report page to write (default: the CSV's name with .report.html)
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
}

fn options(a: &PlanArgs) -> Result<PlanOptions, CliError> {
    if a.poses == 0 {
        return Err(CliError::Usage("--poses must be at least 1".into()));
    }
    if a.starts == 0 {
        return Err(CliError::Usage("--starts must be at least 1".into()));
    }
    for (name, v, n) in [("--tracker", &a.tracker, 3), ("--smr-axis", &a.smr_axis, 3)] {
        if v.len() != n {
            return Err(CliError::Usage(format!(
                "{name} takes {n} comma-separated numbers, not {}",
                v.len()
            )));
        }
    }
    if a.workspace.as_ref().is_some_and(|b| b.len() != 6) {
        return Err(CliError::Usage(
            "--box takes 6 comma-separated numbers: xmin,xmax,ymin,ymax,zmin,zmax".into(),
        ));
    }
    let tracker = Vector3::new(a.tracker[0], a.tracker[1], a.tracker[2]);
    let axis = Vector3::new(a.smr_axis[0], a.smr_axis[1], a.smr_axis[2]);
    if !(axis.norm() > 0.0 && axis.norm().is_finite()) {
        return Err(CliError::Usage(
            "--smr-axis must be a non-zero vector".into(),
        ));
    }
    if !(a.noise_orientation.is_finite() && a.noise_orientation > 0.0) {
        return Err(CliError::Usage(
            "--noise-orientation must be a positive σ (rad)".into(),
        ));
    }
    let workspace = a
        .workspace
        .as_ref()
        .map(|b| [b[0], b[1], b[2], b[3], b[4], b[5]]);
    let constraints = Constraints {
        margin: a.margin,
        workspace,
        sight: Some(Sight {
            tracker,
            max_range: a.max_range,
            max_incidence: a.max_incidence,
            smr_axis: axis.normalize(),
        }),
        min_distance: a.min_distance,
    };
    constraints
        .check()
        .map_err(|e| CliError::Usage(format!("{e}")))?;
    if a.criterion == Criterion::TestPose && a.working.is_none() {
        return Err(CliError::Usage(
            "--criterion test-pose needs --working FILE (the working configurations)".into(),
        ));
    }
    Ok(PlanOptions {
        poses: a.poses,
        criterion: a.criterion,
        starts: a.starts,
        seed: a.seed,
        noise: NoiseSpec {
            noise: NoiseModel::LaserTracker {
                orientation: a.noise_orientation,
            },
            tracker,
        },
        constraints,
        ..PlanOptions::default()
    })
}

fn report_path(a: &PlanArgs) -> PathBuf {
    a.report.clone().unwrap_or_else(|| {
        let stem = a
            .out
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "plan".into());
        a.out.with_file_name(format!("{stem}.report.html"))
    })
}

/// The configurations CSV: a header `q1,…,qn`, one configuration per line, every value in
/// its shortest exact form.
pub fn configurations_csv<R: ErrorModel>(qs: &[R::Joints]) -> String {
    let mut s = String::new();
    let names: Vec<String> = (1..=R::DOF).map(|i| format!("q{i}")).collect();
    let _ = writeln!(s, "{}", names.join(","));
    for q in qs {
        let v: Vec<String> = q.as_ref().iter().map(|v| format!("{v:?}")).collect();
        let _ = writeln!(s, "{}", v.join(","));
    }
    s
}

fn write_new(path: &Path, text: &str) -> Result<(), Error> {
    output::write_with(path, Overwrite::Never, |w| {
        std::io::Write::write_all(w, text.as_bytes())
    })
}

/// Runs `plan` for robot `R`.
pub fn plan<R: ErrorModel>(a: &PlanArgs) -> Result<(), CliError> {
    let options = options(a)?;
    let report_path = report_path(a);
    if report_path == a.out {
        return Err(CliError::Usage("--report must differ from --out".into()));
    }
    for p in [&a.out, &report_path] {
        if p.exists() {
            return Err(Error::OutputExists(p.clone()).into());
        }
    }
    let kind = match a.kind {
        KindArg::Pose => Measurement::Pose,
        KindArg::Position => Measurement::Position,
    };
    let (candidates, source) = match &a.candidates_csv {
        Some(f) => {
            let qs = plan::candidates::read::<R>(f)?;
            let source = format!("the {} configurations of {}", qs.len(), f.display());
            (qs, source)
        }
        None => {
            if a.candidates == 0 {
                return Err(CliError::Usage("--candidates must be at least 1".into()));
            }
            (
                plan::candidates::random::<R>(a.candidates, a.margin, a.seed)?,
                format!("{} random configurations (seed {})", a.candidates, a.seed),
            )
        }
    };
    let working = a
        .working
        .as_ref()
        .map(|f| plan::candidates::read::<R>(f))
        .transpose()?;
    let t0 = std::time::Instant::now();
    let p = plan::plan::<R>(candidates, &kind, working.as_deref(), &options)?;
    let info = ReportInfo {
        kind: kind.name().into(),
        criterion: options.criterion,
        source,
        seconds: t0.elapsed().as_secs_f64(),
    };
    write_new(&a.out, &configurations_csv::<R>(&p.configurations))?;
    if let Err(e) = write_new(&report_path, &report::html(&p, &info)) {
        let _ = std::fs::remove_file(&a.out);
        return Err(e.into());
    }
    super::console::out(format_args!("{}", report::text(&p, &info)));
    say!(
        "wrote {} ({} configurations: measure them and add the x,y,z{} columns) and {}",
        a.out.display(),
        p.configurations.len(),
        if kind == Measurement::Pose {
            ",qw,qx,qy,qz"
        } else {
            ""
        },
        report_path.display()
    );
    Ok(())
}
