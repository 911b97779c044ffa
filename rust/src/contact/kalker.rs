//! Kalker's linear-theory creep coefficients C11, C22, C23 (Kalker 1990, table E3).
//!
//! The table (`python/bogie_rs/data/kalker_coefficients.csv`, with its sources) gives the
//! coefficients at a/b = 0.1 ... 10 (19 distinct ratios) and Poisson's ratio 0, 0.25, 0.5.
//! Interpolation, the same spec as the NumPy reference:
//! - in `x = ln(a/b)`: a natural cubic spline through the 19 nodes, per coefficient and per
//!   nu column; outside `[ln 0.1, ln 10]` the coefficient is clamped to its end value (a
//!   documented clamp, not Kalker's asymptotics);
//! - in nu: the quadratic Lagrange polynomial through nu = 0, 0.25, 0.5.
//!
//! Both steps are linear in the tabulated values, so the result is exact at the nodes and
//! twice continuously differentiable in `ln(a/b)` and smooth in nu.

use std::sync::OnceLock;

use crate::dual::Real;
use crate::error::{BogieError, Result};

const KALKER_CSV: &str = include_str!("../../../python/bogie_rs/data/kalker_coefficients.csv");

/// Number of distinct a/b nodes.
pub const N_NODES: usize = 19;
/// Poisson's ratios of the table columns.
pub const NU_NODES: [f64; 3] = [0.0, 0.25, 0.5];

/// The parsed table: nodes in `ln(a/b)` (ascending) and, for each coefficient (C11, C22,
/// C23) and nu column, the values and the natural spline's second derivatives.
pub struct KalkerTable {
    /// `ln(a/b)` at the nodes, ascending.
    pub x: [f64; N_NODES],
    /// `values[c][j][k]`: coefficient c (0: C11, 1: C22, 2: C23) at `NU_NODES[j]`, node k.
    pub values: [[[f64; N_NODES]; 3]; 3],
    second: [[[f64; N_NODES]; 3]; 3],
}

