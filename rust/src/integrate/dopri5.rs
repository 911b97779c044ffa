//! Adaptive Dormand-Prince 5(4) with dense output (Dormand & Prince 1980; step control
//! and continuous extension as in Hairer, Norsett & Wanner, "Solving Ordinary
//! Differential Equations I", section II.4-II.6). SciPy calls this method "RK45".

use crate::error::{BogieError, Result};
use crate::integrate::{allocate, check_finite, check_grid, Ended, State, Trajectory, CHECK_EVERY};
use crate::interrupt::Interrupt;

// Butcher tableau (c, a) and the 5th-order weights b (= last row of a: FSAL).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error estimate: b - b* (5th minus embedded 4th order weights).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Continuous extension of order 4 (Hairer's dense output coefficients).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Options of [`dopri5`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0), in the state's units.
    pub atol: f64,
    /// Cap on the number of attempted steps.
    pub max_steps: usize,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Dopri5Options {
            rtol: 1e-8,
            atol: 1e-12,
            max_steps: 10_000_000,
        }
    }
}

/// Counters of one [`dopri5`] run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dopri5Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand side evaluations.
    pub evaluations: usize,
    /// Steps that ended on a change of the right-hand side's piece (flange contact
    /// switches located, [`dopri5_switched`]).
    pub events: usize,
}

fn error_norm(err: &State, x: &State, y: &State, o: &Dopri5Options) -> f64 {
    let mut sum = 0.0;
    for i in 0..8 {
        let sc = o.atol + o.rtol * x[i].abs().max(y[i].abs());
        sum += (err[i] / sc).powi(2);
    }
    (sum / 8.0).sqrt()
}

/// Integrates `x' = f(t, x)` from `x(0) = x0` and returns the states at `t_k = k dt_out`,
/// `k = 0..=n_out`, from the method's dense output. Steps are chosen by the error control.
/// An error at the first non-finite value or error of `f`; [`dopri5_run`] keeps the
/// states before it.
pub fn dopri5<F>(
    mut f: F,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
) -> Result<(Vec<State>, Dopri5Stats)>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    let (ended, stats) = dopri5_ended(
        |t, x, _| f(t, x),
        |_| [],
        x0,
        dt_out,
        n_out,
        opts,
        &Interrupt::NEVER,
    )?;
    Ok((ended.states()?, stats))
}

/// [`dopri5`] up to the last good sample: a non-finite value, an error of `f` or a step
/// size that underflows end the run with a [`Stop`](crate::integrate::Stop) instead of an
/// error.
pub fn dopri5_run<F>(
    f: F,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
) -> Result<(Trajectory, Dopri5Stats)>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    dopri5_run_interruptible(f, x0, dt_out, n_out, opts, &Interrupt::NEVER)
}

/// [`dopri5_run`] that checks `interrupt` every [`CHECK_EVERY`] attempted steps and every
/// [`CHECK_EVERY`] output samples: an [`BogieError::Interrupted`] when it asks to stop,
/// else the same trajectory and counters as [`dopri5_run`], bitwise.
pub fn dopri5_run_interruptible<F>(
    mut f: F,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
    interrupt: &Interrupt,
) -> Result<(Trajectory, Dopri5Stats)>
where
    F: FnMut(f64, &State) -> Result<State>,
{
    let (ended, stats) = dopri5_ended(
        |t, x, _| f(t, x),
        |_| [],
        x0,
        dt_out,
        n_out,
        opts,
        interrupt,
    )?;
    Ok((ended.trajectory(dt_out), stats))
}

