//! `compensate`: joint commands with which the calibrated arm reaches target poses (source
//! Fig. 6). Every solution of the calibrated arm comes from continuing the nominal analytic
//! IK's solutions to the calibrated chain (`fk_with_errors`; `ta40_model::ik::CalibratedIk::
//! solve_all`); the command is the one on `--branch` (shoulder, elbow, wrist signs), else the
//! one nearest the previous target's command (the first target: the first solution). An arm
//! without analytic IK is solved numerically on the calibrated chain from the previous command.
//!
//! Targets are in the world frame, or in the tracker's with `--frame tracker` (the model's
//! registration brings them to the world frame). A target with a position only (`x,y,z`
//! columns) leaves the orientation free: it is solved on the position alone by damped least
//! squares on the calibrated chain, from the previous target's solution (so the arm moves as
//! little as it can in joint space), else from the all-zero configuration, else from 16 fixed
//! random configurations within the limits; the first start that converges wins. For a
//! model calibrated with run-time targets (`calibrate --target`), the point brought onto the
//! target is a calibrated target (`--point K`, default 1), not the tool frame's origin.

use super::console::{say, tell};
use super::CliError;
use crate::io::data::tokenizer::{csv_lines, parse_number};
use crate::io::message::echo;
use crate::io::output::{self, Overwrite};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use ta40_model::ik::{AnalyticIk, Branch, CalibratedIk, IkError, IkSolution};
use ta40_model::{ErrorModel, FixedVector};

/// Target poses file: a header `x,y,z,qw,qx,qy,qz` or `x,y,z` (any order), then one target
/// per line (metres; unit quaternion).
#[derive(Debug, Clone, clap::Args)]
pub struct CompensateArgs {
    /// Calibrated model YAML (written by calibrate or demo)
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// Target poses CSV: header x,y,z,qw,qx,qy,qz, or x,y,z (orientation free)
    #[arg(long, value_name = "FILE")]
    pub targets: PathBuf,
    /// The frame of the targets: the robot's base (world) frame, or the tracker's (needs a
    /// model calibrated with --register)
    #[arg(long, value_enum, default_value = "base")]
    pub frame: TargetFrame,
    /// For a model calibrated with run-time targets: which calibrated target (1, 2, …) is
    /// brought onto the targets
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub point: usize,
    /// Joint commands CSV to write (a new file): target, q1..qn, residuals, status
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Use a model calibrated for another version of the arm's description (warn, not refuse)
    #[arg(long)]
    pub force: bool,
    /// Payload the arm carries at the tool (kg): evaluates a model with generalized
    /// (load-dependent) terms under it
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    pub payload: Option<f64>,
    /// Keep every command on this branch: three signs for shoulder, elbow and wrist, e.g.
    /// `+-+` (a target without a solution on it is `unreachable`); default: the solution
    /// nearest the previous command
    #[arg(long, value_name = "SEW", value_parser = parse_branch)]
    pub branch: Option<Branch>,
}

fn parse_branch(s: &str) -> Result<Branch, String> {
    Branch::parse(s).ok_or_else(|| {
        format!(
            "`{}` is not a branch: expected three signs for shoulder, elbow and wrist, each \
             `+`, `-` or `0` (e.g. `+-+`)",
            echo(s)
        )
    })
}

/// The calibrated arm's command for `t`: the solution on `branch`, else the one nearest
/// `seed` (the first without one); without analytic IK, Newton on the calibrated chain.
fn command<R: ErrorModel + AnalyticIk>(
    ik: &CalibratedIk<R>,
    t: &Isometry3<f64>,
    seed: Option<&R::Joints>,
    branch: Option<Branch>,
) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
    let all = ik.solve_all(t, seed);
    let pick = match branch {
        Some(b) => all.on_branch(b).next(),
        None => all.first(),
    };
    let as_solution = |s: &ta40_model::ik::CalibratedSolution<R::Joints>| IkSolution {
        q: s.q,
        position_residual: s.position_residual,
        orientation_residual: s.orientation_residual,
        iterations: 0,
        start: 0,
    };
    match (pick, branch) {
        (Some(s), _) => Ok(as_solution(s)),
        (None, None) => ik.solve(t, seed),
        (None, Some(_)) => {
            let best = seed.copied().unwrap_or_else(R::Joints::zeros);
            let x = ik.chain.fk(&best);
            Err(IkError::Unreachable {
                best,
                position_residual: (x.translation.vector - t.translation.vector).norm(),
                orientation_residual: x.rotation.angle_to(&t.rotation),
            })
        }
    }
}

