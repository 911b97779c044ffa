//! Hertz's coefficients m and n of the contact ellipse (eqs 11-14, with eq 14 corrected as
//! docs/model.md, "Contact geometry", describes).
//!
//! With `A <= B` the relative curvatures (`A + B = K3` of eq 12, `B - A = K4` of the
//! corrected eq 14), the semi-axes are `m c` (along the direction of `A`) and `n c`, with
//! `c = cbrt(3 pi Q (K1 + K2) / (4 (A + B)))` (eq 11). Two ways to get m and n:
//!
//! - [`HertzMethod::Exact`]: Hertz's theory. With `w = 1 - e^2` (e the ellipse
//!   eccentricity, `n/m = sqrt(w)`), the curvature ratio is
//!   `B/A = R_D(0, 1, w) / R_D(0, w, 1)` — Carlson's form of
//!   `[E/(1-e^2) - K] / [K - E]`, free of cancellation — which is solved for `w`; then
//!   `m^3 = 2 E / (pi w)`, `n^3 = 2 E sqrt(w) / pi`. For use inside the equations of
//!   motion, [`HertzTable`] interpolates the exact solution (cubic Hermite in `ln(B/A)`)
//!   with an error below 1e-12 (tested).
//! - [`HertzMethod::Shabana`]: the curve fit of eq 13 (Shabana, Berzeri & Sany 2001) in
//!   `theta = acos((B - A)/(A + B))`, the paper's choice; it is off the exact values by up
//!   to 7.8 %.

use std::f64::consts::PI;
use std::sync::OnceLock;

use crate::contact::elliptic::{carlson_rd, complete_ke};
use crate::dual::{Dual, Real};
use crate::error::{BogieError, Result};
use crate::roots::brent;

/// How to obtain Hertz's m and n.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HertzMethod {
    /// Exact Hertz theory from complete elliptic integrals.
    Exact,
    /// The paper's curve fit (eq 13).
    Shabana,
}

impl HertzMethod {
    /// Parses `"exact"` or `"shabana"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "exact" => Ok(HertzMethod::Exact),
            "shabana" => Ok(HertzMethod::Shabana),
            other => Err(BogieError::argument(
                "hertz",
                format!("{other:?}"),
                "\"exact\" or \"shabana\"",
            )),
        }
    }
}

/// The curvature ratio `B/A` for the angle `theta = acos((B-A)/(A+B))` (radians):
/// `(1 + cos theta) / (1 - cos theta) = cot^2(theta / 2)`, the second form free of the
/// cancellation of `1 - cos theta` at small angles.
pub fn ratio_from_theta(theta: f64) -> f64 {
    let t = (0.5 * theta).tan();
    1.0 / (t * t)
}

/// The angle `theta = acos((B-A)/(A+B))` (radians) for the curvature ratio `B/A >= 1`,
/// as `2 atan(sqrt(A/B))` (accurate at small angles, where `acos` near 1 is not).
pub fn theta_from_ratio(ratio: f64) -> f64 {
    2.0 * (1.0 / ratio.sqrt()).atan()
}

pub(crate) fn check_ratio(ratio: f64) -> Result<()> {
    if ratio.is_finite() && ratio >= 1.0 {
        Ok(())
    } else {
        Err(BogieError::argument(
            "B/A",
            ratio,
            "finite and >= 1 (ratio of the relative curvatures)",
        ))
    }
}

