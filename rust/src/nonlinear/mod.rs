//! The nonlinear model in the time domain: eqs 1-4 with the creep forces of a contact law
//! ([`ContactLaw`]: coefficients, reading of the creepages, creep-force law) at each
//! wheel's state, the flange force of each wheelset, and the speed as an argument.
//!
//! Each wheel's rolling radius follows the conicity terms of eq 5 with the creepage lever
//! `l_c = creepage.lever(l)` (docs/model.md, "The nonlinear model in the time domain"):
//! `r_1 = r0 - delta0 (y_f + l_c psi_f / 2)`, `r_4 = r0 + delta0 (y_f + l_c psi_f / 2)`,
//! `r_2 = r0 - delta0 (y_r - l_c psi_r / 2)`, `r_3 = r0 + delta0 (y_r - l_c psi_r / 2)`.
//! With Kalker's coefficients the contact ellipse of each wheel (yawed by its wheelset's
//! `psi`) gives `f11, f22, f23` at every right-hand-side call; with the simplified ones
//! they are the constants `mu_x Q`, `mu_y Q`, 0 of eq 6. The linear forces
//! `(f11 xi_x, f22 xi_y + f23 xi_s)` then pass through the creep law
//! ([`creep_forces_of`]); the linear law leaves them bitwise unchanged. Wheels 1, 4 are on
//! the front wheelset, 2, 3 on the rear.
//!
//! The flange force `F(y)` of [`crate::contact::flange`] acts on each wheelset's lateral
//! equation (eqs 1, 2) as a restoring force, `m y'' = ... - F(y)`. For the exact dead band
//! (width 0) the right-hand side has a kink at `|y| = clearance`; [`Branch`] names the
//! three smooth pieces so that an integrator can hold one piece over a step
//! ([`NonlinearModel::rhs_on`]) and locate the crossings ([`NonlinearModel::switches`]).
//!
//! The model's range ([`range`]): a non-positive rolling radius (Kalker's coefficients) or
//! a yaw `|psi| >= pi/4` is an error of the right-hand side, which ends a time response.

pub mod jacobian;
pub mod range;

use crate::contact::creep_law::{creep_forces_of, CreepLaw, WheelCreep};
use crate::contact::flange::flange_force;
use crate::contact::law::{contact_model, Coefficients, ContactLaw};
use crate::contact::{ContactModel, ContactPatch, HertzMethod};
use crate::error::{BogieError, Result};
use crate::integrate::State;
use crate::model::{self, Creep, Mat4};
use crate::params::{check, BogieParams};

/// The piece of the exact dead-band flange law a wheelset's lateral displacement `y` is
/// on (clearance `delta`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// `-delta < y <= delta`: no flange force.
    Clear,
    /// `y > delta`: `F = k0 (y - delta)`.
    Above,
    /// `y <= -delta`: `F = k0 (y + delta)`.
    Below,
}

impl Branch {
    /// The branch of `y` (m) with the clearance `delta` (m): [`Branch::of_signs`] of the
    /// switching functions `[y - delta, y + delta]` (`y = -delta` counts as `Below`,
    /// where both pieces give no force).
    pub fn of(y: f64, delta: f64) -> Self {
        Branch::of_signs([y - delta > 0.0, y + delta > 0.0])
    }

    /// The branch whose switching functions `[y - delta, y + delta]` have the signs
    /// `positive` (`g > 0`): `Above` if `y - delta > 0`, else `Below` unless
    /// `y + delta > 0`, else `Clear`.
    pub fn of_signs(positive: [bool; 2]) -> Self {
        match positive {
            [true, _] => Branch::Above,
            [false, false] => Branch::Below,
            [false, true] => Branch::Clear,
        }
    }

    /// The flange force (N) of this branch at `y` (m), stiffness `k0` (N/m), clearance
    /// `delta` (m): bitwise the dead-band law where `y` lies on the branch, its smooth
    /// continuation elsewhere.
    pub fn force(self, y: f64, k0: f64, delta: f64) -> f64 {
        match self {
            Branch::Clear => 0.0,
            Branch::Above => k0 * (y - delta),
            Branch::Below => k0 * (y + delta),
        }
    }
}

