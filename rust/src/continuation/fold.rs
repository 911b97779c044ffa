//! Folds of a branch of periodic orbits located exactly, and the sensitivities of their
//! speed to the parameters.
//!
//! Near a fold the speed is not a parameter of the branch but the amplitude `a = X_0[0]`
//! (the front wheelset's displacement at the section `y_f' = 0`) is: the orbits with
//! `X_0[0] = a` fixed and the speed free ([`crate::orbit::Closing::Amplitude`]) give `V(a)`, and its
//! slope follows from the derivatives at the orbit: differentiating the shooting equations
//! `G(X, T, V) = 0`, the phase condition and `X_0[0] = a` along `a` gives one bordered
//! linear system whose speed component is `dV/da`. The fold is the root of `dV/da`,
//! bracketed by the two diagram points around it and found by the Illinois method.
//!
//! At the fold the derivatives `A = d(G, phase)/d(X, T)` are singular (the branch's tangent
//! is their null vector), and with `w` the left null vector (`w^T A = 0`) the speed of the
//! fold moves with a parameter `p` as `dV/dp = -(w^T dG/dp) / (w^T dG/dV)`: the first
//! order condition for `G(X(p), T(p), V(p), p) = 0` to stay solvable. `dG/dV` is part of
//! the orbit's derivatives; `dG/dp` (the flow's end state against the parameter) is taken
//! by central differences of the flow with a step of `1e-6 |p|`, accurate to about
//! `1e-9` relative where the flow is smooth in `p`.

use nalgebra::{DMatrix, DVector};

use super::bracket::{illinois, Root};
use crate::error::{BogieError, Result};
use crate::nonlinear::NonlinearModel;
use crate::orbit::flow::Flow;
use crate::orbit::{Closing, Orbit, OrbitOptions, Shooting};
use crate::params::{BogieParams, N_PARAMS};

/// Cap on the Illinois iterations of a fold.
const MAX_FOLD_ITERATIONS: usize = 40;

/// The relative step of the parameter differences.
const PARAM_STEP: f64 = 1e-6;

/// How much larger the clearance of the model is on which a graze is differentiated
/// (relative): beyond the depth (nm) by which the located orbit touches the flange.
const CLEAR_BY: f64 = 1e-5;

/// The square derivatives `d(G, phase, X_0[0])/d(X, T, V)` of an orbit: the bordered
/// matrix whose last row fixes the amplitude.
fn bordered(orbit: &Orbit) -> DMatrix<f64> {
    let len = orbit.jacobian.ncols();
    crate::orbit::bordered(&orbit.jacobian, &Closing::Amplitude(0.0).row(len))
}

/// `dV/da` of the branch at `orbit`, parameterised by the amplitude `a = X_0[0]`.
pub fn speed_slope(orbit: &Orbit) -> Result<f64> {
    let a = bordered(orbit);
    let n = a.nrows();
    let mut rhs = DVector::zeros(n);
    rhs[n - 1] = 1.0;
    let z = a.lu().solve(&rhs).ok_or_else(|| BogieError::NonFinite {
        what: format!(
            "the slope of the branch at V = {} m/s (the bordered derivatives are singular)",
            orbit.speed
        ),
    })?;
    Ok(z[n - 1])
}

/// The fold between the orbits `left` and `right` of a branch (whose slopes `dV/da` have
/// opposite signs), located where `dV/da = 0` (module docs).
pub fn refine_fold(
    shooting: &Shooting<'_>,
    left: &Orbit,
    right: &Orbit,
    check: &dyn Fn() -> Result<()>,
) -> Result<Orbit> {
    let root = Root {
        what: "fold",
        value: &speed_slope,
        done: &|orbit, slope, before| {
            slope == 0.0 || (orbit.speed - before.speed).abs() <= 1e-14 * orbit.speed
        },
        max_iterations: MAX_FOLD_ITERATIONS,
    };
    illinois(shooting, left, right, &root, check)
}