/// The frame targets are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TargetFrame {
    /// The robot's base (world) frame.
    Base,
    /// The laser tracker's frame of the calibration data.
    Tracker,
}

const COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// One target: a position and, unless free, an orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Position (m).
    pub position: nalgebra::Vector3<f64>,
    /// Orientation, `None` when free.
    pub orientation: Option<UnitQuaternion<f64>>,
}

/// Reads the targets with the measurements' tokenizer (`io::data::tokenizer`): 1-based
/// lines counting every line, `#` comments and blank lines skipped; errors name the line.
pub fn read_targets(path: &Path) -> Result<Vec<Target>, CliError> {
    let bad = |line: u64, msg: String| CliError::Input(format!("{}:{line}: {msg}", path.display()));
    let bytes = std::fs::read(path)
        .map_err(|e| CliError::Input(format!("{}: {}", path.display(), echo(&e.to_string()))))?;
    let mut lines = csv_lines(&bytes);
    let Some((header_line, header)) = lines.next() else {
        return Err(CliError::Input(format!(
            "{}: empty input: no header line",
            path.display()
        )));
    };
    let mut index = [usize::MAX; 7];
    for (i, h) in header.iter().enumerate() {
        let h = String::from_utf8_lossy(h);
        match COLUMNS.iter().position(|c| c.eq_ignore_ascii_case(&h)) {
            Some(k) if index[k] == usize::MAX => index[k] = i,
            Some(_) => {
                return Err(bad(
                    header_line,
                    format!("column `{}` appears twice", echo(&h)),
                ))
            }
            None => {
                return Err(bad(
                    header_line,
                    format!(
                        "unknown column `{}`; expected {}",
                        echo(&h),
                        COLUMNS.join(",")
                    ),
                ))
            }
        }
    }
    // The orientation columns all or none (a position-only target).
    let with_orientation = index[3..].iter().any(|&i| i != usize::MAX);
    let needed = if with_orientation { 7 } else { 3 };
    if let Some(k) = index[..needed].iter().position(|&i| i == usize::MAX) {
        return Err(bad(header_line, format!("missing column `{}`", COLUMNS[k])));
    }
    let mut out = Vec::new();
    for (line, rec) in lines {
        if rec.len() != header.len() {
            return Err(bad(
                line,
                format!("{} fields, but the header has {}", rec.len(), header.len()),
            ));
        }
        let mut v = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        for (k, &i) in index[..needed].iter().enumerate() {
            v[k] = parse_number(rec[i], COLUMNS[k]).map_err(|e| bad(line, e.to_string()))?;
        }
        let q: Quaternion<f64> = Quaternion::new(v[3], v[4], v[5], v[6]);
        if with_orientation && (q.norm() - 1.0).abs() > 1e-6 {
            return Err(bad(
                line,
                format!("the quaternion has norm {:.9}, expected 1", q.norm()),
            ));
        }
        if let Some(k) = (0..3).find(|&k| v[k].abs() > crate::io::data::MAX_ABS_VALUE) {
            return Err(bad(
                line,
                format!(
                    "column `{}`: {:e} is outside ±{:e} m",
                    COLUMNS[k],
                    v[k],
                    crate::io::data::MAX_ABS_VALUE
                ),
            ));
        }
        out.push(Target {
            position: nalgebra::Vector3::new(v[0], v[1], v[2]),
            orientation: with_orientation.then(|| UnitQuaternion::from_quaternion(q)),
        });
    }
    if out.is_empty() {
        return Err(CliError::Input(format!(
            "{}: no targets: the file has no data rows after its header",
            path.display()
        )));
    }
    Ok(out)
}

/// The model read for compensation, with what every target needs from it.
struct Setup<R: ErrorModel> {
    model: crate::CalibratedModel,
    eps: R::Errors,
    /// Targets' frame → world (the model's registration for `--frame tracker`).
    world_from_targets: Isometry3<f64>,
    /// The point brought onto the targets, in the tool frame (a calibrated target, or 0).
    offset: nalgebra::Vector3<f64>,
}

