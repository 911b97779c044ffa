//! Time responses of the bogie: the integration method, the model and the speed schedule
//! chosen by the caller, with every argument checked, for Rust callers and the bindings
//! alike.
//!
//! The linear model (simplified coefficients, linear creep law, no flange, a constant
//! speed) integrates `eta' = A(V) eta` of eq 15 by [`integrate::rk4_linear`], [`dopri5_run`]
//! or the exact [`integrate::analytic`]; every other case integrates the nonlinear model
//! ([`NonlinearModel::rhs`], eqs 1-4 with the contact law and the flange) by
//! [`integrate::rk4`] or [`dopri5_run`] (no analytic solution exists for it), with the speed
//! evaluated at every stage time. For the exact flange dead band, DOPRI5 holds each
//! wheelset's flange branch over a step and ends steps on the crossings of
//! `|y| = clearance` ([`dopri5_switched`]).
//!
//! [`simulate_interruptible`] checks an [`Interrupt`] every
//! [`integrate::CHECK_EVERY`] steps of each method (the Python binding passes Ctrl-C);
//! [`simulate`] never stops early for one.
//!
//! [`dopri5_run`]: crate::integrate::dopri5::dopri5_run
//! [`dopri5_switched`]: crate::integrate::dopri5::dopri5_switched

mod speed;

pub use speed::Speed;

use crate::contact::creep_law::CreepLaw;
use crate::contact::law::{self, Coefficients, ContactLaw};
use crate::error::{BogieError, Result};
use crate::integrate::dopri5::{
    dopri5_run_interruptible, dopri5_switched_interruptible, Dopri5Options, Dopri5Stats,
};
pub use crate::integrate::Stop;
use crate::integrate::{self, State, Trajectory, MAX_SAMPLES};
use crate::interrupt::Interrupt;
use crate::nonlinear::{Branch, NonlinearModel};
use crate::params::{check, BogieParams};
/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical fixed-step fourth-order Runge-Kutta with the output step (the paper's).
    Rk4,
    /// Adaptive Dormand-Prince 5(4) with dense output at the grid points.
    Dopri5(Dopri5Options),
    /// The exact `eta(t) = expm(A t) eta(0)` of the linear model.
    Analytic,
}

impl Method {
    /// Parses `"rk4"`, `"dopri5"` (with `options`) or `"analytic"`.
    pub fn parse(name: &str, options: Dopri5Options) -> Result<Self> {
        match name {
            "rk4" => Ok(Method::Rk4),
            "dopri5" => Ok(Method::Dopri5(options)),
            "analytic" => Ok(Method::Analytic),
            other => Err(BogieError::argument(
                "method",
                format!("{other:?}"),
                "\"rk4\", \"dopri5\" or \"analytic\"",
            )),
        }
    }
}

/// A time response on `t_k = k dt`, `k = 0..` up to `n_steps` or its last good sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// The states at `t_k`: `n_steps + 1` of them, fewer if the run stopped early (m, rad,
    /// m/s, rad/s).
    pub states: Vec<State>,
    /// The speed at each returned `t_k`, m/s.
    pub speeds: Vec<f64>,
    /// The counters of [`Method::Dopri5`]; `None` for the other methods.
    pub stats: Option<Dopri5Stats>,
    /// Why the run ended before `t_{n_steps}`: the model left its range (a non-finite
    /// state, a non-positive rolling radius, a yaw beyond pi/4) or DOPRI5's step size
    /// underflowed. `None` when it reached the end.
    pub stop: Option<Stop>,
}

/// The number of steps `N = floor(t_end / dt)` of the output grid `t_k = k dt` up to
/// `t_end` (s), with a relative slack of 1e-9 that absorbs rounding (so `t_end = 10`,
/// `dt = 1e-4` gives 100 000 steps). Refused: `t_end` negative or not finite, `dt` not
/// finite and > 0, or a sample count that overflows or exceeds [`MAX_SAMPLES`].
pub fn steps_for(t_end: f64, dt: f64) -> Result<usize> {
    if !(t_end.is_finite() && t_end >= 0.0) {
        return Err(BogieError::argument("t_end", t_end, "finite and >= 0 (s)"));
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(BogieError::argument("dt", dt, "finite and > 0 (s)"));
    }
    let ratio = t_end / dt * (1.0 + 1e-9);
    if !(ratio.is_finite() && ratio + 1.0 <= MAX_SAMPLES as f64) {
        return Err(BogieError::argument(
            "t_end / dt",
            format!("{t_end} / {dt}"),
            &format!("at most {} samples ({MAX_SAMPLES} states)", MAX_SAMPLES - 1),
        ));
    }
    Ok(ratio.floor() as usize)
}

/// Whether the contact law, the flange and the speed make the linear model of eq 15:
/// simplified coefficients, the linear creep law, no flange stiffness, a constant speed.
pub fn is_linear(p: &BogieParams, speed: &Speed, law: ContactLaw) -> bool {
    law.coefficients == Coefficients::Simplified
        && law.creep_law == CreepLaw::Linear
        && p.flange_stiffness == 0.0
        && speed.constant().is_some()
}

