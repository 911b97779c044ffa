//! Exact Hopf points, stability intervals and the critical speed.
//!
//! With `u = 1/V` the state matrix is affine, `A = A0 + u A1`, so stability can only change
//! where an eigenvalue pair `lambda_i + lambda_j = 0` sits on the imaginary axis (Hopf
//! points; docs/model.md, "Critical speed"). Those speeds are the real roots of
//! `det(2A (.) I) = 0`, where `2A (.) I` is the bialternate product (Guckenheimer, Myers &
//! Sturmfels 1997), whose eigenvalues are the sums `lambda_i + lambda_j, i < j`. Because the
//! bialternate product is linear in `A`, `V L(A(V)) = V L0 + L1` is a 28 x 28 matrix pencil
//! in `V`; its finite real eigenvalues contain every Hopf speed, with no speed grid.
//!
//! For the second-order structure of the bogie this pencil reduces exactly to a 16 x 16
//! one ([`reduced_hopf_pencil`]), solved as one ordinary eigenproblem: shift-free through
//! the block-diagonal creep part `F1` when that is accurate enough, else after a shift; the
//! 28 x 28 form ([`bialternate_candidates`]: with `B = L(A(V0))` invertible and `nu` an
//! eigenvalue of `B^-1 L0`, the roots are `V = V0 (1 - 1/nu)`) is the fallback when the
//! stiffness matrix is singular. Candidates also include neutral saddles (`lambda, -lambda`
//! real) and pairs off the imaginary axis, which the polish sorts out.
//!
//! Polishing a candidate (`Scan::boundary`) tries, in order:
//! 1. the fast path (module `eigen::hopf_newton`): Newton's method on the 4 x 4 quadratic problem
//!    `det(K - omega^2 I + i omega C(u)) = 0` in `(u, omega)`, started from the candidate and
//!    the frequency read from the 16 x 16 pencil's kernel. One 4 x 4 complex inverse per
//!    step. It declines (returns nothing) whenever it is not certain: the kernel has no
//!    Hopf structure (neutral saddle, pair off the axis), `K` is singular, Newton does not
//!    settle within `1e-6` of the candidate inside its window, or the crossing is nearly
//!    tangential;
//! 2. the 8 x 8 path (`polish_hopf`): is there an eigenvalue on the axis at the candidate
//!    speed? If so, Newton's method on the tracked eigenvalue with the exact derivative
//!    from right and left eigenvectors, and Brent's method on its real part when Newton is
//!    not decisive (which also recognises touches: no sign change);
//! 3. otherwise the sign change of the spectral abscissa between the neighbouring samples
//!    (Brent), or the raw candidate.
//!
//! Each Hopf speed comes out to rounding. Stability between consecutive candidates is
//! constant; it is read from the spectral abscissa at one point of each segment, or follows
//! from a transversal destabilising crossing out of a stable segment. The first segment is
//! stable without sampling when the `V -> 0` limit decides it (`stable_at_low_speed`) and
//! the pencil has no root below the low-speed floor. The full analysis and
//! the first-crossing search run the same steps on the same candidates, so they agree
//! bitwise.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::eigen::hopf_newton;
use crate::eigen::hqr::EliminationForm;
use crate::eigen::modes::eigenvector;
use crate::eigen::{eigenvalues, eigenvalues8};
use crate::error::{BogieError, Result};
use crate::model::{Mat4, Mat8, StateMatrices};
use crate::roots::brent;

/// A speed where a complex pair of eigenvalues crosses the imaginary axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopfPoint {
    /// Speed, m/s.
    pub speed: f64,
    /// The crossing eigenvalue (imaginary part > 0) at that speed, 1/s.
    pub eigenvalue: Complex64,
    /// True if the pair moves into the right half-plane as the speed increases.
    pub destabilising: bool,
}

impl HopfPoint {
    /// The frequency of the crossing mode, Hz.
    pub fn frequency(&self) -> f64 {
        self.eigenvalue.im / (2.0 * std::f64::consts::PI)
    }
}

/// All stability information on the speed range `(0, v_max]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityAnalysis {
    /// The upper end of the range searched, m/s.
    pub v_max: f64,
    /// Every Hopf crossing in `(0, v_max]`, by increasing speed (any mode, also while another
    /// mode is already unstable).
    pub hopf_points: Vec<HopfPoint>,
    /// The speed intervals `(start, end)` in which some eigenvalue has a positive real part,
    /// by increasing speed; `start = 0` if unstable at arbitrarily low speed, `end = v_max` if
    /// still unstable at `v_max`. An interval of zero length (`start == end`) is a touch: a
    /// destabilising Hopf crossing to rounding with a clearly stable segment after it (a
    /// tangency, or a window too narrow to resolve); the critical speed is then `start`.
    pub intervals: Vec<(f64, f64)>,
}

impl StabilityAnalysis {
    /// The critical speed (docs/model.md, "Critical speed"): the start of the first unstable
    /// interval; 0 if unstable at arbitrarily low speed, infinity if stable up to `v_max`. m/s.
    pub fn critical_speed(&self) -> f64 {
        self.intervals.first().map_or(f64::INFINITY, |iv| iv.0)
    }

    /// The Hopf point at the critical speed, if the critical speed is one (finite, > 0).
    pub fn critical_hopf(&self) -> Option<&HopfPoint> {
        let vcr = self.critical_speed();
        self.hopf_points.iter().find(|h| h.speed == vcr)
    }
}

/// The bialternate product `2A (.) I` of an n x n matrix: n(n-1)/2 square, with
/// eigenvalues `lambda_i + lambda_j` (i < j).
///
/// On the basis `e_p ^ e_q` (p > q), `(A (x) I + I (x) A)` acting on `e_r ^ e_s` has the
/// coefficient `d_sq a_pr - d_sp a_qr + d_rp a_qs - d_rq a_ps` on `e_p ^ e_q`.
pub fn bialternate_sum(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let pairs: Vec<(usize, usize)> = (0..n).flat_map(|p| (0..p).map(move |q| (p, q))).collect();
    let m = pairs.len();
    DMatrix::from_fn(m, m, |row, col| {
        let (p, q) = pairs[row];
        let (r, s) = pairs[col];
        let mut v = 0.0;
        if s == q {
            v += a[(p, r)];
        }
        if s == p {
            v -= a[(q, r)];
        }
        if r == p {
            v += a[(q, s)];
        }
        if r == q {
            v -= a[(p, s)];
        }
        v
    })
}

fn to_dmatrix(m: &Mat8) -> DMatrix<f64> {
    DMatrix::from_iterator(8, 8, m.iter().copied())
}

/// The spectral abscissa (largest real part of the eigenvalues) of `A(V)`, 1/s.
pub fn max_real_part(sm: &StateMatrices, v: f64) -> Result<f64> {
    Ok(eigenvalues8(&sm.at(v))?[0].re)
}

/// Shifts tried for the pencil: fractions of `v_max`, chosen to be unlikely Hopf speeds.
const SHIFT_FRACTIONS: [f64; 6] = [
    0.5,
    0.6180339887,
    0.3819660113,
    0.7548776662,
    0.2679491924,
    0.9,
];

/// Whether LU pivots span less than `1 / rel` (false for NaN): the matrix is regular enough.
///
/// Only meaningful on an equilibrated matrix ([`equilibrate`]): a regular matrix with rows
/// of very different sizes (a wheelset mass of 1e-9 kg scales its rows of `M^-1 K` by 1e12)
/// has pivots spread as widely as its rows.
fn pivots_regular(min: f64, max: f64, rel: f64) -> bool {
    min.partial_cmp(&(rel * max)) == Some(std::cmp::Ordering::Greater)
}

/// The power of two nearest to `1 / m` on a log scale (1 for a zero or non-finite `m`): an
/// exact scale, `2^-round(log2 m)`.
///
/// Read off the bits of `m` (exponent, plus one if the mantissa is at least sqrt(2)): the
/// logarithm and the power cost more than the rest of the equilibration.
fn inverse_power_of_two(m: f64) -> f64 {
    if !(m > 0.0 && m.is_finite()) {
        return 1.0;
    }
    let bits = m.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        return (-m.log2().round()).exp2(); // subnormal
    }
    let mantissa = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    let e = biased - 1023 + i32::from(mantissa >= std::f64::consts::SQRT_2);
    if (-1022..=1023).contains(&-e) {
        f64::from_bits(((1023 - e) as u64) << 52)
    } else {
        f64::from(-e).exp2()
    }
}

/// The largest `|x|` of `xs` (0 if empty; NaNs ignored, as by `f64::max`), in four
/// independent running maxima: `max` is exact, so the order does not change the result, and
/// the four chains keep the processor busy where one would wait on each comparison.
#[inline(always)]
fn abs_max(xs: &[f64]) -> f64 {
    let mut m = [0.0_f64; 4];
    let chunks = xs.chunks_exact(4);
    let tail = chunks.remainder();
    for c in chunks {
        for (mj, x) in m.iter_mut().zip(c) {
            *mj = mj.max(x.abs());
        }
    }
    for (mj, x) in m.iter_mut().zip(tail) {
        *mj = mj.max(x.abs());
    }
    m[0].max(m[1]).max(m[2].max(m[3]))
}

/// Equilibrates the row-major `n x n` system `A X = B` in place: `A <- Dr A Dc`,
/// `B <- Dr B Dc`, with `Dr` scaling every row of `A` to a largest entry near 1 and then
/// `Dc` every column (powers of two, so no rounding). The solution becomes
/// `Dc^-1 X Dc`, similar to `X`: the same eigenvalues. Returns `Dc` (the first `n`
/// entries).
fn equilibrate(a: &mut [f64], b: &mut [f64], n: usize) -> [f64; 32] {
    #[cfg(target_arch = "x86_64")]
    if crate::eigen::lanes4::available() {
        // SAFETY: the processor supports AVX2, checked just above.
        return unsafe { equilibrate_avx2(a, b, n) };
    }
    equilibrate_portable(a, b, n)
}

/// [`equilibrate`] compiled with AVX2 (the same operations: scalings by powers of two and
/// maxima, exact in any register width).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn equilibrate_avx2(a: &mut [f64], b: &mut [f64], n: usize) -> [f64; 32] {
    equilibrate_portable(a, b, n)
}

#[inline(always)]
fn equilibrate_portable(a: &mut [f64], b: &mut [f64], n: usize) -> [f64; 32] {
    for r in 0..n {
        let f = inverse_power_of_two(abs_max(&a[r * n..(r + 1) * n]));
        a[r * n..(r + 1) * n].iter_mut().for_each(|x| *x *= f);
        b[r * n..(r + 1) * n].iter_mut().for_each(|x| *x *= f);
    }
    // Column maxima and scales row by row (contiguous), the same values as column by column.
    assert!(n <= 32, "equilibrate: n <= 32");
    let mut scales = [0.0_f64; 32];
    let f = &mut scales[..n];
    for row in a.chunks_exact(n) {
        for (m, x) in f.iter_mut().zip(row) {
            *m = m.max(x.abs());
        }
    }
    f.iter_mut().for_each(|m| *m = inverse_power_of_two(*m));
    for (ra, rb) in a.chunks_exact_mut(n).zip(b.chunks_exact_mut(n)) {
        for ((x, y), s) in ra.iter_mut().zip(rb.iter_mut()).zip(f.iter()) {
            *x *= s;
            *y *= s;
        }
    }
    scales
}

/// The 16 x 16 Hopf pencil of the second-order structure: `(F0 + u F1) z = 0`, `u = 1/V`.
///
/// With `A = [[0, I], [-K, -C(u)]]` (`K = M^-1 K`, `C = M^-1 (C0 + u C1)`), a matrix
/// `X = [[P, R], [-R^T, S]]` in the kernel of the bialternate operator `X -> A X + X A^T`
/// (restricted to antisymmetric X) has `R` symmetric, `S = P K^T + R C^T`, and, eliminating
/// `P` through `K` (invertible), satisfies
///
/// - `K S - S K^T - K R C^T - C R K^T = 0` (symmetric: 10 equations),
/// - `R K^T - K R - C S - S C^T = 0` (antisymmetric: 6 equations),
///
/// in the 16 unknowns of `R` (symmetric) and `S` (antisymmetric). Both are affine in `u`,
/// so `det(F0 + u F1)` has degree <= 16: the 28 x 28 bialternate pencil's six roots at
/// `V = 0` and the rest of its structure are removed, and its real roots are the same.
/// Returns `None` when `K` is (numerically) singular; the caller then uses the 28 x 28 form.
pub fn reduced_hopf_pencil(sm: &StateMatrices) -> Option<([f64; 256], [f64; 256])> {
    let (k, c0, c1) = sm.blocks();
    // Regularity of K judged on its rows equilibrated (M^-1 scales them by the masses).
    let mut k_eq = k;
    for r in 0..4 {
        let f = inverse_power_of_two(k_eq.row(r).amax());
        k_eq.row_mut(r).scale_mut(f);
    }
    let piv = k_eq.lu().u().diagonal().map(f64::abs);
    if !pivots_regular(piv.min(), piv.max(), 1e-10) {
        return None;
    }
    let (mut f0, mut f1) = ([0.0; 256], [0.0; 256]);
    hopf_pencil_part(&k, &c0, true, &mut f0);
    hopf_pencil_part(&k, &c1, false, &mut f1);
    Some((f0, f1))
}

