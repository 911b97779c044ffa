//! Where a branch of periodic orbits starts (or stops) touching a flange: the orbit whose
//! peak lateral displacement of one wheelset equals the edge of the flange's dead band,
//! located between two points of the branch on either side of it.
//!
//! The branch has a corner there (its slope changes as the flange begins to act), so a
//! diagram point at the graze itself keeps the corner in the diagram and gives the
//! contact's speed to the solver's tolerance instead of by interpolation between points.
//! The orbit is found by the Illinois method on the amplitude `a = X_0[0]`
//! ([`super::bracket`]), on the root of `peak_w(a) - edge`.

use super::bracket::{illinois, Root};
use crate::error::Result;
use crate::nonlinear::NonlinearModel;
use crate::orbit::{Orbit, Shooting};

/// Cap on the Illinois iterations of a graze.
const MAX_ITERATIONS: usize = 30;

/// A graze is located when the peak is the edge to this fraction of the edge.
const PEAK_TOL: f64 = 1e-8;

/// The edge of the flange's dead band of `model` (m): a wheelset touches the flange where
/// its `|y|` passes `clearance - width / 2`. `None` without a flange.
pub fn flange_edge(model: &NonlinearModel) -> Option<f64> {
    let p = model.params();
    (p.flange_stiffness > 0.0 && p.flange_clearance > 0.0)
        .then(|| p.flange_clearance - 0.5 * model.flange_width())
}

/// The step (weighted norm) below which a sharp turn of the secant is taken as a corner of
/// the branch: where an orbit starts to graze the exact dead band of the flange the branch
/// has a corner (its derivative jumps), which no step is small enough to round off.
pub const CORNER_STEP: f64 = 1e-3;

/// A step aimed at a graze goes this many times the estimated distance...
const OVERSHOOT: f64 = 1.25;

/// ... plus this much (weighted norm), so that it lands just past the graze.
const MARGIN: f64 = 4.0 * CORNER_STEP;

/// The step (weighted norm) from `last` that lands just past where a wheelset's peak
/// lateral displacement reaches the flange's edge, from the distance there estimated by
/// linear extrapolation of the peaks of `before` and `last` (a secant of `length` apart);
/// `None` without a flange or where no peak moves towards the edge.
///
/// A step across the branch's corner at a graze, far from it, turns the secant so much
/// that it is refused; a step that lands just past it crosses the corner at once, and the
/// next step's tangent is that of the other side.
pub fn step_to_graze(
    model: &NonlinearModel,
    before: &Orbit,
    last: &Orbit,
    length: f64,
) -> Option<f64> {
    let edge = flange_edge(model)?;
    if length.is_nan() || length <= 0.0 {
        return None;
    }
    let mut nearest: Option<f64> = None;
    for w in 0..2 {
        let (from, to) = (before.peaks[w] - edge, last.peaks[w] - edge);
        // On the same side, and nearer the edge than before.
        if from * to > 0.0 && to.abs() < from.abs() {
            let distance = to.abs() / ((from - to).abs() / length);
            nearest = Some(nearest.map_or(distance, |d: f64| d.min(distance)));
        }
    }
    nearest.map(|d| OVERSHOOT * d + MARGIN)
}

/// The first wheelset (0 front, 1 rear) whose peak lies on the other side of `edge` in `b`
/// than in `a`.
pub fn crossed(a: &Orbit, b: &Orbit, edge: f64) -> Option<usize> {
    (0..2).find(|&w| (a.peaks[w] - edge) * (b.peaks[w] - edge) < 0.0)
}

/// The orbit between the orbits `a` and `b` of a branch whose peak `|y_w|` (wheelset `w`)
/// is `edge` (m), where the two peaks lie on either side of it (module docs).
pub fn locate_graze(
    shooting: &Shooting<'_>,
    a: &Orbit,
    b: &Orbit,
    w: usize,
    edge: f64,
    check: &dyn Fn() -> Result<()>,
) -> Result<Orbit> {
    let root = Root {
        what: "graze",
        value: &|o| Ok(o.peaks[w] - edge),
        done: &|_, f, _| f.abs() <= PEAK_TOL * edge,
        max_iterations: MAX_ITERATIONS,
    };
    illinois(shooting, a, b, &root, check)
}
