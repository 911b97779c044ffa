//! Periodic orbits of the nonlinear model at a constant speed (hunting), by shooting.
//!
//! An orbit is the start state `x0` and the period `T` with `x(T) = x0`, where `x(t)` is
//! the RK4 flow of [`flow`] on a mesh of steps over the period (uniform, then adapted to
//! the orbit: [`mesh`]): the orbit of the discrete map, which converges to the exact one
//! at fourth order where the right-hand side is smooth. Multiple shooting cuts the period into `m` segments of equal duration, with
//! a start state each (`8 m + 2` unknowns with `T` and `V`); it keeps the Newton matrix
//! well conditioned where the orbit is strongly unstable.
//!
//! The equations (`8 m + 2`):
//! - continuity, `phi(X_j, T/m, V) - X_{j+1} = 0` (`X_m = X_0`, 8 m equations);
//! - the phase condition `X_0[4] = 0`: the orbit starts where the front wheelset's
//!   lateral velocity is 0, a turning point of `y_f` (every hunting motion has two a period);
//! - one condition that fixes the family's parameter ([`Closing`]): the speed, the
//!   amplitude `X_0[0]`, or the pseudo-arclength condition of a continuation step.
//!
//! Newton's method uses the exact derivatives of the discrete map (the variational
//! equations of [`flow::Flow::run_with_tangents`]); its monodromy matrix
//! `M = Phi_{m-1} ... Phi_0` gives the Floquet multipliers ([`floquet`]).

pub mod floquet;
pub mod flow;
pub mod mesh;

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::error::{BogieError, Result};
use crate::integrate::State;
use crate::model::Mat8;
use crate::nonlinear::NonlinearModel;
use crate::params::check;
use floquet::Multipliers;
use flow::{uniform, Flow, Tangents};
use mesh::{equidistribute, MeshOptions};

/// The largest miss of the trivial multiplier from 1 that [`Shooting::refined`] leaves, in
/// units of `local_tol`: 2.5e-7 at the default 1e-11, a quarter of the 1e-6 every orbit is
/// held to (coarser orbits, such as a map's, are held to proportionally less).
pub const TRIVIAL_PER_LOCAL_TOL: f64 = 2.5e4;

/// The most halvings of the steps by [`Shooting::refined`].
pub const REFINEMENTS: usize = 2;

/// A Newton step that stops shrinking while below this many times the tolerance ends the
/// iterations as converged (a grazing contact, [`Shooting::solve`]).
const STALL: f64 = 1e3;

/// How periodic orbits are discretised and solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitOptions {
    /// RK4 steps per period of the first (uniform) mesh, and the fewest of an adapted one
    /// (a multiple of `segments`, >= 16).
    pub steps: usize,
    /// The most steps per period of an adapted mesh.
    pub max_steps: usize,
    /// The local error per step that an adapted mesh aims at ([`mesh`]), relative to the
    /// orbit's size.
    pub local_tol: f64,
    /// Shooting segments (1: single shooting).
    pub segments: usize,
    /// Newton's method stops when no unknown changes by more than `tol` relative to its
    /// scale (the orbit's largest displacement or velocity, the period, the speed).
    pub tol: f64,
    /// Cap on Newton iterations.
    pub max_iterations: usize,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            steps: 256,
            max_steps: 8192,
            local_tol: 1e-11,
            segments: 1,
            tol: 1e-10,
            max_iterations: 30,
        }
    }
}

impl OrbitOptions {
    /// The options of the mesh adaptation.
    pub fn mesh(&self) -> MeshOptions {
        MeshOptions {
            min_steps: self.steps,
            max_steps: self.max_steps,
            local_tol: self.local_tol,
        }
    }

    /// Checks the options.
    pub fn check(&self) -> Result<()> {
        if self.segments == 0 || self.segments > 64 {
            return Err(BogieError::argument(
                "segments",
                self.segments,
                "an integer in 1..=64",
            ));
        }
        if self.steps < 16 || self.steps > 1 << 20 || self.steps % self.segments != 0 {
            return Err(BogieError::argument(
                "steps",
                self.steps,
                &format!(
                    "an integer in 16..=1048576 and a multiple of segments = {}",
                    self.segments
                ),
            ));
        }
        if !(self.tol.is_finite() && self.tol > 0.0 && self.tol < 1e-2) {
            return Err(BogieError::argument(
                "tol",
                self.tol,
                "finite, in (0, 0.01)",
            ));
        }
        self.mesh().check()?;
        if self.max_iterations == 0 || self.max_iterations > 1000 {
            return Err(BogieError::argument(
                "max_iterations",
                self.max_iterations,
                "an integer in 1..=1000",
            ));
        }
        Ok(())
    }
}

