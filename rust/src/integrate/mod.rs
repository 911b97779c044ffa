//! Time integration on the output grid `t_k = k dt`, `k = 0..=n_steps`.
//!
//! - [`rk4`]: the classical fixed-step fourth-order Runge-Kutta method, the paper's
//!   integrator, for any right-hand side `f(t, x)` (linear model, nonlinear model);
//! - [`dopri5::dopri5`]: adaptive Dormand-Prince 5(4) with error control and dense output
//!   at the grid points, and [`dopri5::dopri5_switched`] for a piecewise-smooth
//!   right-hand side whose kinks it locates;
//! - [`analytic`]: the paper's "analytical solution" of the linear model,
//!   `eta(t) = expm(A t) eta(0)`, evaluated as `eta_{k+1} = expm(A dt) eta_k` with the
//!   exponential computed once (nalgebra's scaling-and-squaring Pade). Exact up to
//!   rounding, which grows like `k eps`.
//!
//! The `_run` forms ([`rk4_run`], [`analytic_run`], [`dopri5::dopri5_run`]) return a
//! [`Trajectory`]: the states up to the last good sample and a [`Stop`] saying why a run
//! ended early (a non-finite state, an error of the right-hand side); the plain forms turn
//! that into the error. Their `_interruptible` forms ([`rk4_run_interruptible`],
//! [`analytic_run_interruptible`], [`dopri5::dopri5_run_interruptible`],
//! [`dopri5::dopri5_switched_interruptible`]) check an [`Interrupt`] every
//! [`CHECK_EVERY`] steps and end with [`BogieError::Interrupted`] when it asks them to
//! stop; the other forms run with [`Interrupt::NEVER`], and a run that is not stopped gives
//! bitwise the same states either way.

pub mod dopri5;

use nalgebra::SVector;

use crate::error::{BogieError, Result};
use crate::interrupt::Interrupt;
use crate::model::Mat8;

/// A state vector `[y_f, y_r, psi_f, psi_r, y_f', y_r', psi_f', psi_r']` (m, rad, m/s, rad/s).
pub type State = SVector<f64, 8>;

/// Steps (or output samples) between two checks of the [`Interrupt`]. The slowest model,
/// Kalker's contact with Polach's creep law and the flange, takes about 7 us per RK4 step
/// and 11 us per DOPRI5 step, so 1024 steps last about 12 ms at most; the linear model's
/// take about 0.2 ms (0.1 ms exact), beside which a check (in the Python bindings a clock
/// reading, and every 50 ms a visit to the interpreter of about 0.1 us) is well under 1 %.
pub const CHECK_EVERY: usize = 1 << 10;

/// Largest number of output samples one call may produce (1 GiB of states).
pub const MAX_SAMPLES: usize = (1 << 30) / (8 * 8);

/// Checks the output grid: `dt` finite and > 0, and the sample count within [`MAX_SAMPLES`].
pub fn check_grid(dt: f64, n_steps: usize) -> Result<()> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(BogieError::argument("dt", dt, "finite and > 0 (s)"));
    }
    if n_steps >= MAX_SAMPLES {
        return Err(BogieError::argument(
            "n_steps",
            n_steps,
            &format!(
                "< {MAX_SAMPLES} (the output would need {} bytes)",
                (n_steps as u128 + 1) * 64
            ),
        ));
    }
    Ok(())
}

/// Output storage for `n_steps + 1` states, refused up front if memory cannot be had.
pub fn allocate(n_steps: usize) -> Result<Vec<State>> {
    let mut out = Vec::new();
    out.try_reserve_exact(n_steps + 1).map_err(|_| {
        BogieError::argument(
            "n_steps",
            n_steps,
            &format!(
                "small enough for memory ({} bytes requested)",
                (n_steps as u128 + 1) * 64
            ),
        )
    })?;
    Ok(out)
}

/// An error if the state at output step `k` has a non-finite entry (a blow-up).
pub fn check_finite(x: &State, k: usize, dt: f64) -> Result<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(BogieError::NonFinite {
            what: format!(
                "the state at t = {} s (step {k}): the response blew up",
                k as f64 * dt
            ),
        })
    }
}

