//! Bifurcation diagrams of hunting: pseudo-arclength continuation of periodic orbits in
//! the speed, from each Hopf point of the linearised model.
//!
//! A branch starts from three small orbits at the Hopf point ([`start`]) and is followed
//! by tangent predictor (the null vector of the last orbit's derivatives and its phase
//! condition, oriented along the secant of the last two points) and pseudo-arclength
//! corrector on the shooting equations of
//! [`crate::orbit`] in the unknowns `u = [X_0, ..., X_{m-1}, T, V]`, in the weighted norm
//! `|u|_w` with the weights of [`weights`] (1 per mm of displacement, per
//! `omega mm/s` of velocity, per 2 % of the period, per m/s of speed). The corrector runs
//! chord iterations on the derivatives at the last point (refreshed when they contract
//! slowly). The step `ds` is set so that the correction (the distance between the
//! predicted and the corrected point, which grows with the branch's curvature times the
//! step) is about 5 % of the step, changing by at most a factor 2 a step, and halved after
//! a corrector that needed 10 or more iterations; a step is refused and halved when its corrector
//! fails, when the new secant turns by more than about 25 degrees from the last one (so
//! that the branch is not left for another sheet at a fold: a branch that folds several
//! times within a fraction of a m/s is followed fold by fold) or when the correction is
//! larger than half the step. A step that must be halved below `ds_min` ends the
//! continuation with [`BogieError::NoConvergence`] naming the step, the speed and the
//! reason.
//!
//! Two events cap the step. Where a wheelset's peak approaches the flange's dead band,
//! the step aims just past the graze (the branch's corner, [`graze`]), and the orbit at
//! the graze is located and added between the points on either side of it. Where the
//! amplitude falls towards zero (the branch returning to a Hopf point), a step goes at
//! most 90 % of the way, so that the branch ends next to the straight running.
//!
//! A branch ends when the speed leaves the range, when the orbit's lateral displacement
//! passes `max_lateral`, when its amplitude returns below the start amplitude or through
//! zero (the branch joins the straight running again) or after `max_points` points.

pub mod bracket;
pub mod fold;
pub mod graze;
pub mod grid;
pub mod special;
pub mod start;

use nalgebra::{DMatrix, DVector};

use crate::contact::creep_law::CreepLaw;
use crate::contact::law::{state_matrices_for, ContactLaw};
use crate::error::{BogieError, Result};
use crate::hopf::stability_analysis;
use crate::integrate::State;
use crate::nonlinear::NonlinearModel;
use crate::orbit::{bordered, Closing, Orbit, OrbitOptions, Shooting};
use graze::CORNER_STEP;
pub use special::{SpecialKind, SpecialPoint};
pub use start::HopfType;

/// The correction (distance of the corrected point from the predicted one) aimed at, as a
/// fraction of the step.
const CORRECTION_TARGET: f64 = 0.15;

/// A fold must turn the speed by more than this many times the solver's tolerance on both
/// sides.
const FOLD_RESOLUTION: f64 = 100.0;

/// A corrector that needed this many (chord) iterations halves the step.
const SHRINK_ITERATIONS: usize = 10;

/// Options of a continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// How each orbit is discretised and solved.
    pub orbit: OrbitOptions,
    /// The amplitude `y_f(0)` of the first orbit of a branch, m.
    pub start_amplitude: f64,
    /// The first step, in the weighted norm.
    pub ds: f64,
    /// The smallest step before the continuation fails.
    pub ds_min: f64,
    /// The largest step.
    pub ds_max: f64,
    /// Cap on the points of a branch.
    pub max_points: usize,
    /// A branch ends where the orbit's largest lateral displacement passes this, m.
    pub max_lateral: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            orbit: OrbitOptions::default(),
            start_amplitude: 1e-6,
            ds: 0.05,
            ds_min: 1e-6,
            ds_max: 4.0,
            max_points: 400,
            max_lateral: 0.05,
        }
    }
}

impl ContinuationOptions {
    /// Checks the options.
    pub fn check(&self) -> Result<()> {
        self.orbit.check()?;
        let positive = |name: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(BogieError::argument(
                    name,
                    v,
                    &format!("finite and > 0{unit}"),
                ))
            }
        };
        positive("start_amplitude", self.start_amplitude, " (m)")?;
        positive("ds", self.ds, "")?;
        positive("ds_min", self.ds_min, "")?;
        positive("ds_max", self.ds_max, "")?;
        positive("max_lateral", self.max_lateral, " (m)")?;
        if !(self.ds_min <= self.ds && self.ds <= self.ds_max) {
            return Err(BogieError::argument(
                "ds",
                self.ds,
                &format!(
                    "between ds_min = {} and ds_max = {}",
                    self.ds_min, self.ds_max
                ),
            ));
        }
        if self.start_amplitude * 4.0 >= self.max_lateral {
            return Err(BogieError::argument(
                "start_amplitude",
                self.start_amplitude,
                &format!("below max_lateral / 4 = {} m", self.max_lateral / 4.0),
            ));
        }
        if self.max_points < 4 || self.max_points > 100_000 {
            return Err(BogieError::argument(
                "max_points",
                self.max_points,
                "an integer in 4..=100000",
            ));
        }
        Ok(())
    }
}