/// Second derivatives of the natural cubic spline through `(x, y)` (tridiagonal solve).
fn natural_spline_second_derivatives(x: &[f64; N_NODES], y: &[f64; N_NODES]) -> [f64; N_NODES] {
    let n = N_NODES;
    let mut m = [0.0; N_NODES];
    let mut c = [0.0; N_NODES]; // modified super-diagonal
    let mut d = [0.0; N_NODES]; // modified right-hand side
    for i in 1..n - 1 {
        let h0 = x[i] - x[i - 1];
        let h1 = x[i + 1] - x[i];
        let a = h0 / 6.0;
        let b = (h0 + h1) / 3.0;
        let cc = h1 / 6.0;
        let rhs = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
        // Thomas algorithm with m[0] = 0.
        let denom = b - a * c[i - 1];
        c[i] = cc / denom;
        d[i] = (rhs - a * d[i - 1]) / denom;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

impl KalkerTable {
    /// The shipped table, parsed on first use.
    pub fn get() -> &'static KalkerTable {
        static TABLE: OnceLock<KalkerTable> = OnceLock::new();
        TABLE.get_or_init(|| {
            KalkerTable::parse(KALKER_CSV).expect("the shipped Kalker table parses")
        })
    }

    fn parse(text: &str) -> std::result::Result<Self, String> {
        let mut rows: Vec<(f64, [f64; 9])> = Vec::new();
        let mut header: Option<Vec<String>> = None;
        for line in text
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let Some(h) = &header else {
                header = Some(cells.iter().map(|s| s.to_string()).collect());
                continue;
            };
            let col = |name: &str| -> std::result::Result<f64, String> {
                let i = h
                    .iter()
                    .position(|c| c == name)
                    .ok_or(format!("no column {name}"))?;
                cells[i].parse::<f64>().map_err(|e| format!("{name}: {e}"))
            };
            let ratio = col("ratio")?;
            let a_over_b = match cells[0] {
                "a/b" => ratio,
                "b/a" => 1.0 / ratio,
                other => return Err(format!("unknown branch {other}")),
            };
            let mut v = [0.0; 9];
            for (c, coef) in ["C11", "C22", "C23"].iter().enumerate() {
                for (j, nu) in ["nu0", "nu025", "nu05"].iter().enumerate() {
                    v[3 * c + j] = col(&format!("{coef}_{nu}"))?;
                }
            }
            rows.push((a_over_b.ln(), v));
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        rows.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
        if rows.len() != N_NODES {
            return Err(format!(
                "expected {N_NODES} distinct a/b rows, got {}",
                rows.len()
            ));
        }
        let mut x = [0.0; N_NODES];
        let mut values = [[[0.0; N_NODES]; 3]; 3];
        for (k, (xk, v)) in rows.iter().enumerate() {
            x[k] = *xk;
            for c in 0..3 {
                for j in 0..3 {
                    values[c][j][k] = v[3 * c + j];
                }
            }
        }
        let mut second = [[[0.0; N_NODES]; 3]; 3];
        for c in 0..3 {
            for j in 0..3 {
                second[c][j] = natural_spline_second_derivatives(&x, &values[c][j]);
            }
        }
        Ok(KalkerTable { x, values, second })
    }

    /// The table's coefficients interpolated to one Poisson's ratio (a spline in ln(a/b)).
    pub fn at_nu(&self, nu: f64) -> Result<KalkerAtNu> {
        if !(nu.is_finite() && (0.0..=0.5).contains(&nu)) {
            return Err(BogieError::argument("nu", nu, "finite and in [0, 0.5]"));
        }
        // Quadratic Lagrange weights through nu = 0, 0.25, 0.5.
        let [n0, n1, n2] = NU_NODES;
        let w = [
            (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2)),
            (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2)),
            (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1)),
        ];
        let mut y = [[0.0; N_NODES]; 3];
        let mut m = [[0.0; N_NODES]; 3];
        for c in 0..3 {
            for k in 0..N_NODES {
                y[c][k] = (0..3).map(|j| w[j] * self.values[c][j][k]).sum();
                m[c][k] = (0..3).map(|j| w[j] * self.second[c][j][k]).sum();
            }
        }
        Ok(KalkerAtNu::new(self.x, y, m))
    }
}

impl KalkerTable {
    /// `(C11, C22, C23)` at `a/b` and `nu` over any [`Real`] scalar: the same quadratic
    /// Lagrange weights in nu and natural spline in `ln(a/b)` as [`KalkerTable::at_nu`] and
    /// [`KalkerAtNu::coefficients`] (so dual numbers give their exact derivatives; zero in
    /// `a/b` where the table is clamped). `nu` is not checked here.
    pub fn coefficients_of<T: Real>(&self, a_over_b: T, nu: T) -> [T; 3] {
        let c = |v: f64| T::from(v);
        let [n0, n1, n2] = NU_NODES;
        let w = [
            (nu - c(n1)) * (nu - c(n2)) / c((n0 - n1) * (n0 - n2)),
            (nu - c(n0)) * (nu - c(n2)) / c((n1 - n0) * (n1 - n2)),
            (nu - c(n0)) * (nu - c(n1)) / c((n2 - n0) * (n2 - n1)),
        ];
        let lx = a_over_b.ln();
        let x = if lx.value() < self.x[0] {
            c(self.x[0])
        } else if lx.value() > self.x[N_NODES - 1] {
            c(self.x[N_NODES - 1])
        } else {
            lx
        };
        let xv = x.value();
        let k = match self.x.binary_search_by(|v| v.total_cmp(&xv)) {
            Ok(i) => i.min(N_NODES - 2),
            Err(i) => i.saturating_sub(1).min(N_NODES - 2),
        };
        let h = self.x[k + 1] - self.x[k];
        let a = (c(self.x[k + 1]) - x) / c(h);
        let b = c(1.0) - a;
        let mut out = [c(0.0); 3];
        for ci in 0..3 {
            let blend = |tab: &[[[f64; N_NODES]; 3]; 3], node: usize| {
                w[0] * c(tab[ci][0][node]) + w[1] * c(tab[ci][1][node]) + w[2] * c(tab[ci][2][node])
            };
            let (y0, y1, m0, m1) = (
                blend(&self.values, k),
                blend(&self.values, k + 1),
                blend(&self.second, k),
                blend(&self.second, k + 1),
            );
            out[ci] = a * y0
                + b * y1
                + ((a * a * a - a) * m0 + (b * b * b - b) * m1).times_square(h) / c(6.0);
        }
        out
    }
}

