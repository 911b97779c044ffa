//! What every binding converts from Python: the parameter array and the contact tuple.

use numpy::PyReadonlyArray1;

use crate::contact::law::ContactLaw;
use crate::continuation::ContinuationOptions;
use crate::error::Result;
use crate::orbit::OrbitOptions;
use crate::params::BogieParams;

/// The parameter set of a float64 array in the order of `param_table()`, checked.
pub(super) fn params_from(array: &PyReadonlyArray1<'_, f64>) -> Result<BogieParams> {
    // Any memory layout is accepted (arrays arriving through pickling may be strided).
    let values: Vec<f64> = array.as_array().iter().copied().collect();
    BogieParams::from_slice(&values)
}

/// The contact of an analysis as Python passes it: `(contact, hertz, creepage, creep_law,
/// k_a, k_s)` (`bogie_rs._checks.contact_spec`).
pub(super) type ContactSpec = (String, String, String, String, f64, f64);

/// The contact law of a [`ContactSpec`] ([`ContactLaw::parse_all`]).
pub(super) fn contact_law(spec: &ContactSpec) -> Result<ContactLaw> {
    let (contact, hertz, creepage, creep_law, k_a, k_s) = spec;
    ContactLaw::parse_all(contact, hertz, creepage, creep_law, *k_a, *k_s)
}

/// How periodic orbits are solved, as Python passes it: `(steps, max_steps, local_tol,
/// segments, tol, max_iterations)` (`bogie_rs._hunting_args.orbit_options`).
pub(super) type OrbitSpec = (usize, usize, f64, usize, f64, usize);

/// The options of a continuation as Python passes them: the [`OrbitSpec`] and
/// `(start_amplitude, ds, ds_min, ds_max, max_points, max_lateral)`
/// (`bogie_rs._hunting_args.continuation_options`).
pub(super) type ContinuationSpec = (OrbitSpec, f64, f64, f64, f64, usize, f64);

/// The [`OrbitOptions`] of an [`OrbitSpec`] (checked where they are used).
pub(super) fn orbit_options(spec: &OrbitSpec) -> OrbitOptions {
    let &(steps, max_steps, local_tol, segments, tol, max_iterations) = spec;
    OrbitOptions {
        steps,
        max_steps,
        local_tol,
        segments,
        tol,
        max_iterations,
    }
}

/// The [`ContinuationOptions`] of a [`ContinuationSpec`].
pub(super) fn continuation_options(spec: &ContinuationSpec) -> ContinuationOptions {
    let (orbit, start_amplitude, ds, ds_min, ds_max, max_points, max_lateral) = spec;
    ContinuationOptions {
        orbit: orbit_options(orbit),
        start_amplitude: *start_amplitude,
        ds: *ds,
        ds_min: *ds_min,
        ds_max: *ds_max,
        max_points: *max_points,
        max_lateral: *max_lateral,
    }
}