/// Solves `R_D(0, 1, w) / R_D(0, w, 1) = ratio` for `w = 1 - e^2` in `(0, 1]`.
fn solve_w(ratio: f64) -> Result<f64> {
    check_ratio(ratio)?;
    if ratio == 1.0 {
        return Ok(1.0);
    }
    let target = ratio.ln();
    // In t = ln w the function is smooth and monotone (decreasing ratio with increasing w).
    let g = |t: f64| -> Result<f64> {
        let w = t.exp();
        Ok((carlson_rd(0.0, 1.0, w)? / carlson_rd(0.0, w, 1.0)?).ln() - target)
    };
    let hi = 0.0;
    let g_hi = -target;
    let mut lo = -2.0 * target - 1.0;
    let mut g_lo = g(lo)?;
    let mut expansions = 0;
    while g_lo <= 0.0 {
        lo *= 2.0;
        g_lo = g(lo)?;
        expansions += 1;
        if expansions > 12 || lo < -1400.0 {
            return Err(BogieError::argument(
                "B/A",
                ratio,
                "small enough for a representable contact ellipse",
            ));
        }
    }
    Ok(brent(g, lo, hi, g_lo, g_hi, 1e-15)?.exp())
}

/// Exact Hertz coefficients `(m, n)` for the curvature ratio `B/A >= 1`.
pub fn mn_exact(ratio: f64) -> Result<(f64, f64)> {
    let w = solve_w(ratio)?;
    let (_, e) = complete_ke(w)?;
    let m = (2.0 * e / (PI * w)).cbrt();
    let n = (2.0 * e * w.sqrt() / PI).cbrt();
    Ok((m, n))
}

/// [`mn_exact`] over any [`Real`] scalar: `w` from the root search on the value, its
/// derivative by the implicit function theorem on `g(w) = ln(R_D(0,1,w) / R_D(0,w,1)) =
/// ln(B/A)`, `dw/d(B/A) = 1 / ((B/A) g'(w))`, with `g'` from dual numbers through
/// Carlson's duplication; then `m`, `n` from `E(w)` as in [`mn_exact`].
pub fn mn_exact_of<T: Real>(ratio: T) -> Result<(T, T)> {
    let rv = ratio.value();
    let w0 = solve_w(rv)?;
    let w = ratio.lift(w0, || {
        let wd = Dual::var(w0);
        let one = Dual::constant(1.0);
        let zero = Dual::constant(0.0);
        match (carlson_rd(zero, one, wd), carlson_rd(zero, wd, one)) {
            (Ok(p), Ok(q)) => 1.0 / (rv * (p / q).ln().du),
            _ => f64::NAN,
        }
    });
    let (_, e) = complete_ke(w)?;
    let c = |v: f64| T::from(v);
    let m = (c(2.0) * e / (c(PI) * w)).cbrt();
    let n = (c(2.0) * e * w.sqrt() / c(PI)).cbrt();
    Ok((m, n))
}

/// [`mn_shabana`] over any [`Real`] scalar, from the curvature ratio `B/A >= 1`.
pub fn mn_shabana_of<T: Real>(ratio: T) -> (T, T) {
    let [am, bm, cm, dm, an, bn, cn, dn] = *shabana_constants();
    let c = |v: f64| T::from(v);
    let theta = c(2.0) * (c(1.0) / ratio.sqrt()).atan(); // theta_from_ratio
    let t = (theta - c(PI / 2.0)).tan();
    let m = c(am) * t + c(bm) / theta.powf(cm) + c(dm); // eq 13a
    let n = c(1.0) / (c(an) * t + c(1.0)) + c(bn) * theta.powf(cn) + c(dn) * theta.sin(); // eq 13b
    (m, n)
}

/// [`mn`] over any [`Real`] scalar (see [`mn_exact_of`], [`mn_shabana_of`]).
pub fn mn_of<T: Real>(method: HertzMethod, ratio: T) -> Result<(T, T)> {
    check_ratio(ratio.value())?;
    match method {
        HertzMethod::Exact => mn_exact_of(ratio),
        HertzMethod::Shabana => Ok(mn_shabana_of(ratio)),
    }
}

/// Shabana's fit constants (`python/bogie_rs/data/shabana_fit_constants.csv`, shipped with
/// the Python package).
const SHABANA_CSV: &str = include_str!("../../../python/bogie_rs/data/shabana_fit_constants.csv");

