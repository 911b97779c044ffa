//! The hunting criterion of a constant-speed run, the model the runs integrate, and what
//! the runs measure: peaks and zero-crossing frequencies of `y_f`.

use crate::contact::law::ContactLaw;
use crate::error::{BogieError, Result};
use crate::integrate::{State, Stop};
use crate::params::BogieParams;
use crate::simulation::{simulate, Method, Response, Speed};

/// The model of the runs: the parameters, the contact law, the flange smoothing width
/// `flange_width` (m, 0 = the exact dead band) and the RK4 step `dt` (s).
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    /// The parameter set (with the flange stiffness and clearance).
    pub params: &'a BogieParams,
    /// The contact law (coefficients, creepage reading, creep law).
    pub law: ContactLaw,
    /// The flange smoothing width, m.
    pub flange_width: f64,
    /// The fixed RK4 step, s (default 1e-3).
    pub dt: f64,
}

impl Setup<'_> {
    /// Checks the parameters, the flange width and `dt` (finite and > 0).
    pub(super) fn check(&self) -> Result<()> {
        self.params.validate()?;
        crate::nonlinear::check_flange_width(self.flange_width)?;
        positive("dt", self.dt, "s")
    }

    /// The state that starts both methods: the front wheelset displaced laterally by the
    /// flange clearance (1e-3 m if the clearance is 0), everything else at rest.
    pub fn perturbed_state(&self) -> State {
        let mut x = State::zeros();
        let delta = self.params.flange_clearance;
        x[0] = if delta > 0.0 { delta } else { 1e-3 };
        x
    }

    /// The response at `speed` from `x0` over `n` RK4 steps.
    pub(super) fn run(&self, speed: &Speed, x0: &State, n: usize) -> Result<Response> {
        simulate(
            self.params,
            speed,
            x0.as_slice(),
            self.dt,
            n,
            Method::Rk4,
            self.law,
            self.flange_width,
        )
    }

    /// The number of steps of `seconds` (s) at `dt`, at least 1.
    pub(super) fn steps(&self, seconds: f64) -> usize {
        ((seconds / self.dt) * (1.0 + 1e-9)).floor().max(1.0) as usize
    }
}

/// When a constant-speed run counts as hunting (the documentation of [`crate::hunting`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criterion {
    /// The least peak `|y_f|` of the last window, m (default 1e-3).
    pub threshold: f64,
    /// The least ratio of the last window's peak to the previous window's (default 0.99).
    pub decay: f64,
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion {
            threshold: 1e-3,
            decay: 0.99,
        }
    }
}

impl Criterion {
    /// Checks `threshold` (finite, > 0) and `decay` (in (0, 1]).
    pub fn check(&self) -> Result<()> {
        positive("threshold", self.threshold, "m")?;
        if !(self.decay > 0.0 && self.decay <= 1.0) {
            return Err(BogieError::argument("decay", self.decay, "in (0, 1]"));
        }
        Ok(())
    }

    /// Whether a run whose last window peaks at `last` (m) after a window peaking at
    /// `previous` (m) hunts: `last >= threshold` and `last >= decay previous`.
    pub fn hunting(&self, last: f64, previous: f64) -> bool {
        last >= self.threshold && last >= self.decay * previous
    }
}

/// One constant-speed run and what the criterion read from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantRun {
    /// The speed, m/s.
    pub speed: f64,
    /// The peak `|y_f|` over the last window, m.
    pub amplitude: f64,
    /// The peak `|y_f|` over the window before, m.
    pub previous: f64,
    /// Whether the run hunts ([`Criterion::hunting`]).
    pub hunting: bool,
    /// The frequency of `y_f` over the last window from its upward zero crossings, Hz
    /// (NaN with fewer than two crossings).
    pub frequency: f64,
}

/// How a run at constant speed ended.
pub(super) enum Outcome {
    /// The run reached its end: the record and the last state.
    Done(ConstantRun, State),
    /// The state left the model's range.
    Left(Stop),
}

/// A constant-speed run at `v` from `x0` over `settle + measure` s, read by `criterion`
/// over the last `measure` s and the `measure` s before.
pub(super) fn constant_run(
    setup: &Setup,
    v: f64,
    x0: &State,
    settle: f64,
    measure: f64,
    criterion: &Criterion,
) -> Result<Outcome> {
    let window = setup.steps(measure);
    let n = setup.steps(settle) + window;
    let r = setup.run(&Speed::Constant(v), x0, n)?;
    if let Some(stop) = r.stop {
        return Ok(Outcome::Left(stop));
    }
    let ys: Vec<f64> = r.states.iter().map(|x| x[0]).collect();
    let last = &ys[ys.len() - window..];
    // settle >= measure (checked by the callers): the window before lies in the run.
    let before = &ys[ys.len() - 2 * window..ys.len() - window];
    let (amplitude, previous) = (peak(last), peak(before));
    let record = ConstantRun {
        speed: v,
        amplitude,
        previous,
        hunting: criterion.hunting(amplitude, previous),
        frequency: zero_crossing_frequency(last, setup.dt),
    };
    Ok(Outcome::Done(record, r.states[r.states.len() - 1]))
}

/// The largest `|y|` of the samples (0 for none).
pub fn peak(ys: &[f64]) -> f64 {
    ys.iter().fold(0.0, |m, y| m.max(y.abs()))
}

/// The frequency (Hz) of samples `ys` on a grid of step `dt` (s) from their upward zero
/// crossings, located by linear interpolation: `(crossings - 1) / (t_last - t_first)`;
/// NaN with fewer than two crossings.
pub fn zero_crossing_frequency(ys: &[f64], dt: f64) -> f64 {
    let mut times = ys
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(k, w)| (k as f64 + w[0] / (w[0] - w[1])) * dt);
    let Some(first) = times.next() else {
        return f64::NAN;
    };
    let (count, last) = times.fold((0usize, first), |(c, _), t| (c + 1, t));
    if count == 0 {
        f64::NAN
    } else {
        count as f64 / (last - first)
    }
}

/// An error unless `value` is finite and > 0.
pub(super) fn positive(name: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BogieError::argument(
            name,
            value,
            &format!("finite and > 0 ({unit})"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_crossings_give_the_frequency_of_a_sine() {
        let dt = 1e-3;
        let ys: Vec<f64> = (0..5000)
            .map(|k| (2.0 * std::f64::consts::PI * 6.0 * k as f64 * dt - 0.3).sin())
            .collect();
        // Linear interpolation of a sine between samples: error O((omega dt)^2).
        let omega_dt = 2.0 * std::f64::consts::PI * 6.0 * dt;
        assert!((zero_crossing_frequency(&ys, dt) - 6.0).abs() <= 6.0 * omega_dt * omega_dt);
        assert!(zero_crossing_frequency(&[1.0, -1.0, 1.0], dt).is_nan());
    }

    #[test]
    fn the_criterion_needs_the_threshold_and_no_decay() {
        let c = Criterion::default();
        assert!(c.hunting(5e-3, 5e-3));
        assert!(c.hunting(5e-3, 4e-3));
        assert!(!c.hunting(5e-3, 5.1e-3));
        assert!(!c.hunting(0.9e-3, 0.5e-3));
    }
}