/// A point of a diagram: an orbit and its branch.
#[derive(Debug, Clone)]
pub struct DiagramPoint {
    /// The orbit.
    pub orbit: Orbit,
    /// The branch, 0, 1, ... in the order followed.
    pub branch: usize,
}

/// A branch's start and end.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchInfo {
    /// The Hopf point's speed from the linearised model, m/s (NaN for a branch from a
    /// seed).
    pub linear_speed: f64,
    /// The speed extrapolated from the small orbits, m/s (NaN for a branch from a seed).
    pub hopf_speed: f64,
    /// The direction at the Hopf point (None for a branch from a seed).
    pub hopf_type: Option<HopfType>,
    /// Why the branch ended.
    pub end: String,
}

/// A fold located exactly ([`fold::refine_fold`]).
#[derive(Debug, Clone)]
pub struct FoldOrbit {
    /// The branch.
    pub branch: usize,
    /// The diagram point nearest to it (its special point's `row`).
    pub row: usize,
    /// The orbit at the fold.
    pub orbit: Orbit,
}

/// A bifurcation diagram.
#[derive(Debug, Clone)]
pub struct Diagram {
    /// The points of every branch, branch after branch, each in the order followed.
    pub points: Vec<DiagramPoint>,
    /// The orbits at the folds that were located exactly (a fold whose location failed
    /// keeps the parabola's estimate in its special point and has none).
    pub folds: Vec<FoldOrbit>,
    /// The special points.
    pub special: Vec<SpecialPoint>,
    /// The branches.
    pub branches: Vec<BranchInfo>,
    /// The Hopf speeds of the linearised model in the range, m/s.
    pub hopf_speeds: Vec<f64>,
    /// The linear critical speed (NaN if stable over the range), m/s.
    pub linear_speed: f64,
    /// The speed range, m/s.
    pub v_range: (f64, f64),
}

/// The nonlinear critical speed read from a diagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonlinearSpeed {
    /// The lowest speed with a stable periodic orbit, m/s.
    pub speed: f64,
    /// The diagram point nearest to it.
    pub row: usize,
    /// The peak `|y_f|` there, m.
    pub amplitude: f64,
    /// The frequency there, Hz.
    pub frequency: f64,
}

impl Diagram {
    /// The nonlinear critical speed: the lowest speed of a stable orbit, where a fold next
    /// to a stable point gives its (interpolated) speed, and a Hopf point whose first orbit
    /// is stable its own. `None` if no orbit in the diagram is stable.
    pub fn nonlinear_critical_speed(&self) -> Option<NonlinearSpeed> {
        let mut best: Option<NonlinearSpeed> = None;
        let mut consider = |speed: f64, row: usize, amplitude: f64| {
            let o = &self.points[row].orbit;
            if best.is_none_or(|b| speed < b.speed) {
                best = Some(NonlinearSpeed {
                    speed,
                    row,
                    amplitude,
                    frequency: 1.0 / o.period,
                });
            }
        };
        for (i, p) in self.points.iter().enumerate() {
            if p.orbit.multipliers.stable() {
                consider(p.orbit.speed, i, p.orbit.peaks[0]);
            }
        }
        for s in &self.special {
            let stable_next = |r: usize| {
                self.points
                    .get(r)
                    .is_some_and(|p| p.branch == s.branch && p.orbit.multipliers.stable())
            };
            let near_stable = stable_next(s.row)
                || stable_next(s.row + 1)
                || (s.row > 0 && stable_next(s.row - 1));
            match s.kind {
                SpecialKind::Fold | SpecialKind::Hopf if near_stable => {
                    consider(s.speed, s.row, s.amplitude)
                }
                _ => {}
            }
        }
        best
    }
}

/// The weights of the norm of the unknowns (module docs), for `m` segments, an orbit of
/// period `period` (s).
pub fn weights(m: usize, period: f64) -> Vec<f64> {
    let omega = 2.0 * std::f64::consts::PI / period;
    let share = 1.0 / (m as f64).sqrt();
    let mut w = Vec::with_capacity(8 * m + 2);
    for _ in 0..m {
        for i in 0..8 {
            w.push(share * if i < 4 { 1e3 } else { 1e3 / omega });
        }
    }
    w.push(1.0 / (0.02 * period));
    w.push(1.0);
    w
}