/// The constants `A_m, B_m, C_m, D_m, A_n, B_n, C_n, D_n` of eq 13.
pub fn shabana_constants() -> &'static [f64; 8] {
    static CONSTANTS: OnceLock<[f64; 8]> = OnceLock::new();
    CONSTANTS.get_or_init(|| {
        let names = ["A_m", "B_m", "C_m", "D_m", "A_n", "B_n", "C_n", "D_n"];
        let mut out = [f64::NAN; 8];
        for line in SHABANA_CSV.lines().filter(|l| !l.starts_with('#')) {
            if let Some((key, value)) = line.split_once(',') {
                if let Some(i) = names.iter().position(|n| *n == key.trim()) {
                    out[i] = value
                        .trim()
                        .parse()
                        .expect("numeric constant in the shipped CSV");
                }
            }
        }
        assert!(
            out.iter().all(|v| v.is_finite()),
            "all eight Shabana constants in the shipped CSV"
        );
        out
    })
}

/// Hertz coefficients `(m, n)` by the curve fit of eq 13, `theta` in radians (0, pi/2].
pub fn mn_shabana(theta: f64) -> (f64, f64) {
    let [am, bm, cm, dm, an, bn, cn, dn] = *shabana_constants();
    let t = (theta - PI / 2.0).tan();
    let m = am * t + bm / theta.powf(cm) + dm; // eq 13a
    let n = 1.0 / (an * t + 1.0) + bn * theta.powf(cn) + dn * theta.sin(); // eq 13b
    (m, n)
}

/// Hertz coefficients by either method, for the curvature ratio `B/A >= 1`.
pub fn mn(method: HertzMethod, ratio: f64) -> Result<(f64, f64)> {
    match method {
        HertzMethod::Exact => mn_exact(ratio),
        HertzMethod::Shabana => {
            check_ratio(ratio)?;
            Ok(mn_shabana(theta_from_ratio(ratio)))
        }
    }
}

/// Hertz coefficients by either method for the angle `theta = acos((B - A)/(A + B))`,
/// refused unless `0 < theta <= pi/2` (rad).
pub fn mn_at_theta(method: HertzMethod, theta: f64) -> Result<(f64, f64)> {
    if !(theta.is_finite() && theta > 0.0 && theta <= std::f64::consts::FRAC_PI_2) {
        return Err(BogieError::argument("theta", theta, "in (0, pi/2] rad"));
    }
    mn(method, ratio_from_theta(theta))
}

/// Tabulated exact `(m, n)` for fast evaluation inside the equations of motion.
///
/// Cubic Hermite interpolation of `ln m` and `ln n` in `s = ln(B/A)` on a uniform grid of
/// step 1/256 up to `B/A = 1e6`; slopes from a fourth-order central difference of the
/// exact solution. Beyond the table the exact solution is computed directly.
pub struct HertzTable {
    /// Per node: `[ln m, ln n, d ln m / ds, d ln n / ds]`, values and slopes together so
    /// that an interval reads two adjacent records.
    nodes: Vec<[f64; 4]>,
}

const TABLE_STEP: f64 = 1.0 / 256.0;
const TABLE_S_MAX: f64 = 13.815_510_557_964_274; // ln(1e6)

fn log_mn(s: f64) -> Result<[f64; 2]> {
    let (m, n) = mn_exact(s.exp())?;
    Ok([m.ln(), n.ln()])
}