/// How a fold's speed is defined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FoldKind {
    /// A smooth turning point: `dV/da = 0`.
    Smooth,
    /// A corner where the orbit grazes the flange of a wheelset (0 front, 1 rear): its
    /// largest `|y|` equals the clearance, and the branch's slope jumps there.
    Grazing(usize),
}

/// A wheelset whose peak lies within this fraction of the clearance grazes it.
const GRAZING: f64 = 1e-4;

/// The kind of the fold `orbit` of `model`: grazing where a wheelset's peak `|y|` is the
/// flange clearance to `GRAZING` (1e-4) (the corner of the branch at the start of a flange
/// contact), else smooth.
pub fn fold_kind(model: &NonlinearModel, orbit: &Orbit) -> FoldKind {
    let p = model.params();
    if p.flange_stiffness > 0.0 && p.flange_clearance > 0.0 {
        for w in 0..2 {
            if (orbit.peaks[w] / p.flange_clearance - 1.0).abs() <= GRAZING {
                return FoldKind::Grazing(w);
            }
        }
    }
    FoldKind::Smooth
}

/// The end states of the segments of `orbit` on the model of the parameters `v` (or the
/// state at the end of a prefix of segment `j`'s mesh), and whether the flange of wheelset
/// `graze` was reached on the way (its largest `|y|` at a step end at or beyond the
/// clearance).
fn ends_on(
    model: &NonlinearModel,
    v: &[f64; N_PARAMS],
    orbit: &Orbit,
    prefix: Option<(usize, &[f64])>,
    graze: Option<usize>,
) -> Result<(Vec<f64>, bool)> {
    let p = BogieParams::from_array(v);
    let perturbed = NonlinearModel::new(&p, model.law(), model.flange_width())?;
    let flow = Flow::new(&perturbed, orbit.speed);
    let touched = |peaks: &[f64; 4]| graze.is_some_and(|w| peaks[w] >= p.flange_clearance);
    if let Some((j, mesh)) = prefix {
        let end = flow.run(&orbit.starts[j], orbit.period, mesh)?;
        return Ok((end.state.iter().copied().collect(), touched(&end.peaks)));
    }
    let m = orbit.starts.len();
    let per = orbit.mesh.len() / m;
    let mut ends = Vec::with_capacity(8 * m);
    let mut reached = false;
    for (s, start) in orbit.starts.iter().enumerate() {
        let end = flow.run(start, orbit.period, &orbit.mesh[s * per..(s + 1) * per])?;
        ends.extend(end.state.iter().copied());
        reached |= touched(&end.peaks);
    }
    Ok((ends, reached))
}

/// A vector function of the parameters, and whether the grazing flange was reached.
type OfParameters<'a> = dyn Fn(&[f64; N_PARAMS]) -> Result<(Vec<f64>, bool)> + 'a;

/// Differences in each parameter of `f(parameters)` (a vector, and whether the grazing
/// flange was reached), with the step `PARAM_STEP |p|`: central, or one-sided from the side
/// on which the grazing flange is not reached (at a graze the flow is differentiable only
/// from that side: a contact of depth `d` adds a term of order `d^(3/2)`); None where the
/// parameter is 0 or a perturbed set is refused.
fn parameter_derivatives(
    base: &[f64; N_PARAMS],
    f: &OfParameters<'_>,
    check: &dyn Fn() -> Result<()>,
) -> Result<Vec<Option<Vec<f64>>>> {
    let at_base = f(base)?.0;
    let mut out = Vec::with_capacity(N_PARAMS);
    for j in 0..N_PARAMS {
        check()?;
        let h = PARAM_STEP * base[j].abs();
        if h == 0.0 {
            out.push(None);
            continue;
        }
        let (mut up, mut down) = (*base, *base);
        up[j] += h;
        down[j] -= h;
        let quotient = |a: &[f64], b: &[f64], width: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| (x - y) / width).collect()
        };
        out.push(match (f(&up), f(&down)) {
            (Ok((a, false)), Ok((b, false))) | (Ok((a, true)), Ok((b, true))) => {
                Some(quotient(&a, &b, up[j] - down[j]))
            }
            (Ok((a, false)), _) => Some(quotient(&a, &at_base, up[j] - base[j])),
            (_, Ok((b, false))) => Some(quotient(&at_base, &b, base[j] - down[j])),
            _ => None,
        });
    }
    Ok(out)
}

