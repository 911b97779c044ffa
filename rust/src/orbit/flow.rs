//! The flow map of the nonlinear model over a time span by classical Runge-Kutta with a
//! fixed number of steps, and its derivatives (the variational equations).
//!
//! In the scaled time `sigma = t / tau` the equations are `x' = tau f(V, x)` on
//! `sigma in [0, 1]`, integrated by RK4 with `n` steps of `1/n` (the stages of RK4 with
//! step `tau / n` in `t`). Differentiating every stage of the scheme gives the derivatives
//! of the discrete map `x_n(x0, tau, V)`, not an approximation of those of the flow: with
//! `Z = dx/d(x0, tau, V)` (8 x 10) each stage's slope `k = tau f(x_s)` has the derivative
//! `K = tau J(x_s) Z_s + [0 | f(x_s) | tau f_V(x_s)]`, with `J = df/dx` and `f_V = df/dV`
//! exact ([`Flow::jacobian`]). The monodromy matrix of an orbit is the
//! first eight columns of `Z` after one period. The steps need not be equal: a mesh of
//! steps in scaled time ([`uniform`], or one adapted to the orbit, [`crate::orbit::mesh`]) is
//! given.
//!
//! The exact flange dead band (`flange_width = 0`) has a kink at `|y| = clearance`. A step
//! over which a wheelset's branch ([`Branch`]) changes is cut where it changes: the
//! crossing is located on RK4 sub-steps of the held branch (Illinois' method, to 1e-13 of
//! the step), the step goes there on the old branch and on from there on the new one, so
//! that every stage sees one smooth piece and the scheme keeps its fourth order. The flange
//! force is continuous at the kink, so the derivatives need no jump there (the saltation
//! matrix is the identity); what the tangents leave out at a cut is the dependence of the
//! cut's position on the state, whose effect vanishes with the scheme's local error (the two
//! pieces' slopes agree on the switching surface): the derivatives at a cut are those of the
//! discrete map to that order, not to rounding.

use nalgebra::SMatrix;

use crate::error::Result;
use crate::integrate::dopri5::locate;
use crate::integrate::State;
use crate::model::Mat8;
use crate::nonlinear::{Branch, NonlinearModel};

/// The derivatives of the end state of a flow map: `d x_n / d(x0, tau, V)` as columns
/// 0..8, 8 and 9.
pub type Tangents = SMatrix<f64, 8, 10>;

/// The end of a flow map and what was seen on the way.
#[derive(Debug, Clone, Copy)]
pub struct FlowEnd {
    /// The state after the span.
    pub state: State,
    /// The largest `|y_f|, |y_r|, |psi_f|, |psi_r|` along the span: the step ends and the
    /// extrema of the cubic through each step's end values and velocities (m, m, rad, rad).
    pub peaks: [f64; 4],
}

/// The pieces of a step: fractions of it and the branches held on each.
type Pieces = Vec<(f64, Option<[Branch; 2]>)>;

/// The most sub-steps one step is cut into at branch changes.
const MAX_PIECES: usize = 8;

/// The flow of a model at one speed.
#[derive(Debug, Clone, Copy)]
pub struct Flow<'a> {
    model: &'a NonlinearModel,
    v: f64,
    kinks: bool,
}

/// The peaks `|y_f|, |y_r|, |psi_f|, |psi_r|` of a step from `x0` to `x1` (span `span`, s)
/// taken into `peaks`: the end's values, and where a displacement's velocity changes sign
/// within the step the extremum of the cubic through both ends' values and velocities
/// (accurate to the fourth order in the step, where the step ends alone are to the second).
fn track(peaks: &mut [f64; 4], x0: &State, x1: &State, span: f64) {
    for i in 0..4 {
        let mut p = peaks[i].max(x1[i].abs());
        if x0[4 + i] * x1[4 + i] < 0.0 {
            let cubic = Hermite::new(x0[i], x0[4 + i], x1[i], x1[4 + i], span);
            for t in cubic.turning_points() {
                p = p.max(cubic.at(t).abs());
            }
        }
        peaks[i] = p;
    }
}