/// [`dopri5_run`] for a piecewise-smooth right-hand side whose piece is selected by the
/// signs of `N` switching functions `g(x)` (`true` where `g_j > 0`).
///
/// Each step holds the piece of its start, `f(t, x, signs)`, so that the stages see a
/// smooth function. When an accepted step ends with other signs, the first crossing is
/// located on the step's dense output (Illinois' regula falsi on each switching function
/// that changed sign, to `1e-12 max(t, h)` in time, keeping the bracket end past the
/// crossing), the step is cut there, the piece is switched and `f` is evaluated afresh;
/// each such cut counts in [`Dopri5Stats::events`]. A function that changes sign twice
/// within one step is not seen (the error control keeps steps short where the solution
/// bends).
pub fn dopri5_switched<F, G, const N: usize>(
    f: F,
    g: G,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
) -> Result<(Trajectory, Dopri5Stats)>
where
    F: FnMut(f64, &State, [bool; N]) -> Result<State>,
    G: Fn(&State) -> [f64; N],
{
    dopri5_switched_interruptible(f, g, x0, dt_out, n_out, opts, &Interrupt::NEVER)
}

/// [`dopri5_switched`] that checks `interrupt` as [`dopri5_run_interruptible`] does: an
/// [`BogieError::Interrupted`] when it asks to stop, else the same trajectory and counters
/// as [`dopri5_switched`], bitwise.
pub fn dopri5_switched_interruptible<F, G, const N: usize>(
    f: F,
    g: G,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
    interrupt: &Interrupt,
) -> Result<(Trajectory, Dopri5Stats)>
where
    F: FnMut(f64, &State, [bool; N]) -> Result<State>,
    G: Fn(&State) -> [f64; N],
{
    let (ended, stats) = dopri5_ended(f, g, x0, dt_out, n_out, opts, interrupt)?;
    Ok((ended.trajectory(dt_out), stats))
}

/// The signs `g_j > 0` of the switching functions at `x`.
fn signs<const N: usize>(g: &impl Fn(&State) -> [f64; N], x: &State) -> [bool; N] {
    g(x).map(|v| v > 0.0)
}

/// The crossing of switching function `j` on `(0, 1]` of a step's dense output `dense`,
/// where its sign at 0 is `before` and at 1 is not: the end `theta` of a bracket no wider
/// than `tol` (in units of the step) on the side past the crossing.
pub(crate) fn locate<const N: usize>(
    g: &impl Fn(&State) -> [f64; N],
    dense: &impl Fn(f64) -> State,
    j: usize,
    before: bool,
    at_start: f64,
    at_end: f64,
    tol: f64,
) -> f64 {
    let (mut a, mut fa) = (0.0_f64, at_start);
    let (mut b, mut fb) = (1.0_f64, at_end);
    // Illinois: the regula falsi point, with the value kept twice in a row halved.
    let mut kept = 0i8;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut c = if fb != fa {
            (a * fb - b * fa) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = g(&dense(c))[j];
        if (fc > 0.0) == before {
            a = c;
            fa = fc;
            if kept == -1 {
                fb *= 0.5;
            }
            kept = -1;
        } else {
            b = c;
            fb = fc;
            if kept == 1 {
                fa *= 0.5;
            }
            kept = 1;
        }
    }
    b
}

fn dopri5_ended<F, G, const N: usize>(
    mut f: F,
    g: G,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
    interrupt: &Interrupt,
) -> Result<(Ended, Dopri5Stats)>
where
    F: FnMut(f64, &State, [bool; N]) -> Result<State>,
    G: Fn(&State) -> [f64; N],
{
    check_grid(dt_out, n_out)?;
    for (name, v) in [("rtol", opts.rtol), ("atol", opts.atol)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(BogieError::argument(name, v, "finite and > 0"));
        }
    }
    let mut out = allocate(n_out)?;
    let mut stats = Dopri5Stats::default();
    check_finite(&x0, 0, dt_out)?;
    out.push(x0);
    if n_out == 0 {
        return Ok((
            Ended {
                states: out,
                error: None,
            },
            stats,
        ));
    }
    let mut eval = |t: f64, x: &State, s: [bool; N], stats: &mut Dopri5Stats| -> Result<State> {
        stats.evaluations += 1;
        let d = f(t, x, s)?;
        if d.iter().all(|v| v.is_finite()) {
            Ok(d)
        } else {
            Err(BogieError::NonFinite {
                what: format!("the right-hand side at t = {t} s"),
            })
        }
    };
    let run = steps(
        &mut eval, &g, x0, dt_out, n_out, opts, interrupt, &mut out, &mut stats,
    );
    let error = match run {
        Ok(()) => None,
        Err(e @ (BogieError::NoConvergence { .. } | BogieError::Interrupted)) => return Err(e),
        Err(e) => Some(e),
    };
    Ok((Ended { states: out, error }, stats))
}