/// One matrix of the 16 x 16 Hopf pencil ([`reduced_hopf_pencil`]), row-major into `out`:
/// the part linear in the damping `c` and, if `with_k`, the part with `K` alone. So
/// `F0 = part(K, C0, true)`, `F1 = part(K, C1, false)`, and `F0 + u F1` is (to rounding)
/// `part(K, C0 + u C1, true)`.
///
/// Rows are the equations (10 symmetric entries (p <= q), then 6 antisymmetric ones
/// (p < q)); columns the unknowns in the same order (R, then S). The basis matrices are
/// R = e_i e_j^T + e_j e_i^T (one term if i = j) and S = e_i e_j^T - e_j e_i^T, so every
/// product is a sum of outer products and each entry has a closed form.
pub(crate) fn hopf_pencil_part(k: &Mat4, c: &Mat4, with_k: bool, out: &mut [f64; 256]) {
    let kk: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| k[(i, j)]));
    let cc: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| c[(i, j)]));
    out.fill(0.0);
    // `(m e_a)_b`-type terms: `at(m, x, y)` is m[x][y]; delta terms are written as branches.
    for (row, &(p, q)) in SYM.iter().enumerate() {
        let line = &mut out[row * 16..row * 16 + 16];
        // R columns: -(K R C^T + C R K^T).
        for (col, &(i, j)) in SYM.iter().enumerate() {
            let mut v = kk[p][i] * cc[q][j] + cc[p][i] * kk[q][j];
            if i != j {
                v += kk[p][j] * cc[q][i] + cc[p][j] * kk[q][i];
            }
            line[col] = -v;
        }
        // S columns: K S - S K^T.
        if with_k {
            for (col, &(i, j)) in ANTI.iter().enumerate() {
                let (mut ms, mut smt) = (0.0, 0.0);
                if q == j {
                    ms += kk[p][i];
                }
                if q == i {
                    ms -= kk[p][j];
                }
                if p == i {
                    smt += kk[q][j];
                }
                if p == j {
                    smt -= kk[q][i];
                }
                line[10 + col] = ms - smt;
            }
        }
    }
    for (row, &(p, q)) in ANTI.iter().enumerate() {
        let line = &mut out[(10 + row) * 16..(10 + row) * 16 + 16];
        // R columns: R K^T - K R.
        if with_k {
            for (col, &(i, j)) in SYM.iter().enumerate() {
                let (mut rkt, mut kr) = (0.0, 0.0);
                if p == i {
                    rkt += kk[q][j];
                }
                if q == j {
                    kr += kk[p][i];
                }
                if i != j {
                    if p == j {
                        rkt += kk[q][i];
                    }
                    if q == i {
                        kr += kk[p][j];
                    }
                }
                line[col] = rkt - kr;
            }
        }
        // S columns: -(C S + S C^T).
        for (col, &(i, j)) in ANTI.iter().enumerate() {
            let (mut ms, mut smt) = (0.0, 0.0);
            if q == j {
                ms += cc[p][i];
            }
            if q == i {
                ms -= cc[p][j];
            }
            if p == i {
                smt += cc[q][j];
            }
            if p == j {
                smt -= cc[q][i];
            }
            line[10 + col] = -(ms + smt);
        }
    }
}

/// Index pairs of the symmetric (p <= q) and antisymmetric (p < q) 4 x 4 entries.
pub(crate) const SYM: [(usize, usize); 10] = [
    (0, 0),
    (0, 1),
    (0, 2),
    (0, 3),
    (1, 1),
    (1, 2),
    (1, 3),
    (2, 2),
    (2, 3),
    (3, 3),
];
pub(crate) const ANTI: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// Solves `A X = B` in place for a row-major `n x n` matrix `A` (destroyed) and a
/// row-major `n x nrhs` right-hand side `B` (overwritten by X), Gaussian elimination with
/// partial pivoting. Returns the smallest and largest pivot magnitudes (0 pivot: singular).
///
/// On processors with AVX2 the same code runs compiled for it (wider registers for the
/// row updates; no fused multiply-add, so bitwise the same results).
pub(crate) fn lu_solve(a: &mut [f64], b: &mut [f64], n: usize, nrhs: usize) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if crate::eigen::lanes4::available() {
        // SAFETY: the processor supports AVX2, checked just above.
        return unsafe { lu_solve_avx2(a, b, n, nrhs) };
    }
    lu_solve_sizes(a, b, n, nrhs)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn lu_solve_avx2(a: &mut [f64], b: &mut [f64], n: usize, nrhs: usize) -> (f64, f64) {
    lu_solve_sizes(a, b, n, nrhs)
}

#[inline(always)]
fn lu_solve_sizes(a: &mut [f64], b: &mut [f64], n: usize, nrhs: usize) -> (f64, f64) {
    // The sizes used get code with the sizes as constants (loops without run-time bounds);
    // the arithmetic is the same.
    match (n, nrhs) {
        (16, 16) => lu_solve_g(a, b, 16, 16),
        (10, 16) => lu_solve_g(a, b, 10, 16),
        (6, 16) => lu_solve_g(a, b, 6, 16),
        (16, 1) => lu_solve_g(a, b, 16, 1),
        _ => lu_solve_g(a, b, n, nrhs),
    }
}

#[inline(always)]
fn lu_solve_g(a: &mut [f64], b: &mut [f64], n: usize, nrhs: usize) -> (f64, f64) {
    assert!(
        a.len() >= n * n && b.len() >= n * nrhs,
        "an n x n matrix, n x nrhs right side"
    );
    let (mut pmin, mut pmax) = (f64::INFINITY, 0.0_f64);
    for c in 0..n {
        let (mut best, mut arg) = (-1.0, c);
        for r in c..n {
            let v = a[r * n + c].abs();
            if v > best {
                best = v;
                arg = r;
            }
        }
        pmin = pmin.min(best);
        pmax = pmax.max(best);
        if best == 0.0 {
            return (0.0, pmax);
        }
        if arg != c {
            for t in 0..n {
                a.swap(c * n + t, arg * n + t);
            }
            for t in 0..nrhs {
                b.swap(c * nrhs + t, arg * nrhs + t);
            }
        }
        let inv = 1.0 / a[c * n + c];
        for r in c + 1..n {
            let f = a[r * n + c] * inv;
            if f == 0.0 {
                continue;
            }
            a[r * n + c] = 0.0;
            let (upper, lower) = a.split_at_mut(r * n);
            for (x, y) in lower[c + 1..n]
                .iter_mut()
                .zip(&upper[c * n + c + 1..c * n + n])
            {
                *x -= f * y;
            }
            let (bu, bl) = b.split_at_mut(r * nrhs);
            for (x, y) in bl[..nrhs].iter_mut().zip(&bu[c * nrhs..c * nrhs + nrhs]) {
                *x -= f * y;
            }
        }
    }
    // Back substitution, row by row from the bottom.
    for c in (0..n).rev() {
        let inv = 1.0 / a[c * n + c];
        for t in 0..nrhs {
            b[c * nrhs + t] *= inv;
        }
        for r in 0..c {
            let f = a[r * n + c];
            if f == 0.0 {
                continue;
            }
            let (upper, lower) = b.split_at_mut(c * nrhs);
            for (x, y) in upper[r * nrhs..r * nrhs + nrhs]
                .iter_mut()
                .zip(&lower[..nrhs])
            {
                *x -= f * y;
            }
        }
    }
    (pmin, pmax)
}

/// Real roots in `(0, v_max]` of the 16 x 16 pencil, or `None` if it cannot be used:
/// shift-free ([`shift_free_candidates`]) when that is accurate enough, else
/// shift-and-invert ([`shifted_candidates`]).
#[cfg(test)]
fn reduced_candidates(sm: &StateMatrices, v_max: f64) -> Result<Option<Vec<f64>>> {
    let Some((f0, f1)) = reduced_hopf_pencil(sm) else {
        return Ok(None);
    };
    if let Some(c) = shift_free_candidates(&f0, &f1, v_max)? {
        return Ok(Some(c));
    }
    shifted_candidates(&f0, &f1, v_max)
}

/// The candidates of one set as far as they can be taken without the 16 x 16 QR
/// iteration: either finished, or the shift-free pencil's matrix, whose eigenvalues
/// [`shift_free_roots`] turns into candidates. The Hessenberg reduction and the QR
/// iteration are left out so that [`critical_speeds_lockstep`] can run several sets' in
/// lockstep.
enum Prepared {
    /// Candidates and the floor flag of [`candidates_and_floor`] (or its error).
    Done(Result<(Vec<f64>, bool)>),
    /// The shift-free pencil's matrix `N` ([`shift_free_solve`], not yet balanced).
    Pencil(Box<PencilSolve>),
}

/// The shift-free pencil's matrix `N = -F1^-1 F0` as its eigenvalues are computed, with
/// what it takes to read the pencil's kernel at a root afterwards in `O(n^2)`
/// ([`PencilSolve::kernel`], the start of the Newton polish).
pub(crate) struct PencilSolve {
    /// `D^-1 N D`: equilibrated, then balanced, then reduced and iterated on in place.
    n: [f64; 256],
    /// The diagonal of `D`: the equilibration's column scales times the balancing's.
    scale: [f64; 16],
    /// The Hessenberg form of the balanced matrix and its transformations.
    form: crate::eigen::hqr::EliminationForm,
}

impl PencilSolve {
    /// Balances `n`, keeping the scales.
    fn balance(&mut self) {
        crate::eigen::hqr::balance_scaled(&mut self.n[..], &mut self.scale);
    }

    /// The eigenvalues `u` of the balanced `n` (consumed): Hessenberg form by elimination
    /// (kept in `form`), then the QR iteration.
    fn eigenvalues(&mut self) -> Result<Vec<Complex64>> {
        crate::eigen::hqr::eigenvalues_kept(&mut self.n[..], &mut self.form)
    }

    /// A kernel vector of `F0 + u F1` at a root `u` of the pencil (an eigenvalue of `N`),
    /// in the unknowns' order (`R`, then `S`): the null vector of the Hessenberg form
    /// mapped back through the reduction, the balancing and the equilibration. `None` if
    /// the result is not finite.
    pub(crate) fn kernel(&self, u: f64) -> Option<[f64; 16]> {
        let mut z = self.form.null_vector(u)?;
        for (x, d) in z.iter_mut().zip(&self.scale) {
            *x *= d;
        }
        // Scales spread beyond the exponent range (not seen) would overflow: the caller
        // then factorises the pencil afresh.
        z.iter().all(|x| x.is_finite()).then_some(z)
    }
}

/// The candidates of a [`Prepared::Pencil`] once its `N` is balanced: from `N`'s
/// eigenvalues `us` if [`shift_free_accepted`] took it, else (`None`) from the shifted
/// form, the pencil rebuilt for that rare case.
fn finish_pencil(
    sm: &StateMatrices,
    v_max: f64,
    us: Option<Result<Vec<Complex64>>>,
) -> Result<(Vec<f64>, bool)> {
    match us {
        Some(us) => shift_free_roots(us, v_max),
        None => {
            let (f0, f1) = reduced_hopf_pencil(sm).expect("the pencil N was solved from");
            shifted_or_full(sm, v_max, shifted_candidates(&f0, &f1, v_max))
        }
    }
}

/// The shifted form's candidates, else (no regular shift) the 28 x 28 pencil's.
fn shifted_or_full(
    sm: &StateMatrices,
    v_max: f64,
    shifted: Result<Option<Vec<f64>>>,
) -> Result<(Vec<f64>, bool)> {
    match shifted {
        Ok(Some(c)) => Ok((c, false)),
        Ok(None) => bialternate_candidates(sm, v_max).map(|c| (c, false)),
        Err(e) => Err(e),
    }
}

/// [`candidates_and_floor`] up to the QR iteration of the shift-free pencil ([`Prepared`]).
fn prepare_candidates(sm: &StateMatrices, v_max: f64) -> Prepared {
    if sm.a1.iter().all(|&x| x == 0.0) {
        // No creep damping (mu_x = mu_y = 0): A does not depend on V, so stability cannot
        // change with speed (and the pencils, constant in V, are singular when K is).
        return Prepared::Done(Ok((Vec::new(), false)));
    }
    let reduced = match reduced_hopf_pencil(sm) {
        None => Ok(None),
        Some((f0, f1)) => {
            if let Some(solve) = shift_free_solve(&f0, &f1) {
                return Prepared::Pencil(solve);
            }
            shifted_candidates(&f0, &f1, v_max)
        }
    };
    Prepared::Done(shifted_or_full(sm, v_max, reduced))
}