/// The peaks of a start state: its displacements' sizes.
fn start_peaks(x: &State) -> [f64; 4] {
    [x[0].abs(), x[1].abs(), x[2].abs(), x[3].abs()]
}

/// The cubic Hermite interpolant of a displacement over a step, in the step's fraction
/// `t` in [0, 1]: values `y0, y1` and slopes `d0, d1` (per unit of `t`) at the ends.
#[derive(Debug, Clone, Copy)]
struct Hermite {
    y0: f64,
    d0: f64,
    y1: f64,
    d1: f64,
}

impl Hermite {
    /// The cubic through the displacements `y0, y1` (m) and velocities `v0, v1` (m/s) at
    /// the ends of a step of `span` (s).
    fn new(y0: f64, v0: f64, y1: f64, v1: f64, span: f64) -> Self {
        Hermite {
            y0,
            d0: span * v0,
            y1,
            d1: span * v1,
        }
    }

    fn at(&self, t: f64) -> f64 {
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * self.y0
            + (t3 - 2.0 * t2 + t) * self.d0
            + (-2.0 * t3 + 3.0 * t2) * self.y1
            + (t3 - t2) * self.d1
    }

    /// The fractions in (0, 1) where the cubic's slope vanishes, in increasing order.
    fn turning_points(&self) -> impl Iterator<Item = f64> {
        // The slope in t: a t^2 + b t + c.
        let a = 6.0 * (self.y0 - self.y1) + 3.0 * (self.d0 + self.d1);
        let b = -6.0 * (self.y0 - self.y1) - 4.0 * self.d0 - 2.0 * self.d1;
        let c = self.d0;
        let mut roots = [f64::NAN; 2];
        if a.abs() > 1e-300 {
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                roots = [q / a, if q != 0.0 { c / q } else { f64::NAN }];
            }
        } else if b != 0.0 {
            roots[0] = -c / b;
        }
        roots.sort_by(f64::total_cmp);
        roots.into_iter().filter(|t| *t > 0.0 && *t < 1.0)
    }
}

impl<'a> Flow<'a> {
    /// The flow of `model` at speed `v` (m/s).
    pub fn new(model: &'a NonlinearModel, v: f64) -> Self {
        Flow {
            model,
            v,
            kinks: model.has_kinks(),
        }
    }

    fn branches(&self, x: &State) -> Option<[Branch; 2]> {
        self.kinks.then(|| self.model.branches(x))
    }

    fn rhs(&self, v: f64, x: &State, on: Option<[Branch; 2]>) -> Result<State> {
        match on {
            Some(b) => self.model.rhs_on(v, x, b),
            None => self.model.rhs(v, x),
        }
    }

    /// The Jacobian `J = df/dx` (8 x 8) and `f_V = df/dV` (8) of the right-hand side at
    /// `x` (on the branches `on`): exact, by dual numbers through the right-hand side's own
    /// steps ([`NonlinearModel::jacobian`]).
    pub fn jacobian(&self, x: &State, on: Option<[Branch; 2]>) -> Result<(Mat8, State)> {
        self.model.jacobian(self.v, x, on)
    }