fn setup<R: ErrorModel>(a: &CompensateArgs) -> Result<Setup<R>, CliError> {
    let model = super::commands::read_model::<R>(&a.model, a.force)?;
    let eps = model.full_errors::<R>()?;
    let world_from_targets = match (a.frame, &model.registration) {
        (TargetFrame::Base, _) => Isometry3::identity(),
        (TargetFrame::Tracker, Some(r)) => r.to_isometry().inverse(),
        (TargetFrame::Tracker, None) => {
            return Err(CliError::Usage(format!(
                "--frame tracker: {} has no registration (calibrate with --register)",
                a.model.display()
            )))
        }
    };
    let offsets: Vec<nalgebra::Vector3<f64>> = match &model.setup {
        Some(s) => s.calibrated.target_offsets()?,
        None => vec![nalgebra::Vector3::zeros()],
    };
    let offset = *offsets.get(a.point.wrapping_sub(1)).ok_or_else(|| {
        CliError::Usage(format!(
            "--point {}: the model has {} target{} (1 … {})",
            a.point,
            offsets.len(),
            if offsets.len() == 1 { "" } else { "s" },
            offsets.len()
        ))
    })?;
    Ok(Setup {
        model,
        eps,
        world_from_targets,
        offset,
    })
}

/// `--payload` checked against the model: a mass in range, a warning when it has no effect or
/// is missing for a load-dependent model.
fn payload(
    a: &CompensateArgs,
    model: &crate::CalibratedModel,
) -> Result<Option<crate::io::data::Load>, CliError> {
    if let Some(p) = a
        .payload
        .filter(|p| !(p.is_finite() && (0.0..=crate::io::data::MAX_LOAD).contains(p)))
    {
        return Err(CliError::Usage(format!(
            "--payload: {p:.3e} is not a mass in [0, {:.0e}] kg",
            crate::io::data::MAX_LOAD
        )));
    }
    let load_terms = model
        .generalized
        .as_ref()
        .is_some_and(crate::workflow::generalized::GeneralizedModel::depends_on_load);
    match (a.payload, load_terms) {
        (None, true) => tell!(
            "warning: the model has load-dependent terms and no --payload was given: the \
             commands are for no load at the tool (give --payload KG for the load carried)"
        ),
        (Some(p), false) => {
            tell!("warning: --payload {p} kg has no effect: the model has no load-dependent terms")
        }
        (Some(p), true) => say!("payload: {p} kg at the tool"),
        (None, false) => {}
    }
    Ok(a.payload.map(crate::io::data::Load::payload))
}

/// Solves a full tool pose from an optional seed.
type PoseSolver<'a, J> =
    dyn Fn(&Isometry3<f64>, Option<&J>) -> Result<IkSolution<J>, IkError<J>> + 'a;

/// The commands CSV for `targets` (one row each, `ok` or `unreachable` with the best
/// residuals) and how many were reached; each solution seeds the next target's.
fn command_table<R: ErrorModel + AnalyticIk>(
    a: &CompensateArgs,
    s: &Setup<R>,
    targets: &[Target],
    solve: &PoseSolver<'_, R::Joints>,
    full_pose_only: bool,
) -> Result<(String, usize), CliError> {
    let mut table = String::new();
    let qs: Vec<String> = (1..=R::DOF).map(|i| format!("q{i}")).collect();
    let _ = writeln!(
        table,
        "target,{},position_residual,orientation_residual,status",
        qs.join(",")
    );
    let (mut reached, mut seed): (usize, Option<R::Joints>) = (0, None);
    for (k, t) in targets.iter().enumerate() {
        let position = s
            .world_from_targets
            .transform_point(&t.position.into())
            .coords;
        let Some(r) = t.orientation else {
            if full_pose_only {
                return Err(CliError::Usage(format!(
                    "{}: target {} has no orientation; a model with generalized terms needs \
                     full-pose targets",
                    a.targets.display(),
                    k + 1
                )));
            }
            let (q, p, ok) =
                super::reach::reach_point::<R>(&s.eps, &s.offset, &position, seed.as_ref());
            let vals: Vec<String> = q.as_ref().iter().map(|v| format!("{v:?}")).collect();
            let status = if ok { "ok" } else { "unreachable" };
            let _ = writeln!(table, "{},{},{p:?},,{status}", k + 1, vals.join(","));
            if ok {
                reached += 1;
                seed = Some(q);
            }
            continue;
        };
        let rotation = s.world_from_targets.rotation * r;
        // The tool pose that puts the point at the target.
        let tool =
            Isometry3::from_parts(Translation3::from(position - rotation * s.offset), rotation);
        let (q, p, o, status) = match solve(&tool, seed.as_ref()) {
            Ok(sol) => {
                reached += 1;
                (sol.q, sol.position_residual, sol.orientation_residual, "ok")
            }
            Err(IkError::Unreachable {
                best,
                position_residual,
                orientation_residual,
            }) => (best, position_residual, orientation_residual, "unreachable"),
            Err(e) => return Err(CliError::Failed(format!("target {}: {e}", k + 1))),
        };
        let vals: Vec<String> = q.as_ref().iter().map(|v| format!("{v:?}")).collect();
        let _ = writeln!(table, "{},{},{p:?},{o:?},{status}", k + 1, vals.join(","));
        if status == "ok" {
            seed = Some(q);
        }
    }
    Ok((table, reached))
}