/// Why a time response ended before its last sample: the model left its range (a
/// non-finite state, an error of the right-hand side such as a non-positive rolling
/// radius) or the step size of an adaptive method underflowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// The time of the last good sample, s.
    pub time: f64,
    /// What happened, naming the time.
    pub message: String,
}

/// The states of a time response up to its last good sample, and why it stopped early
/// (`None`: it reached the last sample of the grid).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The states at `t_k = k dt`, `k = 0..states.len()` (m, rad, m/s, rad/s).
    pub states: Vec<State>,
    /// Why the response stopped before `t_{n_steps}`, if it did.
    pub stop: Option<Stop>,
}

/// How a run ended: every sample, or the error that ended it after the last good sample.
pub(crate) struct Ended {
    pub(crate) states: Vec<State>,
    pub(crate) error: Option<BogieError>,
}

impl Ended {
    /// The trajectory, with the error turned into a [`Stop`] at the last good sample.
    pub(crate) fn trajectory(self, dt: f64) -> Trajectory {
        let time = self.states.len().saturating_sub(1) as f64 * dt;
        let stop = self.error.map(|e| Stop {
            time,
            message: format!("{e}; the response ends at t = {time} s, its last good sample"),
        });
        Trajectory {
            states: self.states,
            stop,
        }
    }

    /// The states, or the error that ended the run.
    pub(crate) fn states(self) -> Result<Vec<State>> {
        match self.error {
            None => Ok(self.states),
            Some(e) => Err(e),
        }
    }
}

fn rk4_ended<F>(
    mut f: F,
    x0: State,
    dt: f64,
    n_steps: usize,
    interrupt: &Interrupt,
) -> Result<Ended>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    check_grid(dt, n_steps)?;
    let mut out = allocate(n_steps)?;
    let mut x = x0;
    check_finite(&x, 0, dt)?;
    out.push(x);
    let mut step = |k: usize, x: &State| -> Result<State> {
        let t = k as f64 * dt;
        let k1 = f(t, x)?;
        let k2 = f(t + 0.5 * dt, &(x + k1 * (0.5 * dt)))?;
        let k3 = f(t + 0.5 * dt, &(x + k2 * (0.5 * dt)))?;
        let k4 = f(t + dt, &(x + k3 * dt))?;
        let next = x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        check_finite(&next, k + 1, dt)?;
        Ok(next)
    };
    for k in 0..n_steps {
        if k % CHECK_EVERY == 0 {
            interrupt.check()?;
        }
        match step(k, &x) {
            Ok(next) => {
                x = next;
                out.push(x);
            }
            Err(e) => {
                return Ok(Ended {
                    states: out,
                    error: Some(e),
                })
            }
        }
    }
    Ok(Ended {
        states: out,
        error: None,
    })
}

/// Classical RK4 with fixed step `dt` for `x' = f(t, x)`: the states at `t_k = k dt` up
/// to the last good sample, and a [`Stop`] if the run ended before `t_{n_steps}` (a
/// non-finite state, or an error of `f` such as a non-positive wheel radius). `f` is
/// evaluated at the stage times `t_k`, `t_k + dt/2`, `t_k + dt`, so a time-dependent
/// right-hand side (a speed schedule) follows `t`. Refused: an invalid grid, a
/// non-finite `x0`.
pub fn rk4_run<F>(f: F, x0: State, dt: f64, n_steps: usize) -> Result<Trajectory>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    rk4_run_interruptible(f, x0, dt, n_steps, &Interrupt::NEVER)
}

/// [`rk4_run`] that checks `interrupt` every [`CHECK_EVERY`] steps: an
/// [`BogieError::Interrupted`] when it asks to stop, else the same trajectory as
/// [`rk4_run`], bitwise.
pub fn rk4_run_interruptible<F>(
    f: F,
    x0: State,
    dt: f64,
    n_steps: usize,
    interrupt: &Interrupt,
) -> Result<Trajectory>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    Ok(rk4_ended(f, x0, dt, n_steps, interrupt)?.trajectory(dt))
}

