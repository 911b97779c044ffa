//! A balanced, capped eigenvalue routine for small real nonsymmetric matrices.
//!
//! Three classical steps (Wilkinson & Reinsch, Handbook for Automatic Computation II):
//! 1. balancing by powers of two (exact similarity, Parlett-Reinsch);
//! 2. reduction to upper Hessenberg form by Householder reflections;
//! 3. the Francis double-shift QR iteration on the Hessenberg matrix, with an exceptional
//!    shift after every 10 iterations without deflation (alternating between the bottom
//!    and the top of the active block, as LAPACK's `dlahqr` does), and a hard cap of
//!    [`max_iterations_per_eigenvalue`] iterations per deflation.
//!
//! nalgebra's Schur iteration has no exceptional shifts: it stalls on matrices such as a
//! cyclic permutation (every eigenvalue on the unit circle) and, without a cap, loops
//! forever. This routine converges on those and reports non-convergence as an error.
//!
//! Matrices are dense, row-major `n x n` slices.

use num_complex::Complex64;

use super::lanes4;
use crate::error::{BogieError, Result};

/// Iterations allowed for one eigenvalue (or pair) to deflate in an `n x n` matrix:
/// `30 max(10, n)`, LAPACK's `dlahqr` budget. Typical use needs 2 to 4.
pub fn max_iterations_per_eigenvalue(n: usize) -> usize {
    30 * n.max(10)
}
const MAX_BALANCE_SWEEPS: usize = 100;

#[inline(always)]
fn at(a: &[f64], n: usize, i: usize, j: usize) -> f64 {
    a[i * n + j]
}

/// The matrix order, either a compile-time constant (so that the common sizes 4, 8, 16
/// and 28 get code specialised for them) or a run-time value.
trait Order: Copy {
    fn get(self) -> usize;
}

#[derive(Clone, Copy)]
struct Fixed<const N: usize>;
impl<const N: usize> Order for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

#[derive(Clone, Copy)]
struct Dynamic(usize);
impl Order for Dynamic {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

/// Calls `$f` with the order as a constant for the specialised sizes.
macro_rules! dispatch {
    ($n:expr, $f:ident ( $($arg:expr),* )) => {
        match $n {
            4 => $f($($arg,)* Fixed::<4>),
            8 => $f($($arg,)* Fixed::<8>),
            16 => $f($($arg,)* Fixed::<16>),
            28 => $f($($arg,)* Fixed::<28>),
            other => $f($($arg,)* Dynamic(other)),
        }
    };
}

/// Balances the row-major `n x n` matrix in place by a diagonal similarity of powers of
/// two, at most `MAX_BALANCE_SWEEPS` sweeps. The eigenvalues do not change.
pub fn balance(a: &mut [f64], n: usize) {
    dispatch!(n, balance_g(a, None))
}

/// [`balance`] for order 16, multiplying `scale[i]` by the factor applied to column `i`
/// (row `i` gets its inverse): the result is `D^-1 A D` with `D` the factors' product.
pub(crate) fn balance_scaled(a: &mut [f64], scale: &mut [f64; LOCKSTEP_N]) {
    balance_g(a, Some(scale), Fixed::<LOCKSTEP_N>);
}

#[inline(always)]
fn balance_g(a: &mut [f64], mut scale: Option<&mut [f64; LOCKSTEP_N]>, order: impl Order) {
    let n = order.get();
    assert!(
        scale.is_none() || n == LOCKSTEP_N,
        "scales are kept for order 16"
    );
    for _ in 0..MAX_BALANCE_SWEEPS {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += at(a, n, j, i).abs();
                    r += at(a, n, i, j).abs();
                }
            }
            if let Some(f) = balance_scale(c, r) {
                converged = false;
                if let Some(d) = scale.as_deref_mut() {
                    d[i] *= f;
                }
                // f is a power of two in [1e-300, 1e300]: 1/f is exact, and so is x / f =
                // x * (1/f) (a multiplication instead of a division).
                let inv = 1.0 / f;
                for j in 0..n {
                    a[j * n + i] *= f;
                    a[i * n + j] *= inv;
                }
            }
        }
        if converged {
            return;
        }
    }
}

/// The power of two `f` by which balancing scales column `i` (and row `i` by `1/f`), given
/// the column's and the row's off-diagonal absolute sums `c` and `r`; `None` when the
/// index is left alone (a zero sum, or less than a 5 % reduction of `c + r`).
#[inline(always)]
fn balance_scale(mut c: f64, mut r: f64) -> Option<f64> {
    if c == 0.0 || r == 0.0 {
        return None;
    }
    let s = c + r;
    let mut f = 1.0;
    // Bounded: finite doubles differ by at most 2^2100.
    while c < r / 2.0 && f < 1e300 {
        c *= 2.0;
        r /= 2.0;
        f *= 2.0;
    }
    while c >= r * 2.0 && f > 1e-300 {
        c /= 2.0;
        r *= 2.0;
        f /= 2.0;
    }
    (c + r < 0.95 * s).then_some(f)
}

/// Reduces the row-major matrix to upper Hessenberg form in place (Householder
/// similarity transformations); entries below the subdiagonal are set to zero.
pub fn hessenberg(a: &mut [f64], n: usize) {
    dispatch!(n, hessenberg_g(a))
}

