//! The nonlinear critical speed by a sweep of constant-speed runs: down from a hunting
//! start until the hunting dies, then up again until it starts (the hysteresis loop).

use super::criterion::{constant_run, positive, ConstantRun, Criterion, Outcome, Setup};
use crate::error::{BogieError, Result};
use crate::integrate::Stop;
use crate::params::check;

/// The most constant-speed runs one direction of a sweep may take.
pub const MAX_RUNS: usize = 10_000;

/// The speeds and windows of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// The first speed, m/s, where the sweep starts on the hunting motion.
    pub v_high: f64,
    /// The lowest speed the down-sweep may reach, m/s (< `v_high`).
    pub v_low: f64,
    /// The speed step, m/s (default 0.5): the resolution of `V_nl`.
    pub step: f64,
    /// The settling time of each run before its measuring window, s (default 10,
    /// `>= measure`).
    pub settle: f64,
    /// The measuring window, s (default 2: about 12 hunting periods at 6 Hz).
    pub measure: f64,
    /// When a run hunts.
    pub criterion: Criterion,
}

impl SweepOptions {
    /// A sweep from `v_high` down to at most `v_low` (m/s) with the default step,
    /// windows and criterion.
    pub fn new(v_high: f64, v_low: f64) -> Self {
        SweepOptions {
            v_high,
            v_low,
            step: 0.5,
            settle: 10.0,
            measure: 2.0,
            criterion: Criterion::default(),
        }
    }

    /// The number of grid speeds `v_high - k step >= v_low`, checked: every argument
    /// finite and > 0, `v_low < v_high`, `settle >= measure`, at most [`MAX_RUNS`].
    fn grid_size(&self) -> Result<usize> {
        check::speed("v_high", self.v_high)?;
        check::speed("v_low", self.v_low)?;
        if self.v_low >= self.v_high {
            return Err(BogieError::argument(
                "v_low",
                self.v_low,
                &format!("< v_high = {} (m/s)", self.v_high),
            ));
        }
        positive("step", self.step, "m/s")?;
        positive("measure", self.measure, "s")?;
        positive("settle", self.settle, "s")?;
        if self.settle < self.measure {
            return Err(BogieError::argument(
                "settle",
                self.settle,
                &format!(">= measure = {} (s)", self.measure),
            ));
        }
        self.criterion.check()?;
        // The slack absorbs the rounding of the quotient (v_low on the grid is included).
        let count = ((self.v_high - self.v_low) / self.step * (1.0 + 1e-9)).floor() + 1.0;
        if count > MAX_RUNS as f64 {
            return Err(BogieError::argument(
                "step",
                self.step,
                &format!(
                    "large enough for at most {MAX_RUNS} speeds between v_low and v_high (m/s)"
                ),
            ));
        }
        Ok(count as usize)
    }

    /// The `k`-th speed of the grid, m/s.
    fn speed(&self, k: usize) -> f64 {
        self.v_high - k as f64 * self.step
    }
}

/// What a sweep found.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// `V_nl`, m/s: the lowest speed still hunting on the way down (resolution `step`);
    /// NaN when the sweep found no bounded hunting (not hunting at `v_high`, or the state
    /// left the model's range).
    pub speed: f64,
    /// The first speed hunting again on the way up, m/s; NaN if none up to `v_high`.
    pub up_speed: f64,
    /// The runs down from `v_high`, in order.
    pub down: Vec<ConstantRun>,
    /// The runs up from the first speed that stopped hunting, in order.
    pub up: Vec<ConstantRun>,
    /// Still hunting at the lowest grid speed `>= v_low`: `speed` is an upper bound.
    pub reached_low: bool,
    /// The speed (m/s) at which the state left the model's range, and why: no bounded
    /// hunting branch there (e.g. the linear creep law without the flange).
    pub left_range: Option<(f64, Stop)>,
    /// Whether `interrupt` stopped the sweep early (the lists hold the runs done).
    pub interrupted: bool,
}

impl SweepResult {
    /// The number of constant-speed runs.
    pub fn runs(&self) -> usize {
        self.down.len() + self.up.len()
    }
}

/// The nonlinear critical speed by a sweep of constant-speed runs.
///
/// Runs at `v_high`, `v_high - step`, ... (each `settle + measure` s, read by
/// `options.criterion`; the first from [`Setup::perturbed_state`], each next one from the
/// last state of the one before) until one stops hunting or the speed would go below
/// `v_low`; then back up by `step` from that state until a run hunts again or the speed
/// passes `v_high`. `interrupt` is called before every run; when it returns true the
/// sweep returns what it has with [`SweepResult::interrupted`] set.
///
/// Refused: the checks of [`Setup`] (parameters, `flange_width`, `dt`), speeds not finite
/// and > 0, `v_low >= v_high`, `step`, `settle` or `measure` not finite and > 0,
/// `settle < measure`, more than [`MAX_RUNS`] grid speeds, an invalid criterion.
pub fn sweep(
    setup: &Setup,
    options: &SweepOptions,
    interrupt: &dyn Fn() -> bool,
) -> Result<SweepResult> {
    setup.check()?;
    let count = options.grid_size()?;
    let mut out = SweepResult {
        speed: f64::NAN,
        up_speed: f64::NAN,
        down: Vec::new(),
        up: Vec::new(),
        reached_low: false,
        left_range: None,
        interrupted: false,
    };
    let run = |v: f64, x: &_| {
        constant_run(
            setup,
            v,
            x,
            options.settle,
            options.measure,
            &options.criterion,
        )
    };
    let mut x = setup.perturbed_state();
    // Down: the last hunting grid speed is V_nl.
    let mut stopped_at = None;
    for k in 0..count {
        if interrupt() {
            out.interrupted = true;
            return Ok(out);
        }
        let v = options.speed(k);
        match run(v, &x)? {
            Outcome::Left(stop) => {
                out.speed = f64::NAN;
                out.left_range = Some((v, stop));
                return Ok(out);
            }
            Outcome::Done(record, last) => {
                out.down.push(record);
                x = last;
                if !record.hunting {
                    stopped_at = Some(k);
                    break;
                }
                out.speed = v;
            }
        }
    }
    let Some(k_stop) = stopped_at else {
        out.reached_low = true;
        return Ok(out);
    };
    if k_stop == 0 {
        return Ok(out); // not hunting at v_high: no hunting branch to follow
    }
    // Up: from the state that stopped hunting to the first speed that hunts again.
    for k in (0..k_stop).rev() {
        if interrupt() {
            out.interrupted = true;
            return Ok(out);
        }
        let v = options.speed(k);
        match run(v, &x)? {
            Outcome::Left(stop) => {
                out.left_range = Some((v, stop));
                return Ok(out);
            }
            Outcome::Done(record, last) => {
                out.up.push(record);
                x = last;
                if record.hunting {
                    out.up_speed = v;
                    break;
                }
            }
        }
    }
    Ok(out)
}