/// Classical RK4 with fixed step `dt` for `x' = f(t, x)`; returns the `n_steps + 1` states
/// at `t_k = k dt`. Stops with an error at the first non-finite state or the first error
/// of `f` (e.g. a wheel radius that became non-positive); [`rk4_run`] keeps the states
/// before it.
pub fn rk4<F>(f: F, x0: State, dt: f64, n_steps: usize) -> Result<Vec<State>>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    rk4_ended(f, x0, dt, n_steps, &Interrupt::NEVER)?.states()
}

/// RK4 for the linear system `x' = A x`.
pub fn rk4_linear(a: &Mat8, x0: State, dt: f64, n_steps: usize) -> Result<Vec<State>> {
    rk4(|_, x| Ok(a * x), x0, dt, n_steps)
}

/// [`rk4_linear`] up to the last good sample, with a [`Stop`] if the response overflows.
pub fn rk4_linear_run(a: &Mat8, x0: State, dt: f64, n_steps: usize) -> Result<Trajectory> {
    rk4_run(|_, x| Ok(a * x), x0, dt, n_steps)
}

fn analytic_ended(
    a: &Mat8,
    x0: State,
    dt: f64,
    n_steps: usize,
    interrupt: &Interrupt,
) -> Result<Ended> {
    check_grid(dt, n_steps)?;
    let step = (a * dt).exp();
    if step.iter().any(|v| !v.is_finite()) {
        return Err(BogieError::NonFinite {
            what: format!("expm(A dt) with dt = {dt} s"),
        });
    }
    let mut out = allocate(n_steps)?;
    let mut x = x0;
    check_finite(&x, 0, dt)?;
    out.push(x);
    for k in 0..n_steps {
        if k % CHECK_EVERY == 0 {
            interrupt.check()?;
        }
        let next = step * x;
        if let Err(e) = check_finite(&next, k + 1, dt) {
            return Ok(Ended {
                states: out,
                error: Some(e),
            });
        }
        x = next;
        out.push(x);
    }
    Ok(Ended {
        states: out,
        error: None,
    })
}

/// The exact solution `x(t_k) = expm(A k dt) x0` of `x' = A x`.
pub fn analytic(a: &Mat8, x0: State, dt: f64, n_steps: usize) -> Result<Vec<State>> {
    analytic_ended(a, x0, dt, n_steps, &Interrupt::NEVER)?.states()
}

/// [`analytic`] up to the last good sample, with a [`Stop`] if the response overflows.
pub fn analytic_run(a: &Mat8, x0: State, dt: f64, n_steps: usize) -> Result<Trajectory> {
    analytic_run_interruptible(a, x0, dt, n_steps, &Interrupt::NEVER)
}

/// [`analytic_run`] that checks `interrupt` every [`CHECK_EVERY`] steps: an
/// [`BogieError::Interrupted`] when it asks to stop, else the same trajectory as
/// [`analytic_run`], bitwise.
pub fn analytic_run_interruptible(
    a: &Mat8,
    x0: State,
    dt: f64,
    n_steps: usize,
    interrupt: &Interrupt,
) -> Result<Trajectory> {
    Ok(analytic_ended(a, x0, dt, n_steps, interrupt)?.trajectory(dt))
}

#[cfg(test)]
mod tests {
    use super::dopri5::{dopri5_run_interruptible, dopri5_switched_interruptible, Dopri5Options};
    use super::*;
    use std::cell::Cell;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// An undamped oscillator in the first two states: x0'' = -x0.
    fn oscillator() -> Mat8 {
        let mut a = Mat8::zeros();
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -1.0;
        a
    }

    fn start() -> State {
        let mut x = State::zeros();
        x[0] = 1.0;
        x
    }

    /// A callback that says "stop" at its `n`-th call (1-based) and after, and its calls.
    struct StopAt {
        n: usize,
        calls: AtomicUsize,
    }