#[inline(always)]
fn hessenberg_g(a: &mut [f64], order: impl Order) {
    let n = order.get();
    let (mut v_stack, mut w_stack) = ([0.0; 64], [0.0; 64]);
    let (mut v_heap, mut w_heap) = (Vec::new(), Vec::new());
    let (v, w): (&mut [f64], &mut [f64]) = if n <= 64 {
        (&mut v_stack[..n], &mut w_stack[..n])
    } else {
        v_heap.resize(n, 0.0);
        w_heap.resize(n, 0.0);
        (&mut v_heap, &mut w_heap)
    };
    for k in 0..n.saturating_sub(2) {
        // Reflector that zeroes a[k+2.., k].
        let mut alpha = 0.0;
        for i in (k + 1)..n {
            alpha += at(a, n, i, k) * at(a, n, i, k);
        }
        let norm = alpha.sqrt();
        if norm == 0.0 {
            continue;
        }
        let x0 = at(a, n, k + 1, k);
        let beta = if x0 >= 0.0 { -norm } else { norm };
        // v = x - beta e1, H = I - 2 v v^T / (v^T v)
        for i in (k + 1)..n {
            v[i] = at(a, n, i, k);
        }
        v[k + 1] -= beta;
        let vtv: f64 = ((k + 1)..n).map(|i| v[i] * v[i]).sum();
        if vtv == 0.0 {
            continue;
        }
        let tau = 2.0 / vtv;
        // A <- H A (rows k+1..n, columns k..n): w = v^T A row by row (contiguous in
        // row-major storage), then A -= tau v w^T.
        w[k..n].fill(0.0);
        for i in (k + 1)..n {
            let vi = v[i];
            for (wj, aij) in w[k..n].iter_mut().zip(&a[i * n + k..i * n + n]) {
                *wj += vi * aij;
            }
        }
        for i in (k + 1)..n {
            let f = tau * v[i];
            for (aij, wj) in a[i * n + k..i * n + n].iter_mut().zip(&w[k..n]) {
                *aij -= f * wj;
            }
        }
        // A <- A H (all rows, columns k+1..n)
        let vk = &v[k + 1..n];
        for row in a.chunks_exact_mut(n) {
            let seg = &mut row[k + 1..n];
            let dot: f64 = seg.iter().zip(vk).map(|(x, y)| x * y).sum();
            let f = tau * dot;
            for (x, y) in seg.iter_mut().zip(vk) {
                *x -= f * y;
            }
        }
        a[(k + 1) * n + k] = beta;
        for i in (k + 2)..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// Reduces the row-major matrix to upper Hessenberg form in place by Gaussian elimination
/// with partial pivoting (stabilised elementary similarity transformations, EISPACK's
/// `elmhes`); entries below the subdiagonal are set to zero.
///
/// Half the flops of [`hessenberg`] (`5/3 n^3` against `10/3 n^3`) and, like Gaussian
/// elimination, backward stable in practice though not provably (the pivots bound each
/// multiplier by 1, not the growth). For matrices whose eigenvalues are only a starting
/// point: the 16 x 16 Hopf pencil, whose roots are polished afterwards.
pub fn hessenberg_elimination(a: &mut [f64], n: usize) {
    dispatch!(n, elmhes_g(a, None))
}

/// [`hessenberg_elimination`] for order 16, keeping the form and its transformations in
/// `form` (for [`EliminationForm::null_vector`]); `a` is reduced exactly as by
/// `hessenberg_elimination`.
pub(crate) fn hessenberg_elimination_kept(a: &mut [f64], form: &mut EliminationForm) {
    elmhes_g(a, Some(form), Fixed::<LOCKSTEP_N>);
}

#[inline(always)]
fn elmhes_g(a: &mut [f64], mut form: Option<&mut EliminationForm>, order: impl Order) {
    let n = order.get();
    assert!(
        form.is_none() || n == LOCKSTEP_N,
        "forms are kept for order 16"
    );
    let mut y_stack = [0.0; 64];
    let mut y_heap = Vec::new();
    let y: &mut [f64] = if n <= 64 {
        &mut y_stack[..n]
    } else {
        y_heap.resize(n, 0.0);
        &mut y_heap
    };
    for m in 1..n.saturating_sub(1) {
        // Pivot: the largest entry of column m-1 on or below row m.
        let (mut x, mut piv) = (0.0_f64, m);
        for j in m..n {
            if a[j * n + m - 1].abs() > x.abs() {
                x = a[j * n + m - 1];
                piv = j;
            }
        }
        if let Some(f) = form.as_deref_mut() {
            f.swaps[m] = piv as u8;
        }
        if piv != m {
            for j in (m - 1)..n {
                a.swap(piv * n + j, m * n + j);
            }
            for row in a.chunks_exact_mut(n) {
                row.swap(piv, m);
            }
        }
        if x == 0.0 {
            continue;
        }
        // A <- L^-1 A: row i -= y_i row m (columns m..n), y_i = a[i, m-1] / x.
        let mut any = false;
        for i in (m + 1)..n {
            let yi = a[i * n + m - 1] / x;
            y[i] = yi;
            if let Some(f) = form.as_deref_mut() {
                f.h[i * n + m - 1] = yi;
            }
            a[i * n + m - 1] = 0.0;
            if yi != 0.0 {
                any = true;
                let (upper, lower) = a.split_at_mut(i * n);
                for (t, s) in lower[m..n].iter_mut().zip(&upper[m * n + m..m * n + n]) {
                    *t -= yi * s;
                }
            }
        }
        if !any {
            continue;
        }
        // A <- A L: column m += sum_i y_i column i, row by row (contiguous).
        let ys = &y[m + 1..n];
        for row in a.chunks_exact_mut(n) {
            let dot: f64 = row[m + 1..n].iter().zip(ys).map(|(r, w)| r * w).sum();
            row[m] += dot;
        }
    }
    if let Some(f) = form {
        f.keep_hessenberg(|i, j| a[i * n + j]);
    }
}

/// [`hessenberg_elimination_kept`] then [`hessenberg_eigenvalues_capped`] (the default
/// cap) on the row-major 16 x 16 `a` (consumed).
pub(crate) fn eigenvalues_kept(
    a: &mut [f64],
    form: &mut EliminationForm,
) -> Result<Vec<Complex64>> {
    hessenberg_elimination_kept(a, form);
    hessenberg_eigenvalues_capped(a, LOCKSTEP_N, max_iterations_per_eigenvalue(LOCKSTEP_N))
}

/// A Hessenberg form `H = T^-1 A T` by elimination ([`hessenberg_elimination_kept`],
/// [`eigenvalues_lockstep_elimination`]) kept beside the QR iteration, which destroys its
/// own copy: `H` in the Hessenberg pattern, the multipliers of step `m` below it in column
/// `m - 1` (EISPACK's storage), and the row swap of each step. `T = P_1 L_1 ... P_14 L_14`.
#[derive(Clone)]
pub(crate) struct EliminationForm {
    h: [f64; LOCKSTEP_N * LOCKSTEP_N],
    swaps: [u8; LOCKSTEP_N],
}

impl Default for EliminationForm {
    fn default() -> Self {
        EliminationForm {
            h: [0.0; LOCKSTEP_N * LOCKSTEP_N],
            swaps: std::array::from_fn(|i| i as u8),
        }
    }
}

impl EliminationForm {
    /// Copies the Hessenberg pattern (`j >= i - 1`) of the reduced matrix, read by `e(i, j)`.
    #[inline(always)]
    fn keep_hessenberg(&mut self, e: impl Fn(usize, usize) -> f64) {
        const N: usize = LOCKSTEP_N;
        for i in 0..N {
            for j in i.saturating_sub(1)..N {
                self.h[i * N + j] = e(i, j);
            }
        }
    }

    /// A null vector of `A - shift I` (`A` the matrix before the reduction) when `shift` is
    /// an eigenvalue to rounding: one step of inverse iteration on `H - shift I` (Gaussian
    /// elimination with partial pivoting along the subdiagonal, `O(n^2)`) from a fixed start
    /// with no special structure, mapped back by `T`. `None` if the result is not finite
    /// (or `H` is zero).
    pub(crate) fn null_vector(&self, shift: f64) -> Option<[f64; LOCKSTEP_N]> {
        const N: usize = LOCKSTEP_N;
        let mut u = [[0.0_f64; N]; N];
        for (i, row) in u.iter_mut().enumerate() {
            for j in i.saturating_sub(1)..N {
                row[j] = self.h[i * N + j];
            }
            row[i] -= shift;
        }
        let mut x: [f64; N] = std::array::from_fn(|i| 1.0 + 0.1 * i as f64);
        // An exactly zero pivot (shift an eigenvalue of a leading block to the last bit)
        // becomes eps |H|, as in EISPACK's invit: the solve then still gives the null vector.
        let tiny = || f64::EPSILON * hessenberg_norm(&self.h, N);
        for k in 0..N - 1 {
            if u[k + 1][k].abs() > u[k][k].abs() {
                // Both rows are zero left of column k.
                let (top, bottom) = u.split_at_mut(k + 1);
                top[k][k..].swap_with_slice(&mut bottom[0][k..]);
                x.swap(k, k + 1);
            }
            if u[k][k] == 0.0 {
                u[k][k] = tiny();
            }
            let f = u[k + 1][k] / u[k][k];
            let (top, bottom) = u.split_at_mut(k + 1);
            for (b, t) in bottom[0][k..].iter_mut().zip(&top[k][k..]) {
                *b -= f * t;
            }
            x[k + 1] -= f * x[k];
        }
        if u[N - 1][N - 1] == 0.0 {
            u[N - 1][N - 1] = tiny();
        }
        // Back substitution with the pivots' reciprocals (independent of one another), and
        // the term of the newest x[k + 1] added last, so that the rest of each sum does not
        // wait for it.
        let inv: [f64; N] = std::array::from_fn(|k| 1.0 / u[k][k]);
        for k in (0..N).rev() {
            let mut s = 0.0;
            for j in (k + 2..N).rev() {
                s += u[k][j] * x[j];
            }
            if k + 1 < N {
                s += u[k][k + 1] * x[k + 1];
            }
            x[k] = (x[k] - s) * inv[k];
        }
        // x <- T x = P_1 L_1 (P_2 L_2 (... x)): L_m adds y_i x_m to x_i (i > m).
        for m in (1..N - 1).rev() {
            let xm = x[m];
            for i in m + 1..N {
                x[i] += self.h[i * N + m - 1] * xm;
            }
            x.swap(m, usize::from(self.swaps[m]));
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// Eigenvalues of an upper Hessenberg matrix (destroyed) by the Francis double-shift QR
/// iteration. At most [`max_iterations_per_eigenvalue`] iterations per deflation.
pub fn hessenberg_eigenvalues(h: &mut [f64], n: usize) -> Result<Vec<Complex64>> {
    hessenberg_eigenvalues_capped(h, n, max_iterations_per_eigenvalue(n))
}

/// [`hessenberg_eigenvalues`] with an explicit cap on the iterations per deflation.
pub fn hessenberg_eigenvalues_capped(
    h: &mut [f64],
    n: usize,
    cap: usize,
) -> Result<Vec<Complex64>> {
    dispatch!(n, hqr_g(h, cap))
}

/// The state of the Francis double-shift QR iteration on one Hessenberg matrix.
///
/// Split into [`QrLane::plan`] (deflation, shifts), [`QrLane::setup_sweep`] (where the
/// sweep starts, its first reflector) and [`QrLane::step`] (one bulge-chasing step), so
/// that [`eigenvalues_lockstep_elimination`] can hand a matrix over to it at any of those
/// points and the result stays bitwise that of a run from the start.
struct QrLane<'a, O: Order> {
    h: &'a mut [f64],
    order: O,
    cap: usize,
    norm: f64,
    shift_total: f64,
    nn: isize,
    its: usize,
    out: Vec<Complex64>,
    // The sweep under way (when `sweeping`): active block `l..=nu`, chase from row `m`,
    // now at row `k`, first reflector column `(p, q, r)`.
    sweeping: bool,
    l: usize,
    m: usize,
    nu: usize,
    k: usize,
    p: f64,
    q: f64,
    r: f64,
}

/// What [`QrLane::plan`] found.
enum Plan {
    /// A sweep is set up.
    Sweep,
    /// Every eigenvalue has deflated.
    Done,
    /// The cap was hit.
    Failed(BogieError),
}

/// The sum of `|h_ij|` over the Hessenberg pattern (`j >= i - 1`): the scale of the
/// deflation test when two diagonal entries vanish.
#[inline(always)]
fn hessenberg_norm(h: &[f64], n: usize) -> f64 {
    // Row by row from -0.0, as `Iterator::sum` would (the lockstep QR sums in this order).
    let mut s = -0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            s += at(h, n, i, j).abs();
        }
    }
    s
}

/// The eigenvalues of the trailing 2 x 2 block `[[y, .], [., x]]` with `w` the product of
/// its off-diagonal entries, plus `shift`: two real roots or a conjugate pair.
#[inline(always)]
fn block_roots(x: f64, y: f64, w: f64, shift: f64) -> [Complex64; 2] {
    let p = 0.5 * (y - x);
    let q = p * p + w;
    let z = q.abs().sqrt();
    let xs = x + shift;
    if q >= 0.0 {
        let z = p + z.copysign(p);
        let r1 = xs + z;
        let r2 = if z != 0.0 { xs - w / z } else { r1 };
        [Complex64::new(r1, 0.0), Complex64::new(r2, 0.0)]
    } else {
        [Complex64::new(xs + p, z), Complex64::new(xs + p, -z)]
    }
}

// The scalar tests and formulas of the iteration, on the entries `e(i, j)` of one matrix:
// the single-matrix iteration reads them from its row-major slice, the lockstep one from
// its lane, so both run exactly the same arithmetic.

/// The Wilkinson-type exceptional shift of LAPACK's dlahqr, from the bottom (`bottom`)
/// or the top of the active block: `(x, y, w)` for the double shift.
#[inline(always)]
fn exceptional_shift(
    e: impl Fn(usize, usize) -> f64,
    l: usize,
    nu: usize,
    bottom: bool,
) -> (f64, f64, f64) {
    let s = if bottom {
        e(nu, nu - 1).abs() + e(nu - 1, nu - 2).abs()
    } else {
        e(l + 1, l).abs() + e(l + 2, l + 1).abs()
    };
    let x = 0.75 * s;
    (x, x, -0.4375 * s * s)
}

/// Whether rows `m - 1 .. m + 2` make a small enough pair of subdiagonal entries to start
/// the sweep at row `m` (the test of EISPACK's hqr, invariant under scaling `(p, q, r)`,
/// so it runs on `p h[m+1, m]` and without divisions).
#[inline(always)]
pub(super) fn sweep_can_start(
    e: impl Fn(usize, usize) -> f64,
    m: usize,
    (x, y, w): (f64, f64, f64),
) -> bool {
    let z = e(m, m);
    let (rr, ss) = (x - z, y - z);
    let sub = e(m + 1, m);
    let p = (rr * ss - w) + e(m, m + 1) * sub;
    let q = e(m + 1, m + 1) - z - rr - ss;
    let r = e(m + 2, m + 1);
    let u = e(m, m - 1).abs() * (q.abs() + r.abs()) * sub.abs();
    let v = p.abs() * (e(m - 1, m - 1).abs() + z.abs() + e(m + 1, m + 1).abs());
    u <= f64::EPSILON * v
}

/// The first column `(p, q, r)` of the double-shift polynomial at row `m`, normalised.
#[inline(always)]
fn first_column(
    e: impl Fn(usize, usize) -> f64,
    m: usize,
    (x, y, w): (f64, f64, f64),
) -> (f64, f64, f64) {
    let z = e(m, m);
    let (rr, ss) = (x - z, y - z);
    let p = (rr * ss - w) / e(m + 1, m) + e(m, m + 1);
    let q = e(m + 1, m + 1) - z - rr - ss;
    let r = e(m + 2, m + 1);
    let s = p.abs() + q.abs() + r.abs();
    (p / s, q / s, r / s)
}

/// Whether the subdiagonal entry `h[l, l-1]` is negligible (EISPACK's test).
#[inline(always)]
pub(super) fn negligible(e: impl Fn(usize, usize) -> f64, l: usize, norm: f64) -> bool {
    let mut s = e(l - 1, l - 1).abs() + e(l, l).abs();
    if s == 0.0 {
        s = norm;
    }
    e(l, l - 1).abs() <= f64::EPSILON * s
}

impl<'a, O: Order> QrLane<'a, O> {
    #[inline(always)]
    fn new(h: &'a mut [f64], cap: usize, order: O) -> Self {
        let n = order.get();
        assert_eq!(h.len(), n * n, "a row-major n x n matrix");
        let norm = hessenberg_norm(h, n);
        Self::with_norm(h, cap, order, norm)
    }

    /// [`QrLane::new`] with the [`hessenberg_norm`] of the matrix it started from given.
    #[inline(always)]
    fn with_norm(h: &'a mut [f64], cap: usize, order: O, norm: f64) -> Self {
        let n = order.get();
        assert_eq!(h.len(), n * n, "a row-major n x n matrix");
        QrLane {
            h,
            order,
            cap,
            norm,
            shift_total: 0.0,
            nn: n as isize - 1,
            its: 0,
            out: Vec::with_capacity(n),
            sweeping: false,
            l: 0,
            m: 0,
            nu: 0,
            k: 0,
            p: 0.0,
            q: 0.0,
            r: 0.0,
        }
    }

    /// Deflates what has converged at the bottom of the active block, then sets up the
    /// next double-shift sweep.
    #[inline(always)]
    fn plan(&mut self) -> Plan {
        let n = self.order.get();
        loop {
            if self.nn < 0 {
                return Plan::Done;
            }
            let nu = self.nn as usize;
            let h = &mut *self.h;
            // Look for a single small subdiagonal element.
            let mut l = nu;
            while l >= 1 {
                if negligible(|i, j| h[i * n + j], l, self.norm) {
                    h[l * n + l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = at(h, n, nu, nu);
            if l == nu {
                // One real root.
                self.out.push(Complex64::new(x + self.shift_total, 0.0));
                self.nn -= 1;
                self.its = 0;
                continue;
            }
            let y = at(h, n, nu - 1, nu - 1);
            let w = at(h, n, nu, nu - 1) * at(h, n, nu - 1, nu);
            if l == nu - 1 {
                // A 2 x 2 block: two real roots or a conjugate pair.
                self.out.extend(block_roots(x, y, w, self.shift_total));
                self.nn -= 2;
                self.its = 0;
                continue;
            }
            if self.its == self.cap {
                return Plan::Failed(BogieError::NoConvergence {
                    what: format!(
                        "the QR iteration for eigenvalue {} of a {n}x{n} matrix",
                        n - nu
                    ),
                    max_iterations: self.cap,
                });
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if self.its > 0 && self.its % 10 == 0 {
                // Exceptional shift: breaks the cycles that plain Francis steps can enter
                // (built from the bottom of the active block, and every other time from
                // its top, as in LAPACK's dlahqr).
                self.shift_total += x;
                for i in 0..=nu {
                    h[i * n + i] -= x;
                }
                (x, y, w) = exceptional_shift(|i, j| h[i * n + j], l, nu, (self.its / 10) % 2 == 1);
            }
            self.its += 1;
            self.setup_sweep(l, x, y, w);
            return Plan::Sweep;
        }
    }

    /// Finds the row `m` where the sweep on the active block `l..=nu` starts (two
    /// consecutive small subdiagonal elements), forms its first reflector column and
    /// clears the entries the bulge will fill.
    #[inline(always)]
    fn setup_sweep(&mut self, l: usize, x: f64, y: f64, w: f64) {
        let n = self.order.get();
        let nu = self.nn as usize;
        let h = &mut *self.h;
        let mut m = nu - 2;
        while m > l {
            if sweep_can_start(|i, j| h[i * n + j], m, (x, y, w)) {
                break;
            }
            m -= 1;
        }
        (self.p, self.q, self.r) = first_column(|i, j| h[i * n + j], m, (x, y, w));
        for i in (m + 2)..=nu {
            h[i * n + i - 2] = 0.0;
            if i != m + 2 {
                h[i * n + i - 3] = 0.0;
            }
        }
        (self.l, self.m, self.nu, self.k) = (l, m, nu, m);
        self.sweeping = true;
    }

    /// One step of the double QR sweep on rows `l..=nu`, columns `m..=nu`: the reflector
    /// at row `k` and its application.
    #[inline(always)]
    fn step(&mut self) {
        let n = self.order.get();
        let h = &mut *self.h;
        let (l, m, nu, k) = (self.l, self.m, self.nu, self.k);
        let (mut p, mut q, mut r) = (self.p, self.q, self.r);
        let mut xk = 0.0;
        if k != m {
            p = at(h, n, k, k - 1);
            q = at(h, n, k + 1, k - 1);
            r = if k != nu - 1 {
                at(h, n, k + 2, k - 1)
            } else {
                0.0
            };
            xk = p.abs() + q.abs() + r.abs();
            if xk != 0.0 {
                p /= xk;
                q /= xk;
                r /= xk;
            }
        }
        let s = (p * p + q * q + r * r).sqrt().copysign(p);
        if s != 0.0 {
            if k == m {
                if l != m {
                    h[k * n + k - 1] = -h[k * n + k - 1];
                }
            } else {
                h[k * n + k - 1] = -s * xk;
            }
            p += s;
            // (p, q, r) has |p| + |q| + |r| = 1 here, so s and p + s are of order 1
            // and their reciprocals are safe (two divisions instead of five).
            let (inv_s, inv_p) = (1.0 / s, 1.0 / p);
            let xx = p * inv_s;
            let yy = q * inv_s;
            let zz = r * inv_s;
            q *= inv_p;
            r *= inv_p;
            // Row modification (rows k, k+1, k+2 over columns k..=nu, as slices so that
            // the loop runs without index checks).
            let (upper, lower) = h.split_at_mut((k + 1) * n);
            let row0 = &mut upper[k * n + k..k * n + nu + 1];
            let (middle, rest) = lower.split_at_mut(n);
            let row1 = &mut middle[k..=nu];
            if k != nu - 1 {
                let row2 = &mut rest[k..=nu];
                for ((a0, a1), a2) in row0.iter_mut().zip(row1.iter_mut()).zip(row2.iter_mut()) {
                    let pp = *a0 + q * *a1 + r * *a2;
                    *a2 -= pp * zz;
                    *a1 -= pp * yy;
                    *a0 -= pp * xx;
                }
            } else {
                for (a0, a1) in row0.iter_mut().zip(row1.iter_mut()) {
                    let pp = *a0 + q * *a1;
                    *a1 -= pp * yy;
                    *a0 -= pp * xx;
                }
            }
            // Column modification.
            let imax = if nu < k + 3 { nu } else { k + 3 };
            let rows = h[l * n..(imax + 1) * n].chunks_exact_mut(n);
            if k != nu - 1 {
                for row in rows {
                    let t = &mut row[k..k + 3];
                    let pp = xx * t[0] + yy * t[1] + zz * t[2];
                    t[2] -= pp * r;
                    t[1] -= pp * q;
                    t[0] -= pp;
                }
            } else {
                for row in rows {
                    let t = &mut row[k..k + 2];
                    let pp = xx * t[0] + yy * t[1];
                    t[1] -= pp * q;
                    t[0] -= pp;
                }
            }
        }
        self.k = k + 1;
        self.sweeping = self.k < nu;
    }

    /// Runs the iteration from wherever it stands to the end.
    #[inline(always)]
    fn finish(mut self) -> Result<Vec<Complex64>> {
        loop {
            while self.sweeping {
                self.step();
            }
            match self.plan() {
                Plan::Done => return Ok(self.out),
                Plan::Failed(e) => return Err(e),
                Plan::Sweep => {}
            }
        }
    }
}

#[inline(always)]
fn hqr_g(h: &mut [f64], cap: usize, order: impl Order) -> Result<Vec<Complex64>> {
    QrLane::new(h, cap, order).finish()
}

/// Order of the matrices the lockstep routines take: the Hopf pencil's.
const LOCKSTEP_N: usize = 16;

/// The most matrices the lockstep routines take at once.
pub const MAX_LANES: usize = 4;

/// Where the lockstep QR iteration hands its matrices over to [`QrLane`]s.
enum Handoff {
    /// At the start of a plan (nothing of it done yet).
    Plan,
    /// After the shifts of a sweep on the active block from row `l`: each lane's `(x, y, w)`.
    Setup(usize, [(f64, f64, f64); MAX_LANES]),
    /// Before step `k` of the sweep `(l, m)`, with each lane's first column `(p, q, r)`.
    Step(usize, usize, usize, [(f64, f64, f64); MAX_LANES]),
}

/// [`balance`] on `L <= MAX_LANES` matrices of order 16 at once, their sums and scalings side by
/// side: each result is bitwise that of `balance` on the matrix alone. A matrix that has
/// converged goes on through the sweeps the others still need, unchanged: a sweep that
/// changed nothing changes nothing when repeated, and a scale of 1 is exact.
///
/// `scales[j][i]` is multiplied by the factor applied to column `i` of matrix `j`, as by
/// [`balance_scaled`].
pub(crate) fn balance_lockstep<const L: usize>(
    hs: [&mut [f64]; L],
    scales: [&mut [f64; LOCKSTEP_N]; L],
) {
    #[cfg(target_arch = "x86_64")]
    if L == 4 && lanes4::available() {
        // SAFETY: the processor supports AVX2, checked just above.
        return unsafe { balance_lockstep_avx2(hs, scales) };
    }
    balance_lockstep_g(hs, scales)
}

/// [`balance_lockstep`] compiled with AVX2: the four lanes' sums and scalings in one
/// register (absolute values, additions in each lane's order, scalings by powers of two:
/// bitwise the same results).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn balance_lockstep_avx2<const L: usize>(hs: [&mut [f64]; L], scales: [&mut [f64; LOCKSTEP_N]; L]) {
    balance_lockstep_g(hs, scales)
}

#[inline(always)]
fn balance_lockstep_g<const L: usize>(hs: [&mut [f64]; L], scales: [&mut [f64; LOCKSTEP_N]; L]) {
    const N: usize = LOCKSTEP_N;
    let mut g = interleave(&hs);
    let idx = |i: usize, j: usize| i * N + j;
    for _ in 0..MAX_BALANCE_SWEEPS {
        let mut converged = [true; L];
        for i in 0..N {
            let (mut c, mut r) = ([0.0_f64; L], [0.0_f64; L]);
            for k in 0..N {
                if k != i {
                    let (col, row) = (g[idx(k, i)], g[idx(i, k)]);
                    for j in 0..L {
                        c[j] += col[j].abs();
                        r[j] += row[j].abs();
                    }
                }
            }
            let mut f = [1.0_f64; L];
            let mut any = false;
            for j in 0..L {
                if let Some(fj) = balance_scale(c[j], r[j]) {
                    converged[j] = false;
                    f[j] = fj;
                    scales[j][i] *= fj;
                    any = true;
                }
            }
            if any {
                let inv: [f64; L] = std::array::from_fn(|j| 1.0 / f[j]); // exact, as in `balance`
                for k in 0..N {
                    for j in 0..L {
                        g[idx(k, i)][j] *= f[j];
                        g[idx(i, k)][j] *= inv[j];
                    }
                }
            }
        }
        if converged.iter().all(|&c| c) {
            break;
        }
    }
    for (j, h) in hs.into_iter().enumerate() {
        deinterleave(&g, j, h);
    }
}

/// The eigenvalues of `L <= MAX_LANES` general 16 x 16 matrices at once, in lockstep: stored
/// entry by entry side by side, so that every instruction of the Hessenberg reduction by
/// elimination and of the QR sweeps (the index arithmetic, the loop control, the loads and
/// stores of a whole group) serves all of them, and the arithmetic runs on short vectors.
///
/// Lockstep holds while every matrix takes the same decisions (its pivots are its own;
/// in the QR iteration, where the active block ends and where the sweep starts);
/// neighbouring points of a map do for about four fifths of the sweep work. At the first
/// difference the matrices go their own ways, each from exactly where it stood
/// ([`QrLane`]). Each matrix sees the same floating-point operations in the same order as
/// in a run of its own, so each result is bitwise that of [`hessenberg_elimination`] then
/// [`hessenberg_eigenvalues_capped`] on the matrix alone (tests).
///
/// `forms[j]` receives matrix `j`'s Hessenberg form and transformations, as from
/// [`hessenberg_elimination_kept`].
pub(crate) fn eigenvalues_lockstep_elimination<const L: usize>(
    hs: [&mut [f64]; L],
    forms: [&mut EliminationForm; L],
    cap: usize,
) -> [Result<Vec<Complex64>>; L] {
    let mut g = interleave(&hs);
    elmhes_lockstep(&mut g, forms);
    lockstep(&mut g, hs, cap, None)
}

/// The matrices entry by entry side by side.
fn interleave<const L: usize>(hs: &[&mut [f64]; L]) -> [[f64; L]; LOCKSTEP_N * LOCKSTEP_N] {
    assert!(L <= MAX_LANES, "at most {MAX_LANES} matrices");
    let mut g = [[0.0_f64; L]; LOCKSTEP_N * LOCKSTEP_N];
    for (j, h) in hs.iter().enumerate() {
        assert_eq!(
            h.len(),
            LOCKSTEP_N * LOCKSTEP_N,
            "row-major 16 x 16 matrices"
        );
        for (e, x) in g.iter_mut().zip(h.iter()) {
            e[j] = *x;
        }
    }
    g
}

/// Matrix `j` of the interleaved `g`, into `h`.
fn deinterleave<const L: usize>(g: &[[f64; L]], j: usize, h: &mut [f64]) {
    for (x, e) in h.iter_mut().zip(g) {
        *x = e[j];
    }
}

/// [`hessenberg_elimination`] on interleaved matrices: the same operations on each; the
/// pivots (row and column swaps) are each matrix's own, and steps a matrix skips (a zero
/// pivot, a zero multiplier) leave its entries untouched.
fn elmhes_lockstep<const L: usize>(
    g: &mut [[f64; L]; LOCKSTEP_N * LOCKSTEP_N],
    mut forms: [&mut EliminationForm; L],
) {
    const N: usize = LOCKSTEP_N;
    let idx = |i: usize, j: usize| i * N + j;
    let mut y = [[0.0_f64; L]; N];
    // Four lanes: the elimination and the column update in `lanes4`'s AVX2 kernels.
    let simd = L == 4 && lanes4::available();
    for m in 1..N - 1 {
        let mut x = [0.0_f64; L];
        let mut active = [false; L];
        let mut pivs = [m; L];
        if simd {
            let (x4, p4) = lanes4::pivots(lanes4::four(g), m);
            x = std::array::from_fn(|j| x4[j]);
            pivs = std::array::from_fn(|j| p4[j]);
        } else {
            for j in 0..L {
                for r in m..N {
                    if g[idx(r, m - 1)][j].abs() > x[j].abs() {
                        x[j] = g[idx(r, m - 1)][j];
                        pivs[j] = r;
                    }
                }
            }
        }
        for j in 0..L {
            let piv = pivs[j];
            forms[j].swaps[m] = piv as u8;
            if piv != m {
                for c in (m - 1)..N {
                    let t = g[idx(piv, c)][j];
                    g[idx(piv, c)][j] = g[idx(m, c)][j];
                    g[idx(m, c)][j] = t;
                }
                for r in 0..N {
                    let t = g[idx(r, piv)][j];
                    g[idx(r, piv)][j] = g[idx(r, m)][j];
                    g[idx(r, m)][j] = t;
                }
            }
            active[j] = x[j] != 0.0;
        }
        if simd {
            let g4: &mut lanes4::Lanes = lanes4::four(g);
            let y4: &mut [[f64; 4]; N] = lanes4::four(&mut y);
            let on = mask::<L>(|j| active[j]);
            let any = lanes4::eliminate(g4, m, &std::array::from_fn(|j| x[j]), on, y4);
            for i in (m + 1)..N {
                for j in 0..L {
                    if active[j] {
                        forms[j].h[idx(i, m - 1)] = y4[i][j];
                    }
                }
            }
            lanes4::add_columns(g4, m, y4, on & any);
            continue;
        }
        // Rows below m: row i -= y_i row m, where y_i != 0.
        let mut any = [false; L];
        for i in (m + 1)..N {
            let mut update = [false; L];
            for j in 0..L {
                if active[j] {
                    let yi = g[idx(i, m - 1)][j] / x[j];
                    y[i][j] = yi;
                    forms[j].h[idx(i, m - 1)] = yi;
                    g[idx(i, m - 1)][j] = 0.0;
                    update[j] = yi != 0.0;
                    any[j] |= update[j];
                }
            }
            let yi = y[i];
            for c in m..N {
                let (s, t) = (g[idx(m, c)], g[idx(i, c)]);
                let mut out = t;
                for j in 0..L {
                    let v = t[j] - yi[j] * s[j];
                    out[j] = if update[j] { v } else { t[j] };
                }
                g[idx(i, c)] = out;
            }
        }
        // Column m += sum_i y_i column i, row by row, where some y_i != 0.
        for r in 0..N {
            let mut dot = [-0.0_f64; L];
            for i in (m + 1)..N {
                let (a, w) = (g[idx(r, i)], y[i]);
                for j in 0..L {
                    dot[j] += a[j] * w[j];
                }
            }
            let t = g[idx(r, m)];
            let mut out = t;
            for j in 0..L {
                let v = t[j] + dot[j];
                out[j] = if active[j] && any[j] { v } else { t[j] };
            }
            g[idx(r, m)] = out;
        }
    }
    for (j, f) in forms.iter_mut().enumerate() {
        f.keep_hessenberg(|r, c| g[idx(r, c)][j]);
    }
}

/// The lockstep QR iteration on the interleaved Hessenberg matrices `g`; `hs` receives each
/// matrix where it leaves.
///
/// At a decision the lanes do not all take the same way, the larger group goes on in
/// lockstep (a lone lane does not) and the others leave: each goes on alone from exactly
/// where it stood ([`QrLane`]). A lane that has left keeps being computed on in `g` (the
/// arithmetic is lane by lane) but nothing reads it any more. `part_at = Some(i)` makes
/// every lane leave before the second step of sweep `i` (tests: that hand-over is
/// otherwise rare, a reflector vanishing in some matrices only).
#[inline(always)]
fn lockstep<const L: usize>(
    g: &mut [[f64; L]; LOCKSTEP_N * LOCKSTEP_N],
    hs: [&mut [f64]; L],
    cap: usize,
    part_at: Option<usize>,
) -> [Result<Vec<Complex64>>; L] {
    const N: usize = LOCKSTEP_N;
    // [`hessenberg_norm`] of every matrix, in one pass.
    let mut norm = [-0.0_f64; L];
    for i in 0..N {
        for c in i.saturating_sub(1)..N {
            for j in 0..L {
                norm[j] += g[i * N + c][j].abs();
            }
        }
    }
    let mut lanes = Lanes {
        hs: hs.map(Some),
        outs: std::array::from_fn(|_| Vec::with_capacity(N)),
        results: std::array::from_fn(|_| None),
        shift_total: [0.0_f64; L],
        norm,
        nn: N as isize - 1,
        its: 0,
        cap,
        active: ((1u16 << L) - 1) as u8,
        paused: 0,
        saved: None,
    };
    // Four lanes fill one AVX2 register: the bulge-chasing updates then run in
    // `lanes4`'s kernels (bitwise the same arithmetic).
    let simd = L == 4 && lanes4::available();
    let mut sweeps = 0;
    let idx = |i: usize, j: usize| i * N + j;
    'lockstep: while lanes.active != 0 {
        if lanes.nn < 0 {
            for j in 0..L {
                if lanes.active >> j & 1 == 1 {
                    lanes.results[j] = Some(Ok(std::mem::take(&mut lanes.outs[j])));
                }
            }
            break;
        }
        let nu = lanes.nn as usize;
        // Deflation: each lane's first negligible subdiagonal entry from the bottom, `at[j]`
        // (0 if none). Lanes whose bottom has converged (`at` is `nu` or `nu - 1`) while
        // others still need sweeps wait for them, unchanged, instead of leaving.
        let mut at = [0_usize; L];
        let mut open = lanes.active;
        let mut l = nu;
        if simd {
            let at4: &mut [usize; 4] = lanes4::four(&mut at);
            lanes4::deflation(lanes4::four(g), nu, lanes4::four(&mut norm), open, at4);
            open = 0;
        }
        while l >= 1 && open != 0 {
            let small = open & mask::<L>(|j| negligible(|a, b| g[idx(a, b)][j], l, norm[j]));
            for j in 0..L {
                if small >> j & 1 == 1 {
                    g[idx(l, l - 1)][j] = 0.0;
                    at[j] = l;
                }
            }
            open &= !small;
            l -= 1;
        }
        let Some(l) = lanes.plan(&at, g) else {
            continue 'lockstep;
        };
        let x: [f64; L] = std::array::from_fn(|j| g[idx(nu, nu)][j]);
        if l == nu {
            lanes.each(|j, out, shift| out.push(Complex64::new(x[j] + shift, 0.0)));
            lanes.nn -= 1;
            lanes.its = 0;
            continue;
        }
        let y: [f64; L] = std::array::from_fn(|j| g[idx(nu - 1, nu - 1)][j]);
        let w: [f64; L] = std::array::from_fn(|j| g[idx(nu, nu - 1)][j] * g[idx(nu - 1, nu)][j]);
        if l == nu - 1 {
            lanes.each(|j, out, shift| out.extend(block_roots(x[j], y[j], w[j], shift)));
            lanes.nn -= 2;
            lanes.its = 0;
            continue;
        }
        if lanes.its == cap {
            // Each lane reports the cap itself (a waiting lane, unchanged, deflates first).
            lanes.leave(lanes.active, g, &Handoff::Plan);
            break;
        }
        lanes.save(g);
        #[cfg(test)]
        if lanes.paused != 0 {
            tests::WAITING_SWEEPS.with(|c| c.set(c.get() + 1));
        }
        let mut xyw = [(0.0, 0.0, 0.0); MAX_LANES];
        for j in 0..L {
            xyw[j] = (x[j], y[j], w[j]);
        }
        if lanes.its > 0 && lanes.its % 10 == 0 {
            let bottom = (lanes.its / 10) % 2 == 1;
            for j in (0..L).filter(|j| lanes.paused >> j & 1 == 0) {
                lanes.shift_total[j] += x[j];
                for i in 0..=nu {
                    g[idx(i, i)][j] -= x[j];
                }
            }
            for (j, t) in xyw.iter_mut().enumerate().take(L) {
                *t = exceptional_shift(|a, b| g[idx(a, b)][j], l, nu, bottom);
            }
        }
        lanes.its += 1;
        // Where the sweep starts.
        let mut m = nu - 2;
        while m > l {
            let start = if simd {
                let four = std::array::from_fn(|j| xyw[j]);
                let sweeping = lanes.active & !lanes.paused;
                let (at_m, can) = lanes4::sweep_start(lanes4::four(g), m, l, &four, sweeping);
                m = at_m;
                if m == l {
                    break;
                }
                can
            } else {
                mask::<L>(|j| sweep_can_start(|a, b| g[idx(a, b)][j], m, xyw[j]))
            };
            match lanes.split(start, g, &Handoff::Setup(l, xyw)) {
                None => continue 'lockstep,
                Some(true) => break,
                Some(false) => m -= 1,
            }
        }
        let mut pqr = [(0.0, 0.0, 0.0); MAX_LANES];
        for (j, t) in pqr.iter_mut().enumerate().take(L) {
            *t = first_column(|a, b| g[idx(a, b)][j], m, xyw[j]);
        }
        for i in (m + 2)..=nu {
            g[idx(i, i - 2)] = [0.0; L];
            if i != m + 2 {
                g[idx(i, i - 3)] = [0.0; L];
            }
        }
        // The sweep.
        sweeps += 1;
        for k in m..nu {
            if k == m + 1 && part_at == Some(sweeps) {
                lanes.leave_paused();
                lanes.leave(lanes.active, g, &Handoff::Step(l, m, k, pqr));
                break 'lockstep;
            }
            let imax = if nu < k + 3 { nu } else { k + 3 };
            if simd {
                let four = std::array::from_fn(|j| pqr[j]);
                let step = lanes4::step_reflector(lanes4::four(g), k, m, l, nu, &four);
                match lanes.split(step.zero, g, &Handoff::Step(l, m, k, pqr)) {
                    None => continue 'lockstep,
                    Some(true) => continue, // no reflector in the lanes going on
                    Some(false) => {}
                }
                let g4: &mut lanes4::Lanes = lanes4::four(g);
                if let Some(sub) = step.sub {
                    g4[idx(k, k - 1)] = sub;
                }
                lanes4::rows(g4, k, nu, k != nu - 1, &step.f);
                lanes4::columns(g4, k, l, imax, k != nu - 1, &step.f);
                continue;
            }
            let (mut p, mut q, mut r) = ([0.0; L], [0.0; L], [0.0; L]);
            let mut xk = [0.0; L];
            for j in 0..L {
                if k == m {
                    (p[j], q[j], r[j]) = pqr[j];
                } else {
                    p[j] = g[idx(k, k - 1)][j];
                    q[j] = g[idx(k + 1, k - 1)][j];
                    r[j] = if k != nu - 1 {
                        g[idx(k + 2, k - 1)][j]
                    } else {
                        0.0
                    };
                    xk[j] = p[j].abs() + q[j].abs() + r[j].abs();
                    if xk[j] != 0.0 {
                        p[j] /= xk[j];
                        q[j] /= xk[j];
                        r[j] /= xk[j];
                    }
                }
            }
            let s: [f64; L] = std::array::from_fn(|j| {
                (p[j] * p[j] + q[j] * q[j] + r[j] * r[j])
                    .sqrt()
                    .copysign(p[j])
            });
            match lanes.split(mask::<L>(|j| s[j] == 0.0), g, &Handoff::Step(l, m, k, pqr)) {
                None => continue 'lockstep,
                Some(true) => continue, // no reflector in the lanes going on
                Some(false) => {}
            }
            let (mut xx, mut yy, mut zz) = ([0.0; L], [0.0; L], [0.0; L]);
            for j in 0..L {
                if k == m {
                    if l != m {
                        g[idx(k, k - 1)][j] = -g[idx(k, k - 1)][j];
                    }
                } else {
                    g[idx(k, k - 1)][j] = -s[j] * xk[j];
                }
                p[j] += s[j];
                let (inv_s, inv_p) = (1.0 / s[j], 1.0 / p[j]);
                xx[j] = p[j] * inv_s;
                yy[j] = q[j] * inv_s;
                zz[j] = r[j] * inv_s;
                q[j] *= inv_p;
                r[j] *= inv_p;
            }
            if k != nu - 1 {
                for c in k..=nu {
                    let (a0, a1, a2) = (g[idx(k, c)], g[idx(k + 1, c)], g[idx(k + 2, c)]);
                    let (mut b0, mut b1, mut b2) = (a0, a1, a2);
                    for j in 0..L {
                        let pp = a0[j] + q[j] * a1[j] + r[j] * a2[j];
                        b2[j] = a2[j] - pp * zz[j];
                        b1[j] = a1[j] - pp * yy[j];
                        b0[j] = a0[j] - pp * xx[j];
                    }
                    (g[idx(k, c)], g[idx(k + 1, c)], g[idx(k + 2, c)]) = (b0, b1, b2);
                }
            } else {
                for c in k..=nu {
                    let (a0, a1) = (g[idx(k, c)], g[idx(k + 1, c)]);
                    let (mut b0, mut b1) = (a0, a1);
                    for j in 0..L {
                        let pp = a0[j] + q[j] * a1[j];
                        b1[j] = a1[j] - pp * yy[j];
                        b0[j] = a0[j] - pp * xx[j];
                    }
                    (g[idx(k, c)], g[idx(k + 1, c)]) = (b0, b1);
                }
            }
            for i in l..=imax {
                if k != nu - 1 {
                    let (t0, t1, t2) = (g[idx(i, k)], g[idx(i, k + 1)], g[idx(i, k + 2)]);
                    let (mut u0, mut u1, mut u2) = (t0, t1, t2);
                    for j in 0..L {
                        let pp = xx[j] * t0[j] + yy[j] * t1[j] + zz[j] * t2[j];
                        u2[j] = t2[j] - pp * r[j];
                        u1[j] = t1[j] - pp * q[j];
                        u0[j] = t0[j] - pp;
                    }
                    (g[idx(i, k)], g[idx(i, k + 1)], g[idx(i, k + 2)]) = (u0, u1, u2);
                } else {
                    let (t0, t1) = (g[idx(i, k)], g[idx(i, k + 1)]);
                    let (mut u0, mut u1) = (t0, t1);
                    for j in 0..L {
                        let pp = xx[j] * t0[j] + yy[j] * t1[j];
                        u1[j] = t1[j] - pp * q[j];
                        u0[j] = t0[j] - pp;
                    }
                    (g[idx(i, k)], g[idx(i, k + 1)]) = (u0, u1);
                }
            }
        }
        lanes.restore(g);
    }
    lanes.results.map(|r| r.expect("every lane has finished"))
}

/// The lanes of `[0, L)` for which `f` holds, as a bit mask.
#[inline(always)]
fn mask<const L: usize>(f: impl Fn(usize) -> bool) -> u8 {
    (0..L).fold(0, |m, j| m | (u8::from(f(j)) << j))
}

/// The state of the lockstep QR iteration that every lane shares, and each lane's own.
struct Lanes<'a, const L: usize> {
    /// Each lane's matrix, until the lane leaves.
    hs: [Option<&'a mut [f64]>; L],
    /// The eigenvalues found so far, lane by lane.
    outs: [Vec<Complex64>; L],
    /// The results of the lanes that have finished.
    results: [Option<Result<Vec<Complex64>>>; L],
    shift_total: [f64; L],
    norm: [f64; L],
    nn: isize,
    its: usize,
    cap: usize,
    /// Bit `j`: lane `j` is still in lockstep.
    active: u8,
    /// Bit `j`: lane `j` (active) has converged at the bottom and waits, unchanged, while
    /// the other active lanes sweep ([`Lanes::plan`]).
    paused: u8,
    /// The matrices as they were before the current sweep, while some lanes wait: the
    /// waiting lanes are restored from it afterwards (the sweep runs on all lanes' data)
    /// and leave from it.
    saved: Option<Box<[[f64; L]; LOCKSTEP_N * LOCKSTEP_N]>>,
}

impl<const L: usize> Lanes<'_, L> {
    /// Appends to every active lane's eigenvalues (`f(j, out, shift_total)`).
    #[inline(always)]
    fn each(&mut self, mut f: impl FnMut(usize, &mut Vec<Complex64>, f64)) {
        for j in 0..L {
            if self.active >> j & 1 == 1 {
                f(j, &mut self.outs[j], self.shift_total[j]);
            }
        }
    }

    /// A decision of the sweep where the sweeping lanes in `yes` take one way and the
    /// others the other: the larger group goes on (`yes` on a tie), the rest leave at `at`.
    /// `Some(way)` for the lanes going on, `None` when none is left in lockstep (a lone
    /// lane leaves too, a waiting one with it).
    #[inline(always)]
    fn split(
        &mut self,
        yes: u8,
        g: &[[f64; L]; LOCKSTEP_N * LOCKSTEP_N],
        at: &Handoff,
    ) -> Option<bool> {
        let sweeping = self.active & !self.paused;
        let yes = yes & sweeping;
        let no = sweeping & !yes;
        if no == 0 {
            return Some(true);
        }
        if yes == 0 {
            return Some(false);
        }
        let way = yes.count_ones() >= no.count_ones();
        let (stay, leave) = if way { (yes, no) } else { (no, yes) };
        self.leave(leave, g, at);
        if (stay | self.paused).count_ones() < 2 {
            self.leave(stay, g, at);
            self.leave_paused();
            return None;
        }
        Some(way)
    }

    /// The deflation decision, from each active lane's first negligible subdiagonal
    /// position `at[j]` (0 if none) at the bottom `nn`: the `l` the lanes going on share
    /// (`nn`: a 1 x 1 block deflates, `nn - 1`: a 2 x 2 block, below: a sweep on rows
    /// `l..=nn`), `None` when none is left in lockstep.
    ///
    /// While some lanes need a sweep, those that have converged at the bottom wait
    /// (`paused`) rather than leave: a waiting lane is not changed, and takes the same
    /// decision again after the sweep, so that it deflates with the others once they
    /// converge the same way. Lanes that need sweeps on different rows, or deflate blocks
    /// of different sizes, part: the larger group goes on (the larger `l`, the 1 x 1 block
    /// on a tie), the others leave. A lone lane leaves too.
    fn plan(&mut self, at: &[usize; L], g: &[[f64; L]; LOCKSTEP_N * LOCKSTEP_N]) -> Option<usize> {
        let nu = self.nn as usize;
        self.paused = 0;
        let with = |l: usize| mask::<L>(|j| at[j] == l) & self.active;
        let converged = with(nu) | if nu >= 1 { with(nu - 1) } else { 0 };
        let sweeping = self.active & !converged;
        // The ways open (sweeps below nu - 1, else the two deflations), larger l first:
        // the preference on a tie.
        let ways = if sweeping != 0 {
            0..nu.saturating_sub(1)
        } else {
            nu.saturating_sub(1)..nu + 1
        };
        let mut best: Option<(usize, u8)> = None;
        for l in ways.rev() {
            let group = with(l);
            if group.count_ones() > best.map_or(0, |(_, b)| b.count_ones()) {
                best = Some((l, group));
            }
        }
        let (l, stay) = best.expect("an active lane");
        let waiting = if sweeping != 0 { converged } else { 0 };
        self.leave(self.active & !stay & !waiting, g, &Handoff::Plan);
        if (stay | waiting).count_ones() < 2 {
            self.leave(self.active, g, &Handoff::Plan);
            return None;
        }
        self.paused = waiting;
        Some(l)
    }

    /// Keeps the matrices before a sweep while some lanes wait ([`Lanes::plan`]).
    #[inline(always)]
    fn save(&mut self, g: &[[f64; L]; LOCKSTEP_N * LOCKSTEP_N]) {
        if self.paused != 0 {
            match &mut self.saved {
                Some(s) => **s = *g,
                None => self.saved = Some(Box::new(*g)),
            }
        }
    }

    /// Puts the waiting lanes back as they were before the sweep.
    #[inline(always)]
    fn restore(&mut self, g: &mut [[f64; L]; LOCKSTEP_N * LOCKSTEP_N]) {
        let paused = self.paused & self.active;
        if paused != 0 {
            let saved = self.saved.as_deref().expect("saved before the sweep");
            for (e, s) in g.iter_mut().zip(saved.iter()) {
                for j in 0..L {
                    if paused >> j & 1 == 1 {
                        e[j] = s[j];
                    }
                }
            }
        }
        self.paused = 0;
    }

    /// The waiting lanes leave, as they were before the sweep, at the start of a plan.
    fn leave_paused(&mut self) {
        let paused = self.paused & self.active;
        if paused != 0 {
            let saved = self.saved.take().expect("saved before the sweep");
            self.leave(paused, &saved, &Handoff::Plan);
            self.saved = Some(saved);
        }
        self.paused = 0;
    }

    /// The lanes in `which` leave at `at` and finish alone.
    #[inline(always)]
    fn leave(&mut self, which: u8, g: &[[f64; L]; LOCKSTEP_N * LOCKSTEP_N], at: &Handoff) {
        for j in 0..L {
            if which >> j & 1 == 0 {
                continue;
            }
            let h = self.hs[j].take().expect("a lane leaves once");
            deinterleave(&g[..], j, h);
            let mut lane = QrLane::with_norm(h, self.cap, Fixed::<LOCKSTEP_N>, self.norm[j]);
            lane.shift_total = self.shift_total[j];
            lane.nn = self.nn;
            lane.its = self.its;
            lane.out = std::mem::take(&mut self.outs[j]);
            match at {
                Handoff::Plan => {}
                Handoff::Setup(l, xyw) => {
                    let (x, y, w) = xyw[j];
                    lane.setup_sweep(*l, x, y, w);
                }
                Handoff::Step(l, m, k, pqr) => {
                    (lane.p, lane.q, lane.r) = pqr[j];
                    (lane.l, lane.m, lane.nu, lane.k) = (*l, *m, self.nn as usize, *k);
                    lane.sweeping = true;
                }
            }
            self.results[j] = Some(lane.finish());
        }
        self.active &= !which;
    }
}

/// All eigenvalues of a row-major `n x n` real matrix (unsorted); the input is consumed.
pub fn eigenvalues_in_place(a: &mut [f64], n: usize) -> Result<Vec<Complex64>> {
    eigenvalues_with(a, n, hessenberg)
}

/// [`eigenvalues_in_place`] with the cheaper Hessenberg reduction by elimination
/// ([`hessenberg_elimination`]): for eigenvalues that are polished afterwards.
pub fn eigenvalues_in_place_elimination(a: &mut [f64], n: usize) -> Result<Vec<Complex64>> {
    eigenvalues_with(a, n, hessenberg_elimination)
}

fn eigenvalues_with(
    a: &mut [f64],
    n: usize,
    reduce: fn(&mut [f64], usize),
) -> Result<Vec<Complex64>> {
    debug_assert_eq!(a.len(), n * n);
    if a.iter().any(|x| !x.is_finite()) {
        return Err(BogieError::NonFinite {
            what: format!("a {n}x{n} matrix passed to the eigenvalue solver"),
        });
    }
    balance(a, n);
    reduce(a, n);
    let values = hessenberg_eigenvalues(a, n)?;
    if values
        .iter()
        .any(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return Err(BogieError::NonFinite {
            what: "the computed eigenvalues".to_string(),
        });
    }
    Ok(values)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::rounding::{gamma, EPS};
    use num_complex::Complex64;

    /// A reproducible stream of uniform numbers in [-1, 1) (a 64-bit LCG).
    pub(crate) fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn cyclic(n: usize) -> Vec<f64> {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[((i + 1) % n) * n + i] = 1.0;
        }
        a
    }

    #[test]
    fn the_cap_is_enforced() {
        // A cyclic permutation is already Hessenberg and needs exceptional shifts: with a
        // cap of 5 iterations per deflation the routine must give up, not run on.
        let mut h = cyclic(8);
        match hessenberg_eigenvalues_capped(&mut h, 8, 5) {
            Err(BogieError::NoConvergence { max_iterations, .. }) => assert_eq!(max_iterations, 5),
            other => panic!("expected NoConvergence, got {other:?}"),
        }
        let mut h = cyclic(8);
        let ev = hessenberg_eigenvalues(&mut h, 8).unwrap();
        assert_eq!(ev.len(), 8);
    }

    /// `L` matrices through the lockstep routine against each alone, bitwise.
    fn check_lockstep<const L: usize>(mats: [Vec<f64>; L], cap: usize) -> usize {
        check_lockstep_parting(mats, cap, None)
    }

    fn check_lockstep_parting<const L: usize>(
        mats: [Vec<f64>; L],
        cap: usize,
        part_at: Option<usize>,
    ) -> usize {
        let alone: Vec<Result<Vec<Complex64>>> = mats
            .iter()
            .map(|m| hessenberg_eigenvalues_capped(&mut m.clone(), 16, cap))
            .collect();
        let mut copies = mats.clone();
        let refs = copies.each_mut().map(|m| m.as_mut_slice());
        let mut g = interleave(&refs);
        let together = lockstep(&mut g, refs, cap, part_at);
        let mut failures = 0;
        for (a, t) in alone.iter().zip(&together) {
            match (a, t) {
                (Ok(a), Ok(t)) => {
                    assert_eq!(a.len(), t.len());
                    for (x, y) in a.iter().zip(t) {
                        assert_eq!(x.re.to_bits(), y.re.to_bits(), "{x} vs {y}");
                        assert_eq!(x.im.to_bits(), y.im.to_bits(), "{x} vs {y}");
                    }
                }
                (Err(a), Err(t)) => {
                    assert_eq!(a.to_string(), t.to_string());
                    failures += 1;
                }
                _ => panic!("{a:?} vs {t:?}"),
            }
        }
        failures
    }

    fn random_hessenberg(next: &mut impl FnMut() -> f64) -> Vec<f64> {
        let mut h: Vec<f64> = (0..256).map(|_| next()).collect();
        hessenberg_elimination(&mut h, 16);
        h
    }

    #[test]
    fn lockstep_results_are_bitwise_those_of_single_runs() {
        let mut next = uniform(4242);
        let cap = max_iterations_per_eigenvalue(16);
        for _ in 0..40 {
            let a = random_hessenberg(&mut next);
            // Identical matrices never part; independent ones part early; a small
            // perturbation parts late (as neighbouring map points do).
            let mut near = a.clone();
            for x in near.iter_mut() {
                *x *= 1.0 + 1e-3 * next();
            }
            check_lockstep([a.clone(), a.clone()], cap);
            check_lockstep([a.clone(), random_hessenberg(&mut next)], cap);
            check_lockstep([a.clone(), near.clone()], cap);
            check_lockstep([a.clone()], cap);
            check_lockstep([a.clone(), near.clone(), random_hessenberg(&mut next)], cap);
            check_lockstep([near.clone(), a.clone(), near.clone(), a.clone()], cap);
            // One lane leaves and three go on together; two pairs; a lone lane left.
            let b = random_hessenberg(&mut next);
            check_lockstep([a.clone(), a.clone(), b.clone(), a.clone()], cap);
            check_lockstep([a.clone(), b.clone(), a.clone(), b.clone()], cap);
            check_lockstep([a.clone(), near.clone(), near.clone(), b.clone()], cap);
            check_lockstep([a.clone(), a.clone(), near, b], cap);
        }
        // The cap hit by three lanes going on together after the fourth left.
        let cyclic16 = cyclic(16);
        let other = random_hessenberg(&mut next);
        let three = [cyclic16.clone(), cyclic16.clone(), other, cyclic16];
        assert!(check_lockstep(three, 5) >= 3);
        // Exceptional shifts (a cyclic permutation) in lockstep, and the cap hit by both.
        let cyclic16 = cyclic(16);
        let mut scaled = cyclic16.clone();
        scaled.iter_mut().for_each(|x| *x *= 3.0);
        check_lockstep([cyclic16.clone(), scaled.clone()], cap);
        assert_eq!(check_lockstep([cyclic16.clone(), scaled], 5), 2);
        // Parting in the middle of a sweep (as when a reflector vanishes in one matrix
        // only), at every sweep the pair runs in lockstep.
        let a = random_hessenberg(&mut next);
        for sweep in 1..30 {
            check_lockstep_parting([a.clone(), a.clone()], cap, Some(sweep));
        }
    }

    thread_local! {
        /// Sweeps the lockstep QR ran while some lane waited (this thread's count).
        pub(super) static WAITING_SWEEPS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    #[test]
    fn lanes_that_converge_first_wait_and_stay_bitwise() {
        let mut next = uniform(777);
        let cap = max_iterations_per_eigenvalue(16);
        let waited = || WAITING_SWEEPS.with(|c| c.get());
        let before = waited();
        for _ in 0..20 {
            let a = random_hessenberg(&mut next);
            // The same matrix with its last row decoupled: that lane deflates at once and
            // waits while the others sweep; the copies with a tiny change part later.
            let mut first = a.clone();
            first[15 * 16 + 14] = 0.0;
            let mut near = a.clone();
            for x in near.iter_mut() {
                *x *= 1.0 + 1e-9 * next();
            }
            check_lockstep([first.clone(), a.clone(), a.clone(), near.clone()], cap);
            check_lockstep([a.clone(), first.clone()], cap);
            check_lockstep([first.clone(), first.clone(), a.clone()], cap);
            // Every lane leaving in the middle of a sweep while one waits.
            for sweep in 1..8 {
                check_lockstep_parting([first.clone(), a.clone(), a.clone()], cap, Some(sweep));
            }
        }
        assert!(waited() > before, "no lane ever waited");
        // The cap hit while a lane waits: the waiting lane still deflates and fails
        // alone, as in a run of its own.
        let mut first = cyclic(16);
        first[15 * 16 + 14] = 0.0;
        check_lockstep([first, cyclic(16), cyclic(16)], 5);
    }

    #[test]
    fn lockstep_balancing_is_bitwise_that_of_single_runs() {
        let mut next = uniform(31337);
        for case in 0..20 {
            // Badly scaled rows and columns (several sweeps), an already balanced matrix
            // (converges at once) and a zero row (skipped) side by side.
            let mut mats: [Vec<f64>; 3] =
                std::array::from_fn(|_| (0..256).map(|_| next()).collect());
            for (k, x) in mats[0].iter_mut().enumerate() {
                *x *= 10f64.powi(((k / 16) as i32 - (k % 16) as i32) * (case % 4));
            }
            for x in mats[2][5 * 16..6 * 16].iter_mut() {
                *x = 0.0;
            }
            let alone: Vec<(Vec<f64>, [f64; 16])> = mats
                .iter()
                .map(|m| {
                    let (mut h, mut d) = (m.clone(), [1.0; 16]);
                    balance_scaled(&mut h, &mut d);
                    let mut plain = m.clone();
                    balance(&mut plain, 16);
                    assert_eq!(plain, h, "the scales are kept without changing the result");
                    h
                        // The kept scales are those of the similarity: D^-1 A D, exactly.
                        .iter()
                        .enumerate()
                        .for_each(|(k, &x)| assert_eq!(x, m[k] * d[k % 16] / d[k / 16]));
                    (h, d)
                })
                .collect();
            let mut copies = mats.clone();
            let mut scales = [[1.0; 16]; 3];
            balance_lockstep(
                copies.each_mut().map(|m| m.as_mut_slice()),
                scales.each_mut(),
            );
            for ((a, d), (t, e)) in alone.iter().zip(copies.iter().zip(&scales)) {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(a), bits(t));
                assert_eq!(bits(d), bits(e));
            }
        }
    }

    #[test]
    fn lockstep_reduction_is_bitwise_that_of_single_runs() {
        let mut next = uniform(777);
        let cap = max_iterations_per_eigenvalue(16);
        for case in 0..30 {
            let mut mats: [Vec<f64>; 4] =
                std::array::from_fn(|_| (0..256).map(|_| next()).collect());
            if case % 3 == 1 {
                // A zero column below the diagonal (a zero pivot: the step is skipped) in one
                // matrix, zero multipliers in another.
                for r in 2..16 {
                    mats[1][r * 16] = 0.0;
                }
                mats[2][3 * 16 + 1] = 0.0;
                mats[2][5 * 16 + 1] = 0.0;
            }
            if case % 3 == 2 {
                mats[3] = mats[0].clone();
            }
            let alone: Vec<(Result<Vec<Complex64>>, EliminationForm)> = mats
                .iter()
                .map(|m| {
                    let mut h = m.clone();
                    let mut form = EliminationForm::default();
                    let ev = eigenvalues_kept(&mut h, &mut form);
                    let mut plain = m.clone();
                    hessenberg_elimination(&mut plain, 16);
                    let want = hessenberg_eigenvalues_capped(&mut plain, 16, cap);
                    assert_eq!(
                        format!("{want:?}"),
                        format!("{ev:?}"),
                        "kept form, same roots"
                    );
                    (ev, form)
                })
                .collect();
            let mut copies = mats.clone();
            let mut forms: [EliminationForm; 4] = Default::default();
            let refs = copies.each_mut().map(|m| m.as_mut_slice());
            let together = eigenvalues_lockstep_elimination(refs, forms.each_mut(), cap);
            for ((a, fa), (t, ft)) in alone.iter().zip(together.iter().zip(&forms)) {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&fa.h), bits(&ft.h));
                assert_eq!(fa.swaps, ft.swaps);
                let (a, t) = (a.as_ref().unwrap(), t.as_ref().unwrap());
                assert_eq!(a.len(), t.len());
                for (x, y) in a.iter().zip(t) {
                    assert_eq!(
                        (x.re.to_bits(), x.im.to_bits()),
                        (y.re.to_bits(), y.im.to_bits())
                    );
                }
            }
        }
    }

    #[test]
    fn null_vectors_from_the_kept_form_solve_the_original_matrix() {
        let mut next = uniform(2718);
        let mut checked = 0;
        for case in 0..60 {
            let mut a: Vec<f64> = (0..256).map(|_| next()).collect();
            if case % 4 == 1 {
                // Zero multipliers and a skipped step.
                for r in 2..16 {
                    a[r * 16] = 0.0;
                }
            }
            // mu is an exact eigenvalue of H + E (||E|| within n^2 EPS ||H||), the null
            // vector's solve on H - mu adds n EPS: ||(H - mu) z|| <= (n^2 + n) EPS ||H|| ||z||.
            // Mapped back, x = T z with H = T^-1 A T (the reduction's own error is of the
            // same size): the residual is within that times cond(T) twice (||T|| and ||z||
            // <= ||T^-1|| ||x||, and ||H|| <= cond(T) ||A||), plus the 16-term rows'
            // gamma(16) |A| |x|.
            let fro = a.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut h = a.clone();
            let mut form = EliminationForm::default();
            let ev = eigenvalues_kept(&mut h, &mut form).unwrap();
            let t = nalgebra::DMatrix::<f64>::from_fn(16, 16, |i, j| {
                // T e_j, as null_vector maps its solution back
                let mut x = [0.0; 16];
                x[j] = 1.0;
                for m in (1..15).rev() {
                    let xm = x[m];
                    for r in m + 1..16 {
                        x[r] += form.h[r * 16 + m - 1] * xm;
                    }
                    x.swap(m, usize::from(form.swaps[m]));
                }
                x[i]
            });
            let cond = t.norm() * t.clone().try_inverse().unwrap().norm();
            for mu in ev.iter().filter(|z| z.im == 0.0) {
                let x = form.null_vector(mu.re).expect("a finite null vector");
                let x2 = x.iter().map(|v| v * v).sum::<f64>().sqrt();
                for i in 0..16 {
                    let ax: f64 = (0..16).map(|j| a[i * 16 + j] * x[j]).sum();
                    let terms: f64 = (0..16).map(|j| (a[i * 16 + j] * x[j]).abs()).sum();
                    let r = (ax - mu.re * x[i]).abs();
                    let bound = (256.0 + 16.0) * EPS * fro * x2 * cond * cond + gamma(16) * terms;
                    assert!(r <= bound, "case {case}: residual {r} at {mu}");
                }
                checked += 1;
            }
        }
        assert!(checked > 60, "{checked} real eigenvalues checked");
    }

    #[test]
    fn elimination_reduction_keeps_the_eigenvalues() {
        let mut next = uniform(99);
        for n in [5, 8, 16] {
            for _ in 0..20 {
                let a: Vec<f64> = (0..n * n).map(|_| next()).collect();
                let mut h = a.clone();
                hessenberg_elimination(&mut h, n);
                for i in 2..n {
                    for j in 0..i - 1 {
                        assert_eq!(h[i * n + j], 0.0);
                    }
                }
                let (mut x, mut y) = (a.clone(), a.clone());
                let want = eigenvalues_in_place(&mut x, n).unwrap();
                let got = eigenvalues_in_place_elimination(&mut y, n).unwrap();
                assert_eq!(want.len(), got.len());
                // Each eigenvalue of the elimination route is an exact one of a matrix
                // within the backward error (n^2 EPS ||A||, Wilkinson's bound for the
                // reduction and the sweeps; the pivoting keeps the multipliers <= 1):
                // sigma_min(A - z I) within it plus the SVD's n EPS ||A||.
                let m = nalgebra::DMatrix::from_row_slice(n, n, &a).map(Complex64::from);
                let norm = m.norm();
                for g in &got {
                    let shifted = &m - nalgebra::DMatrix::<Complex64>::identity(n, n) * *g;
                    let smin = shifted.svd(false, false).singular_values.min();
                    assert!(smin <= (n * n + n) as f64 * EPS * norm, "n = {n}: {g}");
                }
            }
        }
        // A zero column below the subdiagonal (nothing to eliminate) is left alone.
        let mut h = vec![1.0, 2.0, 3.0, 0.0, 4.0, 5.0, 0.0, 6.0, 7.0];
        hessenberg_elimination(&mut h, 3);
        assert_eq!(h, vec![1.0, 2.0, 3.0, 0.0, 4.0, 5.0, 0.0, 6.0, 7.0]);
    }

    #[test]
    fn hessenberg_reduction_is_a_similarity() {
        let n = 6;
        let mut a: Vec<f64> = (0..n * n).map(|k| ((k * 37 % 11) as f64) - 5.0).collect();
        let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
        let fro: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        hessenberg(&mut a, n);
        for i in 2..n {
            for j in 0..i - 1 {
                assert_eq!(a[i * n + j], 0.0);
            }
        }
        let trace_h: f64 = (0..n).map(|i| a[i * n + i]).sum();
        let fro_h: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        // An orthogonal similarity of A + E, ||E||_F within n^2 EPS ||A||_F: the trace
        // moves by at most n ||E|| (and the sums' gamma(n)), the norm by ||E||_F (and the
        // sum of squares' gamma(n^2 + 1)).
        let e = (n * n) as f64 * EPS * fro;
        let diag: f64 = (0..n).map(|i| a[i * n + i].abs()).sum();
        assert!((trace - trace_h).abs() <= n as f64 * e + 2.0 * gamma(n) * (diag + trace.abs()));
        assert!((fro - fro_h).abs() <= e + 2.0 * gamma(n * n + 1) * fro);
    }
}
