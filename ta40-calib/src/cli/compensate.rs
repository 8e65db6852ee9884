//! `compensate`: joint commands with which the calibrated arm reaches target poses (source
//! Fig. 6). Nominal analytic IK gives the starts, Newton steps on the calibrated chain
//! (`fk_with_errors`) finish them; each target seeds the next.

use super::console::{say, tell};
use super::CliError;
use crate::message::echo;
use crate::output::{self, Overwrite};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use ta40_model::ik::{AnalyticIk, CalibratedIk, IkError};
use ta40_model::ErrorModel;

/// Target poses file: a header `x,y,z,qw,qx,qy,qz` (any order), then one pose per line in the
/// world frame (metres; unit quaternion).
#[derive(Debug, Clone, clap::Args)]
pub struct CompensateArgs {
    /// Calibrated model YAML (written by calibrate or demo)
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// Target poses CSV: header x,y,z,qw,qx,qy,qz
    #[arg(long, value_name = "FILE")]
    pub targets: PathBuf,
    /// Joint commands CSV to write (a new file): target, q1..qn, residuals, status
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Use a model calibrated for another version of the arm's description (warn, not refuse)
    #[arg(long)]
    pub force: bool,
}

const COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// Reads the targets; errors name the line.
pub fn read_targets(path: &Path) -> Result<Vec<Isometry3<f64>>, CliError> {
    let bad = |line: u64, msg: String| CliError::Input(format!("{}:{line}: {msg}", path.display()));
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| CliError::Input(format!("{}: {}", path.display(), echo(&e.to_string()))))?;
    let header = r
        .headers()
        .map_err(|e| bad(1, echo(&e.to_string())))?
        .clone();
    let mut index = [usize::MAX; 7];
    for (i, h) in header.iter().enumerate() {
        match COLUMNS.iter().position(|c| c.eq_ignore_ascii_case(h)) {
            Some(k) if index[k] == usize::MAX => index[k] = i,
            Some(_) => return Err(bad(1, format!("column `{}` appears twice", echo(h)))),
            None => {
                return Err(bad(
                    1,
                    format!(
                        "unknown column `{}`; expected {}",
                        echo(h),
                        COLUMNS.join(",")
                    ),
                ))
            }
        }
    }
    if let Some(k) = index.iter().position(|&i| i == usize::MAX) {
        return Err(bad(1, format!("missing column `{}`", COLUMNS[k])));
    }
    let mut out = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            bad(line, echo(&e.to_string()))
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        let mut v = [0.0; 7];
        for (k, &i) in index.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            v[k] = cell
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(
                        line,
                        format!(
                            "column `{}`: `{}` is not a finite number",
                            COLUMNS[k],
                            echo(cell)
                        ),
                    )
                })?;
        }
        let q: Quaternion<f64> = Quaternion::new(v[3], v[4], v[5], v[6]);
        if (q.norm() - 1.0).abs() > 1e-6 {
            return Err(bad(
                line,
                format!("the quaternion has norm {:.9}, expected 1", q.norm()),
            ));
        }
        if let Some(k) = (0..3).find(|&k| v[k].abs() > crate::data::MAX_ABS_VALUE) {
            return Err(bad(
                line,
                format!(
                    "column `{}`: {:e} is outside ±{:e} m",
                    COLUMNS[k],
                    v[k],
                    crate::data::MAX_ABS_VALUE
                ),
            ));
        }
        out.push(Isometry3::from_parts(
            Translation3::new(v[0], v[1], v[2]),
            UnitQuaternion::from_quaternion(q),
        ));
    }
    if out.is_empty() {
        return Err(CliError::Input(format!(
            "{}: no targets: the file has no data rows after its header",
            path.display()
        )));
    }
    Ok(out)
}

pub(super) fn compensate<R: ErrorModel + AnalyticIk>(a: &CompensateArgs) -> Result<(), CliError> {
    if a.out.exists() {
        return Err(crate::Error::OutputExists(a.out.clone()).into());
    }
    let model = super::commands::read_model::<R>(&a.model, a.force)?;
    let eps = model.full_errors::<R>()?;
    let targets = read_targets(&a.targets)?;
    let ik = CalibratedIk::<R>::new(&eps)
        .map_err(|e: IkError<R::Joints>| CliError::Failed(format!("compensate: {e}")))?;
    // The whole table first, then one atomic write: never a file cut mid-row.
    let mut table = String::new();
    let qs: Vec<String> = (1..=R::DOF).map(|i| format!("q{i}")).collect();
    let _ = writeln!(
        table,
        "target,{},position_residual,orientation_residual,status",
        qs.join(",")
    );
    let (mut reached, mut seed): (usize, Option<R::Joints>) = (0, None);
    for (k, t) in targets.iter().enumerate() {
        let (q, p, o, status) = match ik.solve(t, seed.as_ref()) {
            Ok(s) => {
                reached += 1;
                (s.q, s.position_residual, s.orientation_residual, "ok")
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
    output::write_with(&a.out, Overwrite::Never, |w| {
        std::io::Write::write_all(w, table.as_bytes())
    })?;
    say!(
        "wrote {}: {reached} of {} targets reached by the calibrated arm",
        a.out.display(),
        targets.len()
    );
    if reached < targets.len() {
        tell!(
            "warning: {} targets are out of reach (status `unreachable`, best residuals given)",
            targets.len() - reached
        );
    }
    Ok(())
}
