//! The bindings of periodic orbits ([`crate::orbit`]) and bifurcation diagrams
//! ([`crate::continuation`]).

use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{
    contact_law, continuation_options, orbit_options, params_from, ContactSpec, ContinuationSpec,
    OrbitSpec,
};
use super::errors;
use crate::continuation::fold::{fold_sensitivities, FoldKind};
use crate::continuation::{
    bifurcation_diagram as diagram_of, bifurcation_diagram_with as diagram_with, Diagram, Seed,
};
use crate::error::{BogieError, Result};
use crate::integrate::State;
use crate::nonlinear::NonlinearModel;
use crate::orbit::{periodic_orbit as orbit_of, Orbit};

fn nontrivial(o: &Orbit) -> [Complex64; 7] {
    o.multipliers.others.map(|m| Complex64::new(m.re, m.im))
}

fn trivial(o: &Orbit) -> Complex64 {
    Complex64::new(o.multipliers.trivial.re, o.multipliers.trivial.im)
}

fn orbit_dict<'py>(py: Python<'py>, o: &Orbit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("speed", o.speed)?;
    d.set_item("period", o.period)?;
    d.set_item(
        "state0",
        Array1::from(o.state0().as_slice().to_vec()).into_pyarray(py),
    )?;
    d.set_item("amplitude", Array1::from(o.peaks.to_vec()).into_pyarray(py))?;
    d.set_item(
        "multipliers",
        Array1::from(nontrivial(o).to_vec()).into_pyarray(py),
    )?;
    let t = trivial(o);
    d.set_item(
        "trivial",
        pyo3::types::PyComplex::from_doubles(py, t.re, t.im),
    )?;
    d.set_item("stable", o.multipliers.stable())?;
    d.set_item("steps", o.mesh.len())?;
    d.set_item("mesh", Array1::from(o.mesh.clone()).into_pyarray(py))?;
    d.set_item("iterations", o.iterations)?;
    d.set_item("residual", o.residual)?;
    Ok(d)
}

/// The periodic orbit at speed `v` near the state `guess` of a hunting motion of period
/// about `period` (s): a dict (`speed, period, state0, amplitude` (peak |y_f|, |y_r|,
/// |psi_f|, |psi_r|), `multipliers` (7 nontrivial, by decreasing modulus), `trivial`,
/// `stable, steps, mesh, iterations, residual`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn periodic_orbit<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    contact: ContactSpec,
    flange_width: f64,
    v: f64,
    guess: PyReadonlyArray1<'py, f64>,
    period: f64,
    options: OrbitSpec,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params);
    let guess: Vec<f64> = guess.as_array().iter().copied().collect();
    let opts = orbit_options(&options);
    let orbit = errors::run_interruptible(py, move |interrupt| -> Result<Orbit> {
        let p = p?;
        if guess.len() != 8 {
            return Err(BogieError::argument(
                "guess",
                format!("{} values", guess.len()),
                "8 values [y_f, y_r, psi_f, psi_r, y_f', y_r', psi_f', psi_r']",
            ));
        }
        let model = NonlinearModel::new(&p, contact_law(&contact)?, flange_width)?;
        orbit_of(
            &model,
            v,
            &State::from_column_slice(&guess),
            period,
            opts,
            &|| interrupt.check(),
        )
    })?;
    orbit_dict(py, &orbit)
}

fn diagram_dict<'py>(py: Python<'py>, d: &Diagram) -> PyResult<Bound<'py, PyDict>> {
    let n = d.points.len();
    let out = PyDict::new(py);
    let column = |f: &dyn Fn(&Orbit) -> f64| -> Array1<f64> {
        d.points.iter().map(|p| f(&p.orbit)).collect()
    };
    out.set_item("speed", column(&|o| o.speed).into_pyarray(py))?;
    out.set_item("period", column(&|o| o.period).into_pyarray(py))?;
    out.set_item(
        "state0",
        Array2::from_shape_fn((n, 8), |(i, j)| d.points[i].orbit.state0()[j]).into_pyarray(py),
    )?;
    out.set_item(
        "amplitude",
        Array2::from_shape_fn((n, 4), |(i, j)| d.points[i].orbit.peaks[j]).into_pyarray(py),
    )?;
    out.set_item(
        "multipliers",
        Array2::from_shape_fn((n, 7), |(i, j)| nontrivial(&d.points[i].orbit)[j]).into_pyarray(py),
    )?;
    let triv: Array1<Complex64> = d.points.iter().map(|p| trivial(&p.orbit)).collect();
    out.set_item("trivial", triv.into_pyarray(py))?;
    let stable: Vec<bool> = d
        .points
        .iter()
        .map(|p| p.orbit.multipliers.stable())
        .collect();
    out.set_item("stable", stable)?;
    let branch: Array1<i64> = d.points.iter().map(|p| p.branch as i64).collect();
    out.set_item("branch", branch.into_pyarray(py))?;
    let steps: Array1<i64> = d.points.iter().map(|p| p.orbit.mesh.len() as i64).collect();
    out.set_item("steps", steps.into_pyarray(py))?;
    let special: Vec<(&str, f64, usize, f64, usize)> = d
        .special
        .iter()
        .map(|s| (s.kind.name(), s.speed, s.row, s.amplitude, s.branch))
        .collect();
    out.set_item("special", special)?;
    out.set_item(
        "hopf_speeds",
        Array1::from(d.hopf_speeds.clone()).into_pyarray(py),
    )?;
    out.set_item("linear_speed", d.linear_speed)?;
    let types: Vec<&str> = d
        .branches
        .iter()
        .map(|b| b.hopf_type.map_or("", |t| t.name()))
        .collect();
    out.set_item("hopf_type", types)?;
    let ends: Vec<String> = d.branches.iter().map(|b| b.end.clone()).collect();
    out.set_item("branch_end", ends)?;
    out.set_item("v_range", d.v_range)?;
    match d.nonlinear_critical_speed() {
        Some(s) => out.set_item(
            "nonlinear_speed",
            (s.speed, s.row, s.amplitude, s.frequency),
        )?,
        None => out.set_item("nonlinear_speed", py.None())?,
    }
    Ok(out)
}