pub(super) fn compensate<R: ErrorModel + AnalyticIk>(a: &CompensateArgs) -> Result<(), CliError> {
    if a.out.exists() {
        return Err(crate::Error::OutputExists(a.out.clone()).into());
    }
    let s = setup::<R>(a)?;
    let targets = read_targets(&a.targets)?;
    let ik = CalibratedIk::<R>::new(&s.eps)
        .map_err(|e: IkError<R::Joints>| CliError::Failed(format!("compensate: {e}")))?;
    let load = payload(a, &s.model)?;
    // A model with generalized terms: its errors at the commands and the load.
    let generalized = s
        .model
        .generalized
        .as_ref()
        .map(|g| {
            crate::workflow::generalized::Evaluator::of::<R>(g, s.model.kind, &s.model.estimate())
        })
        .transpose()?;
    let solve = |t: &Isometry3<f64>, seed: Option<&R::Joints>| match &generalized {
        Some(ev) => {
            crate::workflow::generalized::compensate::command::<R>(ev, t, load.as_ref(), seed)
        }
        None => command::<R>(&ik, t, seed, a.branch),
    };
    // The whole table first, then one atomic write: never a file cut mid-row.
    let (table, reached) = command_table(a, &s, &targets, &solve, generalized.is_some())?;
    output::write_with(&a.out, Overwrite::Never, |w| {
        std::io::Write::write_all(w, table.as_bytes())
    })?;
    say!(
        "wrote {}: {reached} of {} targets reached by the calibrated arm (targets in the {} frame{}{})",
        a.out.display(),
        targets.len(),
        match a.frame {
            TargetFrame::Base => "base",
            TargetFrame::Tracker => "tracker",
        },
        if s.model.setup.is_some() {
            format!(", calibrated target {} brought onto them", a.point)
        } else {
            String::new()
        },
        if targets.iter().any(|t| t.orientation.is_none()) {
            "; free orientations: position-only solutions nearest the previous one"
        } else {
            ""
        }
    );
    if reached < targets.len() {
        tell!(
            "warning: {} targets are out of reach (status `unreachable`, best residuals given)",
            targets.len() - reached
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Vec<Target>, CliError> {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        std::fs::write(&p, text).unwrap();
        read_targets(&p)
    }

    #[test]
    fn targets_share_the_measurements_tokenizer_comments_blank_lines_and_lines() {
        let ok = "# targets in the world frame\n\nx,y,z,qw,qx,qy,qz\n# first\n0.9,0,1,1,0,0,0\n\n1.0,0.1,0.9,1,0,0,0\n";
        let t = read(ok).unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t[1].position.y, 0.1);
        let free = read("x,y,z\n0.9,0,1\n").unwrap();
        assert!(free[0].orientation.is_none());
        // A bad cell after comments and blank lines is reported at its own line (7).
        let bad = "# c\n\nx,y,z,qw,qx,qy,qz\n0.9,0,1,1,0,0,0\n# c\n\n1.0,zero,0.9,1,0,0,0\n";
        let e = read(bad).unwrap_err().to_string();
        assert!(e.ends_with(":7: column `y`: `zero` is not a number"), "{e}");
        // The header's line is the one named for header errors.
        let e = read("# c\nx,y,z,qw,qx,qy\n").unwrap_err().to_string();
        assert!(e.ends_with(":2: missing column `qz`"), "{e}");
        let e = read("# c\nx,y,qw,qx,qy,qz\n").unwrap_err().to_string();
        assert!(e.ends_with(":2: missing column `z`"), "{e}");
        let e = read("# c\nx,y,z,qw,qx,qy\n").unwrap_err().to_string();
        assert!(e.ends_with(":2: missing column `qz`"), "{e}");
        let e = read("x,y,z,qw,qx,qy,qz\n1,2,3,1,0,0\n")
            .unwrap_err()
            .to_string();
        assert!(e.ends_with(":2: 6 fields, but the header has 7"), "{e}");
    }
}
