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
    dispatch!(n, balance_g(a))
}

#[inline(always)]
fn balance_g(a: &mut [f64], order: impl Order) {
    let n = order.get();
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
            if c == 0.0 || r == 0.0 {
                continue;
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
            if c + r < 0.95 * s {
                converged = false;
                for j in 0..n {
                    a[j * n + i] *= f;
                    a[i * n + j] /= f;
                }
            }
        }
        if converged {
            return;
        }
    }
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
    dispatch!(n, elmhes_g(a))
}

#[inline(always)]
fn elmhes_g(a: &mut [f64], order: impl Order) {
    let n = order.get();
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

#[inline(always)]
fn hqr_g(h: &mut [f64], cap: usize, order: impl Order) -> Result<Vec<Complex64>> {
    let n = order.get();
    assert_eq!(h.len(), n * n, "a row-major n x n matrix");
    let mut out = Vec::with_capacity(n);
    if n == 0 {
        return Ok(out);
    }
    let norm: f64 = (0..n)
        .flat_map(|i| (i.saturating_sub(1)..n).map(move |j| (i, j)))
        .map(|(i, j)| at(h, n, i, j).abs())
        .sum();
    let idx = |i: usize, j: usize| i * n + j;
    let mut shift_total = 0.0;
    let mut nn = n as isize - 1;
    while nn >= 0 {
        let mut its = 0;
        loop {
            let nu = nn as usize;
            // Look for a single small subdiagonal element.
            let mut l = nu;
            while l >= 1 {
                let mut s = h[idx(l - 1, l - 1)].abs() + h[idx(l, l)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if h[idx(l, l - 1)].abs() <= f64::EPSILON * s {
                    h[idx(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = h[idx(nu, nu)];
            if l == nu {
                // One real root.
                out.push(Complex64::new(x + shift_total, 0.0));
                nn -= 1;
                break;
            }
            let y = h[idx(nu - 1, nu - 1)];
            let w = h[idx(nu, nu - 1)] * h[idx(nu - 1, nu)];
            if l == nu - 1 {
                // A 2 x 2 block: two real roots or a conjugate pair.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                let xs = x + shift_total;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    let r1 = xs + z;
                    let r2 = if z != 0.0 { xs - w / z } else { r1 };
                    out.push(Complex64::new(r1, 0.0));
                    out.push(Complex64::new(r2, 0.0));
                } else {
                    out.push(Complex64::new(xs + p, z));
                    out.push(Complex64::new(xs + p, -z));
                }
                nn -= 2;
                break;
            }
            if its == cap {
                return Err(BogieError::NoConvergence {
                    what: format!(
                        "the QR iteration for eigenvalue {} of a {n}x{n} matrix",
                        n - nu
                    ),
                    max_iterations: cap,
                });
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if its > 0 && its % 10 == 0 {
                // Exceptional shift: breaks the cycles that plain Francis steps can enter
                // (Wilkinson's ad hoc shift, built from the bottom of the active block, and
                // every other time from its top, as in LAPACK's dlahqr).
                shift_total += x;
                for i in 0..=nu {
                    h[idx(i, i)] -= x;
                }
                let s = if (its / 10) % 2 == 1 {
                    h[idx(nu, nu - 1)].abs() + h[idx(nu - 1, nu - 2)].abs()
                } else {
                    h[idx(l + 1, l)].abs() + h[idx(l + 2, l + 1)].abs()
                };
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Look for two consecutive small subdiagonal elements (the test is invariant
            // under scaling (p, q, r), so it runs on p h[m+1, m] and without divisions),
            // then form the first column of the double shift at that row.
            let mut m = nu - 2;
            while m > l {
                let z = h[idx(m, m)];
                let (rr, ss) = (x - z, y - z);
                let sub = h[idx(m + 1, m)];
                let p = (rr * ss - w) + h[idx(m, m + 1)] * sub;
                let q = h[idx(m + 1, m + 1)] - z - rr - ss;
                let r = h[idx(m + 2, m + 1)];
                let u = h[idx(m, m - 1)].abs() * (q.abs() + r.abs()) * sub.abs();
                let v =
                    p.abs() * (h[idx(m - 1, m - 1)].abs() + z.abs() + h[idx(m + 1, m + 1)].abs());
                if u <= f64::EPSILON * v {
                    break;
                }
                m -= 1;
            }
            let (mut p, mut q, mut r) = {
                let z = h[idx(m, m)];
                let (rr, ss) = (x - z, y - z);
                let p = (rr * ss - w) / h[idx(m + 1, m)] + h[idx(m, m + 1)];
                let q = h[idx(m + 1, m + 1)] - z - rr - ss;
                let r = h[idx(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                (p / s, q / s, r / s)
            };
            for i in (m + 2)..=nu {
                h[idx(i, i - 2)] = 0.0;
                if i != m + 2 {
                    h[idx(i, i - 3)] = 0.0;
                }
            }
            // The double QR step on rows l..=nu and columns m..=nu.
            let mut k = m;
            while k < nu {
                let mut xk = 0.0;
                if k != m {
                    p = h[idx(k, k - 1)];
                    q = h[idx(k + 1, k - 1)];
                    r = if k != nu - 1 {
                        h[idx(k + 2, k - 1)]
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
                            h[idx(k, k - 1)] = -h[idx(k, k - 1)];
                        }
                    } else {
                        h[idx(k, k - 1)] = -s * xk;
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
                    // Row modification (rows k, k+1, k+2 over columns k..=nu, as slices so
                    // that the loop runs without index checks).
                    let (upper, lower) = h.split_at_mut((k + 1) * n);
                    let row0 = &mut upper[k * n + k..k * n + nu + 1];
                    let (middle, rest) = lower.split_at_mut(n);
                    let row1 = &mut middle[k..=nu];
                    if k != nu - 1 {
                        let row2 = &mut rest[k..=nu];
                        for ((a0, a1), a2) in
                            row0.iter_mut().zip(row1.iter_mut()).zip(row2.iter_mut())
                        {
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
                k += 1;
            }
            if (nn as usize) < l + 1 {
                break;
            }
        }
    }
    Ok(out)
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
mod tests {
    use super::*;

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

    #[test]
    fn elimination_reduction_keeps_the_eigenvalues() {
        let mut state = 99_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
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
                let mut want = eigenvalues_in_place(&mut x, n).unwrap();
                let mut got = eigenvalues_in_place_elimination(&mut y, n).unwrap();
                crate::eigen::sort_eigenvalues(&mut want);
                crate::eigen::sort_eigenvalues(&mut got);
                for (w, g) in want.iter().zip(&got) {
                    assert!((w - g).norm() < 1e-10, "n = {n}: {w} vs {g}");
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
        assert!((trace - trace_h).abs() < 1e-12 && (fro - fro_h).abs() < 1e-12);
    }
}
