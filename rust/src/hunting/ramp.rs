//! The nonlinear critical speed by a deceleration: from the hunting motion at `v_start`
//! the speed falls at a constant rate until the motion stops hunting; the rate is halved
//! until two successive speeds agree.

use super::criterion::{
    constant_run, peak, positive, zero_crossing_frequency, ConstantRun, Criterion, Outcome, Setup,
};
use crate::error::{BogieError, Result};
use crate::integrate::{State, Stop};
use crate::params::check;
use crate::simulation::Speed;

/// The most halvings of the rate (2^-30 of the first rate).
pub const MAX_HALVINGS: usize = 30;

/// The length of one piece of a ramp's response, s: the response is integrated piece by
/// piece so that a run ends soon after the hunting does and holds little memory.
const PIECE: f64 = 10.0;

/// The speeds, the rates and the windows of the ramp method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampOptions {
    /// The speed of the hunting start, m/s.
    pub v_start: f64,
    /// The speed the deceleration ends at and holds, m/s (< `v_start`).
    pub v_end: f64,
    /// The first rate, m/s^2 (< 0; default -5/3.6, 5 km/h per second).
    pub rate: f64,
    /// Two successive speeds within `tol` (m/s, default 0.1) end the halvings.
    pub tol: f64,
    /// The most halvings of the rate (default 8, at most [`MAX_HALVINGS`]).
    pub max_halvings: usize,
    /// The settling time at `v_start` before the first window, s (default 10, `>= window`).
    pub settle: f64,
    /// The window, s (default 2): of the start's criterion, and the time `|y_f|` must stay
    /// below the threshold for the hunting to count as over.
    pub window: f64,
    /// The threshold of the envelope and the criterion of the start.
    pub criterion: Criterion,
}

impl RampOptions {
    /// A ramp from `v_start` down to `v_end` (m/s) with the default rate, tolerance,
    /// halvings, windows and criterion.
    pub fn new(v_start: f64, v_end: f64) -> Self {
        RampOptions {
            v_start,
            v_end,
            rate: -5.0 / 3.6,
            tol: 0.1,
            max_halvings: 8,
            settle: 10.0,
            window: 2.0,
            criterion: Criterion::default(),
        }
    }

    fn check(&self) -> Result<()> {
        check::speed("v_start", self.v_start)?;
        check::speed("v_end", self.v_end)?;
        if self.v_end >= self.v_start {
            return Err(BogieError::argument(
                "v_end",
                self.v_end,
                &format!("< v_start = {} (m/s)", self.v_start),
            ));
        }
        if !(self.rate.is_finite() && self.rate < 0.0) {
            return Err(BogieError::argument(
                "rate",
                self.rate,
                "finite and < 0 (m/s^2, a deceleration)",
            ));
        }
        positive("tol", self.tol, "m/s")?;
        if self.max_halvings > MAX_HALVINGS {
            return Err(BogieError::argument(
                "max_halvings",
                self.max_halvings,
                &format!("<= {MAX_HALVINGS}"),
            ));
        }
        positive("window", self.window, "s")?;
        positive("settle", self.settle, "s")?;
        if self.settle < self.window {
            return Err(BogieError::argument(
                "settle",
                self.settle,
                &format!(">= window = {} (s)", self.window),
            ));
        }
        self.criterion.check()
    }
}

/// One deceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampRun {
    /// The rate, m/s^2.
    pub rate: f64,
    /// The speed at the last sample with `|y_f| >= threshold`, m/s; NaN if the motion
    /// still hunted when the speed reached `v_end`.
    pub speed: f64,
    /// The peak `|y_f|` over the window that ends at that sample, m.
    pub amplitude: f64,
    /// The frequency of `y_f` over that window from its upward zero crossings, Hz.
    pub frequency: f64,
    /// The RK4 steps of the run.
    pub steps: usize,
}

/// What the ramp method found.
#[derive(Debug, Clone, PartialEq)]
pub struct RampResult {
    /// `V_nl`, m/s: the speed of the last run once two successive runs agree within `tol`
    /// (or after `max_halvings`, see `converged`); NaN without a bounded hunting start.
    pub speed: f64,
    /// The settling run at `v_start` from [`Setup::perturbed_state`] (None if it left the
    /// model's range or was interrupted before).
    pub start: Option<ConstantRun>,
    /// One run per rate, the rate halved each time.
    pub runs: Vec<RampRun>,
    /// Whether the last two runs agree within `tol`.
    pub converged: bool,
    /// Aitken's delta-squared extrapolation of the last three speeds to the rate 0, m/s
    /// (NaN with fewer than three finite speeds or differences not shrinking): the speeds
    /// approach `V_nl` from below, their differences shrinking by about `2^-1/2` a halving
    /// on the default bogie, and the extrapolation removes most of the remaining lag.
    pub extrapolated: f64,
    /// The speed (m/s) at which the state left the model's range, and why: no bounded
    /// hunting branch (e.g. the linear creep law without the flange).
    pub left_range: Option<(f64, Stop)>,
    /// Whether `interrupt` stopped the halvings early (the lists hold the runs done).
    pub interrupted: bool,
}

/// How one deceleration ended.
enum Ramped {
    Done(RampRun),
    Left(f64, Stop),
    Interrupted,
}