fn norm(d: &[f64], w: &[f64]) -> f64 {
    d.iter()
        .zip(w)
        .map(|(x, w)| (x * w).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// The unit tangent (weighted norm `w`) of the branch at an orbit whose continuity
/// residuals have the derivatives `jac` (8 m x (8 m + 2)): the null vector of `jac` and
/// the phase condition, oriented along `along`. `None` where that system is singular.
fn tangent(jac: &DMatrix<f64>, along: &[f64], w: &[f64]) -> Option<Vec<f64>> {
    let n = jac.nrows();
    if jac.ncols() != n + 2 || along.len() != n + 2 {
        return None;
    }
    let row: Vec<f64> = (0..n + 2).map(|i| w[i] * w[i] * along[i]).collect();
    let a = bordered(jac, &row);
    let mut rhs = DVector::zeros(n + 2);
    rhs[n + 1] = 1.0;
    let t: Vec<f64> = a.lu().solve(&rhs)?.iter().copied().collect();
    let length = norm(&t, w);
    (length.is_finite() && length > 0.0).then(|| t.iter().map(|x| x / length).collect())
}

/// The fraction of the distance to zero amplitude that a step towards it may go.
const ZERO_APPROACH: f64 = 0.9;

/// Whether the model bounds the amplitude of hunting: a saturating creep law or a flange.
pub fn bounds_hunting(model: &NonlinearModel) -> bool {
    model.params().flange_stiffness > 0.0 || model.law().creep_law != CreepLaw::Linear
}

/// One branch from three start orbits: the points and why it ended.
fn follow(
    shooting: &Shooting<'_>,
    seeds: Vec<Orbit>,
    v_range: (f64, f64),
    opts: &ContinuationOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<(Vec<Orbit>, String)> {
    let m = shooting.options().segments;
    let w = weights(m, seeds[0].period);
    let mut shooting = shooting.with_mesh(shooting.adapted_mesh(&seeds[seeds.len() - 1])?);
    let mut orbits = seeds;
    let mut ds = opts.ds;
    while orbits.len() < opts.max_points {
        check()?;
        let last = &orbits[orbits.len() - 1];
        let before = &orbits[orbits.len() - 2];
        let cur = last.unknowns();
        let prev = before.unknowns();
        let secant = difference(&cur, &prev);
        let length = norm(&secant, &w);
        let direction = tangent(&last.jacobian, &secant, &w)
            .unwrap_or_else(|| secant.iter().map(|x| x / length).collect());
        if let Some(cap) = graze::step_to_graze(shooting.model(), before, last, length) {
            ds = ds.min(cap.max(opts.ds_min));
        }
        // Towards the straight running (the amplitude X_0[0] falling to 0, where the branch
        // ends at a Hopf point): a step goes at most ZERO_APPROACH of the way, so that the
        // branch's last points approach the Hopf point instead of one step jumping through it.
        if cur[0] > 0.0 && direction[0] < 0.0 {
            ds = ds.min((ZERO_APPROACH * cur[0] / -direction[0]).max(opts.ds_min));
        }
        let accepted = loop {
            let predicted: Vec<f64> = cur
                .iter()
                .zip(&direction)
                .map(|(u, d)| u + ds * d)
                .collect();
            let closing = Closing::Arclength {
                direction: direction.clone(),
                predicted: predicted.clone(),
                weights: w.clone(),
            };
            let near = &orbits[orbits.len() - 1].jacobian;
            let reason = match shooting.solve(&predicted, &closing, Some(near), check) {
                Ok(orbit) => {
                    let new = orbit.unknowns();
                    let step = difference(&new, &cur);
                    let turn: f64 = step
                        .iter()
                        .zip(&direction)
                        .zip(&w)
                        .map(|((s, d), w)| s * d * w * w)
                        .sum::<f64>()
                        / norm(&step, &w).max(f64::MIN_POSITIVE);
                    let correction = norm(&difference(&new, &predicted), &w);
                    // Below CORNER_STEP a turn is a corner of the branch (the orbit grazing
                    // the flange's dead band), not a jump to another sheet.
                    if (turn >= 0.9 && correction <= 0.5 * ds) || ds <= CORNER_STEP {
                        break Some((orbit, ds, correction / ds, closing));
                    }
                    format!(
                        "the step turns the branch by {:.0} degrees (correction {correction:.3e} of step {ds:.3e})",
                        turn.clamp(-1.0, 1.0).acos().to_degrees()
                    )
                }
                Err(BogieError::NoConvergence { what, .. }) => what,
                Err(BogieError::NonFinite { what }) => {
                    format!("the orbit leaves the model's range ({what})")
                }
                Err(BogieError::InvalidArgument { name, value, .. }) if name == "V" => {
                    format!("the predicted speed {value} m/s is not > 0")
                }
                Err(e) => return Err(e),
            };
            ds *= 0.5;
            if ds < opts.ds_min {
                let speed = cur[cur.len() - 1];
                if reason.starts_with("the orbit leaves") {
                    break None;
                }
                return Err(BogieError::NoConvergence {
                    what: format!(
                        "the continuation at step {} (V = {speed} m/s, peak y_f = {:.4e} m): the step fell below ds_min = {}; {reason}",
                        orbits.len(),
                        orbits[orbits.len() - 1].peaks[0],
                        opts.ds_min
                    ),
                    max_iterations: opts.orbit.max_iterations,
                });
            }
        };
        let Some((orbit, used, relative, closing)) = accepted else {
            return Ok((orbits, "the orbit leaves the model's range".to_string()));
        };
        let orbit = shooting.refined(orbit, &closing, check)?;
        // The correction grows with the branch's curvature times the step: aim it at
        // CORRECTION_TARGET of the step, changing the step by at most 2 either way.
        let factor = if orbit.iterations >= SHRINK_ITERATIONS {
            0.5
        } else {
            (CORRECTION_TARGET / relative.max(1e-12))
                .sqrt()
                .clamp(0.5, 2.0)
        };
        ds = (used * factor).clamp(opts.ds_min, opts.ds_max);
        // The next orbit on the mesh adapted to this one (whose segments keep their spans).
        shooting = shooting.with_mesh(shooting.adapted_mesh(&orbit)?);
        // Through zero amplitude the section y_f' = 0 finds the same cycles half a period
        // on (y_f(0) < 0): the branch has passed through the straight running.
        if orbit.state0()[0] * orbits[orbits.len() - 1].state0()[0] < 0.0 {
            return Ok((
                orbits,
                "the branch returns to the straight running".to_string(),
            ));
        }
        let (speed, lateral, amplitude) = (orbit.speed, orbit.lateral_peak(), orbit.peaks[0]);
        if speed < v_range.0 || speed > v_range.1 {
            return Ok((orbits, format!("the speed {speed:.6} m/s leaves the range")));
        }
        if let Some(edge) = graze::flange_edge(shooting.model()) {
            let last = &orbits[orbits.len() - 1];
            if let Some(w) = graze::crossed(last, &orbit, edge) {
                match graze::locate_graze(&shooting, last, &orbit, w, edge, check) {
                    Ok(touch) if touch.speed >= v_range.0 && touch.speed <= v_range.1 => {
                        let at = Closing::Amplitude(touch.state0()[0]);
                        orbits.push(shooting.refined(touch, &at, check)?)
                    }
                    Err(BogieError::Interrupted) => return Err(BogieError::Interrupted),
                    // Not located: the contact's speed is interpolated between the points.
                    _ => {}
                }
            }
        }
        orbits.push(orbit);
        if lateral > opts.max_lateral {
            return Ok((
                orbits,
                format!("the lateral displacement {lateral:.4e} m passes max_lateral"),
            ));
        }
        if amplitude < 0.5 * opts.start_amplitude {
            return Ok((
                orbits,
                "the branch returns to the straight running".to_string(),
            ));
        }
    }
    Ok((orbits, format!("max_points = {} reached", opts.max_points)))
}

/// Where a branch starts: its Hopf point (NaN and no type for a branch from a seed).
struct BranchStart {
    linear_speed: f64,
    hopf_speed: f64,
    hopf_type: Option<HopfType>,
}

/// A state on (or near) a hunting motion at a speed, from which a branch is followed both
/// ways (e.g. the end of a simulation at a high speed, where the bogie hunts on its
/// stable cycle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed {
    /// Speed, m/s.
    pub speed: f64,
    /// A state on the orbit's section `y_f' = 0` (or near the orbit: it is solved first).
    pub state: State,
    /// The period about, s.
    pub period: f64,
}

/// The branch through the orbit of `seed`: solved at its speed (on a mesh adapted to it),
/// then followed down in speed and up, joined in the order of increasing speed at the
/// seed.
fn branch_from_seed(
    shooting: &Shooting<'_>,
    seed: &Seed,
    v_range: (f64, f64),
    opts: &ContinuationOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<(Vec<Orbit>, String)> {
    let at = Closing::Speed(seed.speed);
    let first = shooting.solve(
        &shooting.unknowns_from(&seed.state, seed.period, seed.speed)?,
        &at,
        None,
        check,
    )?;
    let sh = shooting.with_mesh(shooting.adapted_mesh(&first)?);
    let here = sh.solve(&first.unknowns(), &at, Some(&first.jacobian), check)?;
    // A second orbit a little below gives the branch's direction.
    let below = Closing::Speed(seed.speed * (1.0 - SEED_STEP));
    let next = sh.solve(&here.unknowns(), &below, Some(&here.jacobian), check)?;
    let (down, end_down) = follow(&sh, vec![here.clone(), next.clone()], v_range, opts, check)?;
    let (up, end_up) = follow(&sh, vec![next, here], v_range, opts, check)?;
    let mut orbits: Vec<Orbit> = down.into_iter().rev().collect();
    orbits.extend(up.into_iter().skip(2));
    Ok((orbits, format!("down: {end_down}; up: {end_up}")))
}

/// The relative speed step between a seed's orbit and the second one that gives the
/// branch's direction.
const SEED_STEP: f64 = 1e-3;

/// Adds a followed branch to the diagram with its special points (folds located exactly).
#[allow(clippy::too_many_arguments)]
fn add_branch(
    diagram: &mut Diagram,
    model: &NonlinearModel,
    shooting: &Shooting<'_>,
    orbits: Vec<Orbit>,
    start: BranchStart,
    end: String,
    opts: &ContinuationOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<()> {
    let branch = diagram.branches.len();
    let first_row = diagram.points.len();
    let mut arc = vec![0.0];
    let w = weights(opts.orbit.segments, orbits[0].period);
    for k in 1..orbits.len() {
        let d = difference(&orbits[k].unknowns(), &orbits[k - 1].unknowns());
        arc.push(arc[k - 1] + norm(&d, &w));
    }
    if start.hopf_type.is_some() {
        diagram.special.push(SpecialPoint {
            kind: SpecialKind::Hopf,
            speed: start.hopf_speed,
            row: first_row,
            amplitude: 0.0,
            branch,
        });
    }
    // Speeds that differ by less than this are the same to the solver's tolerance.
    let resolution = FOLD_RESOLUTION * opts.orbit.tol * orbits[0].speed;
    let mut folds = special::folds(&orbits, &arc, resolution, first_row, branch);
    let fold_rows: Vec<usize> = folds.iter().map(|f| f.row).collect();
    for f in &mut folds {
        let k = f.row - first_row;
        // The fold lies between the neighbours of its nearest point; a located fold far
        // from the parabola's estimate (another fold, a failed bracket) is not used.
        let spread = (orbits[k + 1].speed - orbits[k - 1].speed).abs()
            + (orbits[k].speed - f.speed).abs()
            + 1e-9 * f.speed;
        let near = shooting.with_mesh(orbits[k].mesh.clone());
        match fold::refine_fold(&near, &orbits[k - 1], &orbits[k + 1], check) {
            Ok(orbit) if (orbit.speed - f.speed).abs() <= spread => {
                f.speed = orbit.speed;
                f.amplitude = orbit.peaks[0];
                diagram.folds.push(FoldOrbit {
                    branch,
                    row: f.row,
                    orbit,
                });
            }
            Err(BogieError::Interrupted) => return Err(BogieError::Interrupted),
            _ => {}
        }
    }
    diagram.special.extend(folds);
    diagram
        .special
        .extend(special::crossings(&orbits, &fold_rows, first_row, branch));
    if let Some(edge) = graze::flange_edge(model) {
        diagram
            .special
            .extend(special::flange_contacts(&orbits, edge, first_row, branch));
    }
    diagram.branches.push(BranchInfo {
        linear_speed: start.linear_speed,
        hopf_speed: start.hopf_speed,
        hopf_type: start.hopf_type,
        end,
    });
    diagram.points.extend(
        orbits
            .into_iter()
            .map(|orbit| DiagramPoint { orbit, branch }),
    );
    Ok(())
}

/// The bifurcation diagram of `model` over the speeds `v_range` (m/s): a branch from each
/// Hopf point of the linearised model in the range.
pub fn bifurcation_diagram(
    model: &NonlinearModel,
    v_range: (f64, f64),
    opts: &ContinuationOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<Diagram> {
    bifurcation_diagram_with(model, v_range, opts, &[], check)
}

/// [`bifurcation_diagram`] with a branch through each of `seeds` besides those from the
/// Hopf points.
pub fn bifurcation_diagram_with(
    model: &NonlinearModel,
    v_range: (f64, f64),
    opts: &ContinuationOptions,
    seeds: &[Seed],
    check: &dyn Fn() -> Result<()>,
) -> Result<Diagram> {
    let (v_min, v_max) = v_range;
    if !(v_min.is_finite() && v_max.is_finite() && v_min > 0.0 && v_min < v_max) {
        return Err(BogieError::argument(
            "v_range",
            format!("({v_min}, {v_max})"),
            "finite speeds 0 < v_min < v_max (m/s)",
        ));
    }
    opts.check()?;
    if !bounds_hunting(model) {
        return Err(BogieError::argument(
            "creep_law",
            "\"linear\" with flange_stiffness = 0",
            "a saturating creep law (\"she\", \"polach\") or a flange (flange_stiffness > 0): with linear creep forces and no flange nothing bounds the amplitude, so there is no branch of bounded hunting",
        ));
    }
    let law: ContactLaw = model.law();
    let sm = state_matrices_for(model.params(), law)?;
    let analysis = stability_analysis(&sm, v_max)?;
    let critical = analysis.critical_speed();
    let linear_speed = if critical.is_finite() && critical > 0.0 {
        critical
    } else {
        f64::NAN
    };
    let hopfs: Vec<_> = analysis
        .hopf_points
        .iter()
        .filter(|h| h.speed >= v_min && h.speed <= v_max)
        .copied()
        .collect();
    let shooting = Shooting::new(model, opts.orbit)?;
    let mut diagram = Diagram {
        points: Vec::new(),
        folds: Vec::new(),
        special: Vec::new(),
        branches: Vec::new(),
        hopf_speeds: hopfs.iter().map(|h| h.speed).collect(),
        linear_speed,
        v_range,
    };
    for hopf in &hopfs {
        let begin = start::start_at_hopf(&shooting, &sm, hopf, opts.start_amplitude, check)?;
        let (orbits, end) = follow(&shooting, begin.orbits.to_vec(), v_range, opts, check)?;
        let start = BranchStart {
            linear_speed: hopf.speed,
            hopf_speed: begin.speed,
            hopf_type: Some(begin.hopf_type),
        };
        add_branch(
            &mut diagram,
            model,
            &shooting,
            orbits,
            start,
            end,
            opts,
            check,
        )?;
    }
    for seed in seeds {
        let (orbits, end) = branch_from_seed(&shooting, seed, v_range, opts, check)?;
        let start = BranchStart {
            linear_speed: f64::NAN,
            hopf_speed: f64::NAN,
            hopf_type: None,
        };
        add_branch(
            &mut diagram,
            model,
            &shooting,
            orbits,
            start,
            end,
            opts,
            check,
        )?;
    }
    diagram
        .special
        .sort_by(|a, b| a.branch.cmp(&b.branch).then(a.row.cmp(&b.row)));
    Ok(diagram)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::HertzMethod;
    use crate::params::BogieParams;

    fn flanged() -> BogieParams {
        BogieParams {
            flange_stiffness: 1.46e7,
            ..BogieParams::default()
        }
    }

    fn never() -> Result<()> {
        Ok(())
    }

    /// The default bogie with Kalker's contact, SHE's law and the flange: the branch leaves
    /// the Hopf point at the linearised model's critical speed (two independent
    /// computations: the Hopf pencil, and orbits of 1-4 um extrapolated to zero amplitude)
    /// to 1e-8 relative, every orbit's trivial multiplier is within 1e-6 of 1, the small
    /// orbits lie above V_cr and are stable (supercritical), and the rear wheelset's
    /// flange contact is marked.
    #[test]
    fn the_default_branch_leaves_the_hopf_point_at_the_critical_speed() {
        let law = ContactLaw::kalker(HertzMethod::Exact).with_creep_law(CreepLaw::She);
        let model = NonlinearModel::new(&flanged(), law, 0.0).unwrap();
        let opts = ContinuationOptions {
            max_points: 24,
            ..ContinuationOptions::default()
        };
        let d = bifurcation_diagram(&model, (40.0, 80.0), &opts, &never).unwrap();
        let v_cr = d.linear_speed;
        let hopf = d
            .special
            .iter()
            .find(|s| s.kind == SpecialKind::Hopf)
            .unwrap();
        assert!(
            (hopf.speed - v_cr).abs() <= 1e-8 * v_cr,
            "{} against {v_cr}",
            hopf.speed
        );
        assert_eq!(d.branches[0].hopf_type, Some(HopfType::Supercritical));
        for p in &d.points {
            let mu = p.orbit.multipliers.trivial;
            assert!((mu - 1.0).norm() <= 1e-6, "V = {}: {mu}", p.orbit.speed);
            assert!(p.orbit.speed > v_cr && p.orbit.multipliers.stable());
        }
        assert!(d
            .special
            .iter()
            .any(|s| s.kind == SpecialKind::FlangeContact));
        let nl = d.nonlinear_critical_speed().unwrap();
        assert_eq!(nl.speed, hopf.speed);
    }

    /// Linear creep forces with the flange (simplified contact: a piecewise-linear model):
    /// below the flange the orbits are the linear model's neutral family, all at its Hopf
    /// speed (to the solver's tolerance), whatever their amplitude; the flange then bends
    /// the branch away.
    #[test]
    fn linear_forces_give_a_vertical_branch_until_the_flange() {
        let law = ContactLaw::SIMPLIFIED;
        let model = NonlinearModel::new(&flanged(), law, 0.0).unwrap();
        let opts = ContinuationOptions {
            max_points: 30,
            ..ContinuationOptions::default()
        };
        let d = bifurcation_diagram(&model, (40.0, 80.0), &opts, &never).unwrap();
        let v_cr = d.linear_speed;
        let clear = flanged().flange_clearance;
        let below: Vec<_> = d
            .points
            .iter()
            .filter(|p| p.orbit.lateral_peak() < clear)
            .collect();
        assert!(below.len() >= 5, "{} points below the flange", below.len());
        for p in below {
            assert!(
                (p.orbit.speed - v_cr).abs() <= 1e-8 * v_cr,
                "{} m/s at peak {} m",
                p.orbit.speed,
                p.orbit.lateral_peak()
            );
        }
        assert!(d.points.iter().any(|p| p.orbit.lateral_peak() > clear));
    }

    /// Nothing bounds hunting with linear forces and no flange: refused by name.
    #[test]
    fn linear_forces_without_a_flange_are_refused() {
        let model =
            NonlinearModel::new(&BogieParams::default(), ContactLaw::SIMPLIFIED, 0.0).unwrap();
        let err = bifurcation_diagram(
            &model,
            (40.0, 80.0),
            &ContinuationOptions::default(),
            &never,
        )
        .unwrap_err();
        assert!(matches!(err, BogieError::InvalidArgument { ref name, .. } if name == "creep_law"));
    }

    /// A continuation that cannot go on says at which step, at which speed and why: here
    /// a branch started as usual and followed with one Newton iteration a step and no room
    /// to halve the step.
    #[test]
    fn a_failing_continuation_names_the_step_the_speed_and_the_reason() {
        let law = ContactLaw::kalker(HertzMethod::Exact).with_creep_law(CreepLaw::She);
        let model = NonlinearModel::new(&flanged(), law, 0.0).unwrap();
        let p = flanged();
        let sm = state_matrices_for(&p, law).unwrap();
        let hopf = stability_analysis(&sm, 80.0).unwrap().hopf_points[0];
        let shooting = Shooting::new(&model, OrbitOptions::default()).unwrap();
        let begin = start::start_at_hopf(&shooting, &sm, &hopf, 1e-6, &never).unwrap();
        let strict = Shooting::new(
            &model,
            OrbitOptions {
                max_iterations: 1,
                ..OrbitOptions::default()
            },
        )
        .unwrap();
        let opts = ContinuationOptions {
            ds: 0.5,
            ds_min: 0.5,
            ..ContinuationOptions::default()
        };
        let err = follow(&strict, begin.orbits.to_vec(), (40.0, 80.0), &opts, &never).unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, BogieError::NoConvergence { .. }), "{text}");
        assert!(
            text.starts_with("the continuation at step 3 (V = 59.05")
                && text.contains("the step fell below ds_min = 0.5")
                && text.contains("did not converge"),
            "{text}"
        );
    }

    /// Bad ranges and options are refused by name; a stop request ends the continuation
    /// with its error.
    #[test]
    fn bad_input_and_a_stop_request() {
        let law = ContactLaw::kalker(HertzMethod::Exact).with_creep_law(CreepLaw::She);
        let model = NonlinearModel::new(&flanged(), law, 0.0).unwrap();
        let opts = ContinuationOptions::default();
        for range in [
            (0.0, 10.0),
            (-1.0, 10.0),
            (10.0, 10.0),
            (20.0, 10.0),
            (1.0, f64::INFINITY),
            (f64::NAN, 10.0),
        ] {
            let err = bifurcation_diagram(&model, range, &opts, &never).unwrap_err();
            assert!(
                matches!(err, BogieError::InvalidArgument { ref name, .. } if name == "v_range"),
                "{range:?}"
            );
        }
        let bad = ContinuationOptions { ds: 10.0, ..opts };
        assert!(bifurcation_diagram(&model, (40.0, 80.0), &bad, &never).is_err());
        let stop = || -> Result<()> {
            Err(BogieError::NonFinite {
                what: "stop".into(),
            })
        };
        assert!(bifurcation_diagram(&model, (40.0, 80.0), &opts, &stop).is_err());
    }
}

#[cfg(test)]
mod fold_tests {
    use super::*;
    use crate::contact::HertzMethod;
    use crate::orbit::Closing;
    use crate::params::{BogieParams, PARAMS};

    /// The fold of `p`'s branch (Kalker, SHE, the dead band), its kind, and its speed's
    /// sensitivities to `names` against central differences (1e-4 relative) of the fold
    /// located again on the perturbed model, an independent computation (the root of the
    /// branch's slope, not the bordered system), within `rel`.
    fn check_fold(p: &BogieParams, kind: fold::FoldKind, names: &[&str], rel: f64) {
        let law = ContactLaw::kalker(HertzMethod::Exact).with_creep_law(CreepLaw::She);
        let model = NonlinearModel::new(p, law, 0.0).unwrap();
        let opts = ContinuationOptions::default();
        let d = bifurcation_diagram(&model, (40.0, 80.0), &opts, &|| Ok(())).unwrap();
        assert_eq!(d.branches[0].hopf_type, Some(HopfType::Subcritical));
        let f = &d.folds[0];
        let nl = d.nonlinear_critical_speed().unwrap();
        assert_eq!(nl.speed, f.orbit.speed);
        assert!(nl.speed < d.linear_speed - 0.1);
        assert_eq!(fold::fold_kind(&model, &f.orbit), kind);
        let (_, sens) = fold::fold_sensitivities(&model, &f.orbit, opts.orbit, &|| Ok(())).unwrap();
        let k = f.row - d.points.iter().position(|q| q.branch == f.branch).unwrap();
        let (left, right) = (&d.points[k - 1].orbit, &d.points[k + 1].orbit);
        for name in names {
            let i = PARAMS.iter().position(|s| s.name == *name).unwrap();
            let located = |sign: f64| {
                let mut v = p.to_array();
                let h = 1e-4 * v[i].abs();
                v[i] += sign * h;
                let other = NonlinearModel::new(&BogieParams::from_array(&v), law, 0.0).unwrap();
                let sh = Shooting::new(&other, opts.orbit)
                    .unwrap()
                    .with_mesh(d.points[k].orbit.mesh.clone());
                let solve = |o: &Orbit| {
                    sh.solve(
                        &o.unknowns(),
                        &Closing::Amplitude(o.state0()[0]),
                        Some(&o.jacobian),
                        &|| Ok(()),
                    )
                    .unwrap()
                };
                let (l, r) = (solve(left), solve(right));
                (fold::refine_fold(&sh, &l, &r, &|| Ok(())).unwrap().speed, h)
            };
            let ((up, h), (down, _)) = (located(1.0), located(-1.0));
            let fd = (up - down) / (2.0 * h);
            assert!(
                (sens[i] - fd).abs() <= rel * fd.abs(),
                "{name}: {} against {fd}",
                sens[i]
            );
        }
    }

    /// Soft lateral axlebox springs (k_y = 1e5 N/m): a subcritical branch whose fold is the
    /// corner where the unstable cycle grazes the rear flange. Measured agreement with the
    /// differences 1e-9 to 2e-7 relative, held at 1e-5 (their truncation is ~1e-8 and the
    /// located folds' noise ~1e-10 m/s).
    #[test]
    fn the_grazing_fold_and_its_sensitivities() {
        let p = BogieParams {
            flange_stiffness: 1.46e7,
            k_y: 1e5,
            ..BogieParams::default()
        };
        check_fold(
            &p,
            fold::FoldKind::Grazing(1),
            &["k_y", "friction", "flange_clearance"],
            1e-5,
        );
    }

    /// With low friction (0.1) the same bogie folds before either flange is reached: a
    /// smooth fold, whose sensitivities come from the adjoint. Measured agreement 4e-8 to
    /// 1.4e-7 for these parameters (friction moves this fold too little, 1.8e-3 m/s per
    /// unit, for its differences to resolve it).
    #[test]
    fn a_smooth_fold_and_its_sensitivities() {
        let p = BogieParams {
            flange_stiffness: 1.46e7,
            k_y: 1e5,
            friction: 0.1,
            ..BogieParams::default()
        };
        check_fold(&p, fold::FoldKind::Smooth, &["k_y", "delta0", "m_r"], 1e-5);
    }
}
