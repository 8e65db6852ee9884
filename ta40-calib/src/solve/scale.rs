//! The uniform scale of a cell whose readings carry no length (contacts with planes of
//! unknown place): scaling the whole arm, its targets and its planes about the world origin
//! by `1 + s` leaves every contact a contact at the same joint values, so the scale is not
//! determined by the data — but the first-order rank at a misfitting start cannot see it.
//!
//! Its direction in the unknowns `[θ; setup]` is found, not assumed: per unit of scale, every
//! model tool frame moves by its own position and does not turn (`ΔX_i = [p_i; 0]`) while the
//! setup moves as the kind says ([`MeasurementKind::scale_setup`]). The arm's part `v_θ`
//! solves `G_e(q_i)·∂ε*/∂θ·v_θ = ΔX_i` over the samples in the least-squares sense (SVD); the
//! parametrisation can scale the arm when the solution is exact (relative residual below
//! [`EXACT_TOLERANCE`]: a revolute arm with its lengths free; not joint offsets, angles, a
//! prismatic joint's travel or a fixed length, which set the scale). The rows of the scale
//! direction are then `s·(residual)`: zero at a perfect fit only, hence the fit's slide
//! towards a collapsed arm when the direction is left free.

use crate::io::data::Samples;
use crate::model::measure::MeasurementKind;
use crate::model::param::Parametrisation;
use crate::Error;
use nalgebra::{DMatrix, DVector};
use ta40_model::ErrorModel;

/// The arm's part of the scale is exact when `‖A·v − b‖ ≤ EXACT_TOLERANCE·‖b‖`.
pub const EXACT_TOLERANCE: f64 = 1e-8;

/// Samples the direction is solved on (evenly spread over the set): a structural property of
/// the chain, which a few hundred configurations determine.
const SAMPLES: usize = 256;

/// The direction `[v_θ; v_setup]` of a uniform scale of the cell about the world origin, per
/// unit of scale, at the unknowns `x0`; `None` when the kind's readings carry a length or the
/// parametrisation cannot scale the arm (see the module documentation).
pub fn uniform_scale<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    x0: &[f64],
) -> Result<Option<DVector<f64>>, Error> {
    let m = params.len();
    let (theta, setup) = x0.split_at(m.min(x0.len()));
    let Some(v_setup) = kind.scale_setup(setup) else {
        return Ok(None);
    };
    if m == 0 || set.is_empty() {
        return Ok(None);
    }
    let obs = kind.observation();
    let pk = R::independent_count(obs);
    let rows = obs.rows();
    let stride = set.len().div_ceil(SAMPLES).max(1);
    let mut a_rows: Vec<f64> = Vec::new();
    let mut b: Vec<f64> = Vec::new();
    let (mut red, mut deriv) = (vec![0.0; pk], vec![0.0; pk * m]);
    set.for_each(&mut |i, _, s| {
        if i % stride != 0 {
            return Ok(());
        }
        params.reduced(theta, Some(s), &mut red);
        params.derivative(theta, Some(s), &mut deriv);
        let eps = R::expand_dyn(obs, &red).ok_or_else(|| {
            Error::invalid("parametrisation", format!("{} errors for {obs}", red.len()))
        })?;
        let p = R::fk_with_errors(&s.q, &eps).translation.vector;
        let g = R::independent_jacobian_dyn(obs, &s.q, &eps);
        let d = DMatrix::from_column_slice(pk, m, &deriv);
        let gd = g * d;
        for r in 0..rows {
            a_rows.extend(gd.row(r).iter());
            b.push(if r < 3 { p[r] } else { 0.0 });
        }
        Ok(())
    })?;
    let n = b.len();
    let a = DMatrix::from_row_slice(n, m, &a_rows);
    let b = DVector::from_vec(b);
    let v = a
        .clone()
        .svd(true, true)
        .solve(&b, 1e-12)
        .map_err(|e| Error::Numerical(format!("uniform scale: {e}")))?;
    if (&a * &v - &b).norm() > EXACT_TOLERANCE * b.norm() {
        return Ok(None);
    }
    let mut full = v.as_slice().to_vec();
    full.extend(v_setup);
    Ok(Some(DVector::from_vec(full)))
}
