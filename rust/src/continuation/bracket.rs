//! Roots along a branch of periodic orbits between two of its orbits, by the Illinois
//! method in the amplitude `a = X_0[0]`: each trial orbit is solved with the amplitude
//! fixed and the speed free ([`Closing::Amplitude`]) from the two ends' unknowns
//! interpolated in `a`, and the bracket shrinks to the side where the function changes
//! sign (a fold's `dV/da`, a graze's peak against the flange's edge).

use crate::error::{BogieError, Result};
use crate::orbit::{Closing, Orbit, Shooting};

/// The root sought: what it is, the function, when a trial is close enough, the cap.
pub struct Root<'f> {
    /// Names the root in the errors.
    pub what: &'static str,
    /// The function of an orbit whose root is sought.
    pub value: &'f dyn Fn(&Orbit) -> Result<f64>,
    /// Whether a trial orbit, with its value and the trial before it, ends the search.
    pub done: &'f dyn Fn(&Orbit, f64, &Orbit) -> bool,
    /// Cap on the trials.
    pub max_iterations: usize,
}

/// The orbit between `left` and `right` (where `root.value` has opposite signs) at which
/// it vanishes: the last trial orbit when `root.done` holds, when the bracket in the
/// amplitude is narrower than 1e-12 of it, or after `root.max_iterations` trials.
pub fn illinois(
    shooting: &Shooting<'_>,
    left: &Orbit,
    right: &Orbit,
    root: &Root<'_>,
    check: &dyn Fn() -> Result<()>,
) -> Result<Orbit> {
    let (value, done, what) = (root.value, root.done, root.what);
    let (mut a0, mut f0) = (left.state0()[0], value(left)?);
    let (mut a1, mut f1) = (right.state0()[0], value(right)?);
    if f0 * f1 > 0.0 || a0 == a1 {
        return Err(BogieError::argument(
            what,
            format!("values {f0:e} and {f1:e} at the amplitudes {a0:e} and {a1:e} m"),
            "two orbits on either side of it, at different amplitudes",
        ));
    }
    let (u0, u1) = (left.unknowns(), right.unknowns());
    let (from, to) = (a0, a1);
    let mut best = if f0.abs() < f1.abs() {
        left.clone()
    } else {
        right.clone()
    };
    let mut kept = 0i8;
    for _ in 0..root.max_iterations {
        check()?;
        if (a1 - a0).abs() <= 1e-12 * a0.abs().max(a1.abs()) {
            break;
        }
        let a = if f1 != f0 {
            (a0 * f1 - a1 * f0) / (f1 - f0)
        } else {
            0.5 * (a0 + a1)
        };
        let a = if (a - a0) * (a - a1) < 0.0 {
            a
        } else {
            0.5 * (a0 + a1)
        };
        let t = (a - from) / (to - from);
        let guess: Vec<f64> = u0.iter().zip(&u1).map(|(x, y)| x + t * (y - x)).collect();
        let orbit = shooting.solve(&guess, &Closing::Amplitude(a), Some(&best.jacobian), check)?;
        let f = value(&orbit)?;
        let finished = done(&orbit, f, &best);
        if (f > 0.0) == (f0 > 0.0) {
            (a0, f0) = (a, f);
            if kept == -1 {
                f1 *= 0.5;
            }
            kept = -1;
        } else {
            (a1, f1) = (a, f);
            if kept == 1 {
                f0 *= 0.5;
            }
            kept = 1;
        }
        best = orbit;
        if finished {
            break;
        }
    }
    Ok(best)
}
