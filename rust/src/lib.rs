//! # bogie_rs
//!
//! Hunting stability of the two-axle bogie of O.T. Sen, "Assessment of a simplified
//! wheel/rail contact model and Kalker's linear theory from the perspective of hunting
//! instability", Railway Engineering 14 (2021), doi:10.47072/demiryolu.860789.
//!
//! Four degrees of freedom, `[y_f, y_r, psi_f, psi_r]` (lateral displacement and yaw of the
//! front and rear wheelsets), creep forces from the simplified law of eq 6 or from Kalker's
//! linear theory on a Hertz ellipse, and the speed `V` entering through `1/V` creep
//! damping. The crate computes the matrices of eqs 7-10 ([`model`]), the eigenvalues of
//! eq 15 with a balanced, capped QR iteration ([`eigen`], on the small dense kernels and
//! the AVX2 switch of [`linalg`]), exact Hopf points and the critical speed ([`hopf`]), the
//! contact of eqs 11-14 ([`contact`]), the
//! nonlinear equations of section 4 ([`nonlinear`]), exact critical-speed sensitivities
//! ([`sensitivity`], with the dual numbers of [`dual`]), time responses ([`integrate`], by
//! method and model in [`simulation`]), the nonlinear critical speed by sweeps and ramps
//! of time responses ([`hunting`]) and parallel sweeps and parameter grids
//! ([`sweep`]). The linear model's creep law is [`contact::law`]; the parameters and the
//! checks of the other inputs are [`params`] and [`params::check`].
//!
//! The numerics are free of Python; the `python` feature adds the PyO3 bindings.

pub mod contact;
pub mod continuation;
pub mod dual;
pub mod eigen;
pub mod error;
pub mod hopf;
pub mod hunting;
pub mod integrate;
pub mod interrupt;
pub mod linalg;
pub mod model;
pub mod nonlinear;
pub mod orbit;
pub mod params;
pub mod roots;
pub mod sensitivity;
pub mod simulation;
pub mod sweep;

#[cfg(test)]
mod rounding;

#[cfg(feature = "python")]
mod py;

pub use error::{BogieError, Result};
pub use params::BogieParams;
