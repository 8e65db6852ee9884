//! Python bindings of ta40: one extension module per generated arm.
//!
//! The TA-40's module (`ta40._ta40`, feature `ta40`) is built by `pip install python/`; another
//! arm's package (scaffolded by `ta40-calib new DIR --python …`) derives its arm and calls
//! [`arm_module!`]. Every entry point takes and returns numpy arrays, releases the GIL while the
//! Rust code runs, and turns every error into the exception [`Ta40Error`] (a `ValueError`)
//! carrying the library's message unchanged (file, line, field); nothing panics across the
//! boundary (a panic would be caught by PyO3 and raised as `PanicException`, and none is
//! expected: inputs are checked first).

mod arm;
mod batch;
mod calibration;
mod columns;
mod ops;

pub use arm::{Arm, PyCalibration};
pub use calibration::{CalibrateRequest, CalibrationOutput, Source};
pub use ops::{ArmOps, Ops};

use pyo3::prelude::*;

// The bindings crates, for [`arm_module!`]'s expansion in a crate that depends only on this one.
#[doc(hidden)]
pub use pyo3;
// `ta40_python::…` paths (the expansion's `crate = "ta40_python::pyo3"`) inside this crate too.
extern crate self as ta40_python;

pyo3::create_exception!(
    ta40,
    Ta40Error,
    pyo3::exceptions::PyValueError,
    "A ta40 error: bad input data, options or a failed calibration (the message names the cause)."
);

/// Adds the arm `ops` to the extension module `m`: the class `Arm`, the instance `arm`, the
/// exception `Ta40Error`.
pub fn init_module(m: &Bound<'_, PyModule>, ops: &'static dyn ArmOps) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Arm>()?;
    m.add_class::<PyCalibration>()?;
    m.add("Ta40Error", py.get_type::<Ta40Error>())?;
    m.add("arm", Py::new(py, Arm::new(ops))?)?;
    Ok(())
}

/// Defines the `#[pymodule]` of a generated arm: `ta40_python::arm_module!(my_arm, MyArm);`
/// in the extension crate (which depends on `ta40-python` under that name; `pyo3` comes
/// through it) gives the module `my_arm` whose `arm` object computes on `MyArm`.
#[macro_export]
macro_rules! arm_module {
    ($module:ident, $robot:ty) => {
        #[$crate::pyo3::pymodule]
        #[pyo3(crate = "ta40_python::pyo3")]
        fn $module(
            m: &$crate::pyo3::Bound<'_, $crate::pyo3::types::PyModule>,
        ) -> $crate::pyo3::PyResult<()> {
            static OPS: $crate::Ops<$robot> = $crate::Ops::<$robot>::NEW;
            $crate::init_module(m, &OPS)
        }
    };
}

#[cfg(feature = "ta40")]
arm_module!(_ta40, ta40_model::Ta40);