/// The deceleration at `rate` from `x0` at `v_start`: integrated piece by piece until
/// `|y_f|` has stayed below the threshold for a whole window, or the speed has been held
/// at `v_end` for a window; `interrupt` is called before every piece.
fn decelerate(
    setup: &Setup,
    o: &RampOptions,
    rate: f64,
    x0: &State,
    interrupt: &dyn Fn() -> bool,
) -> Result<Ramped> {
    let schedule = Speed::Ramp {
        start: o.v_start,
        end: o.v_end,
        rate,
    };
    let dt = setup.dt;
    let window = setup.steps(o.window);
    let total = setup.steps((o.v_end - o.v_start) / rate) + window;
    let piece = setup.steps(PIECE).max(window);
    let mut ys = vec![x0[0]];
    let mut x = *x0;
    let mut last_above = (x0[0].abs() >= o.criterion.threshold).then_some(0);
    let mut k0 = 0;
    while k0 < total {
        if interrupt() {
            return Ok(Ramped::Interrupted);
        }
        let n = piece.min(total - k0);
        let v0 = schedule.at(k0 as f64 * dt, dt);
        let speed = Speed::Ramp {
            start: v0,
            end: o.v_end,
            rate,
        };
        let r = setup.run(&speed, &x, n)?;
        if let Some(stop) = r.stop {
            let k = k0 + r.states.len() - 1;
            return Ok(Ramped::Left(schedule.at(k as f64 * dt, dt), stop));
        }
        for (i, s) in r.states.iter().enumerate().skip(1) {
            if s[0].abs() >= o.criterion.threshold {
                last_above = Some(k0 + i);
            }
            ys.push(s[0]);
        }
        x = r.states[r.states.len() - 1];
        k0 += n;
        if k0 - last_above.unwrap_or(0) >= window {
            break;
        }
    }
    let k = last_above.unwrap_or(0);
    let v = schedule.at(k as f64 * dt, dt);
    let hunted_to_end = k0 - k < window || v <= o.v_end;
    let recent = &ys[k.saturating_sub(window)..=k];
    Ok(Ramped::Done(RampRun {
        rate,
        speed: if hunted_to_end { f64::NAN } else { v },
        amplitude: peak(recent),
        frequency: zero_crossing_frequency(recent, dt),
        steps: k0,
    }))
}

/// The nonlinear critical speed by decelerations.
///
/// Settles at `v_start` for `settle + window` s from [`Setup::perturbed_state`] (read by
/// the criterion: if that run does not hunt there is no hunting start and the speed is
/// NaN); then decelerates from the settled state with [`Speed::Ramp`] at `rate`,
/// `rate / 2`, ... The speed of a run is `V(t*)`, where `t*` is the time of the last sample
/// with `|y_f| >= threshold` followed by a whole window below it (the envelope of `|y_f|`
/// falls below the threshold for good). The halvings stop when two successive speeds
/// agree within `tol`, after `max_halvings`, or when `interrupt` (called before every run
/// and every 10 s piece of a run) returns true; an interrupted run is left out.
///
/// Refused: the checks of [`Setup`], speeds not finite and > 0, `v_end >= v_start`,
/// `rate` not finite and < 0, `tol`, `settle`, `window` not finite and > 0,
/// `settle < window`, `max_halvings > MAX_HALVINGS`, an invalid criterion.
pub fn ramp(
    setup: &Setup,
    options: &RampOptions,
    interrupt: &dyn Fn() -> bool,
) -> Result<RampResult> {
    setup.check()?;
    options.check()?;
    let mut out = RampResult {
        speed: f64::NAN,
        start: None,
        runs: Vec::new(),
        converged: false,
        extrapolated: f64::NAN,
        left_range: None,
        interrupted: false,
    };
    if interrupt() {
        out.interrupted = true;
        return Ok(out);
    }
    let x0 = match constant_run(
        setup,
        options.v_start,
        &setup.perturbed_state(),
        options.settle,
        options.window,
        &options.criterion,
    )? {
        Outcome::Left(stop) => {
            out.left_range = Some((options.v_start, stop));
            return Ok(out);
        }
        Outcome::Done(record, last) => {
            out.start = Some(record);
            if !record.hunting {
                return Ok(out);
            }
            last
        }
    };
    for h in 0..=options.max_halvings {
        let rate = options.rate / f64::powi(2.0, h as i32);
        match decelerate(setup, options, rate, &x0, interrupt)? {
            Ramped::Interrupted => {
                out.interrupted = true;
                return Ok(out);
            }
            Ramped::Left(v, stop) => {
                out.speed = f64::NAN;
                out.left_range = Some((v, stop));
                return Ok(out);
            }
            Ramped::Done(run) => {
                let previous = out.runs.last().map_or(f64::NAN, |r| r.speed);
                out.runs.push(run);
                out.speed = run.speed;
                out.extrapolated = aitken(&out.runs);
                if (run.speed - previous).abs() <= options.tol {
                    out.converged = true;
                    break;
                }
            }
        }
    }
    Ok(out)
}

/// Aitken's delta-squared extrapolation `v2 - d2^2 / (d2 - d1)` of the last three speeds
/// (`d1 = v1 - v0`, `d2 = v2 - v1`), m/s; NaN unless all three are finite and the
/// differences shrink without changing sign (`0 < d2 / d1 < 1`).
fn aitken(runs: &[RampRun]) -> f64 {
    let [.., a, b, c] = runs else {
        return f64::NAN;
    };
    let (d1, d2) = (b.speed - a.speed, c.speed - b.speed);
    let q = d2 / d1;
    if q.is_finite() && q > 0.0 && q < 1.0 {
        c.speed - d2 * d2 / (d2 - d1)
    } else {
        f64::NAN
    }
}