    impl StopAt {
        fn new(n: usize) -> Self {
            StopAt {
                n,
                calls: AtomicUsize::new(0),
            }
        }
        fn ask(&self) -> bool {
            self.calls.fetch_add(1, Ordering::Relaxed) + 1 >= self.n
        }
        fn calls(&self) -> usize {
            self.calls.load(Ordering::Relaxed)
        }
    }

    #[test]
    fn an_interrupt_that_says_stop_ends_rk4_run_with_interrupted() {
        // Asked before the first step, then every CHECK_EVERY steps: a "stop" at the third
        // question ends the run before step 2 CHECK_EVERY, after exactly that many steps
        // (four evaluations each), and no states come back.
        let stop = StopAt::new(3);
        let ask = || stop.ask();
        let evaluations = Cell::new(0usize);
        let a = oscillator();
        let f = |_: f64, x: &State| {
            evaluations.set(evaluations.get() + 1);
            Ok(a * x)
        };
        let run = rk4_run_interruptible(f, start(), 1e-3, 10 * CHECK_EVERY, &Interrupt::new(&ask));
        assert_eq!(run, Err(BogieError::Interrupted));
        assert_eq!(stop.calls(), 3);
        assert_eq!(evaluations.get(), 4 * 2 * CHECK_EVERY);
    }

    #[test]
    fn a_run_shorter_than_a_chunk_is_still_asked_once() {
        let yes = || true;
        let stop = Interrupt::new(&yes);
        let a = oscillator();
        assert_eq!(
            rk4_run_interruptible(|_, x| Ok(a * x), start(), 1e-3, 10, &stop),
            Err(BogieError::Interrupted)
        );
        assert_eq!(
            analytic_run_interruptible(&a, start(), 1e-3, 10, &stop),
            Err(BogieError::Interrupted)
        );
    }

    #[test]
    fn analytic_and_dopri5_stop_at_a_later_question_too() {
        let a = oscillator();
        let stop = StopAt::new(2);
        let ask = || stop.ask();
        let run =
            analytic_run_interruptible(&a, start(), 1e-3, 3 * CHECK_EVERY, &Interrupt::new(&ask));
        assert_eq!(run, Err(BogieError::Interrupted));
        assert_eq!(stop.calls(), 2);

        // DOPRI5 takes few steps on this smooth problem but puts out 3 CHECK_EVERY samples:
        // it is asked between output samples as well as between steps, and its
        // Interrupted is an error, not the end of a partial trajectory.
        let opts = Dopri5Options::default();
        let stop = StopAt::new(3);
        let ask = || stop.ask();
        let run = dopri5_run_interruptible(
            |_, x| Ok(a * x),
            start(),
            1e-4,
            3 * CHECK_EVERY,
            opts,
            &Interrupt::new(&ask),
        );
        assert_eq!(run, Err(BogieError::Interrupted));
        assert_eq!(stop.calls(), 3);

        let stop = StopAt::new(2);
        let ask = || stop.ask();
        let run = dopri5_switched_interruptible(
            |_, x, _| Ok(a * x),
            |x| [x[0]],
            start(),
            1e-4,
            3 * CHECK_EVERY,
            opts,
            &Interrupt::new(&ask),
        );
        assert_eq!(run, Err(BogieError::Interrupted));
    }

    #[test]
    fn an_interrupt_that_never_says_stop_changes_nothing() {
        let no = || false;
        let keep_going = Interrupt::new(&no);
        let a = oscillator();
        let n = 3 * CHECK_EVERY + 5;
        assert_eq!(
            rk4_run_interruptible(|_, x| Ok(a * x), start(), 1e-3, n, &keep_going),
            rk4_linear_run(&a, start(), 1e-3, n)
        );
        assert_eq!(
            analytic_run_interruptible(&a, start(), 1e-3, n, &keep_going),
            analytic_run(&a, start(), 1e-3, n)
        );
        let opts = Dopri5Options::default();
        assert_eq!(
            dopri5_run_interruptible(|_, x| Ok(a * x), start(), 1e-3, n, opts, &keep_going),
            dopri5::dopri5_run(|_, x| Ok(a * x), start(), 1e-3, n, opts)
        );
    }
}