/// The reference speed of the real-root test of [`push_candidate`] (the first shift).
fn reference_speed(v_max: f64) -> f64 {
    SHIFT_FRACTIONS[0] * v_max
}

/// Appends the root speed `v` if it is real (to within the splitting of a double root)
/// and in `(0, v_max]`.
///
/// Simple real roots come out real; a double (tangential) root splits by ~sqrt(eps),
/// into two real roots or into a complex pair, depending on rounding. So the test is
/// relative to `v0` ([`reference_speed`]) or `|v|`, and a pair that passes it gives the two
/// speeds `Re v -+ |Im v|` bracketing the double root, as two real roots would: the
/// polish then examines both sides (a touch of the imaginary axis is found either way;
/// found when the shift-free form turned two real roots of the closing window of
/// `a_closing_window_is_resolved_the_same_by_both_functions` into a pair).
fn push_candidate(v: Complex64, v0: f64, v_max: f64, out: &mut Vec<f64>) {
    if v.im.abs() > 1e-6 * v0.max(v.re.abs()) {
        return;
    }
    for speed in [v.re - v.im.abs(), v.re + v.im.abs()] {
        if speed > 0.0 && speed <= v_max * (1.0 + 1e-9) {
            out.push(speed.min(v_max));
        }
    }
}

/// Sorts the candidate speeds and merges those equal to rounding.
fn sorted_candidates(mut out: Vec<f64>) -> Vec<f64> {
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    out
}

/// Above this `||N||_inf v_max` (largest absolute row sum of the balanced
/// `N = -F1^-1 F0`, whose eigenvalues are the roots `u = 1/V`) the shift-free form is not
/// used: its roots carry absolute errors of ~`eps ||N||`, i.e. relative errors up to
/// `eps ||N|| v_max` at `V = v_max` (2e-10 here). Below it, every root has
/// `|u| <= ||N||_inf <= 1e6 / v_max`, i.e. `|V| >= LOW_SPEED_FLOOR * v_max`. Only sets with
/// roots far below `v_max` (sub-millimetre-per-second speeds) or a badly graded pencil
/// exceed it.
const SHIFT_FREE_MAX_SPREAD: f64 = 1e6;

/// The roots of the 16 x 16 pencil as the eigenvalues `u` of `N = -F1^-1 F0`, or `None`
/// when `F1` is (numerically) singular or `N` too spread ([`SHIFT_FREE_MAX_SPREAD`]).
///
/// `F1` (the creep-damping part) is block diagonal, symmetric (10) and antisymmetric (6)
/// unknowns apart ([`hopf_pencil_part`] with `with_k = false`), so `F1^-1 F0` costs a
/// 10 x 10 and a 6 x 6 solve instead of the 16 x 16 one of the shifted form; and no shift
/// has to be chosen, none can hit a root.
#[cfg(test)]
fn shift_free_candidates(f0: &[f64; 256], f1: &[f64; 256], v_max: f64) -> Result<Option<Vec<f64>>> {
    let Some(mut solve) = shift_free_matrix(f0, f1, v_max) else {
        return Ok(None);
    };
    let us = solve.eigenvalues();
    Ok(Some(shift_free_roots(us, v_max)?.0))
}

/// The balanced `N = -F1^-1 F0` of [`shift_free_candidates`] (row-major), or `None` if
/// the shift-free form is not used.
#[cfg(test)]
fn shift_free_matrix(f0: &[f64; 256], f1: &[f64; 256], v_max: f64) -> Option<Box<PencilSolve>> {
    let mut solve = shift_free_solve(f0, f1)?;
    solve.balance();
    shift_free_accepted(&solve.n, v_max).then_some(solve)
}

/// Whether the balanced `N` is compact enough for the shift-free form
/// ([`SHIFT_FREE_MAX_SPREAD`]).
fn shift_free_accepted(n: &[f64], v_max: f64) -> bool {
    let row_sum = |r: &[f64]| r.iter().map(|x| x.abs()).sum::<f64>();
    let spread = n.chunks_exact(16).map(row_sum).fold(0.0_f64, f64::max) * v_max;
    !(spread.is_nan() || spread > SHIFT_FREE_MAX_SPREAD)
}

/// `N = -F1^-1 F0` (equilibrated, not yet balanced), or `None` if `F1` is (numerically)
/// singular or `N` not finite.
fn shift_free_solve(f0: &[f64; 256], f1: &[f64; 256]) -> Option<Box<PencilSolve>> {
    let mut solve = Box::new(PencilSolve {
        n: *f0,
        scale: [1.0; 16],
        form: Default::default(),
    });
    let mut a = *f1;
    let n = &mut solve.n;
    // The solution becomes Dc^-1 (F1^-1 F0) Dc: the same eigenvalues.
    let dc = equilibrate(&mut a, n, 16);
    let mut sym = [0.0; 100];
    let mut anti = [0.0; 36];
    for r in 0..10 {
        sym[r * 10..r * 10 + 10].copy_from_slice(&a[r * 16..r * 16 + 10]);
    }
    for r in 0..6 {
        anti[r * 6..r * 6 + 6].copy_from_slice(&a[(10 + r) * 16 + 10..(10 + r) * 16 + 16]);
    }
    let (top, bottom) = n.split_at_mut(160);
    let (smin, smax) = lu_solve(&mut sym, top, 10, 16);
    let (amin, amax) = lu_solve(&mut anti, bottom, 6, 16);
    if !pivots_regular(smin.min(amin), smax.max(amax), 1e-12) {
        return None;
    }
    n.iter_mut().for_each(|x| *x = -*x);
    if n.iter().any(|x| !x.is_finite()) {
        return None;
    }
    solve.scale.copy_from_slice(&dc[..16]);
    Some(solve)
}

/// The candidates from the eigenvalues `u` of [`shift_free_matrix`]'s matrix, and
/// `true`: every root is above the low-speed floor ([`SHIFT_FREE_MAX_SPREAD`]).
fn shift_free_roots(us: Result<Vec<Complex64>>, v_max: f64) -> Result<(Vec<f64>, bool)> {
    let v0 = reference_speed(v_max);
    let mut out = Vec::new();
    for u in us? {
        // u != 0 (as |u| > 0, without the hypot).
        if u.re != 0.0 || u.im != 0.0 {
            push_candidate(u.inv(), v0, v_max, &mut out);
        }
    }
    Ok((sorted_candidates(out), true))
}

/// The roots of the 16 x 16 pencil by shift and invert, `N = (F0 + u0 F1)^-1 F1` at the
/// first regular shift `u0 = 1 / (f v_max)` of [`SHIFT_FRACTIONS`]; `None` if none is.
fn shifted_candidates(f0: &[f64; 256], f1: &[f64; 256], v_max: f64) -> Result<Option<Vec<f64>>> {
    for frac in SHIFT_FRACTIONS {
        let v0 = frac * v_max;
        let u0 = 1.0 / v0;
        // N = (F0 + u0 F1)^-1 F1, row-major.
        let mut b = [0.0; 256];
        for (x, (a0, a1)) in b.iter_mut().zip(f0.iter().zip(f1)) {
            *x = a0 + u0 * a1;
        }
        let mut n = *f1;
        // N's eigenvalues are unchanged (equilibrate gives Dc^-1 N Dc).
        equilibrate(&mut b, &mut n, 16);
        let (pmin, pmax) = lu_solve(&mut b, &mut n, 16, 16);
        if !pivots_regular(pmin, pmax, 1e-12) {
            continue;
        }
        let mus = crate::eigen::hqr::eigenvalues_in_place_elimination(&mut n, 16)?;
        let mut out = Vec::new();
        for mu in mus {
            // u = u0 - 1/mu, V = 1/u = mu / (u0 mu - 1); mu = 1/u0 is V = inf (undamped).
            let den = Complex64::new(u0, 0.0) * mu - 1.0;
            if den.norm() <= 1e-14 {
                continue;
            }
            push_candidate(mu / den, v0, v_max, &mut out);
        }
        return Ok(Some(sorted_candidates(out)));
    }
    Ok(None)
}

/// The candidate Hopf speeds in `(0, v_max]`: the real roots of `det L(A(V)) = 0`, from
/// the 16 x 16 reduced pencil ([`reduced_hopf_pencil`]) when `K` is invertible, else from
/// the 28 x 28 bialternate pencil ([`bialternate_candidates`]).
///
/// A superset: neutral saddles, pairs off the axis and near-double (tangential) roots are
/// included; [`stability_analysis`] sorts them out.
pub fn hopf_candidates(sm: &StateMatrices, v_max: f64) -> Result<Vec<f64>> {
    Ok(candidates_and_floor(sm, v_max)?.0)
}

/// [`hopf_candidates`], whether the pencil is known to have no root at all (real or
/// not) below `LOW_SPEED_FLOOR * v_max` (true when the shift-free form was used: its
/// spread bound [`SHIFT_FREE_MAX_SPREAD`] bounds every `|u|` by `1e6 / v_max`, the
/// spectral radius being at most the largest row sum), and the shift-free solve when it
/// gave the roots (the pencil's kernel at a root, [`PencilSolve::kernel`]).
fn candidates_and_floor(sm: &StateMatrices, v_max: f64) -> Result<Candidates> {
    match prepare_candidates(sm, v_max) {
        Prepared::Done(r) => r.map(|(c, floor)| (c, floor, None)),
        Prepared::Pencil(mut solve) => {
            solve.balance();
            let us = shift_free_accepted(&solve.n, v_max).then(|| solve.eigenvalues());
            let taken = us.is_some();
            let (c, floor) = finish_pencil(sm, v_max, us)?;
            Ok((c, floor, taken.then_some(solve)))
        }
    }
}

/// What [`candidates_and_floor`] finds: the candidate speeds, the floor flag and the
/// shift-free solve if it gave them.
type Candidates = (Vec<f64>, bool, Option<Box<PencilSolve>>);

/// Relative margin by which every eigenvalue of `C1` and of `C1^-1 K` must lie in the right
/// half-plane for [`stable_at_low_speed`] to decide.
const LOW_SPEED_MARGIN: f64 = 1e-6;

/// Whether `A(V)` is stable for all small enough `V > 0`, decided from the limit `V -> 0`
/// (`u = 1/V -> inf`) of `det(lambda^2 + lambda (C0 + u C1) + K) = 0`: four fast
/// eigenvalues `lambda ~ -u c` (`c` the eigenvalues of `C1`) and four slow ones
/// `lambda ~ -kappa / u` (`kappa` those of `C1^-1 K`). If every `c` and every `kappa` has a
/// real part above [`LOW_SPEED_MARGIN`] times the largest modulus, all eight are in the
/// left half-plane for large `u`. `false` means "not decided" (a real part near zero, e.g.
/// `K` singular, or `C1` singular): the caller then samples.
fn stable_at_low_speed(sm: &StateMatrices) -> bool {
    let (k, _, c1) = sm.blocks();
    let Some(c1_inv) = c1.try_inverse() else {
        return false;
    };
    right_half_plane(&c1) && right_half_plane(&(c1_inv * k))
}

/// Whether every eigenvalue of `m` has a real part above [`LOW_SPEED_MARGIN`] times the
/// largest modulus (false for a non-finite or zero matrix, or if the QR fails).
fn right_half_plane(m: &Mat4) -> bool {
    if (0..4).all(|i| (0..i).all(|j| m[(i, j)] == 0.0)) {
        // Upper triangular (C1 of eqs 7-10 is): the eigenvalues are the diagonal.
        let largest = (0..4).fold(0.0_f64, |r, i| r.max(m[(i, i)].abs()));
        return largest.is_finite()
            && largest > 0.0
            && (0..4).all(|i| m[(i, i)] > LOW_SPEED_MARGIN * largest);
    }
    hurwitz_certifies(m) || right_half_plane_by_eigenvalues(m)
}

/// [`right_half_plane`] from the computed eigenvalues of `m` (false if the QR fails).
fn right_half_plane_by_eigenvalues(m: &Mat4) -> bool {
    let mut a = [0.0; 16];
    for i in 0..4 {
        for j in 0..4 {
            a[i * 4 + j] = m[(i, j)];
        }
    }
    let Ok(ev) = crate::eigen::hqr::eigenvalues_in_place(&mut a, 4) else {
        return false;
    };
    let largest = ev.iter().fold(0.0_f64, |r, z| r.max(z.norm()));
    largest > 0.0 && ev.iter().all(|z| z.re > LOW_SPEED_MARGIN * largest)
}

