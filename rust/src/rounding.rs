//! Rounding bounds for the unit tests' floating-point comparisons (test builds only).
//!
//! Every tolerance of the tests follows from a rounding bound: `f64::EPSILON` (2^-52)
//! times the magnitudes involved, times a stated constant for the operation count or a
//! condition number. `gamma(k) = k u / (1 - k u)`, `u = 2^-53`, bounds the relative error
//! of `k` chained roundings: a sum or dot product of `k` terms, relative to the sum of the
//! terms' magnitudes (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed.,
//! section 3.1). The Rust results themselves do not depend on the processor (no fused
//! multiply-add; the AVX2 kernels round as the portable loops), so these bounds are what
//! separates two algorithms, or an algorithm and a closed form.

/// Machine epsilon, 2^-52.
pub(crate) const EPS: f64 = f64::EPSILON;

/// Higham's `gamma_k = k u / (1 - k u)` with the unit roundoff `u = 2^-53`.
pub(crate) fn gamma(k: usize) -> f64 {
    let ku = k as f64 * (EPS / 2.0);
    assert!(ku < 1.0, "gamma({k}) is not defined");
    ku / (1.0 - ku)
}

/// Whether `a` and `b` agree within `gamma(k)` of `terms`, the sum of the magnitudes of
/// the terms either was computed from.
pub(crate) fn within(a: f64, b: f64, k: usize, terms: f64) -> bool {
    (a - b).abs() <= gamma(k) * terms
}
