//! PyO3 bindings: the compiled module `bogie_rs._core`.
//!
//! Thin wrappers only: convert arrays, call the numerics through [`errors::run`] (which
//! releases the GIL and catches panics), convert back. Parameters cross the boundary as a
//! float64 array in the order of `param_table()`; the Python layer builds it.

mod convert;
mod errors;
mod flange;
mod hunting;
mod nonlinear_map;
mod orbit;
mod simulation;

use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use std::collections::HashMap;

use crate::contact::law;
use crate::contact::{self, creep_law, hertz, kalker, HertzMethod};
use crate::eigen::modes::eigenvector;
use crate::error::{BogieError, Result};
use crate::hopf::stability_analysis as analyse;
use crate::integrate;
use crate::model::{Mat4, StateMatrices};
use crate::params::check;
use crate::params::{BogieParams, PARAMS};
use crate::sweep::{self as sweeps, eigenvalues_over_speed, ParamGrid};
use convert::{contact_law, params_from, ContactSpec};

/// The split state matrix for the parameters and the contact named from Python.
fn linear_model(array: &PyReadonlyArray1<'_, f64>, contact: &ContactSpec) -> Result<StateMatrices> {
    law::finite_state_matrices_for(&params_from(array)?, contact_law(contact)?)
}

fn mat_to_numpy<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &nalgebra::SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A row of the parameter table: name, unit, description, allowed values in words, and the
/// same domain as numbers (lower, lower inclusive, upper, upper inclusive).
type ParamRow = (
    &'static str,
    &'static str,
    &'static str,
    String,
    f64,
    bool,
    f64,
    bool,
);

/// The parameter table in canonical order.
#[pyfunction]
fn param_table() -> Vec<ParamRow> {
    PARAMS
        .iter()
        .map(|s| {
            let d = s.constraint.domain();
            (
                s.name,
                s.unit,
                s.description,
                s.constraint.describe(),
                d.lower,
                d.lower_inclusive,
                d.upper,
                d.upper_inclusive,
            )
        })
        .collect()
}

/// Raises ValueError naming the first invalid parameter.
#[pyfunction]
fn check_params(py: Python<'_>, params: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
    let p = params_from(&params);
    errors::run(py, move || p.map(|_| ()))
}

/// (M, C0, C1, K) of eqs 7-10, each (4, 4), for the simplified or the linearised Kalker
/// contact, with the creepages read as `contact` says (a [`ContactSpec`]).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn system_matrices<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    contact: ContactSpec,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
)> {
    let p = params_from(&params);
    let law = contact_law(&contact);
    let sys = errors::run(py, move || law::system_matrices_for(&p?, law?))?;
    let conv = |m: &Mat4| mat_to_numpy(py, m);
    Ok((conv(&sys.m), conv(&sys.c0), conv(&sys.c1), conv(&sys.k)))
}

/// The 8 x 8 state matrix A(V) of eq 15.
#[pyfunction]
fn state_matrix<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    v: f64,
    contact: ContactSpec,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let sm = linear_model(&params, &contact);
    let a = errors::run(py, move || {
        check::speed("V", v)?;
        sm?.finite_at(v)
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
    contact: ContactSpec,
) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
    let sm = linear_model(&params, &contact);
    let speeds: Vec<f64> = speeds.as_array().iter().copied().collect();
    let n = speeds.len();
    let rows = errors::run(py, move || eigenvalues_over_speed(&sm?, &speeds))?;
    let out = Array2::from_shape_fn((n, 8), |(i, j)| rows[i][j]);
    Ok(out.into_pyarray(py))
}

/// A Hopf point as (speed m/s, Re lambda, Im lambda, destabilising).
type HopfTuple = (f64, f64, f64, bool);
/// Hopf points, unstable intervals and the index of the critical Hopf point (None when the
/// critical speed is not a Hopf point), as returned to Python.
type AnalysisTuple = (Vec<HopfTuple>, Vec<(f64, f64)>, Option<usize>);

