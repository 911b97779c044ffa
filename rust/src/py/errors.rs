//! The one place where Rust errors and panics become Python exceptions.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::marker::Ungil;
use pyo3::prelude::*;

use crate::error::BogieError;

pyo3::create_exception!(
    bogie_rs._core,
    NumericalError,
    PyRuntimeError,
    "A computation could not be completed (no convergence, non-finite intermediate result)."
);
pyo3::create_exception!(
    bogie_rs._core,
    ConvergenceError,
    NumericalError,
    "An iterative algorithm (QR iteration, root search) reached its iteration cap."
);
pyo3::create_exception!(
    bogie_rs._core,
    NonFiniteError,
    NumericalError,
    "A NaN or infinite number appeared, e.g. a time response that blew up."
);
pyo3::create_exception!(
    bogie_rs._core,
    InternalError,
    PyRuntimeError,
    "A bug in bogie_rs: a Rust panic, caught before it could abort the interpreter."
);

/// Converts a crate error into the matching Python exception.
pub fn to_pyerr(err: BogieError) -> PyErr {
    let msg = err.to_string();
    match err {
        BogieError::InvalidParameter { .. } | BogieError::InvalidArgument { .. } => {
            PyValueError::new_err(msg)
        }
        BogieError::NoConvergence { .. } => ConvergenceError::new_err(msg),
        BogieError::NonFinite { .. } => NonFiniteError::new_err(msg),
    }
}

/// Runs `f` without the GIL, turning a panic into [`InternalError`] and a crate error
/// into its Python exception. Every binding that computes goes through here.
pub fn run<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: Ungil + Send + FnOnce() -> crate::error::Result<T>,
    T: Send,
{
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    match outcome {
        Ok(result) => result.map_err(to_pyerr),
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic payload".to_string());
            Err(InternalError::new_err(format!(
                "internal error in bogie_rs (please report it): {what}"
            )))
        }
    }
}

/// Registers the exception types on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("NumericalError", py.get_type::<NumericalError>())?;
    m.add("ConvergenceError", py.get_type::<ConvergenceError>())?;
    m.add("NonFiniteError", py.get_type::<NonFiniteError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}
