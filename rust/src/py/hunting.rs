//! The bindings of the nonlinear critical speed by brute force ([`crate::hunting`]): a
//! sweep of constant-speed runs and decelerations, each returned as a dict.

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{contact_law, params_from, ContactSpec};
use super::errors;
use crate::hunting::{self, ConstantRun, Criterion, RampOptions, Setup, SweepOptions};
use crate::integrate::Stop;

/// Puts the runs' fields under `prefix` + speeds, amplitudes, previous, hunting,
/// frequencies.
fn put_runs(d: &Bound<'_, PyDict>, prefix: &str, runs: &[ConstantRun]) -> PyResult<()> {
    let py = d.py();
    let col = |f: fn(&ConstantRun) -> f64| Array1::from_iter(runs.iter().map(f)).into_pyarray(py);
    d.set_item(format!("{prefix}speeds"), col(|r| r.speed))?;
    d.set_item(format!("{prefix}amplitudes"), col(|r| r.amplitude))?;
    d.set_item(format!("{prefix}previous"), col(|r| r.previous))?;
    d.set_item(format!("{prefix}frequencies"), col(|r| r.frequency))?;
    let hunting = Array1::from_iter(runs.iter().map(|r| r.hunting));
    d.set_item(format!("{prefix}hunting"), hunting.into_pyarray(py))
}

/// Puts `left_range` (the speed, NaN if none) and `message` ("" if none).
fn put_left(d: &Bound<'_, PyDict>, left: &Option<(f64, Stop)>) -> PyResult<()> {
    let (v, message) = left
        .as_ref()
        .map_or((f64::NAN, String::new()), |(v, s)| (*v, s.message.clone()));
    d.set_item("left_range", v)?;
    d.set_item("message", message)
}

/// The nonlinear critical speed by a sweep of constant-speed RK4 runs (step dt, s): down
/// from v_high by step (m/s) while hunting, not below v_low, then back up; each run
/// settle + measure s. contact: (contact, hertz, creepage, creep_law, k_a, k_s).
///
/// Returns a dict: speed (V_nl, the lowest speed hunting on the way down, m/s; NaN if
/// none), up_speed (the first speed hunting again on the way up, NaN if none), the (k,)
/// arrays down_speeds, down_amplitudes (peak |y_f| over the last window, m), down_previous
/// (over the window before, m), down_hunting (bool), down_frequencies (Hz) and the same
/// with up_, runs (int), reached_low (bool: still hunting at the lowest speed), left_range
/// (the speed where the state left the model's range, NaN if it did not), message (why,
/// "" if it did not), interrupted (bool), threshold (m) and decay (-) of the criterion.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn hunting_sweep<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    contact: ContactSpec,
    flange_width: f64,
    v_high: f64,
    v_low: f64,
    step: f64,
    settle: f64,
    measure: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params);
    let criterion = Criterion::default();
    let result = errors::run_interruptible(py, move |interrupt| {
        let p = p?;
        let setup = Setup {
            params: &p,
            law: contact_law(&contact)?,
            flange_width,
            dt,
        };
        let options = SweepOptions {
            v_high,
            v_low,
            step,
            settle,
            measure,
            criterion,
        };
        hunting::sweep(&setup, &options, &|| interrupt.check().is_err())
    })?;
    let d = PyDict::new(py);
    d.set_item("speed", result.speed)?;
    d.set_item("up_speed", result.up_speed)?;
    put_runs(&d, "down_", &result.down)?;
    put_runs(&d, "up_", &result.up)?;
    d.set_item("runs", result.runs())?;
    d.set_item("reached_low", result.reached_low)?;
    put_left(&d, &result.left_range)?;
    d.set_item("interrupted", result.interrupted)?;
    d.set_item("threshold", criterion.threshold)?;
    d.set_item("decay", criterion.decay)?;
    Ok(d)
}

/// The nonlinear critical speed by decelerations (RK4, step dt, s): settled at v_start
/// (m/s) for 10 + 2 s, then at rate (m/s^2, < 0), rate / 2, ... towards v_end until two
/// successive speeds agree within tol (m/s) or after max_halvings. contact: (contact,
/// hertz, creepage, creep_law, k_a, k_s).
///
/// Returns a dict: speed (V_nl of the last run, m/s; NaN without a bounded hunting
/// start), extrapolated (Aitken's extrapolation of the last three speeds to rate 0, m/s,
/// NaN if undefined), converged (bool), the (k,) arrays rates (m/s^2), speeds (m/s, NaN
/// where the motion hunted down to v_end), amplitude (peak |y_f| over the last window of
/// hunting, m), frequency (Hz there) and steps (int64, RK4 steps of each run), runs (int),
/// start_speed, start_amplitude (m), start_frequency (Hz), start_hunting (bool) of the
/// settling run (NaN, False if it did not end), left_range (m/s, NaN if the state stayed in
/// the model's range), message ("" if so), interrupted (bool), threshold (m), window (s).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn hunting_ramp<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    contact: ContactSpec,
    flange_width: f64,
    v_start: f64,
    v_end: f64,
    rate: f64,
    tol: f64,
    max_halvings: usize,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params);
    let options = RampOptions {
        rate,
        tol,
        max_halvings,
        ..RampOptions::new(v_start, v_end)
    };
    let result = errors::run_interruptible(py, move |interrupt| {
        let p = p?;
        let setup = Setup {
            params: &p,
            law: contact_law(&contact)?,
            flange_width,
            dt,
        };
        hunting::ramp(&setup, &options, &|| interrupt.check().is_err())
    })?;
    let d = PyDict::new(py);
    let col = |f: fn(&hunting::RampRun) -> f64| {
        Array1::from_iter(result.runs.iter().map(f)).into_pyarray(py)
    };
    d.set_item("speed", result.speed)?;
    d.set_item("extrapolated", result.extrapolated)?;
    d.set_item("converged", result.converged)?;
    d.set_item("rates", col(|r| r.rate))?;
    d.set_item("speeds", col(|r| r.speed))?;
    d.set_item("amplitude", col(|r| r.amplitude))?;
    d.set_item("frequency", col(|r| r.frequency))?;
    let steps = Array1::from_iter(result.runs.iter().map(|r| r.steps as i64));
    d.set_item("steps", steps.into_pyarray(py))?;
    d.set_item("runs", result.runs.len())?;
    let start = result.start.as_ref();
    d.set_item("start_speed", start.map_or(f64::NAN, |s| s.speed))?;
    d.set_item("start_amplitude", start.map_or(f64::NAN, |s| s.amplitude))?;
    d.set_item("start_frequency", start.map_or(f64::NAN, |s| s.frequency))?;
    d.set_item("start_hunting", start.is_some_and(|s| s.hunting))?;
    put_left(&d, &result.left_range)?;
    d.set_item("interrupted", result.interrupted)?;
    d.set_item("threshold", options.criterion.threshold)?;
    d.set_item("window", options.window)?;
    Ok(d)
}

/// Add the bindings to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(hunting_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(hunting_ramp, m)?)
}