/// The condition that closes the shooting equations.
#[derive(Debug, Clone, PartialEq)]
pub enum Closing {
    /// The speed is fixed, m/s.
    Speed(f64),
    /// The start displacement `X_0[0] = y_f(0)` is fixed, m (the speed is free).
    Amplitude(f64),
    /// Pseudo-arclength: `sum_i w_i d_i (u_i - p_i) = 0` over the unknowns `u`, with the
    /// direction `d`, the predicted point `p` and the weights `w`.
    Arclength {
        /// The unit direction of the step (in the weighted norm).
        direction: Vec<f64>,
        /// The predicted unknowns.
        predicted: Vec<f64>,
        /// The weights of the norm.
        weights: Vec<f64>,
    },
}

impl Closing {
    /// The condition's row of the Newton matrix over the `len` unknowns
    /// `[X_0, ..., X_{m-1}, T, V]`.
    pub fn row(&self, len: usize) -> Vec<f64> {
        let mut row = vec![0.0; len];
        match self {
            Closing::Speed(_) => row[len - 1] = 1.0,
            Closing::Amplitude(_) => row[0] = 1.0,
            Closing::Arclength {
                direction, weights, ..
            } => {
                for i in 0..len {
                    row[i] = weights[i] * weights[i] * direction[i];
                }
            }
        }
        row
    }
}

/// The square matrix of a shooting problem's equations: the continuity residuals'
/// derivatives `jac` (8 m x (8 m + 2)), the phase condition `X_0[4] = 0` and the closing
/// condition's row `row` (8 m + 2).
pub fn bordered(jac: &DMatrix<f64>, row: &[f64]) -> DMatrix<f64> {
    let n = jac.nrows();
    let mut a = DMatrix::zeros(n + 2, n + 2);
    a.view_mut((0, 0), (n, n + 2)).copy_from(jac);
    a[(n, 4)] = 1.0;
    for (i, r) in row.iter().enumerate() {
        a[(n + 1, i)] = *r;
    }
    a
}

/// A periodic orbit of the discrete map.
#[derive(Debug, Clone)]
pub struct Orbit {
    /// Speed, m/s.
    pub speed: f64,
    /// Period, s.
    pub period: f64,
    /// The start states of the segments (the first is the orbit's state at `t = 0`).
    pub starts: Vec<State>,
    /// The largest `|y_f|, |y_r|, |psi_f|, |psi_r|` over the orbit: its steps' ends and the
    /// extrema of the cubic through each step's end values and velocities (m, m, rad, rad).
    pub peaks: [f64; 4],
    /// The monodromy matrix.
    pub monodromy: Mat8,
    /// The Floquet multipliers.
    pub multipliers: Multipliers,
    /// Newton iterations used.
    pub iterations: usize,
    /// `max |x(T) - x0|` relative to the orbit's scale at the solution.
    pub residual: f64,
    /// The mesh: RK4 steps in scaled time (fractions of the period).
    pub mesh: Vec<f64>,
    /// The derivatives of the continuity residuals at the orbit (8 m x (8 m + 2)): the
    /// Newton matrix of the next solve near it (chord iterations).
    pub jacobian: DMatrix<f64>,
    /// The states at the ends of each segment's steps (its start included), segment by
    /// segment.
    pub states: Vec<Vec<State>>,
}

impl Orbit {
    /// The state at `t = 0`.
    pub fn state0(&self) -> State {
        self.starts[0]
    }

    /// The unknowns `[X_0, ..., X_{m-1}, T, V]`.
    pub fn unknowns(&self) -> Vec<f64> {
        let mut u: Vec<f64> = self.starts.iter().flat_map(|s| s.iter().copied()).collect();
        u.push(self.period);
        u.push(self.speed);
        u
    }

    /// The largest lateral displacement of the two wheelsets, m.
    pub fn lateral_peak(&self) -> f64 {
        self.peaks[0].max(self.peaks[1])
    }
}