/// Whether the Routh-Hurwitz conditions prove, rounding errors included, that every
/// eigenvalue of `m` has a real part above [`LOW_SPEED_MARGIN`] times `r`, the smaller of
/// its largest absolute row and column sums (`r` bounds every modulus, so this implies the
/// test of [`right_half_plane`]). `false` means "not proved"; the caller then computes the
/// eigenvalues. About 150 flops instead of a 4 x 4 QR iteration.
///
/// With `B = m - sigma I`, `sigma = LOW_SPEED_MARGIN r`, the eigenvalues of `B` lie in the
/// open right half-plane iff `det(s I + B) = s^4 + a1 s^3 + a2 s^2 + a3 s + a4` is a Hurwitz
/// polynomial: `a1, a3, a4 > 0`, `D2 = a1 a2 - a3 > 0` and `D3 = a3 D2 - a1^2 a4 > 0`
/// (Hurwitz determinants; `a_k` is the sum of the `k x k` principal minors of `B`). Each
/// `a_k` is evaluated with the bound `64 eps p_k`, `p_k` the same expansion in `|b_ij|`
/// (a bound on the rounding error of any evaluation of depth below 64), and the
/// determinants are bounded below over the resulting intervals.
fn hurwitz_certifies(m: &Mat4) -> bool {
    let row = (0..4).fold(0.0_f64, |r, i| r.max((0..4).map(|j| m[(i, j)].abs()).sum()));
    let col = (0..4).fold(0.0_f64, |r, j| r.max((0..4).map(|i| m[(i, j)].abs()).sum()));
    let r = row.min(col);
    if !(r > 0.0 && r.is_finite()) {
        return false;
    }
    let sigma = LOW_SPEED_MARGIN * r;
    let b: [[f64; 4]; 4] = std::array::from_fn(|i| {
        std::array::from_fn(|j| m[(i, j)] - if i == j { sigma } else { 0.0 })
    });
    let ab: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| b[i][j].abs()));
    // 2 x 2 minors of rows (i, j) and columns (k, l), and their absolute expansions.
    let minor = |x: &[[f64; 4]; 4], sign: f64, i: usize, j: usize, k: usize, l: usize| {
        x[i][k] * x[j][l] - sign * x[i][l] * x[j][k]
    };
    let (mut a2, mut p2) = (0.0, 0.0);
    for i in 0..4 {
        for j in i + 1..4 {
            a2 += minor(&b, 1.0, i, j, i, j);
            p2 += minor(&ab, -1.0, i, j, i, j);
        }
    }
    let (mut a3, mut p3) = (0.0, 0.0);
    for skip in 0..4 {
        let [i, j, k] = [0, 1, 2, 3].map(|x| x + usize::from(x >= skip))[..3] else {
            unreachable!()
        };
        // Cofactor expansion along row i of the principal minor on {i, j, k}.
        a3 += b[i][i] * minor(&b, 1.0, j, k, j, k) - b[i][j] * minor(&b, 1.0, j, k, i, k)
            + b[i][k] * minor(&b, 1.0, j, k, i, j);
        p3 += ab[i][i] * minor(&ab, -1.0, j, k, j, k)
            + ab[i][j] * minor(&ab, -1.0, j, k, i, k)
            + ab[i][k] * minor(&ab, -1.0, j, k, i, j);
    }
    // Laplace expansion of det B along rows 0 and 1: column pairs and their complements.
    type Pair = (usize, usize);
    const PAIRS: [(Pair, Pair, f64); 6] = [
        ((0, 1), (2, 3), 1.0),
        ((0, 2), (1, 3), -1.0),
        ((0, 3), (1, 2), 1.0),
        ((1, 2), (0, 3), 1.0),
        ((1, 3), (0, 2), -1.0),
        ((2, 3), (0, 1), 1.0),
    ];
    let (mut a4, mut p4) = (0.0, 0.0);
    for ((k, l), (x, y), sign) in PAIRS {
        a4 += sign * minor(&b, 1.0, 0, 1, k, l) * minor(&b, 1.0, 2, 3, x, y);
        p4 += minor(&ab, -1.0, 0, 1, k, l) * minor(&ab, -1.0, 2, 3, x, y);
    }
    let a1: f64 = (0..4).map(|i| b[i][i]).sum();
    let p1: f64 = (0..4).map(|i| ab[i][i]).sum();
    let slack = 64.0 * f64::EPSILON;
    let lower = |a: f64, p: f64| a - slack * p;
    let upper = |a: f64, p: f64| a + slack * p;
    let (l1, l2, l3, l4) = (lower(a1, p1), lower(a2, p2), lower(a3, p3), lower(a4, p4));
    let (u1, u3, u4) = (upper(a1, p1), upper(a3, p3), upper(a4, p4));
    if !(l1 > 0.0 && l2 > 0.0 && l3 > 0.0 && l4 > 0.0) {
        return false; // also for NaN
    }
    // D2 >= l1 l2 - u3 and D3 >= l3 D2 - u1^2 u4 over the intervals; the few roundings of
    // these bounds are covered by a relative margin of 16 eps.
    let d2 = l1 * l2 - u3;
    if d2 <= 16.0 * f64::EPSILON * (l1 * l2 + u3) {
        return false; // l1..l4 are finite and positive here, so no NaN
    }
    let (plus, minus) = (l3 * d2, u1 * u1 * u4);
    plus - minus > 16.0 * f64::EPSILON * (plus + minus)
}

/// [`hopf_candidates`] from the full 28 x 28 bialternate pencil.
pub fn bialternate_candidates(sm: &StateMatrices, v_max: f64) -> Result<Vec<f64>> {
    let l0 = bialternate_sum(&to_dmatrix(&sm.a0));
    let l1 = bialternate_sum(&to_dmatrix(&sm.a1));
    let scale = l0.amax().max(l1.amax() / v_max).max(f64::MIN_POSITIVE);
    for frac in SHIFT_FRACTIONS {
        let v0 = frac * v_max;
        let mut b = &l0 + &l1 * (1.0 / v0);
        // Equilibrated as in `equilibrate` (N becomes Dc^-1 N Dc: the same eigenvalues).
        let mut rhs = l0.clone();
        for r in 0..b.nrows() {
            let f = inverse_power_of_two(b.row(r).amax());
            b.row_mut(r).scale_mut(f);
            rhs.row_mut(r).scale_mut(f);
        }
        for c in 0..b.ncols() {
            let f = inverse_power_of_two(b.column(c).amax());
            b.column_mut(c).scale_mut(f);
            rhs.column_mut(c).scale_mut(f);
        }
        let lu = b.lu();
        // Reject a shift that is (nearly) a root itself: B would be singular.
        let u = lu.u();
        let pivots = u.diagonal().map(f64::abs);
        if pivots.min() <= 1e-12 * pivots.max().max(scale * 1e-300) {
            continue;
        }
        let Some(n) = lu.solve(&rhs) else { continue };
        let nus = eigenvalues(&n)?;
        let numax = nus.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let mut out: Vec<f64> = Vec::new();
        for nu in nus {
            if nu.norm() <= 1e-13 * numax {
                continue; // an infinite root (V = inf): undamped suspension
            }
            let v = Complex64::new(v0, 0.0) * (Complex64::new(1.0, 0.0) - nu.inv());
            push_candidate(v, v0, v_max, &mut out);
        }
        return Ok(sorted_candidates(out));
    }
    // Singular at every shift: a pair of eigenvalues sums to zero at every speed. Seen for
    // a zero eigenvalue whose Jordan chain persists at every speed (a triple zero when
    // k_x = k_y = c_x = c_s = K_b = s_a = delta0 = 0); its chain vectors depend on V, so
    // it cannot be deflated by a fixed subspace. Refused (docs/errors.md).
    Err(BogieError::NoConvergence {
        what: format!(
            "finding a regular shift of the Hopf pencil on (0, {v_max}] m/s (the pencil is \
             singular at every shift tried: a pair of eigenvalues sums to zero at every \
             speed, e.g. a multiple zero eigenvalue of a set without stiffness in some mode)"
        ),
        max_iterations: SHIFT_FRACTIONS.len(),
    })
}

/// The eigenvalue of `a` with positive imaginary part nearest to `target`.
fn nearest_upper(a: &Mat8, target: Complex64) -> Result<Option<Complex64>> {
    let ev = eigenvalues8(a)?;
    Ok(ev
        .iter()
        .filter(|z| z.im > 0.0)
        .min_by(|x, y| (**x - target).norm().total_cmp(&(**y - target).norm()))
        .copied())
}

/// The fast polish of candidate `v` ([`hopf_newton`]): the Hopf mode's frequency from
/// the 16 x 16 pencil's kernel, then Newton's method on the 4 x 4 quadratic problem.
/// `None` whenever it is not decisive; [`polish_hopf`] then decides.
///
/// The kernel comes from the shift-free solve's Hessenberg form when there is one
/// (`O(n^2)`), else from a fresh 16 x 16 factorisation of the pencil at `1/v`.
fn fast_hopf(
    sm: &StateMatrices,
    v: f64,
    lo: f64,
    hi: f64,
    solve: Option<&PencilSolve>,
) -> Option<HopfPoint> {
    let u = 1.0 / v;
    let z = solve
        .and_then(|s| s.kernel(u))
        .or_else(|| hopf_newton::pencil_kernel(sm, u))?;
    let w2 = hopf_newton::omega_squared(sm, u, &z)?;
    let scale = abs_max(sm.at(v).as_slice()).max(1.0); // = amax(), in four chains
    hopf_newton::newton_quadratic(sm, v, w2.sqrt(), lo, hi, scale)
}

/// Checks a candidate speed for a Hopf crossing and polishes it on the 8 x 8 problem.
///
/// `lo` and `hi` bound the search (the neighbouring candidates' midpoints).
fn polish_hopf(sm: &StateMatrices, v: f64, lo: f64, hi: f64) -> Result<Option<HopfPoint>> {
    let a = sm.at(v);
    let ev = eigenvalues8(&a)?;
    let graded = graded_factor(&ev);
    let scale = (a.amax() * graded).max(1.0);
    // The eigenvalue nearest the imaginary axis among those with Im > 0.
    let Some(start) = ev
        .iter()
        .filter(|z| z.im > 1e-9 * scale)
        .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
        .copied()
    else {
        return Ok(None); // only real eigenvalues: a neutral saddle
    };
    if start.re.abs() > 1e-5 * start.norm().max(1e-3 * scale) {
        return Ok(None); // lambda_i + lambda_j = 0 off the imaginary axis
    }
    if let Some(h) = newton_hopf(sm, v, start, lo, hi, graded)? {
        return Ok(Some(h));
    }
    // Fallback: Brent's method on the real part of the eigenvalue tracked from `start`
    // (nearest in the complex plane), which also recognises touches (no sign change).
    let tracked = |speed: f64| -> Result<f64> {
        Ok(nearest_upper(&sm.at(speed), Complex64::new(0.0, start.im))?.map_or(f64::NAN, |z| z.re))
    };
    let mut h = 1e-7 * v;
    loop {
        let (a_, b_) = ((v - h).max(lo), (v + h).min(hi));
        let (fa, fb) = (tracked(a_)?, tracked(b_)?);
        if fa.is_finite() && fb.is_finite() && (fa <= 0.0) != (fb <= 0.0) {
            let speed = match brent(&tracked, a_, b_, fa, fb, 0.0) {
                Ok(speed) => speed,
                // The pair became real inside the bracket (found by the hypothesis tests:
                // NonFiniteError from the tracked NaN): not a clean Hopf crossing, so the
                // caller takes the sign change of the spectral abscissa instead.
                Err(BogieError::NonFinite { .. }) => return Ok(None),
                Err(e) => return Err(e),
            };
            let eigenvalue =
                nearest_upper(&sm.at(speed), Complex64::new(0.0, start.im))?.unwrap_or(start);
            return Ok(Some(HopfPoint {
                speed,
                eigenvalue,
                destabilising: fb > 0.0,
            }));
        }
        if (a_ <= lo && b_ >= hi) || h > 1e-2 * v {
            return Ok(None); // a touch (tangency) or no crossing at all
        }
        h *= 10.0;
    }
}

const MAX_NEWTON_STEPS: usize = 8;