/// The steps of [`dopri5_ended`], pushing the output samples into `out`.
#[allow(clippy::too_many_arguments)]
fn steps<E, G, const N: usize>(
    eval: &mut E,
    g: &G,
    x0: State,
    dt_out: f64,
    n_out: usize,
    opts: Dopri5Options,
    interrupt: &Interrupt,
    out: &mut Vec<State>,
    stats: &mut Dopri5Stats,
) -> Result<()>
where
    E: FnMut(f64, &State, [bool; N], &mut Dopri5Stats) -> Result<State>,
    G: Fn(&State) -> [f64; N],
{
    let t_end = n_out as f64 * dt_out;
    let mut t = 0.0;
    let mut x = x0;
    let mut side = signs(g, &x);
    let mut k1 = eval(t, &x, side, stats)?;

    // Initial step (Hairer, Norsett & Wanner II.4).
    let sc = |x: &State| x.map(|v| opts.atol + opts.rtol * v.abs());
    let norm = |v: &State, s: &State| (v.component_div(s).norm_squared() / 8.0).sqrt();
    let s0 = sc(&x);
    let d0 = norm(&x, &s0);
    let d1 = norm(&k1, &s0);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let h0 = h0.min(t_end);
    let k_probe = eval(h0, &(x + k1 * h0), side, stats)?;
    let d2 = norm(&(k_probe - k1), &s0) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(0.2)
    };
    let mut h = (100.0 * h0).min(h1).min(t_end);

    let mut next_out = 1usize;
    let mut last_rejected = false;
    while next_out <= n_out {
        let attempts = stats.accepted + stats.rejected;
        if attempts % CHECK_EVERY == 0 {
            interrupt.check()?;
        }
        if attempts >= opts.max_steps {
            return Err(BogieError::NoConvergence {
                what: format!(
                    "Dormand-Prince integration (reached t = {t} s of {t_end} s; raise max_steps = {} or loosen rtol/atol)",
                    opts.max_steps
                ),
                max_iterations: opts.max_steps,
            });
        }
        if h < 16.0 * f64::EPSILON * t.abs().max(dt_out) {
            return Err(BogieError::NonFinite {
                what: format!("the Dormand-Prince step size at t = {t} s (step underflow: the solution is singular or blows up)"),
            });
        }
        let mut last = t + h >= t_end * (1.0 - 4.0 * f64::EPSILON);
        if last {
            h = t_end - t;
        }
        let k2 = eval(t + C2 * h, &(x + k1 * (h * A21)), side, stats)?;
        let k3 = eval(t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h), side, stats)?;
        let k4 = eval(
            t + C4 * h,
            &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h),
            side,
            stats,
        )?;
        let k5 = eval(
            t + C5 * h,
            &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
            side,
            stats,
        )?;
        let k6 = eval(
            t + h,
            &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
            side,
            stats,
        )?;
        let y = x + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
        let k7 = eval(t + h, &y, side, stats)?;
        let err_vec = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let err = error_norm(&err_vec, &x, &y, &opts);
        if err <= 1.0 {
            stats.accepted += 1;
            // Dense output on (t, t + h].
            let ydiff = y - x;
            let bspl = k1 * h - ydiff;
            let r4 = ydiff - k7 * h - bspl;
            let r5 = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
            let dense = |th: f64| {
                let th1 = 1.0 - th;
                x + (ydiff + (bspl + (r4 + r5 * th1) * th) * th1) * th
            };
            // A change of piece: cut the step at the first crossing.
            let end_side = signs(g, &y);
            let mut cut = None;
            if end_side != side {
                stats.events += 1;
                let (at_start, at_end) = (g(&x), g(&y));
                let tol = 1e-12 * t.abs().max(h) / h;
                let theta = (0..N)
                    .filter(|&j| end_side[j] != side[j])
                    .map(|j| locate(g, &dense, j, side[j], at_start[j], at_end[j], tol))
                    .fold(1.0_f64, f64::min);
                if theta < 1.0 {
                    cut = Some(theta);
                    last = false;
                }
            }
            let (t_new, x_new) = match cut {
                Some(theta) => (t + theta * h, dense(theta)),
                None => (if last { t_end } else { t + h }, y),
            };
            while next_out <= n_out {
                let tk = next_out as f64 * dt_out;
                if tk > t_new && !(last && next_out == n_out) {
                    break;
                }
                let xk = if next_out == n_out && last {
                    y
                } else {
                    dense((tk - t) / h)
                };
                check_finite(&xk, next_out, dt_out)?;
                out.push(xk);
                next_out += 1;
                if next_out % CHECK_EVERY == 0 {
                    interrupt.check()?;
                }
            }
            t = t_new;
            x = x_new;
            let new_side = signs(g, &x);
            k1 = if cut.is_some() || new_side != side {
                side = new_side;
                eval(t, &x, side, stats)?
            } else {
                k7 // first same as last
            };
            let mut fac = if err == 0.0 {
                10.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 10.0)
            };
            if last_rejected {
                fac = fac.min(1.0);
            }
            last_rejected = false;
            h *= fac;
        } else {
            stats.rejected += 1;
            last_rejected = true;
            h *= (0.9 * err.powf(-0.2)).max(0.2);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn located_crossing_is_past_the_root_within_the_tolerance() {
        // A cubic path with one root in (0, 1), 0.3 (and a curvature that stalls plain
        // regula falsi on one side): the returned end lies past it, within tol.
        let dense = |th: f64| {
            let mut x = State::zeros();
            x[0] = (th - 0.3) * (1.0 + 5.0 * th * th);
            x
        };
        let g = |x: &State| [x[0]];
        for tol in [1e-12, 1e-6] {
            let b = locate(
                &g,
                &dense,
                0,
                false,
                g(&dense(0.0))[0],
                g(&dense(1.0))[0],
                tol,
            );
            assert!(b >= 0.3 && b - 0.3 <= tol, "{b}");
            assert!(g(&dense(b))[0] > 0.0);
        }
    }

    #[test]
    fn tableau_is_consistent() {
        use crate::rounding::within;
        // Row sums equal c; b sums to 1; the embedded weights also sum to 1 (e sums to 0).
        // Each coefficient is a rational rounded once, the sum of k of them k - 1 more
        // roundings and c one: within gamma(k + 1) of the terms' magnitudes.
        let sum_abs = |t: &[f64]| t.iter().map(|x| x.abs()).sum::<f64>();
        let rows: [(&[f64], f64); 7] = [
            (&[A21], C2),
            (&[A31, A32], C3),
            (&[A41, A42, A43], C4),
            (&[A51, A52, A53, A54], C5),
            (&[A61, A62, A63, A64, A65], 1.0),
            (&[B1, B3, B4, B5, B6], 1.0),
            (&[E1, E3, E4, E5, E6, E7], 0.0),
        ];
        for (terms, want) in rows {
            let sum: f64 = terms.iter().sum();
            let k = terms.len() + 1;
            assert!(
                within(sum, want, k, sum_abs(terms) + want.abs()),
                "{terms:?}"
            );
        }
        // Fifth-order conditions sum b_i c_i^(q-1) = 1/q: each term q + 1 roundings (the
        // coefficients, the power, the product), the sum five more.
        let c = [0.0, C2, C3, C4, C5, 1.0];
        let b = [B1, 0.0, B3, B4, B5, B6];
        for q in 1..=5 {
            let terms: Vec<f64> = (0..6).map(|i| b[i] * c[i].powi(q - 1)).collect();
            let s: f64 = terms.iter().sum();
            let k = q as usize + 1 + 5 + 1;
            let want = 1.0 / q as f64;
            assert!(
                within(s, want, k, sum_abs(&terms) + want),
                "order condition q = {q}"
            );
        }
    }
}