/// The peak of wheelset `w` along `orbit`: the segment, the mesh prefix that ends at the
/// vertex of the parabola through the largest `|y_w|` at a step end and its neighbours,
/// and the sign of `y_w` there.
fn peak_of(model: &NonlinearModel, orbit: &Orbit, w: usize) -> Result<(usize, Vec<f64>, f64)> {
    let m = orbit.starts.len();
    let per = orbit.mesh.len() / m;
    let flow = Flow::new(model, orbit.speed);
    let mut best = (0usize, 0usize, -1.0_f64);
    let mut all = Vec::with_capacity(m);
    for (j, start) in orbit.starts.iter().enumerate() {
        let states = flow.states(start, orbit.period, &orbit.mesh[j * per..(j + 1) * per])?;
        for (k, x) in states.iter().enumerate() {
            if x[w].abs() > best.2 {
                best = (j, k, x[w].abs());
            }
        }
        all.push(states);
    }
    let (j, k, _) = best;
    let mesh = &orbit.mesh[j * per..(j + 1) * per];
    let states = &all[j];
    let sign = states[k][w].signum();
    let mut prefix: Vec<f64> = mesh[..k].to_vec();
    if k > 0 && k < mesh.len() {
        // The vertex of the parabola through (sigma, |y|) at k - 1, k, k + 1.
        let (h0, h1) = (mesh[k - 1], mesh[k]);
        let (y0, y1, y2) = (
            states[k - 1][w].abs(),
            states[k][w].abs(),
            states[k + 1][w].abs(),
        );
        let d0 = (y1 - y0) / h0;
        let d1 = (y2 - y1) / h1;
        let c = (d1 - d0) / (h0 + h1);
        if c < 0.0 {
            // Vertex offset from point k: solves d0 + c (2 t + h0) = 0 with t from k.
            let t = (-(d0 / c) - h0) / 2.0;
            if t > 0.0 && t < h1 {
                prefix.push(t);
            } else if t < 0.0 && -t < h0 {
                let last = prefix.len() - 1;
                prefix[last] += t;
            }
        }
    }
    Ok((j, prefix, sign))
}