/// A shooting problem: a model and how its orbits are discretised.
#[derive(Debug, Clone)]
pub struct Shooting<'a> {
    model: &'a NonlinearModel,
    opts: OrbitOptions,
    mesh: Vec<f64>,
}

/// The state components' scales of a set of start states: the largest displacement for
/// the first four, the largest velocity for the last four.
pub fn state_scales(starts: &[State]) -> (f64, f64) {
    let mut pos = 0.0_f64;
    let mut vel = 0.0_f64;
    for s in starts {
        for i in 0..4 {
            pos = pos.max(s[i].abs());
            vel = vel.max(s[4 + i].abs());
        }
    }
    (pos.max(f64::MIN_POSITIVE), vel.max(f64::MIN_POSITIVE))
}

/// `run(j)` for the segments `j = 0..m`, in parallel where `m > 1` (each segment's flow is
/// computed alone, so the results do not depend on the threads), in order.
fn each_segment<T: Send>(m: usize, run: impl Fn(usize) -> Result<T> + Sync) -> Result<Vec<T>> {
    if m == 1 {
        return Ok(vec![run(0)?]);
    }
    (0..m).into_par_iter().map(&run).collect()
}

/// The scales of the unknowns `u` (`m` segments): the orbit's largest displacement or
/// velocity for each state component, the period, the speed.
fn unknown_scales(u: &[f64], m: usize) -> Vec<f64> {
    let (pos, vel) = state_scales(&starts_of(u, m));
    let n = 8 * m;
    (0..n + 2)
        .map(|i| {
            if i >= n {
                u[i]
            } else if i % 8 < 4 {
                pos
            } else {
                vel
            }
        })
        .collect()
}

/// The largest component of the Newton step `step` relative to its unknown's scale
/// (`scales`, [`unknown_scales`]).
fn scaled_size(step: &DVector<f64>, scales: &[f64]) -> f64 {
    scales
        .iter()
        .zip(step.iter())
        .map(|(scale, s)| (s / scale).abs())
        .fold(0.0, f64::max)
}

/// Broyden's update of the chord matrix `jac` (the continuity residuals' derivatives) after
/// the step `step` changed the residuals from `before` to `after`: the least change, in the
/// norm with the squared inverse scales `weights` of the unknowns, that makes
/// `jac step = after - before`. It makes the chord iterations converge superlinearly.
fn broyden(jac: &mut DMatrix<f64>, step: &[f64], weights: &[f64], before: &[f64], after: &[f64]) {
    let denominator: f64 = step.iter().zip(weights).map(|(s, w)| w * s * s).sum();
    if !(denominator.is_finite() && denominator > 0.0) {
        return;
    }
    for r in 0..jac.nrows() {
        let predicted: f64 = (0..step.len()).map(|c| jac[(r, c)] * step[c]).sum();
        let miss = (after[r] - before[r] - predicted) / denominator;
        for c in 0..step.len() {
            jac[(r, c)] += miss * weights[c] * step[c];
        }
    }
}

/// What [`Shooting::linearised`] gives at the unknowns.
struct Linearised {
    /// The continuity residuals (8 m).
    g: Vec<f64>,
    /// Their derivatives (8 m x (8 m + 2)).
    jac: DMatrix<f64>,
    /// Each segment's tangents.
    tangents: Vec<Tangents>,
    /// The peaks along the orbit.
    peaks: [f64; 4],
    /// Each segment's states at its steps' ends.
    states: Vec<Vec<State>>,
}

fn starts_of(u: &[f64], m: usize) -> Vec<State> {
    (0..m)
        .map(|j| State::from_column_slice(&u[8 * j..8 * j + 8]))
        .collect()
}

impl<'a> Shooting<'a> {
    /// The problem of `model` with the options `opts` (checked).
    pub fn new(model: &'a NonlinearModel, opts: OrbitOptions) -> Result<Self> {
        opts.check()?;
        Ok(Shooting {
            model,
            opts,
            mesh: uniform(opts.steps),
        })
    }