    /// One RK4 step of `h` (scaled time) of `x' = tau f(x)` on the branches `on`.
    fn step(&self, x: &State, tau: f64, h: f64, on: Option<[Branch; 2]>) -> Result<State> {
        let v = self.v;
        let k1 = self.rhs(v, x, on)? * tau;
        let k2 = self.rhs(v, &(x + k1 * (0.5 * h)), on)? * tau;
        let k3 = self.rhs(v, &(x + k2 * (0.5 * h)), on)? * tau;
        let k4 = self.rhs(v, &(x + k3 * h), on)? * tau;
        Ok(x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0))
    }

    /// The pieces of a step of `h` from `x`: fractions of the step and the branches held
    /// on each, cut where the branch changes (module docs).
    ///
    /// `first` is the end of the whole step on the start's branches if the caller has it.
    /// Returns the pieces and the state at the end of the step.
    fn pieces(&self, x: &State, tau: f64, h: f64, first: Option<State>) -> Result<(Pieces, State)> {
        let on = self.branches(x);
        let mut out = Pieces::new();
        let (mut at, mut start, mut done) = (*x, 0.0_f64, false);
        let mut held = on;
        let mut first = first;
        let mut last = *x;
        while !done {
            let rest = 1.0 - start;
            let end = match first.take() {
                Some(end) => end,
                None => self.step(&at, tau, rest * h, held)?,
            };
            last = end;
            if out.len() + 1 >= MAX_PIECES {
                out.push((rest, held));
                break;
            }
            // The earliest crossing among the switching functions that changed sign, or
            // that the cubic through both ends' displacements and velocities takes across
            // zero and back within the step (a graze).
            let g = |s: &State| self.model.switches(s);
            let g0 = g(&at);
            let g1 = g(&end);
            let fraction = |theta: f64| self.step(&at, tau, theta * rest * h, held);
            // A sub-step that leaves the model's range reads as before the crossing; the
            // cut below then reports the error.
            let dense = |theta: f64| fraction(theta).unwrap_or(at);
            let span = tau * rest * h;
            let mut theta = f64::INFINITY;
            for j in 0..4 {
                let before = g0[j] > 0.0;
                if before != (g1[j] > 0.0) {
                    theta = theta.min(locate(&g, &dense, j, before, g0[j], g1[j], 1e-13));
                    continue;
                }
                let w = j / 2;
                let Some(peak) =
                    excursion(at[w], at[4 + w], end[w], end[4 + w], span, g0[j] - at[w])
                else {
                    continue;
                };
                let inside = g(&dense(peak))[j];
                if (inside > 0.0) != before {
                    let scaled = |phi: f64| dense(phi * peak);
                    theta = theta.min(peak * locate(&g, &scaled, j, before, g0[j], inside, 1e-13));
                }
            }
            if !theta.is_finite() {
                out.push((rest, held));
                done = true;
                continue;
            }
            let cut = fraction(theta)?;
            out.push((theta * rest, held));
            start += theta * rest;
            at = cut;
            last = cut;
            held = self.branches(&at);
            if theta >= 1.0 {
                done = true;
            }
        }
        Ok((out, last))
    }

    /// One step of `h` (scaled time) from `x`, cut where a flange branch changes.
    fn advance(&self, x: &State, tau: f64, h: f64) -> Result<State> {
        if !self.kinks {
            return self.step(x, tau, h, None);
        }
        // The pieces' own sub-steps end where the step ends: their last state is it.
        Ok(self.pieces(x, tau, h, None)?.1)
    }

    /// The RK4 map over the span `tau` (s) from `x0`, with the steps `mesh` in scaled time
    /// (fractions of `tau`; their sum is the span's share of `tau`).
    pub fn run(&self, x0: &State, tau: f64, mesh: &[f64]) -> Result<FlowEnd> {
        let mut x = *x0;
        let mut peaks = start_peaks(&x);
        for &h in mesh {
            let before = x;
            x = self.advance(&x, tau, h)?;
            track(&mut peaks, &before, &x, tau * h);
        }
        Ok(FlowEnd { state: x, peaks })
    }

    /// The states at the start and at the end of every step of [`Flow::run`].
    pub fn states(&self, x0: &State, tau: f64, mesh: &[f64]) -> Result<Vec<State>> {
        let mut x = *x0;
        let mut out = Vec::with_capacity(mesh.len() + 1);
        out.push(x);
        for &h in mesh {
            x = self.advance(&x, tau, h)?;
            out.push(x);
        }
        Ok(out)
    }

    /// The local error of each step of `mesh` along a flow whose states at the steps' ends
    /// are `states` (start included; `mesh.len() + 1` of them), each component divided by
    /// `scale` (the motion's displacement and velocity sizes).
    ///
    /// Two steps `h1, h2` make the errors `C h1^5 + C h2^5` where one step of `h1 + h2`
    /// from the same state makes `C (h1 + h2)^5`: the largest difference between that
    /// double step and the two steps' end gives `C`, and each step's error is `C h^5` (one
    /// double step for two steps of the flow, instead of a step and two half steps for
    /// each). An odd last step takes the estimate of the pair before it.
    pub fn local_errors(
        &self,
        states: &[State],
        tau: f64,
        mesh: &[f64],
        scale: (f64, f64),
    ) -> Result<Vec<f64>> {
        debug_assert_eq!(states.len(), mesh.len() + 1);
        let n = mesh.len();
        let mut out = Vec::with_capacity(n);
        let mut c = 0.0_f64;
        let mut k = 0;
        while k + 1 < n {
            let (h1, h2) = (mesh[k], mesh[k + 1]);
            let double = self.advance(&states[k], tau, h1 + h2)?;
            let two = &states[k + 2];
            let mut e = 0.0_f64;
            for i in 0..8 {
                let sc = if i < 4 { scale.0 } else { scale.1 };
                e = e.max(((double[i] - two[i]) / sc).abs());
            }
            let weight = (h1 + h2).powi(5) - h1.powi(5) - h2.powi(5);
            c = if weight > 0.0 { e / weight } else { 0.0 };
            out.push(c * h1.powi(5));
            out.push(c * h2.powi(5));
            k += 2;
        }
        if k < n {
            out.push(c * mesh[k].powi(5));
        }
        Ok(out)
    }

    /// The slope `k = tau f(x)` of a stage and its derivative `K` (module docs).
    fn stage(
        &self,
        tau: f64,
        x: &State,
        z: &Tangents,
        on: Option<[Branch; 2]>,
    ) -> Result<(State, Tangents)> {
        let f = self.rhs(self.v, x, on)?;
        let (j, fv) = self.jacobian(x, on)?;
        let mut dk = (j * z) * tau;
        for i in 0..8 {
            dk[(i, 8)] += f[i];
            dk[(i, 9)] += tau * fv[i];
        }
        Ok((f * tau, dk))
    }

    fn step_with_tangents(
        &self,
        x: &State,
        z: &Tangents,
        tau: f64,
        h: f64,
        on: Option<[Branch; 2]>,
    ) -> Result<(State, Tangents)> {
        let (k1, d1) = self.stage(tau, x, z, on)?;
        let (k2, d2) = self.stage(tau, &(x + k1 * (0.5 * h)), &(z + d1 * (0.5 * h)), on)?;
        let (k3, d3) = self.stage(tau, &(x + k2 * (0.5 * h)), &(z + d2 * (0.5 * h)), on)?;
        let (k4, d4) = self.stage(tau, &(x + k3 * h), &(z + d3 * h), on)?;
        Ok((
            x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0),
            z + (d1 + (d2 + d3) * 2.0 + d4) * (h / 6.0),
        ))
    }

    /// [`Flow::run`] with the derivatives of the end state with respect to `x0`, `tau`
    /// and the speed.
    pub fn run_with_tangents(
        &self,
        x0: &State,
        tau: f64,
        mesh: &[f64],
    ) -> Result<(FlowEnd, Tangents)> {
        self.tangent_run(x0, tau, mesh, None)
    }

    /// [`Flow::run_with_tangents`] with the states at the steps' ends (start included).
    pub fn run_with_tangents_and_states(
        &self,
        x0: &State,
        tau: f64,
        mesh: &[f64],
    ) -> Result<(FlowEnd, Tangents, Vec<State>)> {
        let mut states = Vec::with_capacity(mesh.len() + 1);
        let (end, z) = self.tangent_run(x0, tau, mesh, Some(&mut states))?;
        Ok((end, z, states))
    }

    fn tangent_run(
        &self,
        x0: &State,
        tau: f64,
        mesh: &[f64],
        mut states: Option<&mut Vec<State>>,
    ) -> Result<(FlowEnd, Tangents)> {
        let mut x = *x0;
        if let Some(s) = states.as_deref_mut() {
            s.push(x);
        }
        let mut z = Tangents::zeros();
        for i in 0..8 {
            z[(i, i)] = 1.0;
        }
        let mut peaks = start_peaks(&x);
        for &h in mesh {
            let before = x;
            // The whole step on the start's branches (its state is the plain step's); cut
            // only where the pieces say so.
            let on = self.branches(&x);
            let (end, dz) = self.step_with_tangents(&x, &z, tau, h, on)?;
            if self.kinks {
                let (pieces, _) = self.pieces(&x, tau, h, Some(end))?;
                if pieces.len() > 1 {
                    for (fraction, held) in pieces {
                        (x, z) = self.step_with_tangents(&x, &z, tau, fraction * h, held)?;
                    }
                    track(&mut peaks, &before, &x, tau * h);
                    if let Some(s) = states.as_deref_mut() {
                        s.push(x);
                    }
                    continue;
                }
            }
            (x, z) = (end, dz);
            track(&mut peaks, &before, &x, tau * h);
            if let Some(s) = states.as_deref_mut() {
                s.push(x);
            }
        }
        Ok((FlowEnd { state: x, peaks }, z))
    }
}