/// The contact of one wheel at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// Rolling radius, m.
    pub radius: f64,
    /// Semi-axis of the contact ellipse in the rolling direction, m (the centred ellipse
    /// for the simplified coefficients, NaN where it was not needed).
    pub a: f64,
    /// Lateral semi-axis, m (as `a`).
    pub b: f64,
    /// Longitudinal creep coefficient, N.
    pub f11: f64,
    /// Lateral creep coefficient, N.
    pub f22: f64,
    /// Lateral/spin creep coefficient, N m.
    pub f23: f64,
    /// Longitudinal creep force `U_i` after the creep law, N.
    pub u: f64,
    /// Lateral creep force `S_i` after the creep law, N.
    pub s: f64,
}

/// The contacts of the four wheels and the flange forces at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contacts {
    /// Wheels 1..4.
    pub wheels: [WheelContact; 4],
    /// The flange force on the front and the rear wheelset, N (positive for `y > 0`).
    pub flange: [f64; 2],
}

/// Where the creep coefficients of a wheel come from in the model.
#[derive(Debug, Clone)]
enum Source {
    /// Kalker's theory on the Hertz ellipse at the wheel's state.
    Kalker(Box<ContactModel>),
    /// The constants of eq 6, with the centred Hertz ellipse (for Polach's law).
    Simplified {
        creep: Creep,
        centred: Option<ContactPatch>,
    },
}

/// The nonlinear equations of motion of a contact law and a flange smoothing width.
#[derive(Debug, Clone)]
pub struct NonlinearModel {
    p: BogieParams,
    law: ContactLaw,
    flange_width: f64,
    source: Source,
    inv_m: [f64; 4],
    c0: Mat4,
    k_susp: Mat4,
}

/// Checks a flange smoothing width: finite and >= 0 (m).
pub fn check_flange_width(width: f64) -> Result<()> {
    if width.is_finite() && width >= 0.0 {
        Ok(())
    } else {
        Err(BogieError::argument(
            "flange_width",
            width,
            "finite and >= 0 (m; 0 for the exact dead band)",
        ))
    }
}

impl NonlinearModel {
    /// The model of `p` under the contact law `law`, with the flange law smoothed over
    /// `flange_width` (m, 0 for the exact dead band; no flange if `p.flange_stiffness` is 0).
    pub fn new(p: &BogieParams, law: ContactLaw, flange_width: f64) -> Result<Self> {
        p.validate()?;
        check_flange_width(flange_width)?;
        // The suspension part of eqs 1-4: the matrices of eqs 7-10 without creep.
        let no_creep = Creep {
            f11: 0.0,
            f22: 0.0,
            f23: 0.0,
        };
        let sys = model::system_matrices(p, &no_creep);
        let source = match law.coefficients {
            Coefficients::Kalker(h) => Source::Kalker(Box::new(contact_model(p, h)?)),
            Coefficients::Simplified => {
                // Polach's law needs the semi-axes: those of the centred Hertz ellipse.
                let centred = match law.creep_law {
                    CreepLaw::Polach(_) => {
                        Some(contact_model(p, HertzMethod::Exact)?.patch(p.r0, 0.0)?)
                    }
                    CreepLaw::Linear | CreepLaw::She => None,
                };
                Source::Simplified {
                    creep: Creep::simplified(p),
                    centred,
                }
            }
        };
        Ok(NonlinearModel {
            p: *p,
            law,
            flange_width,
            source,
            inv_m: [1.0 / p.m_f, 1.0 / p.m_r, 1.0 / p.I_f, 1.0 / p.I_r],
            c0: sys.c0,
            k_susp: sys.k,
        })
    }

    /// The paper's nonlinear model (section 4): Kalker's coefficients with the Hertz
    /// method `hertz`, the paper's creepages, linear forces, and the parameters' flange
    /// (exact dead band).
    pub fn kalker(p: &BogieParams, hertz: HertzMethod) -> Result<Self> {
        NonlinearModel::new(p, ContactLaw::kalker(hertz), 0.0)
    }

    /// The contact law of the model.
    pub fn law(&self) -> ContactLaw {
        self.law
    }

    /// The flange smoothing width, m.
    pub fn flange_width(&self) -> f64 {
        self.flange_width
    }

