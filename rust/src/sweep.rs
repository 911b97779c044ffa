//! Parallel sweeps over speed.
//!
//! Each item is computed independently of the others and collected in input order, so
//! results are bitwise identical for any number of rayon threads.

use num_complex::Complex64;
use rayon::prelude::*;

use crate::eigen::eigenvalues8;
use crate::error::{BogieError, Result};
use crate::model::StateMatrices;

/// Checks that a speed is finite and > 0 (m/s).
pub fn check_speed(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(BogieError::argument(name, v, "finite and > 0 (m/s)"))
    }
}

/// The 8 eigenvalues of `A(V)` (sorted, see [`crate::eigen::sort_eigenvalues`]) at every
/// speed, in parallel.
pub fn eigenvalues_over_speed(sm: &StateMatrices, speeds: &[f64]) -> Result<Vec<[Complex64; 8]>> {
    for &v in speeds {
        check_speed("V", v)?;
    }
    speeds
        .par_iter()
        .map(|&v| eigenvalues8(&sm.at(v)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::simplified_state_matrices;
    use crate::params::BogieParams;

    #[test]
    fn sweep_equals_pointwise_and_is_thread_count_independent() {
        let sm = simplified_state_matrices(&BogieParams::default());
        let speeds: Vec<f64> = (1..200).map(|k| k as f64 * 1.5).collect();
        let par = eigenvalues_over_speed(&sm, &speeds).unwrap();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let serial = one.install(|| eigenvalues_over_speed(&sm, &speeds).unwrap());
        assert_eq!(par, serial);
        for (v, ev) in speeds.iter().zip(&par) {
            assert_eq!(*ev, eigenvalues8(&sm.at(*v)).unwrap());
        }
        assert!(eigenvalues_over_speed(&sm, &[1.0, -1.0]).is_err());
        assert!(eigenvalues_over_speed(&sm, &[f64::NAN]).is_err());
    }
}