impl HertzTable {
    /// The shared table, built on first use (a few tens of milliseconds).
    pub fn get() -> &'static HertzTable {
        static TABLE: OnceLock<HertzTable> = OnceLock::new();
        TABLE.get_or_init(|| HertzTable::build().expect("exact Hertz solution on the table range"))
    }

    fn build() -> Result<Self> {
        let n = (TABLE_S_MAX / TABLE_STEP).ceil() as usize + 1;
        let mut values = Vec::with_capacity(n);
        let mut slopes = Vec::with_capacity(n);
        let d = 1e-3;
        for k in 0..n {
            let s = k as f64 * TABLE_STEP;
            values.push(log_mn(s)?);
            // Fourth-order differences: central, or one-sided next to the circle (s = 0,
            // where m and n have a kink as functions of s over the whole real line).
            let mut slope = [0.0; 2];
            if s >= 2.0 * d {
                let (p1, m1, p2, m2) = (
                    log_mn(s + d)?,
                    log_mn(s - d)?,
                    log_mn(s + 2.0 * d)?,
                    log_mn(s - 2.0 * d)?,
                );
                for j in 0..2 {
                    slope[j] = (8.0 * (p1[j] - m1[j]) - (p2[j] - m2[j])) / (12.0 * d);
                }
            } else {
                let f: Vec<[f64; 2]> = (0..5)
                    .map(|i| log_mn(s + i as f64 * d))
                    .collect::<Result<_>>()?;
                for j in 0..2 {
                    slope[j] = (-25.0 * f[0][j] + 48.0 * f[1][j] - 36.0 * f[2][j] + 16.0 * f[3][j]
                        - 3.0 * f[4][j])
                        / (12.0 * d);
                }
            }
            slopes.push(slope);
        }
        let nodes = values
            .iter()
            .zip(&slopes)
            .map(|(v, d)| [v[0], v[1], d[0], d[1]])
            .collect();
        Ok(HertzTable { nodes })
    }

    /// `(m, n)` for the curvature ratio `B/A >= 1`.
    pub fn mn(&self, ratio: f64) -> Result<(f64, f64)> {
        check_ratio(ratio)?;
        self.mn_at_log(ratio, ratio.ln())
    }

    /// [`HertzTable::mn`] of a checked `ratio` with its logarithm `s = ln(ratio)` given
    /// (so that several patches take their logarithms side by side).
    pub(crate) fn mn_at_log(&self, ratio: f64, s: f64) -> Result<(f64, f64)> {
        // The step is a power of two: the division is an exact scaling (a multiplication).
        let pos = s / TABLE_STEP;
        // The floor: s >= 0 (ratio >= 1), and a conversion to usize saturates at 0 as the
        // floor of a negative would.
        let k = pos as usize;
        let (Some(&[v0m, v0n, d0m, d0n]), Some(&[v1m, v1n, d1m, d1n])) =
            (self.nodes.get(k), self.nodes.get(k.wrapping_add(1)))
        else {
            return mn_exact(ratio);
        };
        let t = pos - k as f64;
        let h = TABLE_STEP;
        // Cubic Hermite basis on [s_k, s_k+1].
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let lm = h00 * v0m + h10 * h * d0m + h01 * v1m + h11 * h * d1m;
        let ln_ = h00 * v0n + h10 * h * d0n + h01 * v1n + h11 * h * d1n;
        Ok((lm.exp(), ln_.exp()))
    }

    /// The derivatives `(dm/ds, dn/ds)` of the function [`HertzTable::mn_at_log`] computes,
    /// `s = ln(B/A)`: on the table, `m` times the slope of the cubic Hermite polynomial of
    /// `ln m` on the same interval (`d/ds = (1/h) d/dt` of the basis
    /// `h00' = 6 t^2 - 6 t`, `h10' = 3 t^2 - 4 t + 1`, `h01' = -h00'`, `h11' = 3 t^2 - 2 t`),
    /// and the same for `n`; beyond the table those of the exact solution ([`mn_exact_of`],
    /// `d/ds = (B/A) d/d(B/A)`). The polynomial is C^1 across the nodes, so either
    /// interval's slope holds there. `ratio` as for `mn_at_log`: checked by the caller.
    pub(crate) fn mn_slopes_at_log(&self, ratio: f64, s: f64) -> Result<(f64, f64)> {
        let pos = s / TABLE_STEP;
        let k = pos as usize;
        let (Some(&[v0m, v0n, d0m, d0n]), Some(&[v1m, v1n, d1m, d1n])) =
            (self.nodes.get(k), self.nodes.get(k.wrapping_add(1)))
        else {
            let (m, n) = mn_exact_of(Dual {
                re: ratio,
                du: ratio,
            })?;
            return Ok((m.du, n.du));
        };
        let t = pos - k as f64;
        let h = TABLE_STEP;
        let t2 = t * t;
        let t3 = t2 * t;
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        let (g00, g10, g11) = (
            6.0 * t2 - 6.0 * t,
            3.0 * t2 - 4.0 * t + 1.0,
            3.0 * t2 - 2.0 * t,
        );
        let lm = h00 * v0m + h10 * h * d0m + h01 * v1m + h11 * h * d1m;
        let ln_ = h00 * v0n + h10 * h * d0n + h01 * v1n + h11 * h * d1n;
        // d/ds = (1/h) d/dt; the slope terms carry h, which cancels.
        let dlm = (g00 * (v0m - v1m)) / h + g10 * d0m + g11 * d1m;
        let dln = (g00 * (v0n - v1n)) / h + g10 * d0n + g11 * d1n;
        Ok((lm.exp() * dlm, ln_.exp() * dln))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rounding::{gamma, EPS};

    #[test]
    fn exact_solution_satisfies_hertz_relations() {
        for ratio in [1.0, 1.0 + 1e-9, 1.5, 3.0, 47.0, 1e4, 1e7] {
            let w = solve_w(ratio).unwrap();
            let (k, e) = complete_ke(w).unwrap();
            if ratio > 1.0 {
                // B/A = [E/(1-e^2) - K] / [K - E] in the classical form (cancellation-prone
                // near the circle, so only checked away from it).
                if ratio > 1.01 {
                    // The two differences cancel: their terms over their values times the
                    // integrals' 8 EPS and four roundings; and w is the root to brent's
                    // 1e-15 in ln w, which moves the ratio by its log-derivative (< 2).
                    let classical = (e / w - k) / (k - e);
                    let cancel = (e / w + k) / (e / w - k).abs() + (k + e) / (k - e).abs();
                    let bound = (8.0 * EPS + gamma(4)) * cancel + 2.0 * 1e-15;
                    assert!(
                        (classical / ratio - 1.0).abs() <= bound,
                        "{ratio}: {classical}"
                    );
                }
            }
            // n / m = sqrt(w): two cube roots of short products, and the root (12
            // roundings); m >= 1 >= n in exact arithmetic, within their 8.
            let (m, n) = mn_exact(ratio).unwrap();
            assert!((n / m - w.sqrt()).abs() <= gamma(12) * (n / m));
            assert!(m >= 1.0 - gamma(8) && n <= 1.0 + gamma(8));
        }
        let (m1, n1) = mn_exact(1.0).unwrap();
        assert!((m1 - 1.0).abs() <= gamma(8) && (n1 - 1.0).abs() <= gamma(8));
        assert!(mn_exact(0.5).is_err());
        assert!(mn_exact(f64::NAN).is_err());
    }

    #[test]
    fn table_error_is_below_1e_12() {
        let table = HertzTable::get();
        let mut worst = 0.0_f64;
        let mut state = 42_u64;
        for i in 0..4000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            // Dense near the circle and in the range that bogies use, plus the whole table.
            let s = if i % 2 == 0 { u * 2.0 } else { u * TABLE_S_MAX };
            let ratio = s.exp();
            let (m, n) = mn_exact(ratio).unwrap();
            let (mt, nt) = table.mn(ratio).unwrap();
            worst = worst.max((mt / m - 1.0).abs()).max((nt / n - 1.0).abs());
        }
        // The table's design bound: interpolation (cubic Hermite, truncation), not
        // rounding, which is 1e3 times smaller.
        assert!(worst < 1e-12, "worst relative table error {worst}");
        // Beyond the table: exact.
        assert_eq!(table.mn(1e7).unwrap(), mn_exact(1e7).unwrap());
    }
}