    /// The parameters of the model.
    pub fn params(&self) -> &BogieParams {
        &self.p
    }

    /// Whether the model has a flange with a kink to locate: `flange_stiffness > 0` and
    /// the exact dead band (`flange_width == 0`).
    pub fn has_kinks(&self) -> bool {
        self.p.flange_stiffness > 0.0 && self.flange_width == 0.0
    }

    /// Rolling radii of wheels 1..4 at the displacements `q` (m): eq 5's conicity terms
    /// with the creepage lever.
    pub fn wheel_radii(&self, q: &[f64]) -> [f64; 4] {
        let p = &self.p;
        let l = self.law.creepage.lever(p.l);
        let front = p.delta0 * (q[0] + 0.5 * l * q[2]);
        let rear = p.delta0 * (q[1] - 0.5 * l * q[3]);
        [p.r0 - front, p.r0 - rear, p.r0 + rear, p.r0 + front]
    }

    /// The switching functions of the exact dead band at `x`:
    /// `[y_f - delta, y_f + delta, y_r - delta, y_r + delta]` (m).
    pub fn switches(&self, x: &State) -> [f64; 4] {
        let c = self.p.flange_clearance;
        [x[0] - c, x[0] + c, x[1] - c, x[1] + c]
    }

    /// The branches of the front and rear wheelsets at `x`.
    pub fn branches(&self, x: &State) -> [Branch; 2] {
        let c = self.p.flange_clearance;
        [Branch::of(x[0], c), Branch::of(x[1], c)]
    }

    /// Creep coefficients and ellipse of the four wheels (`fast`: the tabulated Hertz
    /// coefficients of the equations of motion). `yaw` is `[psi_f, psi_r, psi_r, psi_f]`
    /// (rad), the yaw of each wheel's wheelset.
    fn wheels(&self, radius: &[f64; 4], yaw: [f64; 4], fast: bool) -> Result<[WheelContact; 4]> {
        let blank = WheelContact {
            radius: 0.0,
            a: f64::NAN,
            b: f64::NAN,
            f11: 0.0,
            f22: 0.0,
            f23: 0.0,
            u: 0.0,
            s: 0.0,
        };
        let mut out = [blank; 4];
        match &self.source {
            Source::Kalker(contact) => {
                range::check_radii(radius)?;
                // The two wheels of a wheelset share its cos(2 psi) (eq 14).
                let cos_f = (2.0 * yaw[0]).cos();
                let cos_r = (2.0 * yaw[1]).cos();
                let cos_2yaw = [cos_f, cos_r, cos_r, cos_f];
                let patches = contact.patches_on(radius, &yaw, &cos_2yaw, fast)?;
                for i in 0..4 {
                    let patch = patches[i];
                    out[i] = WheelContact {
                        radius: radius[i],
                        a: patch.a,
                        b: patch.b,
                        f11: patch.f11,
                        f22: patch.f22,
                        f23: patch.f23,
                        ..blank
                    };
                }
            }
            Source::Simplified { creep, centred } => {
                range::check_yaw(yaw[0])?;
                range::check_yaw(yaw[1])?;
                let (a, b) = centred.map_or((f64::NAN, f64::NAN), |c| (c.a, c.b));
                for i in 0..4 {
                    out[i] = WheelContact {
                        radius: radius[i],
                        a,
                        b,
                        f11: creep.f11,
                        f22: creep.f22,
                        f23: creep.f23,
                        ..blank
                    };
                }
            }
        }
        Ok(out)
    }

