//! The bindings of time responses ([`crate::simulation`]) and of the contact along them
//! ([`crate::nonlinear::NonlinearModel::contacts`]).

use std::collections::HashMap;

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use super::convert::{contact_law, params_from, ContactSpec};
use super::errors;
use crate::contact::law::{Coefficients, ContactLaw};
use crate::contact::HertzMethod;
use crate::error::{BogieError, Result};
use crate::integrate::dopri5::Dopri5Options;
use crate::integrate::{State, CHECK_EVERY};
use crate::nonlinear::{Contacts, NonlinearModel};
use crate::simulation::{self, Method, Speed};

/// Counters of an adaptive run: (accepted steps, rejected steps, right-hand sides,
/// flange-contact switches located).
type StatsTuple = (usize, usize, usize, usize);

/// What `simulate` returns: states, speeds, stats, status, message.
type SimulateOut<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    StatsTuple,
    i32,
    String,
);

/// The schedule named by `kind` with its `values`.
fn speed_from(kind: &str, values: Vec<f64>) -> Result<Speed> {
    let count = |n: usize, what: &str| {
        if values.len() == n {
            Ok(())
        } else {
            Err(BogieError::argument(
                "speed_values",
                format!("{} values", values.len()),
                &format!("{n} values for speed_kind = \"{kind}\" ({what})"),
            ))
        }
    };
    match kind {
        "constant" => {
            count(1, "[V]")?;
            Ok(Speed::Constant(values[0]))
        }
        "ramp" => {
            count(3, "[v_start, v_end, rate]")?;
            Ok(Speed::Ramp {
                start: values[0],
                end: values[1],
                rate: values[2],
            })
        }
        "samples" => Ok(Speed::Samples(values)),
        other => Err(BogieError::argument(
            "speed_kind",
            format!("{other:?}"),
            "\"constant\", \"ramp\" or \"samples\"",
        )),
    }
}

/// Time response on t_k = k dt, k = 0..=n_steps: (states (m, 8), speeds (m,), stats,
/// status, message).
///
/// `speed_kind`: "constant" (values [V]), "ramp" ([v_start, v_end, rate]) or "samples"
/// (the n_steps + 1 speeds); `contact`: (contact, hertz, creepage, creep_law, k_a, k_s);
/// `method`: "rk4", "dopri5", or "analytic" (linear model only). `stats` is (accepted,
/// rejected, evaluations, events) for dopri5, zeros otherwise. status 0: reached t_end
/// (m = n_steps + 1); -1: the response left the model's range and ends at its last good
/// sample (message: why, and the time). A signal whose handler raises (Ctrl-C:
/// KeyboardInterrupt) ends the run within about 0.1 s with that exception.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    speed_kind: &str,
    speed_values: PyReadonlyArray1<'py, f64>,
    x0: PyReadonlyArray1<'py, f64>,
    dt: f64,
    n_steps: usize,
    method: &str,
    contact: ContactSpec,
    flange_width: f64,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> PyResult<SimulateOut<'py>> {
    let p = params_from(&params);
    let x0: Vec<f64> = x0.as_array().iter().copied().collect();
    let values: Vec<f64> = speed_values.as_array().iter().copied().collect();
    let (method, kind) = (method.to_string(), speed_kind.to_string());
    let response = errors::run_interruptible(py, move |interrupt| {
        let p = p?;
        let law = contact_law(&contact)?;
        let speed = speed_from(&kind, values)?;
        let opts = Dopri5Options {
            rtol,
            atol,
            max_steps,
        };
        let method = Method::parse(&method, opts)?;
        simulation::simulate_interruptible(
            &p,
            &speed,
            &x0,
            dt,
            n_steps,
            method,
            law,
            flange_width,
            interrupt,
        )
    })?;
    let states = response.states;
    let stats = response.stats.map_or((0, 0, 0, 0), |st| {
        (st.accepted, st.rejected, st.evaluations, st.events)
    });
    let (status, message) = match response.stop {
        None => (0, "reached t_end".to_string()),
        Some(stop) => (-1, stop.message),
    };
    let n = states.len();
    let out = Array2::from_shape_fn((n, 8), |(i, j)| states[i][j]);
    Ok((
        out.into_pyarray(py),
        Array1::from(response.speeds).into_pyarray(py),
        stats,
        status,
        message,
    ))
}

/// Per-wheel contact data along a response: a dict of (n, 4) arrays `radius, a, b, f11,
/// f22, f23, U, S` (wheels 1..4) and the (n, 2) flange forces `flange` (N, front, rear).
///
/// For contact "kalker" these are the contacts that drove the run (exact Hertz solution);
/// for "simplified", Kalker's ellipses and forces (with `hertz`) that the same motion
/// would meet, with the run's creepage and creep law. Ctrl-C stops it as it stops
/// `simulate`.
#[pyfunction]
fn contact_history<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    speeds: PyReadonlyArray1<'py, f64>,
    states: PyReadonlyArray2<'py, f64>,
    contact: ContactSpec,
    flange_width: f64,
) -> PyResult<HashMap<&'static str, Bound<'py, PyArray2<f64>>>> {
    let p = params_from(&params);
    let arr = states.as_array();
    let speeds: Vec<f64> = speeds.as_array().iter().copied().collect();
    if arr.ncols() != 8 || arr.nrows() != speeds.len() {
        return Err(errors::to_pyerr(BogieError::argument(
            "states",
            format!("an array of shape {:?}", arr.shape()),
            &format!("shape (n, 8) with n = {} (one row per speed)", speeds.len()),
        )));
    }
    let rows: Vec<State> = arr
        .rows()
        .into_iter()
        .map(|r| State::from_iterator(r.iter().copied()))
        .collect();
    let contacts = errors::run_interruptible(py, move |interrupt| {
        let law = contact_law(&contact)?;
        let hertz = HertzMethod::parse(&contact.1)?;
        let law = ContactLaw {
            coefficients: Coefficients::Kalker(hertz),
            ..law
        };
        let m = NonlinearModel::new(&p?, law, flange_width)?;
        rows.iter()
            .zip(&speeds)
            .enumerate()
            .map(|(k, (x, &v))| {
                if k % CHECK_EVERY == 0 {
                    interrupt.check()?;
                }
                m.contacts(v, x)
            })
            .collect::<Result<Vec<_>>>()
    })?;
    let n = contacts.len();
    let field = |f: &dyn Fn(&Contacts, usize) -> f64| {
        Array2::from_shape_fn((n, 4), |(i, w)| f(&contacts[i], w)).into_pyarray(py)
    };
    let mut out = HashMap::new();
    out.insert("radius", field(&|c, w| c.wheels[w].radius));
    out.insert("a", field(&|c, w| c.wheels[w].a));
    out.insert("b", field(&|c, w| c.wheels[w].b));
    out.insert("f11", field(&|c, w| c.wheels[w].f11));
    out.insert("f22", field(&|c, w| c.wheels[w].f22));
    out.insert("f23", field(&|c, w| c.wheels[w].f23));
    out.insert("U", field(&|c, w| c.wheels[w].u));
    out.insert("S", field(&|c, w| c.wheels[w].s));
    out.insert(
        "flange",
        Array2::from_shape_fn((n, 2), |(i, j)| contacts[i].flange[j]).into_pyarray(py),
    );
    Ok(out)
}

/// Add the bindings to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(contact_history, m)?)
}
