//! The one place where Rust errors and panics become Python exceptions, and where a
//! signal (Ctrl-C) reaches a computation running without the GIL.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;
use std::thread::{self, ThreadId};
use std::time::{Duration, Instant};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::marker::Ungil;
use pyo3::prelude::*;

use crate::error::BogieError;
use crate::interrupt::Interrupt;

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
        BogieError::Interrupted => PyKeyboardInterrupt::new_err(msg),
    }
}

/// Runs `f` without the GIL, turning a panic into [`InternalError`] and a crate error
/// into its Python exception. Every binding that computes goes through here.
pub fn run<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: Ungil + Send + FnOnce() -> crate::error::Result<T>,
    T: Send,
{
    run_caught(py, f)?.map_err(to_pyerr)
}

/// [`run`] for a computation that checks an [`Interrupt`]: `f` gets the one that asks the
/// interpreter whether a signal arrived. When the signal's Python handler raised (Ctrl-C:
/// `KeyboardInterrupt`), the computation ends at its next check with
/// [`BogieError::Interrupted`] and that exception is raised (an `Interrupted` of another
/// origin is a `KeyboardInterrupt`, [`to_pyerr`]). Every binding whose work can last
/// longer than a fraction of a second goes through here.
pub fn run_interruptible<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: Ungil + Send + FnOnce(&Interrupt) -> crate::error::Result<T>,
    T: Send,
{
    let signals = Signals::new();
    let stop = || signals.stop_requested();
    let outcome = run_caught(py, || f(&Interrupt::new(&stop)))?;
    // The handler's exception wins even over a result: a computation that went on after
    // its interrupt said stop must not swallow the Ctrl-C.
    if let Some(err) = signals.raised().take() {
        return Err(err);
    }
    outcome.map_err(to_pyerr)
}

/// Least time between two visits of [`Signals`] to the interpreter. Taking the GIL back
/// is quick (about 0.1 us) when no other Python thread runs, but waits for the switch
/// interval (`sys.getswitchinterval()`, 5 ms) when one does: spaced by 50 ms, those waits
/// cost at most about 10 % of a run, and a signal is still answered within about 0.1 s
/// (this interval, a chunk of work, the wait).
const ASK_EVERY: Duration = Duration::from_millis(50);

/// The stop request of [`run_interruptible`]: the signal handlers' verdict, asked on the
/// thread that called the binding (Python runs signal handlers only on its main thread)
/// at most every [`ASK_EVERY`].
struct Signals {
    /// The thread that called the binding.
    thread: ThreadId,
    /// When the interpreter was last asked (at first: when the computation began).
    asked: Mutex<Instant>,
    /// The exception a signal handler raised, to raise it again after the computation.
    raised: Mutex<Option<PyErr>>,
}

impl Signals {
    /// No signal seen yet, on the calling thread, now.
    fn new() -> Self {
        Signals {
            thread: thread::current().id(),
            asked: Mutex::new(Instant::now()),
            raised: Mutex::new(None),
        }
    }

    /// Whether to stop: on the calling thread, once [`ASK_EVERY`] has passed since the
    /// last visit, runs the pending signal handlers (with the GIL taken back for the
    /// moment) and keeps the exception one raised; otherwise (too soon, or a worker thread
    /// of a parallel loop), whether an exception is kept already.
    fn stop_requested(&self) -> bool {
        if thread::current().id() != self.thread || !self.due() {
            return self.raised().is_some();
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(err) => {
                *self.raised() = Some(err);
                true
            }
        }
    }

    /// Whether [`ASK_EVERY`] has passed since the last visit; if so, this is the visit.
    fn due(&self) -> bool {
        let now = Instant::now();
        let mut asked = self.asked.lock().unwrap_or_else(|p| p.into_inner());
        if now.duration_since(*asked) < ASK_EVERY {
            return false;
        }
        *asked = now;
        true
    }

    /// The exception kept (a poisoned lock is still read: it guards a plain value).
    fn raised(&self) -> std::sync::MutexGuard<'_, Option<PyErr>> {
        self.raised.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// `f` without the GIL, with a panic turned into [`InternalError`] and its own result
/// kept (for [`run`] and [`run_interruptible`]).
fn run_caught<T, F>(py: Python<'_>, f: F) -> PyResult<crate::error::Result<T>>
where
    F: Ungil + Send + FnOnce() -> crate::error::Result<T>,
    T: Send,
{
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    match outcome {
        Ok(result) => Ok(result),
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