    /// The problem on another mesh (steps in scaled time summing to 1, a multiple of the
    /// segments in number).
    pub fn with_mesh(&self, mesh: Vec<f64>) -> Self {
        debug_assert!(mesh.len() % self.opts.segments == 0);
        Shooting {
            model: self.model,
            opts: self.opts,
            mesh,
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &[f64] {
        &self.mesh
    }

    /// The mesh that spreads the local errors along `orbit` evenly ([`mesh`]).
    pub fn adapted_mesh(&self, orbit: &Orbit) -> Result<Vec<f64>> {
        let scale = state_scales(&orbit.starts);
        let flow = Flow::new(self.model, orbit.speed);
        let per = orbit.mesh.len() / orbit.starts.len();
        let mut errors = Vec::with_capacity(orbit.mesh.len());
        for (j, start) in orbit.starts.iter().enumerate() {
            let steps = &orbit.mesh[j * per..(j + 1) * per];
            let states = match orbit.states.get(j) {
                Some(s) if s.len() == steps.len() + 1 => s.clone(),
                _ => flow.states(start, orbit.period, steps)?,
            };
            errors.extend(flow.local_errors(&states, orbit.period, steps, scale)?);
        }
        Ok(equidistribute(
            &orbit.mesh,
            &errors,
            &self.opts.mesh(),
            self.opts.segments,
        ))
    }

    /// The options.
    pub fn options(&self) -> OrbitOptions {
        self.opts
    }

    /// The model.
    pub fn model(&self) -> &NonlinearModel {
        self.model
    }

    /// The steps of segment `j`.
    fn segment(&self, j: usize) -> &[f64] {
        let per = self.mesh.len() / self.opts.segments;
        &self.mesh[j * per..(j + 1) * per]
    }

    fn check_unknowns(&self, u: &[f64]) -> Result<(f64, f64)> {
        let m = self.opts.segments;
        let (period, v) = (u[8 * m], u[8 * m + 1]);
        if !(period.is_finite() && period > 0.0) {
            return Err(BogieError::NonFinite {
                what: format!("the period of the periodic orbit ({period} s)"),
            });
        }
        check::speed("V", v)?;
        Ok((period, v))
    }

    /// The continuity residuals (8 m) and the peaks along the orbit.
    pub fn residual(&self, u: &[f64]) -> Result<(Vec<f64>, [f64; 4])> {
        let m = self.opts.segments;
        let (period, v) = self.check_unknowns(u)?;
        let starts = starts_of(u, m);
        let flow = Flow::new(self.model, v);
        let mut g = vec![0.0; 8 * m];
        let mut peaks = [0.0_f64; 4];
        let ends = each_segment(m, |j| flow.run(&starts[j], period, self.segment(j)))?;
        for (j, end) in ends.into_iter().enumerate() {
            let next = &starts[(j + 1) % m];
            for i in 0..8 {
                g[8 * j + i] = end.state[i] - next[i];
            }
            for k in 0..4 {
                peaks[k] = peaks[k].max(end.peaks[k]);
            }
        }
        Ok((g, peaks))
    }

    /// The continuity residuals, their derivatives (8 m x (8 m + 2)) and the segments'
    /// tangents, peaks and states.
    fn linearised(&self, u: &[f64]) -> Result<Linearised> {
        let m = self.opts.segments;
        let n = 8 * m;
        let (period, v) = self.check_unknowns(u)?;
        let starts = starts_of(u, m);
        let flow = Flow::new(self.model, v);
        let mut g = vec![0.0; n];
        let mut jac = DMatrix::zeros(n, n + 2);
        let mut tangents = Vec::with_capacity(m);
        let mut peaks = [0.0_f64; 4];
        let mut states = Vec::with_capacity(m);
        let runs = each_segment(m, |j| {
            flow.run_with_tangents_and_states(&starts[j], period, self.segment(j))
        })?;
        for (j, (end, z, path)) in runs.into_iter().enumerate() {
            states.push(path);
            let k = (j + 1) % m;
            for i in 0..8 {
                g[8 * j + i] = end.state[i] - starts[k][i];
                for c in 0..8 {
                    jac[(8 * j + i, 8 * j + c)] += z[(i, c)];
                }
                jac[(8 * j + i, 8 * k + i)] -= 1.0;
                jac[(8 * j + i, n)] = z[(i, 8)];
                jac[(8 * j + i, n + 1)] = z[(i, 9)];
            }
            tangents.push(z);
            for k in 0..4 {
                peaks[k] = peaks[k].max(end.peaks[k]);
            }
        }
        Ok(Linearised {
            g,
            jac,
            tangents,
            peaks,
            states,
        })
    }

    /// The derivatives of the continuity residuals at the unknowns `u` (8 m x (8 m + 2)).
    pub fn derivatives(&self, u: &[f64]) -> Result<DMatrix<f64>> {
        Ok(self.linearised(u)?.jac)
    }

    /// The monodromy matrix of the segments' tangents.
    fn monodromy(tangents: &[Tangents]) -> Mat8 {
        let mut m = Mat8::identity();
        for z in tangents {
            m = z.fixed_view::<8, 8>(0, 0).into_owned() * m;
        }
        m
    }

    /// Solves the shooting equations with the closing condition `closing` by Newton's
    /// method from the unknowns `u0` (`[X_0, ..., X_{m-1}, T, V]`). `check` is called before
    /// each iteration (a stop request ends the solve with its error).
    ///
    /// With `near`, the derivatives of an orbit close by, the first iterations are chord
    /// iterations on them (one flow map each instead of the variational equations), with
    /// Broyden's update after each step; they are computed afresh when a step does not at
    /// least halve. The derivatives at the solution are computed once at the end (the
    /// monodromy matrix); after chord iterations they also check the convergence (Newton's
    /// step on them must be within the tolerance too, else the iterations go on from them).
    pub fn solve(
        &self,
        u0: &[f64],
        closing: &Closing,
        near: Option<&DMatrix<f64>>,
        check: &dyn Fn() -> Result<()>,
    ) -> Result<Orbit> {
        let m = self.opts.segments;
        let n = 8 * m;
        if u0.len() != n + 2 {
            return Err(BogieError::argument(
                "u0",
                format!("{} unknowns", u0.len()),
                &format!("{} unknowns (8 per segment, the period, the speed)", n + 2),
            ));
        }
        let mut u = u0.to_vec();
        let mut last_step = f64::INFINITY;
        let mut jac: Option<DMatrix<f64>> = near.filter(|j| j.shape() == (n, n + 2)).cloned();
        // The last step taken (scaled as below) and the residuals before it, for Broyden's
        // update of the chord matrix.
        let mut taken: Option<(Vec<f64>, Vec<f64>, Vec<f64>)> = None;
        // The exact linearisation at `u` where a chord step's convergence was checked and
        // refuted: the next iteration's Newton matrix.
        let mut pending: Option<Linearised> = None;
        for iteration in 1..=self.opts.max_iterations {
            check()?;
            let fresh = jac.is_none() || pending.is_some();
            let g = if let Some(lin) = pending.take() {
                jac = Some(lin.jac);
                lin.g
            } else {
                match &mut jac {
                    Some(j) => {
                        let g = self.residual(&u)?.0;
                        if let Some((step, weights, g_before)) = taken.take() {
                            broyden(j, &step, &weights, &g_before, &g);
                        }
                        g
                    }
                    None => {
                        let lin = self.linearised(&u)?;
                        jac = Some(lin.jac);
                        lin.g
                    }
                }
            };
            let j = jac.as_ref().expect("a Jacobian");
            let step = self.newton_step(&u, &g, j, closing, iteration)?;
            let scales = unknown_scales(&u, m);
            let size = scaled_size(&step, &scales);
            if !size.is_finite() {
                return Err(BogieError::NonFinite {
                    what: format!(
                        "the Newton step of the periodic orbit near V = {} m/s",
                        u[n + 1]
                    ),
                });
            }
            // A step larger than the orbit itself is cut to its size (a guess far off).
            let damping = if size > 1.0 { 1.0 / size } else { 1.0 };
            let weights: Vec<f64> = scales.iter().map(|s| s.powi(-2)).collect();
            for i in 0..n + 2 {
                u[i] += damping * step[i];
            }
            taken = Some((step.iter().map(|s| damping * s).collect(), weights, g));
            if size <= self.opts.tol {
                // The derivatives at the solution (the orbit's monodromy matrix) also check
                // a chord step's convergence: Newton's step on them must be as small.
                let lin = self.linearised(&u)?;
                if fresh {
                    return self.orbit_from(&u, lin, iteration);
                }
                let exact = self.newton_step(&u, &lin.g, &lin.jac, closing, iteration)?;
                if scaled_size(&exact, &unknown_scales(&u, m)) <= self.opts.tol {
                    return self.orbit_from(&u, lin, iteration);
                }
                pending = Some(lin);
                taken = None;
                last_step = size;
                continue;
            }
            // Where an orbit grazes the flange's dead band the discrete map is not
            // differentiable at the scale of the kinks' location (a piece of a step
            // appears or vanishes): Newton's steps stall there instead of shrinking. A
            // stall below STALL times the tolerance is accepted as converged (of Newton's
            // steps on fresh derivatives only: a chord step that stalls is one on
            // derivatives gone stale, and refreshes them below).
            if fresh && iteration >= 5 && size <= STALL * self.opts.tol && size >= 0.5 * last_step {
                return self.orbit_at(&u, iteration);
            }
            if iteration > 3 && size > 4.0 * last_step {
                return Err(BogieError::NoConvergence {
                    what: format!(
                        "the periodic orbit near V = {} m/s: Newton's method diverges (step {size:e} after {last_step:e})",
                        u[n + 1]
                    ),
                    max_iterations: self.opts.max_iterations,
                });
            }
            // Chord iterations go on while each step at least halves; else the derivatives
            // are computed afresh.
            if size > 0.5 * last_step {
                jac = None;
            }
            last_step = size;
        }
        Err(BogieError::NoConvergence {
            what: format!(
                "the periodic orbit near V = {} m/s (shooting, last relative step {last_step:e})",
                u[n + 1]
            ),
            max_iterations: self.opts.max_iterations,
        })
    }

    /// The Newton step of the shooting equations with the continuity residuals `g`, their
    /// derivatives `jac`, the phase condition and `closing`.
    fn newton_step(
        &self,
        u: &[f64],
        g: &[f64],
        jac: &DMatrix<f64>,
        closing: &Closing,
        iteration: usize,
    ) -> Result<DVector<f64>> {
        let n = 8 * self.opts.segments;
        let row = closing.row(n + 2);
        let a = bordered(jac, &row);
        let mut rhs = DVector::zeros(n + 2);
        for i in 0..n {
            rhs[i] = -g[i];
        }
        // The phase condition X_0[4] = 0.
        rhs[n] = -u[4];
        rhs[n + 1] = match closing {
            Closing::Speed(v) => v - u[n + 1],
            Closing::Amplitude(y) => y - u[0],
            Closing::Arclength { predicted, .. } => {
                let mut r = 0.0;
                for i in 0..n + 2 {
                    r += row[i] * (u[i] - predicted[i]);
                }
                -r
            }
        };
        a.lu().solve(&rhs).ok_or_else(|| BogieError::NoConvergence {
            what: format!(
                "the periodic orbit near V = {} m/s: the shooting equations are singular at Newton iteration {iteration}",
                u[n + 1]
            ),
            max_iterations: self.opts.max_iterations,
        })
    }

    /// The orbit of the converged unknowns `u`, with its derivatives and multipliers.
    fn orbit_at(&self, u: &[f64], iterations: usize) -> Result<Orbit> {
        self.orbit_from(u, self.linearised(u)?, iterations)
    }

    /// The orbit of the converged unknowns `u` from their linearisation `lin`.
    fn orbit_from(&self, u: &[f64], lin: Linearised, iterations: usize) -> Result<Orbit> {
        let m = self.opts.segments;
        let Linearised {
            g,
            jac: jacobian,
            tangents,
            peaks,
            states,
        } = lin;
        let starts = starts_of(u, m);
        let (pos, vel) = state_scales(&starts);
        let residual = g
            .iter()
            .enumerate()
            .map(|(i, r)| (r / if i % 8 < 4 { pos } else { vel }).abs())
            .fold(0.0, f64::max);
        let monodromy = Self::monodromy(&tangents);
        Ok(Orbit {
            speed: u[8 * m + 1],
            period: u[8 * m],
            starts,
            peaks,
            multipliers: Multipliers::of(&monodromy)?,
            monodromy,
            iterations,
            residual,
            mesh: self.mesh.clone(),
            jacobian,
            states,
        })
    }

    /// `orbit`, solved with `closing` on this problem's mesh, or where its trivial
    /// multiplier misses 1 by more than [`TRIVIAL_PER_LOCAL_TOL`] times `local_tol`, the
    /// orbit solved again on the
    /// mesh of halved steps (up to [`REFINEMENTS`] times, while the miss shrinks and the
    /// steps stay within `max_steps`).
    ///
    /// The trivial multiplier's miss measures the error of the monodromy matrix. Kinks of
    /// the right-hand side's derivatives that no step is cut at (Polach's spin switch, the
    /// joins of SHE's saturation) cost the variational equations more accuracy than the
    /// states, whose local errors set the mesh: there the miss can exceed the states' error.
    pub fn refined(
        &self,
        orbit: Orbit,
        closing: &Closing,
        check: &dyn Fn() -> Result<()>,
    ) -> Result<Orbit> {
        let miss = |o: &Orbit| (o.multipliers.trivial - 1.0).norm();
        let target = TRIVIAL_PER_LOCAL_TOL * self.opts.local_tol;
        let mut best = orbit;
        for _ in 0..REFINEMENTS {
            if miss(&best) <= target || 2 * best.mesh.len() > self.opts.max_steps {
                break;
            }
            let halved: Vec<f64> = best.mesh.iter().flat_map(|h| [0.5 * h, 0.5 * h]).collect();
            let finer = self.with_mesh(halved);
            let u = finer.unknowns_from(&best.state0(), best.period, best.speed)?;
            match finer.solve(&u, closing, Some(&best.jacobian), check) {
                Ok(o) if miss(&o) < miss(&best) => best = o,
                Err(BogieError::Interrupted) => return Err(BogieError::Interrupted),
                _ => break,
            }
        }
        Ok(best)
    }

    /// Unknowns for a start state `x0` on the section and a period: the segments' starts
    /// from the flow.
    pub fn unknowns_from(&self, x0: &State, period: f64, v: f64) -> Result<Vec<f64>> {
        let m = self.opts.segments;
        let mut u = Vec::with_capacity(8 * m + 2);
        let mut x = *x0;
        let flow = Flow::new(self.model, v);
        for j in 0..m {
            u.extend(x.iter().copied());
            if j + 1 < m {
                x = flow.run(&x, period, self.segment(j))?.state;
            }
        }
        u.push(period);
        u.push(v);
        Ok(u)
    }
}

/// Moves a state of a hunting motion onto the section `y_f' = 0`: follows the RK4 flow
/// (steps of `period / steps`) for up to one period `period` (s) until `y_f'` changes sign
/// from positive to non-positive (a maximum of `y_f`) and returns the nearer of the two
/// step ends with `y_f'` set to 0.
pub fn onto_section(
    model: &NonlinearModel,
    v: f64,
    x: &State,
    period: f64,
    steps: usize,
) -> Result<State> {
    let h = period / steps as f64;
    let mut a = *x;
    let flow = Flow::new(model, v);
    for _ in 0..2 * steps {
        let b = flow.run(&a, h, &[1.0])?.state;
        if a[4] > 0.0 && b[4] <= 0.0 {
            let mut s = if a[4].abs() < b[4].abs() { a } else { b };
            s[4] = 0.0;
            return Ok(s);
        }
        a = b;
    }
    Err(BogieError::argument(
        "guess",
        "a state whose front lateral velocity y_f' does not change sign within two periods",
        "a state on (or near) a hunting motion with the given period",
    ))
}

/// The periodic orbit at speed `v` (m/s) near the state `guess` of a hunting motion with
/// period about `period` (s).
pub fn periodic_orbit(
    model: &NonlinearModel,
    v: f64,
    guess: &State,
    period: f64,
    opts: OrbitOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<Orbit> {
    check::speed("V", v)?;
    if !(period.is_finite() && period > 0.0) {
        return Err(BogieError::argument("period", period, "finite and > 0 (s)"));
    }
    if guess.iter().any(|x| !x.is_finite()) {
        return Err(BogieError::argument(
            "guess",
            "a state with a non-finite value",
            "8 finite values",
        ));
    }
    let shooting = Shooting::new(model, opts)?;
    let x0 = onto_section(model, v, guess, period, opts.steps)?;
    let u0 = shooting.unknowns_from(&x0, period, v)?;
    let first = shooting.solve(&u0, &Closing::Speed(v), None, check)?;
    // Once more on the mesh adapted to the orbit.
    let adapted = shooting.with_mesh(shooting.adapted_mesh(&first)?);
    let u1 = adapted.unknowns_from(&first.state0(), first.period, v)?;
    let orbit = adapted.solve(&u1, &Closing::Speed(v), Some(&first.jacobian), check)?;
    adapted.refined(orbit, &Closing::Speed(v), check)
}
