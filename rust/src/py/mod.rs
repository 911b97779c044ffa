//! PyO3 bindings: the compiled module `bogie_rs._core`.
//!
//! Thin wrappers only: convert arrays, call the numerics through [`errors::run`] (which
//! releases the GIL and catches panics), convert back. Parameters cross the boundary as a
//! float64 array in the order of `param_table()`; the Python layer builds it.

mod errors;

use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::eigen::critical::stability_analysis as analyse;
use crate::eigen::modes::eigenvector;
use crate::error::{BogieError, Result};
use crate::integrate::{self, State};
use crate::model::{self, Mat4, StateMatrices};
use crate::params::{BogieParams, PARAMS};
use crate::sweep::{check_speed, eigenvalues_over_speed};

fn params_from(array: &PyReadonlyArray1<'_, f64>) -> Result<BogieParams> {
    let values = array.as_slice().map_err(|_| {
        BogieError::argument(
            "params",
            "a non-contiguous array",
            "a contiguous float64 array",
        )
    })?;
    BogieParams::from_slice(values)
}

fn simplified(array: &PyReadonlyArray1<'_, f64>) -> Result<StateMatrices> {
    Ok(model::simplified_state_matrices(&params_from(array)?))
}

fn mat_to_numpy<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &nalgebra::SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// The parameter table: (name, unit, description, allowed values) in canonical order.
#[pyfunction]
fn param_table() -> Vec<(&'static str, &'static str, &'static str, String)> {
    PARAMS
        .iter()
        .map(|s| (s.name, s.unit, s.description, s.constraint.describe()))
        .collect()
}

/// Raises ValueError naming the first invalid parameter.
#[pyfunction]
fn check_params(py: Python<'_>, params: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
    let p = params_from(&params);
    errors::run(py, move || p.map(|_| ()))
}

/// (M, C0, C1, K) of eqs 7-10 for the simplified contact, each (4, 4).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn system_matrices<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
)> {
    let p = params_from(&params);
    let sys = errors::run(py, move || {
        p.map(|p| model::system_matrices(&p, &model::Creep::simplified(&p)))
    })?;
    let conv = |m: &Mat4| mat_to_numpy(py, m);
    Ok((conv(&sys.m), conv(&sys.c0), conv(&sys.c1), conv(&sys.k)))
}

/// The 8 x 8 state matrix A(V) of eq 15.
#[pyfunction]
fn state_matrix<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    v: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let sm = simplified(&params);
    let a = errors::run(py, move || {
        check_speed("V", v)?;
        Ok(sm?.at(v))
    })?;
    Ok(mat_to_numpy(py, &a))
}

/// Eigenvalues at each speed, shape (n, 8), sorted by real part then imaginary part
/// (both descending). Parallel over speeds.
#[pyfunction]
fn eigenvalues<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    speeds: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
    let sm = simplified(&params);
    let speeds: Vec<f64> = speeds.as_array().iter().copied().collect();
    let n = speeds.len();
    let rows = errors::run(py, move || eigenvalues_over_speed(&sm?, &speeds))?;
    let out = Array2::from_shape_fn((n, 8), |(i, j)| rows[i][j]);
    Ok(out.into_pyarray(py))
}

/// A Hopf point as (speed m/s, Re lambda, Im lambda, destabilising).
type HopfTuple = (f64, f64, f64, bool);
/// Hopf points and unstable intervals, as returned to Python.
type AnalysisTuple = (Vec<HopfTuple>, Vec<(f64, f64)>);

/// Exact stability analysis on (0, v_max]: (hopf points, unstable intervals).
#[pyfunction]
fn stability_analysis(
    py: Python<'_>,
    params: PyReadonlyArray1<'_, f64>,
    v_max: f64,
) -> PyResult<AnalysisTuple> {
    let sm = simplified(&params);
    let sa = errors::run(py, move || analyse(&sm?, v_max))?;
    let hopf = sa
        .hopf_points
        .iter()
        .map(|h| (h.speed, h.eigenvalue.re, h.eigenvalue.im, h.destabilising))
        .collect();
    Ok((hopf, sa.intervals))
}

/// The eigenvector of A(V) for the eigenvalue `re + i im`, shape (8,), largest entry 1.
#[pyfunction]
fn mode_shape<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    v: f64,
    re: f64,
    im: f64,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    let sm = simplified(&params);
    let x = errors::run(py, move || {
        check_speed("V", v)?;
        eigenvector(&sm?.at(v), Complex64::new(re, im))
    })?;
    Ok(Array1::from_iter(x.iter().copied()).into_pyarray(py))
}

/// Time response of the linear model on t_k = k dt, k = 0..=n_steps: shape (n_steps+1, 8).
/// `method` is "rk4" or "analytic".
#[pyfunction]
fn simulate_linear<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    v: f64,
    x0: PyReadonlyArray1<'py, f64>,
    dt: f64,
    n_steps: usize,
    method: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let sm = simplified(&params);
    let x0: Vec<f64> = x0.as_array().iter().copied().collect();
    let method = method.to_string();
    let states = errors::run(py, move || {
        check_speed("V", v)?;
        if x0.len() != 8 || x0.iter().any(|x| !x.is_finite()) {
            return Err(BogieError::argument(
                "x0",
                format!("{x0:?}"),
                "8 finite numbers",
            ));
        }
        let a = sm?.at(v);
        let x0 = State::from_column_slice(&x0);
        match method.as_str() {
            "rk4" => integrate::rk4_linear(&a, x0, dt, n_steps),
            "analytic" => integrate::analytic(&a, x0, dt, n_steps),
            other => Err(BogieError::argument(
                "method",
                format!("{other:?}"),
                "\"rk4\" or \"analytic\"",
            )),
        }
    })?;
    let n = states.len();
    let out = Array2::from_shape_fn((n, 8), |(i, j)| states[i][j]);
    Ok(out.into_pyarray(py))
}

/// Panics inside the Rust core on purpose: tests that a panic arrives as InternalError.
#[pyfunction]
fn _force_panic(py: Python<'_>) -> PyResult<()> {
    errors::run(py, || -> Result<()> { panic!("forced panic for testing") })
}

/// The compiled core of bogie_rs.
#[pymodule]
#[pyo3(name = "_core")]
fn core_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_SAMPLES", integrate::MAX_SAMPLES)?;
    m.add_function(wrap_pyfunction!(param_table, m)?)?;
    m.add_function(wrap_pyfunction!(check_params, m)?)?;
    m.add_function(wrap_pyfunction!(system_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(state_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(eigenvalues, m)?)?;
    m.add_function(wrap_pyfunction!(stability_analysis, m)?)?;
    m.add_function(wrap_pyfunction!(mode_shape, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_linear, m)?)?;
    m.add_function(wrap_pyfunction!(_force_panic, m)?)?;
    Ok(())
}
