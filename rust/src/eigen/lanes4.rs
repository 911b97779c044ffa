//! AVX2 kernels for the bulge-chasing updates of the lockstep QR sweep
//! ([`super::hqr`]) when it runs four 16 x 16 matrices side by side.
//!
//! Each entry of the interleaved matrices is an `[f64; 4]` (one value per matrix), so one
//! 256-bit register holds it whole. The compiler's own vectoriser keeps those values in
//! 128-bit halves and spills the five reflector coefficients (measured: ~60 instructions
//! per column of the row update); these kernels do the same arithmetic with one
//! instruction per operation. Multiplications, additions and subtractions round exactly as
//! the portable loops' (no fused multiply-add is used), in the same order, so the results
//! are bitwise those of the portable code (tested in `hqr`).
//!
//! `available()` decides once per call site whether the processor has AVX2; everything else
//! takes the portable loops.

/// Four interleaved row-major 16 x 16 matrices, entry by entry.
pub(crate) type Lanes = [[f64; 4]; 256];

/// Whether the kernels can run on this processor (x86-64 with AVX2).
#[inline]
pub(crate) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The reflector of one step, per matrix: `(q, r, x, y, z)` as in
/// `hqr::lockstep` (rows: `pp = a0 + q a1 + r a2`, `a_i -= pp (x, y, z)_i`; columns:
/// `pp = x t0 + y t1 + z t2`, `t0 -= pp`, `t1 -= pp q`, `t2 -= pp r`).
pub(crate) struct Reflector {
    pub q: [f64; 4],
    pub r: [f64; 4],
    pub x: [f64; 4],
    pub y: [f64; 4],
    pub z: [f64; 4],
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Lanes, Reflector};
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_storeu_pd, _mm256_sub_pd,
    };

    #[inline(always)]
    fn load(g: &Lanes, i: usize) -> __m256d {
        // SAFETY: `g[i]` is four contiguous f64 (bounds-checked index); unaligned load.
        unsafe { _mm256_loadu_pd(g[i].as_ptr()) }
    }

    #[inline(always)]
    fn store(g: &mut Lanes, i: usize, v: __m256d) {
        // SAFETY: `g[i]` is four contiguous f64 (bounds-checked index); unaligned store.
        unsafe { _mm256_storeu_pd(g[i].as_mut_ptr(), v) }
    }

    #[inline(always)]
    fn splat(x: &[f64; 4]) -> __m256d {
        // SAFETY: `x` is four contiguous f64.
        unsafe { _mm256_loadu_pd(x.as_ptr()) }
    }

    /// Rows `k`, `k+1` and, if `three`, `k+2` over columns `k..=nu`.
    #[target_feature(enable = "avx2")]
    pub(super) fn rows(g: &mut Lanes, k: usize, nu: usize, three: bool, f: &Reflector) {
        let (q, r, x, y, z) = (
            splat(&f.q),
            splat(&f.r),
            splat(&f.x),
            splat(&f.y),
            splat(&f.z),
        );
        let (i0, i1, i2) = (k * 16, (k + 1) * 16, (k + 2) * 16);
        if three {
            for c in k..=nu {
                let (a0, a1, a2) = (load(g, i0 + c), load(g, i1 + c), load(g, i2 + c));
                let pp = _mm256_add_pd(
                    _mm256_add_pd(a0, _mm256_mul_pd(q, a1)),
                    _mm256_mul_pd(r, a2),
                );
                store(g, i2 + c, _mm256_sub_pd(a2, _mm256_mul_pd(pp, z)));
                store(g, i1 + c, _mm256_sub_pd(a1, _mm256_mul_pd(pp, y)));
                store(g, i0 + c, _mm256_sub_pd(a0, _mm256_mul_pd(pp, x)));
            }
        } else {
            for c in k..=nu {
                let (a0, a1) = (load(g, i0 + c), load(g, i1 + c));
                let pp = _mm256_add_pd(a0, _mm256_mul_pd(q, a1));
                store(g, i1 + c, _mm256_sub_pd(a1, _mm256_mul_pd(pp, y)));
                store(g, i0 + c, _mm256_sub_pd(a0, _mm256_mul_pd(pp, x)));
            }
        }
    }

    /// Columns `k`, `k+1` and, if `three`, `k+2` over rows `l..=imax`.
    #[target_feature(enable = "avx2")]
    pub(super) fn columns(
        g: &mut Lanes,
        k: usize,
        l: usize,
        imax: usize,
        three: bool,
        f: &Reflector,
    ) {
        let (q, r, x, y, z) = (
            splat(&f.q),
            splat(&f.r),
            splat(&f.x),
            splat(&f.y),
            splat(&f.z),
        );
        for i in l..=imax {
            let row = i * 16 + k;
            if three {
                let (t0, t1, t2) = (load(g, row), load(g, row + 1), load(g, row + 2));
                let pp = _mm256_add_pd(
                    _mm256_add_pd(_mm256_mul_pd(x, t0), _mm256_mul_pd(y, t1)),
                    _mm256_mul_pd(z, t2),
                );
                store(g, row, _mm256_sub_pd(t0, pp));
                store(g, row + 1, _mm256_sub_pd(t1, _mm256_mul_pd(pp, q)));
                store(g, row + 2, _mm256_sub_pd(t2, _mm256_mul_pd(pp, r)));
            } else {
                let (t0, t1) = (load(g, row), load(g, row + 1));
                let pp = _mm256_add_pd(_mm256_mul_pd(x, t0), _mm256_mul_pd(y, t1));
                store(g, row, _mm256_sub_pd(t0, pp));
                store(g, row + 1, _mm256_sub_pd(t1, _mm256_mul_pd(pp, q)));
            }
        }
    }
}