/// Where within a step the cubic through a wheelset's displacement `y0, y1` (m) and
/// velocity `v0, v1` (m/s) at the two ends (span `span`, s) takes the switching function
/// `y + offset` across zero and back: the fraction of the step at the cubic's extremum
/// beyond zero, if the function has the same sign at both ends and the extremum has the
/// other (the earliest such extremum).
fn excursion(y0: f64, v0: f64, y1: f64, v1: f64, span: f64, offset: f64) -> Option<f64> {
    let cubic = Hermite::new(y0, v0, y1, v1, span);
    let start = y0 + offset;
    cubic
        .turning_points()
        .find(|&t| (cubic.at(t) + offset > 0.0) != (start > 0.0))
}

/// A uniform mesh of `n` steps over the scaled time `[0, 1]`.
pub fn uniform(n: usize) -> Vec<f64> {
    vec![1.0 / n as f64; n]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::creep_law::CreepLaw;
    use crate::contact::law::ContactLaw;
    use crate::contact::HertzMethod;
    use crate::params::BogieParams;

    fn model(width: f64) -> NonlinearModel {
        let p = BogieParams {
            flange_stiffness: 1.46e7,
            ..BogieParams::default()
        };
        let law = ContactLaw::kalker(HertzMethod::Exact).with_creep_law(CreepLaw::She);
        NonlinearModel::new(&p, law, width).unwrap()
    }

    /// The tangents are the derivatives of the discrete map: each column against central
    /// differences of `run` (a step of 1e-6 relative: truncation ~1e-12 and rounding ~1e-10
    /// of the column), on a span that crosses
    /// the smoothed flange and, with the exact dead band, the kinks. At the kinks the
    /// tangents leave out the cuts' movement (module docs), of the order of the local
    /// error: measured, 2.3e-5 of the first column with 40 steps of 2 ms and 1.5e-6 with 80
    /// (fourth order); with the 160 steps here at most 5.7e-7 of any column, the
    /// differences' own error included, which the bound 1e-5 holds with a margin.
    #[test]
    fn tangents_are_the_derivatives_of_the_discrete_map() {
        let x0 = State::from_column_slice(&[8.5e-3, 7e-3, 1e-3, -1e-3, 0.0, 0.15, 0.01, 0.02]);
        let (v, tau) = (65.0, 0.08);
        for (width, steps) in [(1e-3, 40), (0.0, 160)] {
            let n = uniform(steps);
            let m = model(width);
            let flow = Flow::new(&m, v);
            let (_, z) = flow.run_with_tangents(&x0, tau, &n).unwrap();
            for c in 0..10 {
                let base = match c {
                    8 => tau,
                    9 => v,
                    _ => x0[c].abs().max(1e-3),
                };
                let h = 1e-6 * base;
                let at = |s: f64| {
                    let (mut x, mut t, mut w) = (x0, tau, v);
                    match c {
                        8 => t += s,
                        9 => w += s,
                        _ => x[c] += s,
                    }
                    Flow::new(&m, w).run(&x, t, &n).unwrap().state
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                let scale = z.column(c).amax().max(fd.amax());
                let err = (z.column(c) - fd).amax();
                assert!(
                    err <= 1e-5 * scale,
                    "width {width}, column {c}: {err:e} of {scale:e}"
                );
            }
        }
    }
}