/// Newton's method on `Re lambda(V) = 0` for the eigenvalue `start` of `A(v)`, with the
/// exact derivative `d lambda / dV = w^T (dA/dV) x / (w^T x)` from the right and left
/// eigenvectors (`dA/dV = -A1 / V^2`). `None` when it does not settle inside `(lo, hi)`
/// or the crossing is not transversal enough to be certain (then Brent decides).
fn newton_hopf(
    sm: &StateMatrices,
    v0: f64,
    start: Complex64,
    lo: f64,
    hi: f64,
    graded: f64,
) -> Result<Option<HopfPoint>> {
    let (mut v, mut lam) = (v0, start);
    let mut previous_step = f64::INFINITY;
    for _ in 0..MAX_NEWTON_STEPS {
        let a = sm.at(v);
        let (Ok(x), Ok(w)) = (eigenvector(&a, lam), eigenvector(&a.transpose(), lam)) else {
            return Ok(None);
        };
        let da = (sm.a1 * (-1.0 / (v * v))).map(Complex64::from);
        let num = (w.transpose() * da * x)[(0, 0)];
        let den = (w.transpose() * x)[(0, 0)];
        if den.norm() == 0.0 {
            return Ok(None);
        }
        let dl = num / den;
        // Rounding noise of Re(lambda) and the speed resolution it allows.
        let noise = 16.0 * f64::EPSILON * (balanced_amax(&a) * graded).max(lam.norm());
        let decisive = dl.re.abs() * (hi - lo) > 1e3 * noise;
        let v_new = v - lam.re / dl.re;
        if !decisive || v_new.is_nan() || v_new <= lo || v_new >= hi {
            return Ok(None); // (nearly) tangential, or leaving the window: Brent decides
        }
        let step = (v_new - v).abs();
        let predicted = lam + dl * (v_new - v);
        // Newton converges quadratically: after a step below 1e-8 V the next one would be
        // below rounding, so the step is accepted with the first-order eigenvalue update,
        // provided the steps do shrink quadratically (a tenfold drop at least). Found by the
        // property tests: on an ill-conditioned set (K singular, max|A| ~ 3e9) the
        // eigenvector derivative made Newton converge linearly, and a step below 1e-8 V
        // left an error of 2.8e-8 V; such an iteration goes on, or Brent decides.
        let quadratic = step <= 0.1 * previous_step;
        if (step <= 1e-8 * v_new && quadratic)
            || step <= 4.0 * f64::EPSILON * v_new + noise / dl.re.abs()
        {
            return Ok(Some(HopfPoint {
                speed: v_new,
                eigenvalue: Complex64::new(0.0, predicted.im),
                destabilising: dl.re > 0.0,
            }));
        }
        let Some(next) = nearest_upper(&sm.at(v_new), predicted)? else {
            return Ok(None);
        };
        v = v_new;
        lam = next;
        previous_step = step;
    }
    Ok(None)
}

/// The spectral abscissa of `A(v)` against its rounding threshold: `Greater` if some
/// eigenvalue has a (numerically) positive real part, `Less` if every real part is below
/// minus the threshold, `Equal` (neutral) in between.
///
/// Real parts within `1e-13 max|A|` of zero (graded: [`noise_scale`]) are rounding noise
/// and count as neutral.
fn stability_sign(sm: &StateMatrices, v: f64) -> Result<std::cmp::Ordering> {
    let a = sm.at(v);
    let ev = eigenvalues8(&a)?;
    let threshold = 1e-13 * noise_scale(&a, &ev);
    Ok(if ev[0].re > threshold {
        std::cmp::Ordering::Greater
    } else if ev[0].re < -threshold {
        std::cmp::Ordering::Less
    } else {
        std::cmp::Ordering::Equal
    })
}

/// Whether the state matrix has an eigenvalue with a (numerically) positive real part.
fn is_unstable(sm: &StateMatrices, v: f64) -> Result<bool> {
    Ok(stability_sign(sm, v)?.is_gt())
}

/// A real eigenvalue more than this factor above every other eigenvalue's modulus is a
/// fast mode of a (nearly) massless body (e.g. `m_f = 1e-9` kg: `-c/m` ~ -3e14 1/s).
const FAST_MODE_SEPARATION: f64 = 1e6;

/// The size of `A` that sets the rounding noise of its slow eigenvalues, 1/s.
///
/// `max|A|`, times [`graded_factor`] when the spectrum has isolated fast real eigenvalues
/// ([`FAST_MODE_SEPARATION`]). Such a graded matrix (rows of `M^-1 K`, `M^-1 C` scaled by
/// a tiny mass) has huge entries, but they only make the fast modes: the slow eigenvalues,
/// where Hopf crossings happen, come out of the balanced QR far more accurately than
/// `eps max|A|`. Measured (scatter of Re lambda about a smooth fit over 1e-3 m/s at
/// 62.24 m/s): 5.6e-6, 5.0e-8, 3.0e-10 1/s for `m_f` = 1e-9, 1e-6, 1e-3 kg, against
/// `eps max|A|` = 4.2, 4.2e-3, 4.2e-6. Equal to `max|A|` otherwise.
fn noise_scale(a: &Mat8, ev: &[Complex64; 8]) -> f64 {
    balanced_amax(a) * graded_factor(ev)
}

/// `max|D^-1 A D|` of the balanced matrix (what the QR iteration works on): the scale of
/// its rounding errors. Found by the hypothesis tests: with `s_a = 1e4` m, `max|A|` is
/// 1.1e11 1/s^2 while the eigenvalues are ~3e5 1/s, and a real part of 2e-4 1/s (agreeing
/// to 1e-10 between the core and the reference) was taken for noise.
fn balanced_amax(a: &Mat8) -> f64 {
    let mut b = [0.0; 64];
    for i in 0..8 {
        for j in 0..8 {
            b[i * 8 + j] = a[(i, j)];
        }
    }
    crate::eigen::balance(&mut b, 8);
    abs_max(&b)
}

/// `sqrt(slow radius / spectral radius)` (1 without isolated fast modes), the slow radius
/// being the largest modulus left after the isolated fast real eigenvalues: the geometric
/// mean of the normwise bound and the slow subsystem's scale, 300-1000 times the measured
/// noise of [`noise_scale`] for `m_f` = 1e-9 and 1e-6 kg.
fn graded_factor(ev: &[Complex64; 8]) -> f64 {
    let mut mods: Vec<(f64, bool)> = ev.iter().map(|z| (z.norm(), z.im == 0.0)).collect();
    mods.sort_by(|x, y| y.0.total_cmp(&x.0));
    // The first gap wider than the separation below which only real eigenvalues lie.
    for k in 1..mods.len() {
        if !mods[k - 1].1 {
            break;
        }
        if mods[k - 1].0 > FAST_MODE_SEPARATION * mods[k].0 {
            return (mods[k].0 / mods[0].0).sqrt().max(f64::EPSILON);
        }
    }
    1.0
}

/// Below this fraction of `v_max` crossings are not resolved: the state matrix grows like
/// `1/V`, so at `V = 1e-6 v_max` (0.3 mm/s for the default range) its eigenvalues carry
/// absolute rounding errors of ~1e-9 1/s and lower speeds are numerically meaningless. The
/// stability found just above the floor stands for all of `(0, floor)`.
pub const LOW_SPEED_FLOOR: f64 = 1e-6;

/// The candidates of one parameter set and one sample speed per segment between them.
///
/// Segments: `(0, c_0), (c_0, c_1), ..., (c_last, v_max]`; segment 0 is sampled between
/// the low-speed floor and `c_0`, the others at their midpoints. Stability is constant on
/// each segment; [`Scan::boundary`] polishes a candidate within its two neighbouring
/// samples. The full analysis and the first-crossing search share these steps, so they
/// give bitwise the same speeds.
struct Scan<'a> {
    sm: &'a StateMatrices,
    v_max: f64,
    candidates: Vec<f64>,
    samples: Vec<f64>,
    /// Segment 0 is known to be stable without sampling: stable as `V -> 0`
    /// ([`stable_at_low_speed`]) and no root of the pencil below the floor, so none between
    /// `V = 0` and the first candidate.
    low_speed_stable: bool,
    /// The shift-free solve that gave the candidates, if it did: the Newton polish reads
    /// the pencil's kernel from it ([`fast_hopf`]).
    solve: Option<Box<PencilSolve>>,
}

impl<'a> Scan<'a> {
    fn new(sm: &'a StateMatrices, v_max: f64) -> Result<Self> {
        check_v_max(v_max)?;
        Self::with_candidates(sm, v_max, candidates_and_floor(sm, v_max)?)
    }

    /// The scan from the candidates and floor flag of [`candidates_and_floor`].
    fn with_candidates(
        sm: &'a StateMatrices,
        v_max: f64,
        (mut candidates, none_below_floor, solve): Candidates,
    ) -> Result<Self> {
        let floor = LOW_SPEED_FLOOR * v_max;
        candidates.retain(|&v| v >= floor && v < v_max);
        let low_speed_stable = none_below_floor && stable_at_low_speed(sm);
        let n = candidates.len();
        let samples = (0..=n)
            .map(|k| {
                let left = if k == 0 { floor } else { candidates[k - 1] };
                let right = if k == n { v_max } else { candidates[k] };
                0.5 * (left + right)
            })
            .collect();
        Ok(Scan {
            sm,
            v_max,
            candidates,
            samples,
            low_speed_stable,
            solve,
        })
    }

    fn segment_unstable(&self, k: usize) -> Result<bool> {
        if k == 0 && self.low_speed_stable {
            return Ok(false);
        }
        is_unstable(self.sm, self.samples[k])
    }

    /// Whether segment `k` is stable beyond the rounding threshold of [`stability_sign`],
    /// not merely neutral.
    fn segment_clearly_stable(&self, k: usize) -> Result<bool> {
        if k == 0 && self.low_speed_stable {
            return Ok(true);
        }
        Ok(stability_sign(self.sm, self.samples[k])?.is_lt())
    }

    /// The sign change of the spectral abscissa between the samples either side of
    /// candidate `i`, by Brent's method; `None` if it has the same sign at both.
    fn abscissa_crossing(&self, i: usize) -> Result<Option<f64>> {
        let (lo, hi) = (self.samples[i], self.samples[i + 1]);
        let g = |v: f64| max_real_part(self.sm, v);
        let (gl, gr) = (g(lo)?, g(hi)?);
        if (gl <= 0.0) == (gr <= 0.0) {
            return Ok(None);
        }
        brent(g, lo, hi, gl, gr, 0.0).map(Some)
    }

    /// Stability of segment `k + 1` given segment `k` and the polished boundary between
    /// them: a transversal destabilising Hopf crossing out of a stable segment makes it
    /// unstable (two eigenvalues enter the right half-plane); anything else is sampled.
    fn next_unstable(&self, k: usize, unstable_k: bool, hopf: Option<&HopfPoint>) -> Result<bool> {
        match hopf {
            Some(h) if !unstable_k && h.destabilising => Ok(true),
            _ => self.segment_unstable(k + 1),
        }
    }

    /// The speed at which stability changes across candidate `i` from `before` to `after`:
    /// the polished `speed`, unless its Hopf point does not explain the change (none, or one
    /// crossing the other way: another mode made the change); then the sign change of the
    /// spectral abscissa between the neighbouring samples, if there is one. Found by the
    /// hypothesis tests: an inaccurate candidate of an ill-conditioned pencil (K singular to
    /// 4.4e9) was polished onto a mode touching the axis at 7.98 m/s while another mode had
    /// crossed at 6.98 m/s.
    fn change_speed(
        &self,
        i: usize,
        before: bool,
        after: bool,
        speed: f64,
        hopf: Option<&HopfPoint>,
    ) -> Result<f64> {
        let explained = hopf.is_some_and(|h| h.destabilising == after);
        if before == after || explained {
            return Ok(speed);
        }
        Ok(self.abscissa_crossing(i)?.unwrap_or(speed))
    }

    /// Candidate `i` polished: its Hopf point if it is one, and the speed to use as a
    /// stability boundary (the Hopf speed, else the sign change of the spectral abscissa
    /// between the neighbouring samples, else the raw candidate).
    fn boundary(&self, i: usize) -> Result<(f64, Option<HopfPoint>)> {
        let (lo, hi) = (self.samples[i], self.samples[i + 1]);
        if let Some(h) = fast_hopf(self.sm, self.candidates[i], lo, hi, self.solve.as_deref()) {
            return Ok((h.speed, Some(h)));
        }
        if let Some(h) = polish_hopf(self.sm, self.candidates[i], lo, hi)? {
            return Ok((h.speed, Some(h)));
        }
        Ok((
            self.abscissa_crossing(i)?.unwrap_or(self.candidates[i]),
            None,
        ))
    }
}