/// Exact stability analysis on (0, v_max]: (hopf points, unstable intervals, index of the
/// critical Hopf point in the first list).
#[pyfunction]
fn stability_analysis(
    py: Python<'_>,
    params: PyReadonlyArray1<'_, f64>,
    v_max: f64,
    contact: ContactSpec,
) -> PyResult<AnalysisTuple> {
    let sm = linear_model(&params, &contact);
    let sa = errors::run(py, move || analyse(&sm?, v_max))?;
    let hopf = sa
        .hopf_points
        .iter()
        .map(|h| (h.speed, h.eigenvalue.re, h.eigenvalue.im, h.destabilising))
        .collect();
    let critical = sa
        .critical_hopf()
        .and_then(|c| sa.hopf_points.iter().position(|h| std::ptr::eq(h, c)));
    Ok((hopf, sa.intervals, critical))
}

/// The critical speed alone (first crossing), m/s: bitwise the start of the first interval
/// of `stability_analysis`.
#[pyfunction]
fn critical_speed(
    py: Python<'_>,
    params: PyReadonlyArray1<'_, f64>,
    v_max: f64,
    contact: ContactSpec,
) -> PyResult<f64> {
    let sm = linear_model(&params, &contact);
    errors::run(py, move || crate::hopf::critical_speed(&sm?, v_max))
}

/// Runs `f` on a rayon pool of `threads` threads (one pool per count, built once and
/// kept), or on the global pool for `None`. The batch sweeps are bitwise independent of the
/// thread count, so this changes the time only.
fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    use std::sync::{Arc, Mutex, OnceLock};
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let Some(n) = threads else {
        return f();
    };
    if n == 0 {
        return Err(BogieError::argument(
            "threads",
            n,
            "an integer >= 1, or None for all cores",
        ));
    }
    let pool = {
        let mut pools = POOLS
            .get_or_init(|| Mutex::new(HashMap::new()))
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        match pools.get(&n) {
            Some(pool) => Arc::clone(pool),
            None => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| BogieError::argument("threads", n, &e.to_string()))?;
                Arc::clone(pools.entry(n).or_insert(Arc::new(pool)))
            }
        }
    };
    pool.install(f)
}

/// Critical speeds of the parameter sets in the rows of an (n, 25) array, in parallel on
/// `threads` threads (`None`: all cores).
#[pyfunction]
#[pyo3(signature = (sets, v_max, contact, threads=None))]
fn critical_speeds<'py>(
    py: Python<'py>,
    sets: numpy::PyReadonlyArray2<'py, f64>,
    v_max: f64,
    contact: ContactSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let arr = sets.as_array();
    let rows: Vec<Vec<f64>> = arr.rows().into_iter().map(|r| r.to_vec()).collect();
    let law = contact_law(&contact);
    let out = errors::run(py, move || {
        let sets: Vec<BogieParams> = rows
            .iter()
            .map(|r| BogieParams::from_slice(r))
            .collect::<Result<_>>()?;
        with_threads(threads, || sweeps::critical_speeds(&sets, v_max, law?))
    })?;
    Ok(Array1::from_vec(out).into_pyarray(py))
}

/// Critical speeds at the flat indices start..stop of a grid (row-major, last axis
/// fastest) built from a base set and axes (parameter index, values), on `threads` threads
/// (`None`: all cores).
#[pyfunction]
#[pyo3(signature = (base, axis_indices, axis_values, start, stop, v_max, contact, threads=None))]
#[allow(clippy::too_many_arguments)]
fn grid_critical_speeds<'py>(
    py: Python<'py>,
    base: PyReadonlyArray1<'py, f64>,
    axis_indices: Vec<usize>,
    axis_values: Vec<PyReadonlyArray1<'py, f64>>,
    start: usize,
    stop: usize,
    v_max: f64,
    contact: ContactSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let base = params_from(&base);
    let values: Vec<Vec<f64>> = axis_values.iter().map(|a| a.as_array().to_vec()).collect();
    let law = contact_law(&contact);
    let out = errors::run(py, move || {
        if axis_indices.len() != values.len() {
            return Err(BogieError::argument(
                "axes",
                "index and value lists of different lengths",
                "one value array per axis",
            ));
        }
        let grid = ParamGrid::new(base?, axis_indices.into_iter().zip(values).collect())?;
        with_threads(threads, || grid.critical_speeds(start, stop, v_max, law?))
    })?;
    Ok(Array1::from_vec(out).into_pyarray(py))
}