/// Kalker's coefficients at a fixed Poisson's ratio, as splines in `ln(a/b)`.
#[derive(Debug, Clone)]
pub struct KalkerAtNu {
    x: [f64; N_NODES],
    /// Per interval `k` (nodes `k`, `k + 1`): `x[k + 1]`, `h = x[k + 1] - x[k]`, and for
    /// each coefficient `[y_k, y_k+1, m_k, m_k+1]` (values and second derivatives), laid
    /// out together so that one evaluation reads one contiguous record.
    intervals: [Interval; N_NODES - 1],
}

/// The interval `k` of `x[k] <= v <= x[k+1]` by a binary search over the nodes `x` in
/// `total_cmp` order, within `0..=N_NODES - 2`.
#[cold]
fn searched_interval(x: &[f64; N_NODES], v: f64) -> usize {
    match x.binary_search_by(|n| n.total_cmp(&v)) {
        Ok(i) => i.min(N_NODES - 2),
        Err(i) => i.saturating_sub(1).min(N_NODES - 2),
    }
}

#[derive(Debug, Clone, Copy)]
struct Interval {
    x1: f64,
    h: f64,
    coef: [[f64; 4]; 3],
}

impl KalkerAtNu {
    fn new(x: [f64; N_NODES], y: [[f64; N_NODES]; 3], m: [[f64; N_NODES]; 3]) -> Self {
        let intervals = std::array::from_fn(|k| Interval {
            x1: x[k + 1],
            h: x[k + 1] - x[k],
            coef: std::array::from_fn(|c| [y[c][k], y[c][k + 1], m[c][k], m[c][k + 1]]),
        });
        KalkerAtNu { x, intervals }
    }

    /// The interval `k` with `x[k] <= x <= x[k+1]` that a binary search over the nodes
    /// (in `total_cmp` order) picks: the number of nodes not above `x`, less one, within
    /// `0..=N_NODES - 2` (so a node itself starts its interval and the last node ends the
    /// last one). The nodes are distinct and finite, so `<=` counts as `total_cmp` does
    /// except for a NaN or a zero `x` (the order of NaNs and of `-0 < +0`), which take
    /// the search itself.
    fn interval(&self, x: f64) -> usize {
        if x.is_nan() || x == 0.0 {
            return searched_interval(&self.x, x);
        }
        let not_above = self.x.iter().filter(|&&v| v <= x).count();
        not_above.saturating_sub(1).min(N_NODES - 2)
    }

    /// `(C11, C22, C23)` at the semi-axis ratio `a/b` (a rolling, b lateral), clamped to the
    /// table's values outside `0.1 <= a/b <= 10`.
    pub fn coefficients(&self, a_over_b: f64) -> [f64; 3] {
        self.coefficients_at_log(a_over_b.ln())
    }