/// The derivatives of the speed of the fold `orbit` (found by [`refine_fold`] on `model`)
/// with respect to each parameter, m/s per SI unit, in the order of
/// [`crate::params::PARAMS`], and the fold's kind; NaN for a parameter that is 0 (no
/// relative step) or whose perturbed set is refused.
///
/// A smooth fold: the adjoint formula of the module docs. A grazing corner: the speed is
/// fixed by the shooting equations, the phase condition and `|y_w(t*)| = clearance` at the
/// peak time `t*` (where `y_w' = 0`, so that by the envelope theorem the peak moves with
/// `u` and `p` as `y_w(t*)` does with `t*` held); the bordered linear system of those
/// equations gives `dV/dp`.
pub fn fold_sensitivities(
    model: &NonlinearModel,
    orbit: &Orbit,
    options: OrbitOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<(FoldKind, [f64; N_PARAMS])> {
    let kind = fold_kind(model, orbit);
    let graze = match kind {
        FoldKind::Grazing(w) => Some(w),
        FoldKind::Smooth => None,
    };
    // At a graze the orbit found touches the flange by the location's tolerance (nm), and
    // even that contact adds a term of the order of its depth's square root to the
    // derivatives. They are taken without it: on the model whose clearance is larger by
    // CLEAR_BY, where the other wheelset stays clear of its flange.
    let p = model.params();
    let free = match graze {
        Some(w) if orbit.peaks[1 - w] < (1.0 - 1e-3) * p.flange_clearance => {
            let q = BogieParams {
                flange_clearance: p.flange_clearance * (1.0 + CLEAR_BY),
                ..*p
            };
            Some(NonlinearModel::new(&q, model.law(), model.flange_width())?)
        }
        _ => None,
    };
    let model = free.as_ref().unwrap_or(model);
    let derivatives = match free {
        Some(_) => Some(
            Shooting::new(model, options)?
                .with_mesh(orbit.mesh.clone())
                .derivatives(&orbit.unknowns())?,
        ),
        None => None,
    };
    let jac = derivatives.as_ref().unwrap_or(&orbit.jacobian);
    let n = jac.nrows();
    let base = model.params().to_array();
    // At a graze: the peak of the grazing wheelset (segment, the mesh prefix that ends
    // there, the sign of y there).
    let peak = match graze {
        Some(w) => Some(peak_of(model, orbit, w)?),
        None => None,
    };
    // The derivatives of the segments' end states, and at a graze of y at the peak after
    // them, from the same perturbed runs (so that both take the same side of the graze).
    let g_p = parameter_derivatives(
        &base,
        &|v| {
            let (mut ends, reached) = ends_on(model, v, orbit, None, graze)?;
            if let (Some((j, prefix, _)), Some(w)) = (&peak, graze) {
                ends.push(ends_on(model, v, orbit, Some((*j, prefix)), graze)?.0[w]);
            }
            Ok((ends, reached))
        },
        check,
    )?;
    let mut out = [f64::NAN; N_PARAMS];
    match kind {
        FoldKind::Smooth => {
            // A = d(G, phase)/d(X, T): the shooting derivatives without the speed column.
            let mut a = DMatrix::zeros(n + 1, n + 1);
            a.view_mut((0, 0), (n, n + 1))
                .copy_from(&jac.view((0, 0), (n, n + 1)));
            a[(n, 4)] = 1.0;
            let svd = a.transpose().svd(false, true);
            let v_t = svd.v_t.ok_or_else(|| BogieError::NonFinite {
                what: "the left null vector of the fold's derivatives (SVD)".to_string(),
            })?;
            // The right singular vector of A^T for its smallest singular value: w^T A = 0.
            let k = svd
                .singular_values
                .iter()
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(y.1))
                .map_or(0, |(i, _)| i);
            let w: DVector<f64> = v_t.row(k).transpose();
            let g_v: f64 = (0..n).map(|i| w[i] * jac[(i, n + 1)]).sum();
            if g_v == 0.0 || !g_v.is_finite() {
                return Err(BogieError::NonFinite {
                    what: format!(
                        "the speed derivative of the fold at V = {} m/s (w^T dG/dV = {g_v})",
                        orbit.speed
                    ),
                });
            }
            for (slot, d) in out.iter_mut().zip(&g_p) {
                if let Some(d) = d {
                    let g: f64 = (0..n).map(|i| w[i] * d[i]).sum();
                    *slot = -g / g_v;
                }
            }
        }
        FoldKind::Grazing(wheelset) => {
            let (j, prefix, sign) = peak.as_ref().expect("the peak of a graze");
            let (j, sign) = (*j, *sign);
            let flow = Flow::new(model, orbit.speed);
            let (_, z) = flow.run_with_tangents(&orbit.starts[j], orbit.period, prefix)?;
            // The bordered system: continuity, phase, graze.
            let mut row = vec![0.0; n + 2];
            for c in 0..8 {
                row[8 * j + c] = sign * z[(wheelset, c)];
            }
            row[n] = sign * z[(wheelset, 8)];
            row[n + 1] = sign * z[(wheelset, 9)];
            let lu = crate::orbit::bordered(jac, &row).lu();
            let clearance = crate::params::PARAMS
                .iter()
                .position(|s| s.name == "flange_clearance")
                .expect("the flange clearance parameter");
            for (index, slot) in out.iter_mut().enumerate() {
                let Some(gp) = &g_p[index] else {
                    continue;
                };
                let mut rhs = DVector::zeros(n + 2);
                for i in 0..n {
                    rhs[i] = -gp[i];
                }
                // h = sign y_w(t*) - clearance.
                let explicit = if index == clearance { -1.0 } else { 0.0 };
                rhs[n + 1] = -(sign * gp[n] + explicit);
                if let Some(du) = lu.solve(&rhs) {
                    *slot = du[n + 1];
                }
            }
        }
    }
    Ok((kind, out))
}