/// The eigenvector of A(V) for the eigenvalue `re + i im`, shape (8,), largest entry 1.
#[pyfunction]
fn mode_shape<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    v: f64,
    re: f64,
    im: f64,
    contact: ContactSpec,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    let sm = linear_model(&params, &contact);
    let x = errors::run(py, move || {
        check::speed("V", v)?;
        eigenvector(&sm?.at(v), Complex64::new(re, im))
    })?;
    Ok(Array1::from_iter(x.iter().copied()).into_pyarray(py))
}

/// The sensitivities of the critical Hopf point as returned to Python: (status code,
/// message, V_cr, Re lambda, Im lambda, dV_cr/dp (25), df/dp (25)). The code is "" when
/// the derivatives are defined, else the [`crate::sensitivity::Undefined`] variant in
/// snake case (the numbers are then NaN, V_cr as known).
type SensitivityTuple = (&'static str, String, f64, f64, f64, Vec<f64>, Vec<f64>);

/// dV_cr/dp and df/dp for every parameter at the critical Hopf point, exactly.
#[pyfunction]
fn sensitivities(
    py: Python<'_>,
    params: PyReadonlyArray1<'_, f64>,
    v_max: f64,
    contact: ContactSpec,
) -> PyResult<SensitivityTuple> {
    use crate::sensitivity;
    let p = params_from(&params);
    let law = contact_law(&contact);
    let outcome = errors::run(py, move || sensitivity::sensitivities(&p?, v_max, law?))?;
    let nan = vec![f64::NAN; PARAMS.len()];
    Ok(match outcome {
        Ok(s) => (
            "",
            String::new(),
            s.critical_speed,
            s.eigenvalue.re,
            s.eigenvalue.im,
            s.d_speed.to_vec(),
            s.d_frequency.to_vec(),
        ),
        Err(reason) => {
            let (code, speed) = (reason.code(), reason.speed());
            (
                code,
                reason.to_string(),
                speed,
                f64::NAN,
                f64::NAN,
                nan.clone(),
                nan,
            )
        }
    })
}

/// The Hertz contact patch of one wheel as a dict (a, b, m, n, theta, C11, C22, C23,
/// f11, f22, f23).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn contact_patch(
    py: Python<'_>,
    q: f64,
    wheel_radius: f64,
    rail_head_radius: f64,
    e: f64,
    nu: f64,
    yaw: f64,
    hertz: &str,
) -> PyResult<HashMap<&'static str, f64>> {
    let method = HertzMethod::parse(hertz);
    let c = errors::run(py, move || {
        contact::contact_patch(q, wheel_radius, rail_head_radius, e, nu, yaw, method?)
    })?;
    Ok(HashMap::from([
        ("a", c.a),
        ("b", c.b),
        ("m", c.m),
        ("n", c.n),
        ("theta", c.theta),
        ("C11", c.c11),
        ("C22", c.c22),
        ("C23", c.c23),
        ("f11", c.f11),
        ("f22", c.f22),
        ("f23", c.f23),
    ]))
}

/// Hertz's (m, n) for theta = acos((B - A)/(A + B)) in radians.
#[pyfunction]
fn hertz_mn(py: Python<'_>, theta: f64, hertz: &str) -> PyResult<(f64, f64)> {
    let method = HertzMethod::parse(hertz);
    errors::run(py, move || hertz::mn_at_theta(method?, theta))
}

