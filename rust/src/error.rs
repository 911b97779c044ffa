//! The one error type of the crate.
//!
//! Every fallible function returns [`Result<T>`]; the Python bindings convert [`BogieError`]
//! into Python exceptions in exactly one place (`py::errors`).

use std::fmt;

/// Everything that can go wrong in the numerics.
#[derive(Debug, Clone, PartialEq)]
pub enum BogieError {
    /// A model parameter is outside its allowed range (or not finite).
    InvalidParameter {
        /// The paper's symbol of the parameter, e.g. `"m_f"`.
        name: String,
        /// The value that was refused.
        value: f64,
        /// What is allowed, e.g. `"> 0"`.
        allowed: String,
    },
    /// A function argument (speed, step, time span, array shape...) is invalid.
    InvalidArgument {
        /// The argument's name, e.g. `"V"` or `"dt"`.
        name: String,
        /// A description of the refused value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// An iterative algorithm hit its iteration cap.
    NoConvergence {
        /// What did not converge (and for which input).
        what: String,
        /// The iteration cap that was reached.
        max_iterations: usize,
    },
    /// A non-finite number appeared where a finite one is required.
    NonFinite {
        /// Where it appeared.
        what: String,
    },
    /// The caller asked the computation to stop ([`crate::interrupt::Interrupt`], e.g.
    /// Ctrl-C in Python) before it finished.
    Interrupted,
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, BogieError>;

impl BogieError {
    /// An [`BogieError::InvalidArgument`] from displayable parts.
    pub fn argument(name: &str, value: impl fmt::Display, allowed: &str) -> Self {
        BogieError::InvalidArgument {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl fmt::Display for BogieError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BogieError::InvalidParameter {
                name,
                value,
                allowed,
            } => write!(
                f,
                "parameter {name} = {value:?} is invalid: it must be {allowed}"
            ),
            BogieError::InvalidArgument {
                name,
                value,
                allowed,
            } => write!(
                f,
                "argument {name} = {value} is invalid: it must be {allowed}"
            ),
            BogieError::NoConvergence {
                what,
                max_iterations,
            } => write!(
                f,
                "{what} did not converge within {max_iterations} iterations"
            ),
            BogieError::NonFinite { what } => write!(f, "non-finite value in {what}"),
            BogieError::Interrupted => {
                write!(f, "interrupted: the computation was asked to stop")
            }
        }
    }
}

impl std::error::Error for BogieError {}