/// The bifurcation diagram over `(v_min, v_max)` (m/s): a dict of per-point arrays
/// (`speed, period, state0 (n, 8), amplitude (n, 4), multipliers (n, 7), trivial, stable,
/// branch, steps`), `special` (kind, speed, row, amplitude, branch), `hopf_speeds`,
/// `linear_speed`, `hopf_type` and `branch_end` (one per branch), `v_range` and
/// `nonlinear_speed` ((speed, row, amplitude, frequency) or None). `seeds`: (speed, state,
/// period) of hunting motions from which a branch is followed both ways besides those
/// from the Hopf points (hopf_type "").
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn bifurcation_diagram<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    contact: ContactSpec,
    flange_width: f64,
    v_min: f64,
    v_max: f64,
    options: ContinuationSpec,
    seeds: Vec<(f64, Vec<f64>, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params);
    let opts = continuation_options(&options);
    let diagram = errors::run_interruptible(py, move |interrupt| -> Result<Diagram> {
        let p = p?;
        let model = NonlinearModel::new(&p, contact_law(&contact)?, flange_width)?;
        let mut starts = Vec::with_capacity(seeds.len());
        for (speed, state, period) in seeds {
            if state.len() != 8 {
                return Err(BogieError::argument(
                    "seeds",
                    format!("a state of {} values", state.len()),
                    "8 values a state",
                ));
            }
            starts.push(Seed {
                speed,
                state: State::from_column_slice(&state),
                period,
            });
        }
        diagram_with(&model, (v_min, v_max), &opts, &starts, &|| {
            interrupt.check()
        })
    })?;
    diagram_dict(py, &diagram)
}

/// The derivatives of the nonlinear critical speed of the diagram over `(v_min, v_max)`
/// with respect to every parameter: a dict of `at` ("fold": a smooth fold, "graze": the
/// corner where an orbit grazes a flange, "hopf": the Hopf point itself, the caller's
/// linear sensitivities apply; "none": no stable orbit), `speed` (m/s), `d_speed` (m/s per
/// SI unit, in the order of `param_table()`; NaN where not computed) and `diagram` (the
/// dict of `bifurcation_diagram`).
#[pyfunction]
fn nonlinear_sensitivities<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    contact: ContactSpec,
    flange_width: f64,
    v_min: f64,
    v_max: f64,
    options: ContinuationSpec,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params);
    let opts = continuation_options(&options);
    let (diagram, at, speed, d_speed) = errors::run_interruptible(py, move |interrupt| {
        let p = p?;
        let model = NonlinearModel::new(&p, contact_law(&contact)?, flange_width)?;
        let check = || interrupt.check();
        let d = diagram_of(&model, (v_min, v_max), &opts, &check)?;
        let nan = [f64::NAN; crate::params::N_PARAMS];
        let Some(nl) = d.nonlinear_critical_speed() else {
            return Ok((d, "none", f64::NAN, nan));
        };
        let fold = d.folds.iter().find(|f| f.orbit.speed == nl.speed);
        let Some(fold) = fold else {
            return Ok((d, "hopf", nl.speed, nan));
        };
        let (kind, sens) = fold_sensitivities(&model, &fold.orbit, opts.orbit, &check)?;
        let at = match kind {
            FoldKind::Smooth => "fold",
            FoldKind::Grazing(_) => "graze",
        };
        Ok((d, at, nl.speed, sens))
    })?;
    let out = PyDict::new(py);
    out.set_item("at", at)?;
    out.set_item("speed", speed)?;
    out.set_item("d_speed", Array1::from(d_speed.to_vec()).into_pyarray(py))?;
    out.set_item("diagram", diagram_dict(py, &diagram)?)?;
    Ok(out)
}

/// Registers the functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(periodic_orbit, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation_diagram, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear_sensitivities, m)?)?;
    Ok(())
}