    /// [`KalkerAtNu::coefficients`] with `ln(a/b)` given (so that several patches take
    /// their logarithms side by side).
    pub(crate) fn coefficients_at_log(&self, ln_a_over_b: f64) -> [f64; 3] {
        let x = ln_a_over_b.clamp(self.x[0], self.x[N_NODES - 1]);
        // Interval k with x[k] <= x <= x[k+1].
        let seg = &self.intervals[self.interval(x)];
        let h = seg.h;
        let a = (seg.x1 - x) / h;
        let b = 1.0 - a;
        let mut out = [0.0; 3];
        for c in 0..3 {
            let [y0, y1, m0, m1] = seg.coef[c];
            out[c] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        }
        out
    }

    /// The derivatives `d(C11, C22, C23) / d ln(a/b)` of the spline that
    /// [`KalkerAtNu::coefficients_at_log`] evaluates, on the same interval:
    /// `(y_k+1 - y_k) / h + ((1 - 3 A^2) m_k + (3 B^2 - 1) m_k+1) h / 6` with
    /// `A = (x_k+1 - x) / h`, `B = 1 - A`; 0 outside the table, where the coefficients are
    /// clamped. At the table's ends `x = ln 0.1, ln 10` (kinks of the clamp) the slope from
    /// inside the table.
    pub(crate) fn slopes_at_log(&self, ln_a_over_b: f64) -> [f64; 3] {
        let x = ln_a_over_b;
        if !(x >= self.x[0] && x <= self.x[N_NODES - 1]) {
            return [0.0; 3];
        }
        let seg = &self.intervals[self.interval(x)];
        let h = seg.h;
        let a = (seg.x1 - x) / h;
        let b = 1.0 - a;
        let mut out = [0.0; 3];
        for c in 0..3 {
            let [y0, y1, m0, m1] = seg.coef[c];
            out[c] =
                (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        }
        out
    }
}

/// Kalker's `(C11, C22, C23)` for the semi-axis ratio `a/b > 0` and Poisson's ratio
/// `0 <= nu <= 0.5`.
pub fn kalker_coefficients(a_over_b: f64, nu: f64) -> Result<[f64; 3]> {
    if !(a_over_b.is_finite() && a_over_b > 0.0) {
        return Err(BogieError::argument("a_over_b", a_over_b, "finite and > 0"));
    }
    Ok(KalkerTable::get().at_nu(nu)?.coefficients(a_over_b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interval of a binary search over the nodes, as the spline used to find it.
    fn searched(x: &[f64; N_NODES], v: f64) -> usize {
        match x.binary_search_by(|n| n.total_cmp(&v)) {
            Ok(i) => i.min(N_NODES - 2),
            Err(i) => i.saturating_sub(1).min(N_NODES - 2),
        }
    }

    /// The neighbour of a finite `v` one ulp up or down.
    fn step(v: f64, up: bool) -> f64 {
        if v == 0.0 {
            let tiny = f64::from_bits(1);
            return if up { tiny } else { -tiny };
        }
        let bits = v.to_bits();
        f64::from_bits(if (v > 0.0) == up { bits + 1 } else { bits - 1 })
    }

    #[test]
    fn interval_is_the_binary_searchs() {
        let at = KalkerTable::get().at_nu(0.3).unwrap();
        let x = at.x;
        let mut probes = vec![
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            0.0,
        ];
        for k in 0..N_NODES {
            // Each node, its neighbours one ulp away, and points inside each interval.
            probes.extend([x[k], step(x[k], true), step(x[k], false)]);
            if k + 1 < N_NODES {
                probes.extend([0.5 * (x[k] + x[k + 1]), 0.1 * x[k] + 0.9 * x[k + 1]]);
            }
        }
        for v in probes {
            assert_eq!(at.interval(v), searched(&x, v), "x = {v:e}");
        }
        // A node, the clamped ends and a point between two nodes cover different
        // intervals (the probe set above exercises every one).
        assert_eq!(at.interval(x[0]), 0);
        assert_eq!(at.interval(x[N_NODES - 1]), N_NODES - 2);
        assert_eq!(at.interval(x[5]), 5);
        assert_eq!(at.interval(step(x[5], false)), 4);
    }
}
