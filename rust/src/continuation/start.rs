//! Starting a branch of periodic orbits at a Hopf point of the linearised model.
//!
//! The creep laws that saturate (SHE, Polach) are not three times differentiable at zero
//! creepage (SHE's force is `f xi (1 - u/3 + u^2/27)` with `u` proportional to `|xi|`), so
//! the first Lyapunov coefficient, which needs third derivatives, does not exist. Instead
//! the branch is started from orbits of small finite amplitude: the critical mode
//! `Re(v e^{i theta})` (eigenvector `v` of `A(V_h)` for `i omega`, phase on the section
//! `y_f' = 0`) scaled to `y_f(0) = a`, solved with the amplitude fixed and the speed free
//! for `a, 2a, 4a`. The speed of these orbits is smooth in `a` with a non-zero slope at 0
//! (the nonlinearity `|xi| xi` is of second degree), and the quadratic through the three
//! extrapolates to the Hopf point: `V_h ~ 8/3 V(a) - 2 V(2a) + 1/3 V(4a)`, with an error of
//! order `a^3`.
//!
//! The direction decides the type: the small orbits lie on the side of the Hopf point
//! where the straight running is stable (below a destabilising Hopf point) for a
//! subcritical bifurcation, on the unstable side for a supercritical one.

use std::f64::consts::PI;

use num_complex::Complex64;

use crate::eigen::modes::eigenvector;
use crate::error::{BogieError, Result};
use crate::hopf::HopfPoint;
use crate::integrate::State;
use crate::model::StateMatrices;
use crate::orbit::{Closing, Orbit, Shooting};

/// The direction of a branch at its Hopf point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HopfType {
    /// Small orbits coexist with the stable straight running (they are unstable): hunting
    /// can start below the Hopf point.
    Subcritical,
    /// Small orbits exist only where the straight running is unstable.
    Supercritical,
}

impl HopfType {
    /// The name used in results.
    pub fn name(self) -> &'static str {
        match self {
            HopfType::Subcritical => "subcritical",
            HopfType::Supercritical => "supercritical",
        }
    }
}

/// The start of a branch: three small orbits, the extrapolated Hopf speed and the type.
#[derive(Debug, Clone)]
pub struct Start {
    /// The orbits at amplitudes `a, 2a, 4a`.
    pub orbits: [Orbit; 3],
    /// The Hopf speed extrapolated from them, m/s.
    pub speed: f64,
    /// The direction of the branch.
    pub hopf_type: HopfType,
}

/// The critical mode at the Hopf point as a start state on the section `y_f' = 0` with
/// `y_f(0) = amplitude` (m), and its period (s).
pub fn critical_mode(sm: &StateMatrices, hopf: &HopfPoint, amplitude: f64) -> Result<(State, f64)> {
    let a = sm.at(hopf.speed);
    let omega = hopf.eigenvalue.im;
    let v = eigenvector(&a, Complex64::new(0.0, omega))?;
    // e^{i theta} v_4 imaginary: the lateral velocity of the front wheelset is 0 at t = 0.
    let theta = 0.5 * PI - v[4].arg();
    let rot = Complex64::from_polar(1.0, theta);
    let mut x = State::zeros();
    for i in 0..8 {
        x[i] = (v[i] * rot).re;
    }
    let peak = x.rows(0, 4).amax();
    if x[0].abs().partial_cmp(&(1e-6 * peak)) != Some(std::cmp::Ordering::Greater) {
        return Err(BogieError::argument(
            "hopf",
            format!("the Hopf point at {} m/s", hopf.speed),
            "a mode in which the front wheelset moves laterally (the phase condition is y_f' = 0)",
        ));
    }
    x *= amplitude / x[0];
    x[4] = 0.0;
    Ok((x, 2.0 * PI / omega))
}

/// The three small orbits at the Hopf point `hopf` (module docs).
pub fn start_at_hopf(
    shooting: &Shooting<'_>,
    sm: &StateMatrices,
    hopf: &HopfPoint,
    amplitude: f64,
    check: &dyn Fn() -> Result<()>,
) -> Result<Start> {
    let (x0, period) = critical_mode(sm, hopf, amplitude)?;
    let mut u = shooting.unknowns_from(&x0, period, hopf.speed)?;
    let mut orbits: Vec<Orbit> = Vec::with_capacity(3);
    for k in 0..3 {
        let a = amplitude * f64::from(1 << k);
        let near = orbits.last().map(|o| &o.jacobian);
        let orbit = shooting.solve(&u, &Closing::Amplitude(a), near, check)?;
        u = orbit.unknowns();
        // The next amplitude's guess: the orbit doubled in size.
        let n = u.len() - 2;
        for x in u.iter_mut().take(n) {
            *x *= 2.0;
        }
        orbits.push(orbit);
    }
    let [o1, o2, o4]: [Orbit; 3] = orbits.try_into().expect("three orbits");
    let speed = 8.0 / 3.0 * o1.speed - 2.0 * o2.speed + o4.speed / 3.0;
    let below = o4.speed < speed;
    let hopf_type = if below == hopf.destabilising {
        HopfType::Subcritical
    } else {
        HopfType::Supercritical
    };
    Ok(Start {
        orbits: [o1, o2, o4],
        speed,
        hopf_type,
    })
}