/// Hopf points, unstable intervals and thus the critical speed on `(0, v_max]`.
///
/// Exact in the sense that no speed grid is involved: every real root of the Hopf pencil
/// is examined, and speeds are polished to rounding. Crossings below
/// `LOW_SPEED_FLOOR * v_max` are not resolved (see [`LOW_SPEED_FLOOR`]).
pub fn stability_analysis(sm: &StateMatrices, v_max: f64) -> Result<StabilityAnalysis> {
    let scan = Scan::new(sm, v_max)?;
    let n = scan.candidates.len();
    let mut hopf_points = Vec::new();
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    let mut unstable = scan.segment_unstable(0)?;
    let mut open = if unstable { Some(0.0) } else { None };
    for i in 0..n {
        let (speed, hopf) = scan.boundary(i)?;
        // The same rule as `critical_speed` (found by the hypothesis tests: sampling every
        // segment disagreed with it where a destabilising crossing leaves Re lambda within
        // the rounding threshold, e.g. s_a = 1e4 m).
        let inferred = matches!(hopf, Some(h) if !unstable && h.destabilising);
        let mut next = scan.next_unstable(i, unstable, hopf.as_ref())?;
        let speed = scan.change_speed(i, unstable, next, speed, hopf.as_ref())?;
        if inferred && scan.segment_clearly_stable(i + 1)? {
            // A touch: the pair reached the axis (Newton converged on Re lambda = 0 to
            // rounding) but the segment after it is clearly stable, i.e. a tangency or a
            // window narrower than the pencil's roots resolve. `critical_speed` stops at
            // this crossing without sampling (the map path), so it is recorded as an
            // unstable interval of zero length: both give the same critical speed, and
            // the stable segment after it is not reported as unstable (before, the full
            // analysis reported it unstable up to the next crossing). Test:
            // `a_touch_is_a_zero_length_interval_in_both_functions`.
            intervals.push((speed, speed));
            next = false;
        }
        unstable = next;
        hopf_points.extend(hopf);
        match (open, unstable) {
            (None, true) => open = Some(speed),
            (Some(start), false) => {
                intervals.push((start, speed));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(start) = open {
        intervals.push((start, scan.v_max));
    }
    Ok(StabilityAnalysis {
        v_max,
        hopf_points,
        intervals,
    })
}

/// The critical speed alone (the start of the first unstable interval; 0 if unstable at
/// arbitrarily low speed, infinity if stable up to `v_max`), m/s.
///
/// Bitwise equal to `stability_analysis(sm, v_max)?.critical_speed()`, but it stops at the
/// first unstable segment and polishes only that boundary: the form used for maps.
pub fn critical_speed(sm: &StateMatrices, v_max: f64) -> Result<f64> {
    first_crossing(&Scan::new(sm, v_max)?)
}

/// `v_max` must be finite and positive (m/s).
fn check_v_max(v_max: f64) -> Result<()> {
    if v_max.is_finite() && v_max > 0.0 {
        Ok(())
    } else {
        Err(BogieError::argument("v_max", v_max, "finite and > 0 (m/s)"))
    }
}

/// The most sets [`critical_speeds_lockstep`] takes at once: the lanes of the lockstep
/// routines.
pub const LOCKSTEP_SETS: usize = crate::eigen::hqr::MAX_LANES;

/// [`critical_speed`] of up to four sets at once, in order: their 16 x 16 Hessenberg
/// reductions and QR iterations run in lockstep
/// ([`crate::eigen::hqr::eigenvalues_lockstep_elimination`]), the rest
/// of the work set by set. Each result is bitwise that of [`critical_speed`] (the
/// lockstep iteration does the same arithmetic on each matrix). The form used for maps,
/// where neighbouring points keep in lockstep for about nine tenths of the iteration.
pub fn critical_speeds_lockstep(sms: &[&StateMatrices], v_max: f64) -> Vec<Result<f64>> {
    assert!(sms.len() <= LOCKSTEP_SETS, "at most {LOCKSTEP_SETS} sets");
    if let Err(e) = check_v_max(v_max) {
        return sms.iter().map(|_| Err(e.clone())).collect();
    }
    let mut prepared: Vec<Prepared> = sms.iter().map(|sm| prepare_candidates(sm, v_max)).collect();
    // Balance the shift-free matrices together, then reduce and iterate together those the
    // shift-free form accepts; each step is bitwise its single-set counterpart.
    let mut solves: Vec<&mut PencilSolve> = prepared
        .iter_mut()
        .filter_map(|p| match p {
            Prepared::Pencil(s) => Some(&mut **s),
            Prepared::Done(_) => None,
        })
        .collect();
    {
        let (mut ns, mut scales): (Vec<&mut [f64]>, Vec<&mut [f64; 16]>) = solves
            .iter_mut()
            .map(|s| (&mut s.n[..], &mut s.scale))
            .unzip();
        use crate::eigen::hqr::balance_lockstep as together;
        match ns.len() {
            0 => {}
            1 => crate::eigen::hqr::balance_scaled(ns[0], scales[0]),
            2 => together(lanes::<_, 2>(&mut ns), lanes::<_, 2>(&mut scales)),
            3 => together(lanes::<_, 3>(&mut ns), lanes::<_, 3>(&mut scales)),
            _ => together(lanes::<_, 4>(&mut ns), lanes::<_, 4>(&mut scales)),
        }
    }
    let accepted: Vec<bool> = solves
        .iter()
        .map(|s| shift_free_accepted(&s.n, v_max))
        .collect();
    let mut taken: Vec<&mut PencilSolve> = solves
        .into_iter()
        .zip(&accepted)
        .filter_map(|(s, &a)| a.then_some(s))
        .collect();
    let cap = crate::eigen::hqr::max_iterations_per_eigenvalue(16);
    let (mut ns, mut forms): (Vec<&mut [f64]>, Vec<&mut EliminationForm>) = taken
        .iter_mut()
        .map(|s| (&mut s.n[..], &mut s.form))
        .unzip();
    use crate::eigen::hqr::eigenvalues_lockstep_elimination as lockstep;
    let mut roots: std::vec::IntoIter<Result<Vec<Complex64>>> = match ns.len() {
        0 => Vec::new(),
        1 => vec![crate::eigen::hqr::eigenvalues_kept(ns[0], forms[0])],
        2 => lockstep(lanes::<_, 2>(&mut ns), lanes::<_, 2>(&mut forms), cap).into(),
        3 => lockstep(lanes::<_, 3>(&mut ns), lanes::<_, 3>(&mut forms), cap).into(),
        _ => lockstep(lanes::<_, 4>(&mut ns), lanes::<_, 4>(&mut forms), cap).into(),
    }
    .into_iter();
    let mut accepted = accepted.into_iter();
    prepared
        .into_iter()
        .zip(sms)
        .map(|(p, sm)| {
            let candidates = match p {
                Prepared::Done(r) => r.map(|(c, floor)| (c, floor, None))?,
                Prepared::Pencil(solve) => {
                    let taken = accepted.next().expect("a flag per pencil");
                    let us = taken.then(|| roots.next().expect("the roots of a taken pencil"));
                    let (c, floor) = finish_pencil(sm, v_max, us)?;
                    (c, floor, taken.then_some(solve))
                }
            };
            first_crossing(&Scan::with_candidates(sm, v_max, candidates)?)
        })
        .collect()
}

/// The first `L` of `ms` as an array, for the lockstep routines.
fn lanes<'a, T: ?Sized, const L: usize>(ms: &'a mut [&mut T]) -> [&'a mut T; L] {
    let mut it = ms.iter_mut();
    std::array::from_fn(|_| &mut **it.next().expect("L matrices"))
}

/// The first-crossing search of [`critical_speed`] on a scan.
fn first_crossing(scan: &Scan) -> Result<f64> {
    if scan.segment_unstable(0)? {
        return Ok(0.0);
    }
    for i in 0..scan.candidates.len() {
        let (speed, hopf) = scan.boundary(i)?;
        if scan.next_unstable(i, false, hopf.as_ref())? {
            return scan.change_speed(i, false, true, speed, hopf.as_ref());
        }
    }
    Ok(f64::INFINITY)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::simplified_state_matrices;
    use crate::params::testing::random_sets;
    use crate::params::BogieParams;

    #[test]
    fn bialternate_eigenvalues_are_pairwise_sums() {
        let a = DMatrix::from_fn(5, 5, |i, j| {
            ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j { i as f64 } else { 0.0 }
        });
        let ev = eigenvalues(&a).unwrap();
        let mut sums: Vec<Complex64> = Vec::new();
        for i in 0..5 {
            for j in 0..i {
                sums.push(ev[i] + ev[j]);
            }
        }
        let bev = eigenvalues(&bialternate_sum(&a)).unwrap();
        assert_eq!(bev.len(), 10);
        for s in &sums {
            let d = bev
                .iter()
                .map(|z| (z - s).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-9, "sum {s} not found");
        }
    }

    #[test]
    fn default_set_critical_speed_is_about_59_2() {
        let p = BogieParams::default();
        let sm = simplified_state_matrices(&p);
        let sa = stability_analysis(&sm, 300.0).unwrap();
        let vcr = sa.critical_speed();
        assert!((vcr - 59.22).abs() < 0.05, "V_cr = {vcr}");
        // The spectral abscissa changes sign at V_cr to rounding.
        assert!(max_real_part(&sm, vcr * (1.0 - 1e-9)).unwrap() < 0.0);
        assert!(max_real_part(&sm, vcr * (1.0 + 1e-9)).unwrap() > 0.0);
        let h = sa.critical_hopf().expect("V_cr is a Hopf point");
        assert!(h.destabilising);
        assert!((h.frequency() - 5.84).abs() < 0.05, "f = {}", h.frequency());
    }

    /// Spectral abscissa on a dense grid: every sign change must lie in a reported
    /// interval boundary's neighbourhood, and every interval must be unstable inside.
    pub(super) fn check_against_sweep(p: &BogieParams, v_max: f64, n: usize) {
        let sm = simplified_state_matrices(p);
        let sa = stability_analysis(&sm, v_max).unwrap();
        let unstable_at = |v: f64| sa.intervals.iter().any(|&(a, b)| v > a && v < b);
        for k in 1..=n {
            let v = v_max * k as f64 / n as f64;
            let near_edge = sa
                .intervals
                .iter()
                .any(|&(a, b)| (v - a).abs() < 1e-6 * v_max || (v - b).abs() < 1e-6 * v_max);
            if near_edge {
                continue;
            }
            let g = max_real_part(&sm, v).unwrap();
            if g.abs() < 1e-9 {
                continue;
            }
            assert_eq!(
                g > 0.0,
                unstable_at(v),
                "V = {v}: g = {g}, intervals {:?}",
                sa.intervals
            );
        }
    }

    /// The pencil built literally from the matrix equations with nalgebra (slow, obvious).
    fn literal_pencil(sm: &StateMatrices) -> (DMatrix<f64>, DMatrix<f64>) {
        let k = -sm.a0.fixed_view::<4, 4>(4, 0).into_owned();
        let c0 = -sm.a0.fixed_view::<4, 4>(4, 4).into_owned();
        let c1 = -sm.a1.fixed_view::<4, 4>(4, 4).into_owned();
        let kt = k.transpose();
        let mut f0 = DMatrix::zeros(16, 16);
        let mut f1 = DMatrix::zeros(16, 16);
        for col in 0..16 {
            let mut r = Mat4::zeros();
            let mut s = Mat4::zeros();
            if col < 10 {
                let (i, j) = SYM[col];
                r[(i, j)] = 1.0;
                r[(j, i)] = 1.0;
            } else {
                let (i, j) = ANTI[col - 10];
                s[(i, j)] = 1.0;
                s[(j, i)] = -1.0;
            }
            let e1 = |c: &Mat4| k * s - s * kt - k * r * c.transpose() - c * r * kt;
            let e2 = |c: &Mat4| r * kt - k * r - c * s - s * c.transpose();
            let (a0, b0) = (e1(&c0), e2(&c0));
            let (a1, b1) = (e1(&c1) - e1(&Mat4::zeros()), e2(&c1) - e2(&Mat4::zeros()));
            for (row, &(p, q)) in SYM.iter().enumerate() {
                f0[(row, col)] = a0[(p, q)];
                f1[(row, col)] = a1[(p, q)];
            }
            for (row, &(p, q)) in ANTI.iter().enumerate() {
                f0[(10 + row, col)] = b0[(p, q)];
                f1[(10 + row, col)] = b1[(p, q)];
            }
        }
        (f0, f1)
    }

    #[test]
    fn closed_form_pencil_equals_the_literal_construction() {
        for p in random_sets(77, 20) {
            let sm = simplified_state_matrices(&p);
            let (f0, f1) = reduced_hopf_pencil(&sm).unwrap();
            let (g0, g1) = literal_pencil(&sm);
            for r in 0..16 {
                for c in 0..16 {
                    let tol = 1e-12 * (1.0 + g0.amax() + g1.amax());
                    assert!((f0[r * 16 + c] - g0[(r, c)]).abs() < tol, "F0[{r},{c}]");
                    assert!((f1[r * 16 + c] - g1[(r, c)]).abs() < tol, "F1[{r},{c}]");
                }
            }
        }
    }

    #[test]
    fn lu_solve_solves() {
        let n = 5;
        let mut a: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7 % 11) as f64) - 4.0 + if k % 6 == 0 { 9.0 } else { 0.0 })
            .collect();
        let a0 = a.clone();
        let mut b: Vec<f64> = (0..n * n).map(|k| (k % 3) as f64 + 0.5).collect();
        let b0 = b.clone();
        let (pmin, pmax) = lu_solve(&mut a, &mut b, n, n);
        assert!(pmin > 0.0 && pmax >= pmin);
        // Partial pivoting is backward stable: |b - A x| <= gamma(3n) |L| |U| |x|, with
        // ||L| |U|| <= n 2^(n-1) ||A|| (the growth factor's bound), plus the residual's own
        // n-term sums, gamma(n) |A| |x|.
        let g = crate::rounding::gamma;
        let amax = a0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let growth = (n * (1 << (n - 1))) as f64 * amax;
        let residual_bound = |x: &dyn Fn(usize) -> f64, r: usize| {
            let xs: f64 = (0..n).map(x).map(f64::abs).sum();
            let terms: f64 = (0..n).map(|t| (a0[r * n + t] * x(t)).abs()).sum();
            g(3 * n) * growth * xs + g(n) * terms
        };
        for r in 0..n {
            for c in 0..n {
                let ax: f64 = (0..n).map(|t| a0[r * n + t] * b[t * n + c]).sum();
                let bound = residual_bound(&|t| b[t * n + c], r);
                assert!((ax - b0[r * n + c]).abs() <= bound, "({r},{c})");
            }
        }
        // One right-hand side (the fast polish's kernel step): the first column of B.
        let mut a1 = a0.clone();
        let mut x: Vec<f64> = (0..n).map(|r| b0[r * n]).collect();
        assert!(lu_solve(&mut a1, &mut x, n, 1).0 > 0.0);
        for r in 0..n {
            let ax: f64 = (0..n).map(|t| a0[r * n + t] * x[t]).sum();
            assert!(
                (ax - b0[r * n]).abs() <= residual_bound(&|t| x[t], r),
                "row {r}"
            );
        }
        let mut sing = vec![1.0, 2.0, 2.0, 4.0];
        let mut rhs = vec![1.0, 0.0, 0.0, 1.0];
        assert_eq!(lu_solve(&mut sing, &mut rhs, 2, 2).0, 0.0);
    }

    #[test]
    fn reduced_pencil_has_the_bialternate_roots() {
        let mut compared = 0;
        for p in random_sets(2468, 300) {
            let sm = simplified_state_matrices(&p);
            let full = bialternate_candidates(&sm, 300.0).unwrap();
            let Some(reduced) = reduced_candidates(&sm, 300.0).unwrap() else {
                continue;
            };
            let keep =
                |v: &Vec<f64>| -> Vec<f64> { v.iter().copied().filter(|&x| x > 1e-3).collect() };
            let (f, r) = (keep(&full), keep(&reduced));
            assert_eq!(f.len(), r.len(), "{f:?} vs {r:?}");
            for (x, y) in f.iter().zip(&r) {
                assert!((x - y).abs() <= 1e-8 * x, "{x} vs {y}");
            }
            compared += 1;
        }
        assert!(compared > 250);
    }

    #[test]
    fn shift_free_and_shifted_pencils_give_the_same_candidates() {
        let mut compared = 0;
        for p in random_sets(97531, 300) {
            let sm = simplified_state_matrices(&p);
            let Some((f0, f1)) = reduced_hopf_pencil(&sm) else {
                continue;
            };
            let (Some(free), Some(shifted)) = (
                shift_free_candidates(&f0, &f1, 300.0).unwrap(),
                shifted_candidates(&f0, &f1, 300.0).unwrap(),
            ) else {
                continue;
            };
            assert_eq!(free.len(), shifted.len(), "{free:?} vs {shifted:?}");
            for (x, y) in free.iter().zip(&shifted) {
                assert!((x - y).abs() <= 1e-8 * x, "{x} vs {y}");
            }
            compared += 1;
        }
        assert!(compared > 250, "{compared}");
    }

    #[test]
    fn lockstep_critical_speeds_are_bitwise_those_of_single_calls() {
        let mut sets = random_sets(2024, 120);
        // A creep-free set (no candidates), a set with K singular (28 x 28 pencil), the
        // window sets and the default, among the random ones.
        sets.insert(
            3,
            BogieParams {
                mu_x: 0.0,
                mu_y: 0.0,
                ..BogieParams::default()
            },
        );
        sets.insert(
            9,
            BogieParams {
                k_y: 0.0,
                delta0: 0.0,
                ..BogieParams::default()
            },
        );
        sets.extend(fast_polish::window_sets());
        sets.push(BogieParams::default());
        let sms: Vec<StateMatrices> = sets.iter().map(simplified_state_matrices).collect();
        for v_max in [80.0, 300.0] {
            for size in 1..=4 {
                for group in sms.chunks(size) {
                    let refs: Vec<&StateMatrices> = group.iter().collect();
                    let together = critical_speeds_lockstep(&refs, v_max);
                    for (sm, t) in group.iter().zip(together) {
                        let alone = critical_speed(sm, v_max).map(f64::to_bits);
                        assert_eq!(t.map(f64::to_bits).ok(), alone.ok());
                    }
                }
            }
        }
        let one = [&sms[0]];
        assert!(critical_speeds_lockstep(&one, f64::NAN)[0].is_err());
    }

    #[test]
    fn the_low_speed_certificate_agrees_with_sampling() {
        // The shift-free spread bound must keep every root above the floor.
        const { assert!(SHIFT_FREE_MAX_SPREAD * LOW_SPEED_FLOOR <= 1.0) };
        let (mut certified, mut sets) = (0, 0);
        for p in random_sets(8642, 300) {
            let sm = simplified_state_matrices(&p);
            for v_max in [80.0, 300.0] {
                let scan = Scan::new(&sm, v_max).unwrap();
                sets += 1;
                if scan.low_speed_stable {
                    certified += 1;
                    assert!(
                        stability_sign(&sm, scan.samples[0]).unwrap().is_lt(),
                        "{p:?}"
                    );
                }
            }
        }
        assert!(certified > sets / 2, "{certified} of {sets}");
        let sm = simplified_state_matrices(&BogieParams::default());
        assert!(Scan::new(&sm, 300.0).unwrap().low_speed_stable);
        // No conicity and no lateral stiffness: K is singular, the limit does not decide.
        let p = BogieParams {
            delta0: 0.0,
            k_y: 0.0,
            ..BogieParams::default()
        };
        assert!(!stable_at_low_speed(&simplified_state_matrices(&p)));
    }

    #[test]
    fn the_hurwitz_certificate_never_contradicts_the_eigenvalues() {
        let mut next = crate::eigen::hqr::tests::uniform(4242);
        let (mut certified, mut comfortable) = (0, 0);
        for case in 0..4000 {
            // Eigenvalues chosen: two pairs or real values, real parts from clearly
            // negative through zero and the margin to clearly positive, moduli spread over
            // up to six decades; then a random similarity.
            let scale = 10f64.powf(3.0 * next());
            let re = |x: f64| match case % 4 {
                0 => x,                                  // anywhere in (-1, 1)
                1 => 0.5 * (x + 1.0),                    // right half-plane
                2 => LOW_SPEED_MARGIN * (1.0 + 2.0 * x), // around the margin
                _ => 1e-12 * x,                          // on the axis to rounding
            };
            let mut d = Mat4::zeros();
            for blk in 0..2 {
                let (r0, w) = (re(next()) * scale, next().abs() * scale);
                let o = 2 * blk;
                if case % 3 == 0 {
                    d[(o, o)] = r0;
                    d[(o + 1, o + 1)] = re(next()) * scale + 0.5 * scale * next().abs();
                } else {
                    d[(o, o)] = r0;
                    d[(o + 1, o + 1)] = r0;
                    d[(o, o + 1)] = w;
                    d[(o + 1, o)] = -w;
                }
            }
            let v = Mat4::from_fn(|_, _| next()) + Mat4::identity() * 2.0;
            let Some(v_inv) = v.try_inverse() else {
                continue;
            };
            let g = v * d * v_inv;
            let by_eigenvalues = right_half_plane_by_eigenvalues(&g);
            if hurwitz_certifies(&g) {
                certified += 1;
                assert!(by_eigenvalues, "case {case}: certified, but {g:?}");
            }
            if case % 4 == 1 {
                comfortable += 1;
            }
        }
        // The certificate decides most sets with a real margin (the point of having it).
        assert!(certified > comfortable / 2, "{certified} of {comfortable}");
        // On the axis, or inside the margin: never certified.
        let rotation = Mat4::from_fn(|i, j| match (i, j) {
            (0, 1) | (2, 3) => 1.0,
            (1, 0) | (3, 2) => -1.0,
            _ => 0.0,
        });
        assert!(!hurwitz_certifies(&rotation));
        assert!(!hurwitz_certifies(&(rotation + Mat4::identity() * 1e-7)));
        assert!(hurwitz_certifies(&(rotation + Mat4::identity() * 1e-3)));
        assert!(!hurwitz_certifies(&Mat4::zeros()));
        assert!(!hurwitz_certifies(&Mat4::from_element(f64::NAN)));
        // The default set's C1^-1 K is decided by it.
        let (k, _, c1) = simplified_state_matrices(&BogieParams::default()).blocks();
        assert!(hurwitz_certifies(&(c1.try_inverse().unwrap() * k)));
    }

    #[test]
    fn inverse_power_of_two_is_the_nearest_power() {
        for m in [
            1.0,
            1.41,
            1.42,
            0.75,
            3.0,
            1e-300,
            5e-324,
            1e300,
            f64::MAX,
            123.456,
        ] {
            let want = (-m.log2().round()).exp2();
            assert_eq!(inverse_power_of_two(m), want, "{m}");
        }
        for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(inverse_power_of_two(m), 1.0);
        }
    }

    #[test]
    fn divergence_at_every_speed_starts_at_zero() {
        // k_y x 100 makes det K < 0: a real eigenvalue is positive at every speed.
        let p = BogieParams {
            k_y: 5e7,
            ..BogieParams::default()
        };
        let sm = simplified_state_matrices(&p);
        let sa = stability_analysis(&sm, 300.0).unwrap();
        assert_eq!(sa.intervals, vec![(0.0, 300.0)]);
        assert_eq!(sa.critical_speed(), 0.0);
        for v in [1e-3, 0.1, 10.0, 299.0] {
            assert!(max_real_part(&sm, v).unwrap() > 0.0);
        }
    }

    #[test]
    fn first_crossing_equals_the_full_analysis_bitwise() {
        for p in random_sets(1357, 200) {
            let sm = simplified_state_matrices(&p);
            for v_max in [80.0, 300.0] {
                let full = stability_analysis(&sm, v_max).unwrap().critical_speed();
                assert_eq!(
                    critical_speed(&sm, v_max).unwrap().to_bits(),
                    full.to_bits()
                );
            }
        }
    }

    #[test]
    fn default_set_matches_a_dense_sweep() {
        check_against_sweep(&BogieParams::default(), 300.0, 3000);
    }

    #[test]
    fn random_sets_match_a_dense_sweep() {
        for p in random_sets(987654321, 25) {
            check_against_sweep(&p, 300.0, 600);
        }
    }
}