/// The time response of `p` with the speed schedule `speed` from the state `x0` (8
/// values: m, rad, m/s, rad/s) on `t_k = k dt` (s), `k = 0..=n_steps`, for a contact law,
/// a flange smoothing width `flange_width` (m, 0 for the exact dead band) and a method.
///
/// Refused (before any step): an invalid speed schedule ([`Speed::check`]), an `x0` that
/// is not 8 finite numbers, an invalid `flange_width`, [`Method::Analytic`] for anything
/// but the linear model ([`is_linear`]), a linear state matrix that overflows double
/// precision, and an invalid grid ([`integrate::check_grid`]). A response that leaves the
/// model's range returns the states up to the last good sample with [`Response::stop`].
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    p: &BogieParams,
    speed: &Speed,
    x0: &[f64],
    dt: f64,
    n_steps: usize,
    method: Method,
    law: ContactLaw,
    flange_width: f64,
) -> Result<Response> {
    simulate_interruptible(
        p,
        speed,
        x0,
        dt,
        n_steps,
        method,
        law,
        flange_width,
        &Interrupt::NEVER,
    )
}

/// [`simulate`] that checks `interrupt` every [`integrate::CHECK_EVERY`] steps:
/// [`BogieError::Interrupted`] (no partial response) when it asks to stop, else the same
/// response as [`simulate`], bitwise.
#[allow(clippy::too_many_arguments)]
pub fn simulate_interruptible(
    p: &BogieParams,
    speed: &Speed,
    x0: &[f64],
    dt: f64,
    n_steps: usize,
    method: Method,
    law: ContactLaw,
    flange_width: f64,
    interrupt: &Interrupt,
) -> Result<Response> {
    p.validate()?;
    speed.check(n_steps)?;
    if x0.len() != 8 || x0.iter().any(|x| !x.is_finite()) {
        return Err(BogieError::argument(
            "x0",
            format!("{x0:?}"),
            "8 finite numbers",
        ));
    }
    crate::nonlinear::check_flange_width(flange_width)?;
    integrate::check_grid(dt, n_steps)?;
    let x0 = State::from_column_slice(x0);
    let response = |run: Trajectory, stats: Option<Dopri5Stats>| {
        let speeds = speed.on_grid(run.states.len(), dt);
        Response {
            states: run.states,
            speeds,
            stats,
            stop: run.stop,
        }
    };
    if let (true, Some(v)) = (is_linear(p, speed, law), speed.constant()) {
        let a = law::state_matrices_for(p, law)?.at(v);
        check::finite("the state matrix A(V) of eq 15", a.iter())?;
        return match method {
            // The right-hand side of integrate::rk4_linear_run.
            Method::Rk4 => Ok(response(
                integrate::rk4_run_interruptible(|_, x| Ok(a * x), x0, dt, n_steps, interrupt)?,
                None,
            )),
            Method::Analytic => Ok(response(
                integrate::analytic_run_interruptible(&a, x0, dt, n_steps, interrupt)?,
                None,
            )),
            Method::Dopri5(opts) => {
                let (run, st) =
                    dopri5_run_interruptible(|_, x| Ok(a * x), x0, dt, n_steps, opts, interrupt)?;
                Ok(response(run, Some(st)))
            }
        };
    }
    let m = NonlinearModel::new(p, law, flange_width)?;
    match method {
        Method::Rk4 => {
            let rhs = |t, x: &State| m.rhs(speed.at(t, dt), x);
            let run = integrate::rk4_run_interruptible(rhs, x0, dt, n_steps, interrupt)?;
            Ok(response(run, None))
        }
        Method::Dopri5(opts) if m.has_kinks() => {
            // Each step holds both wheelsets' flange branches; steps end on the crossings
            // of y = -+ clearance.
            let (run, st) = dopri5_switched_interruptible(
                |t, x, s: [bool; 4]| {
                    let on = [Branch::of_signs([s[0], s[1]]), Branch::of_signs([s[2], s[3]])];
                    m.rhs_on(speed.at(t, dt), x, on)
                },
                |x| m.switches(x),
                x0,
                dt,
                n_steps,
                opts,
                interrupt,
            )?;
            Ok(response(run, Some(st)))
        }
        Method::Dopri5(opts) => {
            let rhs = |t, x: &State| m.rhs(speed.at(t, dt), x);
            let (run, st) = dopri5_run_interruptible(rhs, x0, dt, n_steps, opts, interrupt)?;
            Ok(response(run, Some(st)))
        }
        Method::Analytic => Err(BogieError::argument(
            "method",
            "\"analytic\" with the nonlinear model",
            "\"rk4\" or \"dopri5\" (the analytic solution exists only for the linear model: simplified contact, linear creep law, no flange stiffness, a constant speed)",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::HertzMethod;

    #[test]
    fn every_model_and_method_ends_with_interrupted_when_asked() {
        let p = BogieParams::default();
        let yes = || true;
        let stop = Interrupt::new(&yes);
        let x0 = [1e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let kalker = ContactLaw::kalker(HertzMethod::Exact);
        let opts = Dopri5Options::default();
        for (law, methods) in [
            (
                ContactLaw::SIMPLIFIED,
                vec![Method::Rk4, Method::Analytic, Method::Dopri5(opts)],
            ),
            (kalker, vec![Method::Rk4, Method::Dopri5(opts)]),
        ] {
            for method in methods {
                let run = simulate_interruptible(
                    &p,
                    &Speed::Constant(50.0),
                    &x0,
                    1e-3,
                    100,
                    method,
                    law,
                    0.0,
                    &stop,
                );
                assert_eq!(run, Err(BogieError::Interrupted), "{method:?}, {law:?}");
            }
        }
    }
}