    fn contacts_with(&self, v: f64, x: &State, fast: bool) -> Result<[WheelContact; 4]> {
        let p = &self.p;
        let (yf, yr, pf, pr) = (x[0], x[1], x[2], x[3]);
        let (dyf, dyr, dpf, dpr) = (x[4], x[5], x[6], x[7]);
        let radius = self.wheel_radii(&[yf, yr, pf, pr]);
        let mut wheels = self.wheels(&radius, [pf, pr, pr, pf], fast)?;
        let (s, d0, r0) = (p.s, p.delta0, p.r0);
        let l = self.law.creepage.lever(p.l);
        // eq 5a-5d, with the lever l_c in the l terms
        let xi_x = [
            -s * dpf / (2.0 * v) - d0 * yf / r0 - l * d0 * pf / (2.0 * r0),
            -s * dpr / (2.0 * v) - d0 * yr / r0 + l * d0 * pr / (2.0 * r0),
            s * dpr / (2.0 * v) + d0 * yr / r0 - l * d0 * pr / (2.0 * r0),
            s * dpf / (2.0 * v) + d0 * yf / r0 + l * d0 * pf / (2.0 * r0),
        ];
        let lat_f = dyf / v + l * dpf / (2.0 * v) - pf;
        let lat_r = dyr / v - l * dpr / (2.0 * v) - pr;
        let xi_y = [lat_f, lat_r, lat_r, lat_f];
        let xi_s = [dpf / v, dpr / v, dpr / v, dpf / v];
        for i in 0..4 {
            let w = &mut wheels[i];
            let creep = WheelCreep {
                xi_x: xi_x[i],
                xi_y: xi_y[i],
                phi: xi_s[i],
                f11: w.f11,
                f22: w.f22,
                f23: w.f23,
                a: w.a,
                b: w.b,
                normal_load: p.Q,
                friction: p.friction,
            };
            [w.u, w.s] = creep_forces_of(self.law.creep_law, &creep);
        }
        Ok(wheels)
    }

    /// The flange forces (N) on the two wheelsets at `x`, on the branches `on` if given,
    /// else the smoothed or dead-band law of the model.
    fn flange(&self, x: &State, on: Option<[Branch; 2]>) -> [f64; 2] {
        let p = &self.p;
        let (k0, delta) = (p.flange_stiffness, p.flange_clearance);
        let at = |j: usize| match on {
            Some(b) => b[j].force(x[j], k0, delta),
            None => flange_force(x[j], k0, delta, self.flange_width).0,
        };
        [at(0), at(1)]
    }

    /// Contacts of the four wheels and the flange forces at speed `v` (m/s) and state `x`
    /// (exact Hertz solution, for reporting).
    pub fn contacts(&self, v: f64, x: &State) -> Result<Contacts> {
        check::speed("V", v)?;
        Ok(Contacts {
            wheels: self.contacts_with(v, x, false)?,
            flange: self.flange(x, None),
        })
    }

    /// The right-hand side `x' = f(V, x)` of eqs 1-4 at speed `v` (m/s, > 0; not checked).
    pub fn rhs(&self, v: f64, x: &State) -> Result<State> {
        self.rhs_with(v, x, None)
    }

    /// The right-hand side with the flange law held on the branches `on` (front, rear):
    /// the smooth piece an integrator follows over a step of the exact dead band. Equal
    /// to [`NonlinearModel::rhs`] where `x` lies on those branches and the width is 0.
    pub fn rhs_on(&self, v: f64, x: &State, on: [Branch; 2]) -> Result<State> {
        self.rhs_with(v, x, Some(on))
    }

    fn rhs_with(&self, v: f64, x: &State, on: Option<[Branch; 2]>) -> Result<State> {
        let c = self.contacts_with(v, x, true)?;
        let q = x.fixed_rows::<4>(0);
        let qd = x.fixed_rows::<4>(4);
        // The creep terms of eqs 1-4: S1 + S4, S2 + S3, -(s/2)(U1 - U4), -(s/2)(U2 - U3).
        let half_s = 0.5 * self.p.s;
        let creep = nalgebra::Vector4::new(
            c[0].s + c[3].s,
            c[1].s + c[2].s,
            -half_s * (c[0].u - c[3].u),
            -half_s * (c[1].u - c[2].u),
        );
        let mut force = -(self.c0 * qd) - self.k_susp * q - creep;
        if self.p.flange_stiffness > 0.0 {
            // The flange's restoring force in eqs 1 and 2: m y'' = ... - F(y).
            let flange = self.flange(x, on);
            force[0] -= flange[0];
            force[1] -= flange[1];
        }
        let mut out = State::zeros();
        for i in 0..4 {
            out[i] = x[4 + i];
            out[4 + i] = force[i] * self.inv_m[i];
        }
        Ok(out)
    }
}