#[cfg(test)]
mod regression {
    use super::*;
    use crate::model::simplified_state_matrices;
    use crate::params::BogieParams;

    /// A random set (found by the Python suite) on which the 28 x 28 QR iteration once
    /// failed to converge within 30 iterations per eigenvalue.
    #[test]
    fn qr_on_the_bialternate_matrix_converges_for_a_clustered_set() {
        let p = BogieParams {
            m_f: 1796.3588950779715,
            m_r: 4450.937990215718,
            I_f: 969.4180920258575,
            I_r: 1897.8543535545057,
            k_x: 180538.11304763876,
            k_y: 1749657.3731893883,
            c_x: 8000.479362091642,
            c_y: 3172.6880792833035,
            k_s: 210304.90133890643,
            c_s: 31373.401738611927,
            K_b: 126877.34443998244,
            s: 5.127276399210613,
            s_a: 2.179692371923459,
            l: 1.561646859602364,
            r0: 1.339714461388067,
            delta0: 0.04961382159547933,
            Q: 120571.96803496151,
            mu_x: 91.5809816553204,
            mu_y: 292.4179349748432,
            ..BogieParams::default()
        };
        let sm = simplified_state_matrices(&p);
        let sa = stability_analysis(&sm, 300.0).unwrap();
        assert_eq!(sa.intervals.len(), 1);
        let vcr = sa.critical_speed();
        assert!(max_real_part(&sm, vcr * (1.0 - 1e-9)).unwrap() < 0.0);
        assert!(max_real_part(&sm, vcr * (1.0 + 1e-9)).unwrap() > 0.0);
        super::tests::check_against_sweep(&p, 300.0, 3000);
    }
}

#[cfg(test)]
mod fast_polish {
    use super::*;
    use crate::model::simplified_state_matrices;
    use crate::params::testing::random_sets;
    use crate::params::BogieParams;