/// Kalker's (C11, C22, C23) at a/b and nu.
#[pyfunction]
fn kalker_coefficients(py: Python<'_>, a_over_b: f64, nu: f64) -> PyResult<(f64, f64, f64)> {
    let c = errors::run(py, move || kalker::kalker_coefficients(a_over_b, nu))?;
    Ok((c[0], c[1], c[2]))
}

/// (f11, f22, f23) of Kalker's theory at the centred position.
#[pyfunction]
fn linearised_creep(
    py: Python<'_>,
    params: PyReadonlyArray1<'_, f64>,
    hertz: &str,
) -> PyResult<(f64, f64, f64)> {
    let p = params_from(&params);
    let method = HertzMethod::parse(hertz);
    let c = errors::run(py, move || law::linearised_creep(&p?, method?))?;
    Ok((c.f11, c.f22, c.f23))
}

/// The creep forces (Fx, Fy) (N) of one wheel under a saturating law ("linear", "she",
/// "polach"): creepages xi_x, xi_y (-), spin phi (1/m), creep coefficients f11, f22 (N),
/// f23 (N m), contact semi-axes a, b (m), normal load (N), friction, and Polach's
/// reduction factors k_a, k_s.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn saturated_creep(
    py: Python<'_>,
    law: &str,
    xi_x: f64,
    xi_y: f64,
    phi: f64,
    f11: f64,
    f22: f64,
    f23: f64,
    a: f64,
    b: f64,
    normal_load: f64,
    friction: f64,
    k_a: f64,
    k_s: f64,
) -> PyResult<(f64, f64)> {
    let law = creep_law::CreepLaw::parse(law);
    let wheel = creep_law::WheelCreep {
        xi_x,
        xi_y,
        phi,
        f11,
        f22,
        f23,
        a,
        b,
        normal_load,
        friction,
    };
    let [fx, fy] = errors::run(py, move || {
        let law = match law? {
            creep_law::CreepLaw::Polach(_) => {
                creep_law::CreepLaw::Polach(creep_law::PolachOptions::new(k_a, k_s)?)
            }
            other => other,
        };
        creep_law::saturated_creep(law, &wheel)
    })?;
    Ok((fx, fy))
}

/// The Rust kernels in use in this process: "avx2" or "portable" (no AVX2, or the
/// environment variable BOGIE_RS_PORTABLE forcing the portable loops, read once).
#[pyfunction]
fn simd_kernels() -> &'static str {
    crate::linalg::simd_kernels()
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
    flange::register(m)?;
    hunting::register(m)?;
    nonlinear_map::register(m)?;
    simulation::register(m)?;
    orbit::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_SAMPLES", integrate::MAX_SAMPLES)?;
    m.add_function(wrap_pyfunction!(param_table, m)?)?;
    m.add_function(wrap_pyfunction!(check_params, m)?)?;
    m.add_function(wrap_pyfunction!(system_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(state_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(eigenvalues, m)?)?;
    m.add_function(wrap_pyfunction!(stability_analysis, m)?)?;
    m.add_function(wrap_pyfunction!(critical_speed, m)?)?;
    m.add_function(wrap_pyfunction!(critical_speeds, m)?)?;
    m.add_function(wrap_pyfunction!(grid_critical_speeds, m)?)?;
    m.add_function(wrap_pyfunction!(mode_shape, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivities, m)?)?;
    m.add_function(wrap_pyfunction!(contact_patch, m)?)?;
    m.add_function(wrap_pyfunction!(hertz_mn, m)?)?;
    m.add_function(wrap_pyfunction!(kalker_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(linearised_creep, m)?)?;
    m.add_function(wrap_pyfunction!(saturated_creep, m)?)?;
    m.add_function(wrap_pyfunction!(simd_kernels, m)?)?;
    m.add_function(wrap_pyfunction!(_force_panic, m)?)?;
    Ok(())
}
