//! The nonlinear critical speed `V_nl` by brute force: time responses of the nonlinear
//! model (eqs 1-4 with the creep law and the flange) at constant speeds stepped down and up
//! ([`sweep()`]), or along a deceleration halved until it agrees with itself ([`ramp()`]).
//!
//! `V_nl` is the lowest speed at which a stable hunting motion (a periodic orbit of the
//! nonlinear model at constant speed) exists beside the stable straight running. A time
//! response sees only attractors, so both methods start on the hunting motion (the front
//! wheelset displaced by the flange clearance, settled at a high speed) and lower the speed
//! until the motion stops hunting.
//!
//! Every run integrates with the classical fixed-step RK4 method ([`crate::simulation::Method::Rk4`]) at the
//! step `dt` of [`Setup`] (default 1e-3 s): the paper's integrator, bitwise reproducible
//! and with a cost known in advance; at `dt = 1e-3 s` the hunting amplitudes of
//! docs/model.md agree with DOPRI5 at `rtol = 1e-9` to the digits shown there.
//!
//! # The hunting criterion
//!
//! A constant-speed run of `settle + measure` seconds ([`Criterion::hunting`]) hunts when
//! the peak `|y_f|` over its last `measure` seconds, `A_last` (m), is at least
//! [`Criterion::threshold`] (default 1e-3 m: the default initial displacement of the time
//! responses and a ninth of the default flange clearance of 9.1 mm; a motion that stays
//! below it is not counted as hunting, so `V_nl` is read where the stable hunting reaches
//! 1 mm) and is not decaying: `A_last >= decay A_prev`, where `A_prev` (m) is the peak
//! over the `measure` seconds before (inside the settling time) and [`Criterion::decay`]
//! defaults to 0.99 (a decay faster than 1 % a window is a transient; a settled orbit
//! sampled at `dt = 1e-3 s` repeats its peak within `(2 pi f dt)^2 / 2 < 1e-3` relative
//! at f = 6 Hz).

mod criterion;
mod ramp;
mod sweep;

pub use criterion::{peak, zero_crossing_frequency, ConstantRun, Criterion, Setup};
pub use ramp::{ramp, RampOptions, RampResult, RampRun, MAX_HALVINGS};
pub use sweep::{sweep, SweepOptions, SweepResult, MAX_RUNS};
