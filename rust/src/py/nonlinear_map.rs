//! The binding of nonlinear stability maps ([`crate::continuation::grid`]).

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use super::convert::{
    contact_law, continuation_options, params_from, ContactSpec, ContinuationSpec,
};
use super::errors;
use crate::continuation::grid::{nonlinear_map as map_of, MapOptions, MapPoint};
use crate::error::{BogieError, Result};
use crate::sweep::ParamGrid;

/// The four result arrays: V_cr (m/s), V_nl (m/s), the kind code (0 supercritical, 1
/// subcritical, 2 no Hopf point, 3 failed) and the peak |y_f| at V_nl (m).
type MapArrays<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i8>>,
    Bound<'py, PyArray1<f64>>,
);

/// The nonlinear map at the flat indices start..stop of a grid (row-major, last axis
/// fastest) built from a base set and axes (parameter index, values): per point V_cr,
/// V_nl over `(v_factors[0] V_cr, v_factors[1] V_cr)`, the kind code and the amplitude at
/// V_nl, on `threads` worker threads (`None`: all cores), Ctrl-C seen while they compute.
#[pyfunction]
#[pyo3(signature = (
    base, axis_indices, axis_values, start, stop, contact, flange_width, v_max, v_factors,
    options, threads=None
))]
#[allow(clippy::too_many_arguments)]
fn nonlinear_stability_map<'py>(
    py: Python<'py>,
    base: PyReadonlyArray1<'py, f64>,
    axis_indices: Vec<usize>,
    axis_values: Vec<PyReadonlyArray1<'py, f64>>,
    start: usize,
    stop: usize,
    contact: ContactSpec,
    flange_width: f64,
    v_max: f64,
    v_factors: (f64, f64),
    options: ContinuationSpec,
    threads: Option<usize>,
) -> PyResult<MapArrays<'py>> {
    let base = params_from(&base);
    let values: Vec<Vec<f64>> = axis_values.iter().map(|a| a.as_array().to_vec()).collect();
    let continuation = continuation_options(&options);
    let points = errors::run_interruptible(py, move |interrupt| -> Result<Vec<MapPoint>> {
        if axis_indices.len() != values.len() {
            return Err(BogieError::argument(
                "axes",
                "index and value lists of different lengths",
                "one value array per axis",
            ));
        }
        let grid = ParamGrid::new(base?, axis_indices.into_iter().zip(values).collect())?;
        let opts = MapOptions {
            law: contact_law(&contact)?,
            flange_width,
            v_max,
            factors: v_factors,
            continuation,
        };
        let threads = match threads {
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        map_of(&grid, start, stop, &opts, threads, &|| interrupt.check())
    })?;
    let column = |f: &dyn Fn(&MapPoint) -> f64| -> Bound<'py, PyArray1<f64>> {
        points
            .iter()
            .map(f)
            .collect::<Array1<f64>>()
            .into_pyarray(py)
    };
    let codes: Array1<i8> = points.iter().map(|p| p.kind.code()).collect();
    Ok((
        column(&|p| p.linear_speed),
        column(&|p| p.nonlinear_speed),
        codes.into_pyarray(py),
        column(&|p| p.amplitude),
    ))
}

/// Registers the functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(nonlinear_stability_map, m)?)?;
    Ok(())
}