/// The row update of one step with AVX2. Call only where [`available`] is true.
pub(crate) fn rows(g: &mut Lanes, k: usize, nu: usize, three: bool, f: &Reflector) {
    #[cfg(target_arch = "x86_64")]
    {
        assert!(available(), "AVX2 kernels on a processor without AVX2");
        // SAFETY: the processor supports AVX2 (asserted just above).
        unsafe { avx2::rows(g, k, nu, three, f) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (g, k, nu, three, f);
        unreachable!("AVX2 kernels off x86-64");
    }
}

/// The column update of one step with AVX2. Call only where [`available`] is true.
pub(crate) fn columns(g: &mut Lanes, k: usize, l: usize, imax: usize, three: bool, f: &Reflector) {
    #[cfg(target_arch = "x86_64")]
    {
        assert!(available(), "AVX2 kernels on a processor without AVX2");
        // SAFETY: the processor supports AVX2 (asserted just above).
        unsafe { avx2::columns(g, k, l, imax, three, f) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (g, k, l, imax, three, f);
        unreachable!("AVX2 kernels off x86-64");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The portable loops of `hqr::lockstep`, restated entry by entry for the comparison.
    fn portable(
        g: &mut Lanes,
        k: usize,
        nu: usize,
        l: usize,
        imax: usize,
        three: bool,
        f: &Reflector,
    ) {
        for c in k..=nu {
            for j in 0..4 {
                let (a0, a1) = (g[k * 16 + c][j], g[(k + 1) * 16 + c][j]);
                if three {
                    let a2 = g[(k + 2) * 16 + c][j];
                    let pp = a0 + f.q[j] * a1 + f.r[j] * a2;
                    g[(k + 2) * 16 + c][j] = a2 - pp * f.z[j];
                    g[(k + 1) * 16 + c][j] = a1 - pp * f.y[j];
                    g[k * 16 + c][j] = a0 - pp * f.x[j];
                } else {
                    let pp = a0 + f.q[j] * a1;
                    g[(k + 1) * 16 + c][j] = a1 - pp * f.y[j];
                    g[k * 16 + c][j] = a0 - pp * f.x[j];
                }
            }
        }
        for i in l..=imax {
            for j in 0..4 {
                let (t0, t1) = (g[i * 16 + k][j], g[i * 16 + k + 1][j]);
                if three {
                    let t2 = g[i * 16 + k + 2][j];
                    let pp = f.x[j] * t0 + f.y[j] * t1 + f.z[j] * t2;
                    g[i * 16 + k + 2][j] = t2 - pp * f.r[j];
                    g[i * 16 + k + 1][j] = t1 - pp * f.q[j];
                    g[i * 16 + k][j] = t0 - pp;
                } else {
                    let pp = f.x[j] * t0 + f.y[j] * t1;
                    g[i * 16 + k + 1][j] = t1 - pp * f.q[j];
                    g[i * 16 + k][j] = t0 - pp;
                }
            }
        }
    }

    #[test]
    fn kernels_are_bitwise_the_portable_loops() {
        if !available() {
            return; // nothing to compare on this processor
        }
        let mut next = crate::eigen::hqr::tests::uniform(1618);
        for case in 0..200_usize {
            let g0: Lanes = std::array::from_fn(|_| std::array::from_fn(|_| next() * 1e3));
            let mut four = || std::array::from_fn(|_| next());
            let f = Reflector {
                q: four(),
                r: four(),
                x: four(),
                y: four(),
                z: four(),
            };
            let k = case % 14;
            let nu = (k + 1 + case % 3).min(15);
            let three = k + 2 <= nu;
            let l = k.saturating_sub(case % 5);
            let imax = nu.min(k + 3);
            let (mut a, mut b) = (g0, g0);
            portable(&mut a, k, nu, l, imax, three, &f);
            rows(&mut b, k, nu, three, &f);
            columns(&mut b, k, l, imax, three, &f);
            for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
                assert_eq!(x.to_bits(), y.to_bits(), "case {case}");
            }
        }
    }
}