    /// The window set of tests/param_sets.py: unstable on about (85.87, 102.91) and
    /// (153.20, 300) m/s; and its narrow-window neighbour (about (94.271, 94.556) m/s).
    pub(super) fn window_sets() -> [BogieParams; 2] {
        let w = BogieParams {
            m_f: 6240.0,
            m_r: 975.0,
            I_f: 1460.0,
            I_r: 1220.0,
            k_x: 142000.0,
            k_y: 647000.0,
            c_x: 2570.0,
            c_y: 9580.0,
            k_s: 559000.0,
            c_s: 38800.0,
            K_b: 192000.0,
            s: 0.387,
            s_a: 1.46,
            l: 1.41,
            r0: 0.523,
            delta0: 0.072,
            Q: 106000.0,
            mu_x: 54.9,
            mu_y: 158.0,
            ..BogieParams::default()
        };
        let narrow = BogieParams {
            k_s: 419000.0,
            r0: 0.533,
            m_f: 6044.0,
            ..w
        };
        [w, narrow]
    }

    /// Every candidate of `p`: (fast polish, robust polish). The fast polish starts from
    /// the kernel read off the shift-free solve's Hessenberg form where there is one;
    /// whenever the start from a fresh factorisation of the pencil also answers, the two
    /// agree to rounding.
    type Polished = Vec<(Option<HopfPoint>, Option<HopfPoint>)>;
    fn both_polishes(p: &BogieParams, v_max: f64) -> Polished {
        let sm = simplified_state_matrices(p);
        let scan = Scan::new(&sm, v_max).unwrap();
        (0..scan.candidates.len())
            .map(|i| {
                let (v, lo, hi) = (scan.candidates[i], scan.samples[i], scan.samples[i + 1]);
                let fast = fast_hopf(&sm, v, lo, hi, scan.solve.as_deref());
                if let (Some(a), Some(b)) = (&fast, &fast_hopf(&sm, v, lo, hi, None)) {
                    assert!((a.speed - b.speed).abs() <= 1e-12 * a.speed, "{a:?} {b:?}");
                    assert_eq!(a.destabilising, b.destabilising);
                }
                (fast, polish_hopf(&sm, v, lo, hi).unwrap())
            })
            .collect()
    }

    /// Whenever the fast path answers, the robust 8 x 8 path finds the same Hopf point:
    /// speed to 1e-9, frequency to 1e-8, the same crossing direction. (Both are exact to
    /// their conditioning: slow crossings at low speed, where `|A| ~ 1e7`, are determined
    /// only to ~1e-10; on 20 000 random sets the worst difference was 1.5e-10.)
    fn check_agreement(polished: &Polished) -> (usize, usize) {
        let (mut fast, mut robust) = (0, 0);
        for (f, r) in polished {
            robust += usize::from(r.is_some());
            let Some(f) = f else { continue };
            fast += 1;
            let r = r.expect("the fast path found a Hopf point the robust one did not");
            assert!(
                (f.speed - r.speed).abs() <= 1e-9 * r.speed,
                "{f:?} vs {r:?}"
            );
            assert!((f.eigenvalue.im - r.eigenvalue.im).abs() <= 1e-8 * r.eigenvalue.im);
            assert_eq!(f.destabilising, r.destabilising, "{f:?} vs {r:?}");
        }
        (fast, robust)
    }

    #[test]
    fn fast_polish_agrees_with_the_robust_path_on_random_sets() {
        let (mut fast, mut robust) = (0, 0);
        for p in random_sets(4242, 2000) {
            let (f, r) = check_agreement(&both_polishes(&p, 300.0));
            fast += f;
            robust += r;
        }
        // The fast path decides nearly every Hopf point.
        assert!(
            robust > 1500 && fast * 100 >= robust * 99,
            "{fast} of {robust}"
        );
    }

    #[test]
    fn fast_polish_agrees_on_restabilising_windows() {
        for p in window_sets() {
            let polished = both_polishes(&p, 300.0);
            let (fast, robust) = check_agreement(&polished);
            assert_eq!(fast, robust);
            let directions: Vec<bool> = polished
                .iter()
                .filter_map(|(f, _)| f.map(|h| h.destabilising))
                .collect();
            // Up into the window, down out of it, up again.
            assert!(
                directions.windows(3).any(|w| w == [true, false, true]),
                "{directions:?}"
            );
        }
    }

    /// NARROW_SET with k_s across the point where its window closes (0.7884518 above
    /// 418646 N/m, found by bisection): within ~1e-12 relative of it, whether the window is
    /// there is rounding (the pencil's two roots of the window merge). At every k_s both
    /// functions must give bitwise the same critical speed: the window's start, or the
    /// crossing at about 145.31 m/s once it has closed. A reported window is unstable
    /// inside or of zero length (a touch: the pair reached the axis to rounding and the
    /// segment after it is clearly stable), and the speeds after it are stable. (At the
    /// value first found, the shifted pencil gave a touch; the shift-free one gives the
    /// closed window there and a resolved one 1e-13 relative higher.)
    #[test]
    fn a_closing_window_is_resolved_the_same_by_both_functions() {
        let (mut windows, mut closed) = (0, 0);
        for i in 0..60 {
            let p = BogieParams {
                k_s: 418646.7884515 + i as f64 * 2e-8,
                ..window_sets()[1]
            };
            let sm = simplified_state_matrices(&p);
            let sa = stability_analysis(&sm, 300.0).unwrap();
            let vcr = critical_speed(&sm, 300.0).unwrap();
            assert_eq!(sa.critical_speed().to_bits(), vcr.to_bits(), "{sa:?}");
            let last = *sa.intervals.last().unwrap();
            assert!((last.0 - 145.313).abs() < 0.01 && last.1 == 300.0, "{sa:?}");
            match sa.intervals.len() {
                1 => closed += 1,
                2 => {
                    windows += 1;
                    let (a, b) = sa.intervals[0];
                    assert!(
                        (a - 94.4133).abs() < 1e-3 && b < 94.42 && a == vcr,
                        "{sa:?}"
                    );
                    if b > a {
                        // Unstable, or neutral to rounding (-2.3e-13 1/s for a window
                        // 7e-6 m/s wide, against max|A| ~ 1e3).
                        let mid = 0.5 * (a + b);
                        let inside = max_real_part(&sm, mid).unwrap();
                        assert!(inside >= -1e-13 * sm.at(mid).amax(), "{inside} {sa:?}");
                    }
                    assert!(max_real_part(&sm, 0.5 * (b + last.0)).unwrap() < 0.0);
                }
                _ => panic!("{sa:?}"),
            }
        }
        assert!(
            windows > 0 && closed > 0,
            "{windows} windows, {closed} closed"
        );
    }

    #[test]
    fn fast_polish_declines_what_it_cannot_decide() {
        let sm = simplified_state_matrices(&BogieParams::default());
        let v = stability_analysis(&sm, 300.0).unwrap().critical_speed();
        let fresh = |sm: &StateMatrices, u: f64| {
            hopf_newton::pencil_kernel(sm, u).and_then(|z| hopf_newton::omega_squared(sm, u, &z))
        };
        let scan = Scan::new(&sm, 300.0).unwrap();
        for solve in [None, scan.solve.as_deref()] {
            // A window that excludes the root: Newton leaves it, the robust path decides.
            assert!(fast_hopf(&sm, v, 0.5 * v, v * (1.0 - 1e-7), solve).is_none());
            assert!(fast_hopf(&sm, v, 0.5 * v, 1.5 * v, solve).is_some());
        }
        // Not a root of the pencil: the kernel has no Hopf structure.
        assert!(fresh(&sm, 1.0 / (0.8 * v)).is_none());
        let z = scan
            .solve
            .as_ref()
            .unwrap()
            .kernel(1.0 / (0.8 * v))
            .unwrap();
        assert!(hopf_newton::omega_squared(&sm, 1.0 / (0.8 * v), &z).is_none());
        // Singular K (no lateral or yaw stiffness at all): no reduced pencil.
        let free = BogieParams {
            k_x: 0.0,
            k_y: 0.0,
            k_s: 0.0,
            K_b: 0.0,
            delta0: 0.0,
            ..BogieParams::default()
        };
        let smf = simplified_state_matrices(&free);
        assert!(fresh(&smf, 1.0 / 50.0).is_none());
    }

    #[test]
    fn fast_polish_declines_neutral_saddles_and_off_axis_pairs() {
        // Candidates that are no Hopf point (the robust path says None) are declined.
        let mut declined = 0;
        for p in random_sets(97531, 300) {
            for (f, r) in both_polishes(&p, 300.0) {
                if r.is_none() {
                    assert!(f.is_none());
                    declined += 1;
                }
            }
        }
        assert!(
            declined > 0,
            "no candidate without a Hopf point in the sample"
        );
    }
}

#[cfg(test)]
mod graded {
    use super::*;
    use crate::model::simplified_state_matrices;
    use crate::params::BogieParams;

    /// A wheelset mass of 1e-9 kg scales two rows of `M^-1 K` by 1e12: the unequilibrated
    /// pivot tests rejected every shift (ConvergenceError). The critical speed must be the
    /// sign change of the spectral abscissa (62.2448... m/s by the NumPy reference's sweep).
    #[test]
    fn tiny_wheelset_mass_gives_the_sweep_critical_speed() {
        let p = BogieParams {
            m_f: 1e-9,
            ..BogieParams::default()
        };
        let sm = simplified_state_matrices(&p);
        assert!(reduced_hopf_pencil(&sm).is_some());
        let sa = stability_analysis(&sm, 300.0).unwrap();
        let vcr = sa.critical_speed();
        // The slow eigenvalues carry rounding noise ~5e-6 1/s here (see noise_scale), so
        // V_cr is known to ~1e-6 relative; the reference's bisection gives 62.24483829.
        assert!((vcr - 62.24483829).abs() < 1e-5 * vcr, "V_cr = {vcr}");
        assert!(max_real_part(&sm, vcr * (1.0 - 1e-5)).unwrap() < 0.0);
        assert!(max_real_part(&sm, vcr * (1.0 + 1e-5)).unwrap() > 0.0);
        assert_eq!(critical_speed(&sm, 300.0).unwrap().to_bits(), vcr.to_bits());
        super::tests::check_against_sweep(&p, 300.0, 3000);
        // The 28 x 28 fallback finds the same roots once equilibrated.
        // (The 28 x 28 pencil also has roots at V = 0.)
        let mut full = bialternate_candidates(&sm, 300.0).unwrap();
        full.retain(|&v| v > 1e-3);
        let reduced = reduced_candidates(&sm, 300.0).unwrap().unwrap();
        assert_eq!(full.len(), reduced.len(), "{full:?} vs {reduced:?}");
        for (x, y) in full.iter().zip(&reduced) {
            assert!((x - y).abs() <= 1e-6 * x, "{x} vs {y}");
        }
    }
}

#[cfg(test)]
mod singular_pencils {
    use super::*;
    use crate::model::simplified_state_matrices;
    use crate::params::BogieParams;

    /// Found by the hypothesis tests: no axlebox stiffness, no bending, no conicity. A has
    /// a triple zero eigenvalue (a Jordan chain) at every speed, so both Hopf pencils are
    /// singular at every shift: refused with a ConvergenceError that says so.
    #[test]
    fn persistent_zero_jordan_chain_is_refused() {
        let p = BogieParams {
            k_x: 0.0,
            k_y: 0.0,
            c_x: 0.0,
            c_s: 0.0,
            K_b: 0.0,
            s_a: 0.0,
            delta0: 0.0,
            ..BogieParams::default()
        };
        let sm = simplified_state_matrices(&p);
        let err = critical_speed(&sm, 300.0).unwrap_err();
        assert!(err.to_string().contains("singular at every shift"), "{err}");
    }

    /// mu_x = mu_y = 0: A does not depend on V; with K singular the pencils are constant
    /// and singular. Stability is the same at every speed.
    #[test]
    fn speed_independent_state_matrix_has_no_candidates() {
        let p = BogieParams {
            k_y: 0.0,
            c_x: 0.0,
            c_y: 0.0,
            k_s: 0.0,
            s_a: 0.0,
            mu_x: 0.0,
            mu_y: 0.0,
            ..BogieParams::default()
        };
        let sm = simplified_state_matrices(&p);
        assert_eq!(hopf_candidates(&sm, 300.0).unwrap(), Vec::<f64>::new());
        super::tests::check_against_sweep(&p, 300.0, 300);
    }

    /// Found by the hypothesis tests: critical_speed gave 295.947 m/s (a destabilising Hopf
    /// crossing) while stability_analysis sampled the segment after it as neutral and
    /// reported no interval.
    #[test]
    fn first_crossing_and_full_analysis_agree_on_a_near_neutral_crossing() {
        let p = BogieParams {
            m_r: 1.5,
            I_r: 9000.0,
            c_x: 0.0,
            k_s: 5e6,
            c_s: 0.0,
            K_b: 0.0,
            s_a: 1e4,
            delta0: 0.0,
            Q: 600.0,
            mu_x: 0.0,
            nu: 0.0,
            ..BogieParams::default()
        };
        let sm = simplified_state_matrices(&p);
        let full = stability_analysis(&sm, 300.0).unwrap().critical_speed();
        assert_eq!(
            critical_speed(&sm, 300.0).unwrap().to_bits(),
            full.to_bits()
        );
    }
}
