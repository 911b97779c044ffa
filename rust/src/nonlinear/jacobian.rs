//! The exact Jacobian of the nonlinear right-hand side: `J = df/dx` (8 x 8) and
//! `f_V = df/dV` (8) of [`NonlinearModel::rhs`] and [`NonlinearModel::rhs_on`], by
//! forward-mode dual numbers ([`DualN`]) through the same steps as the `f64` code.
//!
//! `f` is linear in the suspension terms (`-C0 q' - K q` of eqs 1-4) and in the flange's
//! held branch; the creep terms of each wheelset depend on its own `y, psi, y', psi'` and
//! on `V` only, so each wheelset's two wheels run once on a [`DualN`] of those five
//! directions: the rolling radii (eq 5's conicity terms), the contact ellipse (eqs 11, 12,
//! corrected 14) with the tabulated Hertz coefficients that the equations of motion use
//! (`HertzTable::mn_at_log`, its polynomial differentiated by
//! `HertzTable::mn_slopes_at_log`; Shabana's fit by [`mn_shabana_of`]), Kalker's spline
//! as `KalkerAtNu::coefficients_at_log` evaluates it (`KalkerAtNu::slopes_at_log`),
//! the creepages of eq 5 (either reading, `V` in the `1/V` terms) and the creep law
//! ([`creep_forces_of`]). The values carried are bitwise those of the `f64` right-hand side
//! (tested), so the derivatives are those of the function it computes, to rounding.
//!
//! Where `f` has no derivative the one-sided or conventional value below is returned:
//! - the exact dead band (`flange_width = 0`, no branches held) at `|y| = delta`: the
//!   slope of the piece [`flange_force`] evaluates there (0, the clear side);
//! - Shen-Hedrick-Elkins at a zero resultant linear force: the law is `C^1` there with the
//!   linear slope (its scale `F / F'` is 1 at 0), which is returned (the generic code's
//!   early return of zero forces would give 0);
//! - Polach at zero creepage (`s_C = 0`): homogeneous of degree 1 but not linear, so not
//!   differentiable; returned are its partial derivatives along the creepage axes,
//!   `(k_A + k_S)/2 f11`, `(k_A + k_S)/2 f22` and `f23` (those of the linear analyses,
//!   [`crate::contact::law::ContactLaw::linear_factor`]);
//! - the other branches of the laws (SHE's `u = 3`, Polach's choice of `s_yC`, `|.|`), the
//!   clamp of Kalker's table at `a/b = 0.1, 10` and a circular contact (`K4 = 0`, a kink of
//!   `K4`, whose slope is taken as 0 there): the side the generic code takes.

use crate::contact::creep_law::{creep_forces_of, linear, she, CreepLaw, WheelCreep};
use crate::contact::flange::flange_force;
use crate::contact::hertz::{self, mn_shabana_of, HertzMethod, HertzTable};
use crate::contact::kalker::KalkerAtNu;
use crate::contact::ContactModel;
use crate::dual::{Dual, DualN, Real};
use crate::error::Result;
use crate::integrate::State;
use crate::model::Mat8;

use super::{range, Branch, NonlinearModel, Source};

/// A scalar with the derivatives along one wheelset's `[y, psi, y', psi', V]`.
type D5 = DualN<5>;

/// The state components of wheelset `j` (0 front, 1 rear): `y, psi, y', psi'`.
fn components(j: usize) -> [usize; 4] {
    [j, 2 + j, 4 + j, 6 + j]
}

/// The Jacobian `J = df/dx` and `f_V = df/dV` of the right-hand side `f(V, x)` of
/// [`NonlinearModel::rhs`] (`on = None`) or [`NonlinearModel::rhs_on`] (`on = Some`), at
/// speed `v` (m/s, > 0; not checked) and state `x`: the exact derivatives of the function
/// those compute in `f64` (module docs; where it has none, the values listed there). The
/// upper half of `J` is `[0, I]`, that of `f_V` is 0. Refused where the right-hand side
/// is, with its error.
pub fn jacobian(
    model: &NonlinearModel,
    v: f64,
    x: &State,
    on: Option<[Branch; 2]>,
) -> Result<(Mat8, State)> {
    let creep = match creep_terms(model, v, x) {
        Ok(c) => c,
        // The right-hand side's own error (the order of its checks), which it reports.
        Err(e) => return Err(model.rhs_with(v, x, on).err().unwrap_or(e)),
    };
    let mut j = Mat8::zeros();
    let mut fv = State::zeros();
    for i in 0..4 {
        j[(i, 4 + i)] = 1.0;
    }
    for i in 0..4 {
        // Row i of eqs 1-4 (lateral front, rear, yaw front, rear) is wheelset i % 2's.
        let own = components(i % 2);
        let inv_m = model.inv_m[i];
        for c in 0..8 {
            let susp = if c < 4 {
                model.k_susp[(i, c)]
            } else {
                model.c0[(i, c - 4)]
            };
            let d_creep = own
                .iter()
                .position(|&k| k == c)
                .map_or(0.0, |k| creep[i].du[k]);
            j[(4 + i, c)] = -(susp + d_creep) * inv_m;
        }
        fv[4 + i] = -creep[i].du[4] * inv_m;
    }
    let p = &model.p;
    if p.flange_stiffness > 0.0 {
        let (k0, delta) = (p.flange_stiffness, p.flange_clearance);
        for w in 0..2 {
            let slope = match on {
                Some(b) => match b[w] {
                    Branch::Clear => 0.0,
                    Branch::Above | Branch::Below => k0,
                },
                None => flange_force(x[w], k0, delta, model.flange_width).1,
            };
            j[(4 + w, w)] -= slope * model.inv_m[w];
        }
    }
    Ok((j, fv))
}

impl NonlinearModel {
    /// The exact Jacobian `(df/dx, df/dV)` of [`NonlinearModel::rhs`] (`on = None`) or
    /// [`NonlinearModel::rhs_on`] (`on = Some`) at speed `v` (m/s) and state `x`: see
    /// [`jacobian`].
    pub fn jacobian(&self, v: f64, x: &State, on: Option<[Branch; 2]>) -> Result<(Mat8, State)> {
        jacobian(self, v, x, on)
    }
}

/// The creep terms of eqs 1-4, `[S1 + S4, S2 + S3, -(s/2)(U1 - U4), -(s/2)(U2 - U3)]`
/// (N, N, N m, N m), each with its derivatives along its own wheelset's
/// `[y, psi, y', psi', V]` (entries 0, 2: the front's; 1, 3: the rear's). The values are
/// bitwise those of the right-hand side.
fn creep_terms(model: &NonlinearModel, v: f64, x: &State) -> Result<[D5; 4]> {
    let mut out = [D5::constant(0.0); 4];
    let half_s = 0.5 * model.p.s;
    for w in 0..2 {
        let [u_a, s_a, u_b, s_b] = wheelset(model, v, x, w)?;
        out[w] = s_a + s_b;
        out[2 + w] = D5::constant(-half_s) * (u_a - u_b);
    }
    Ok(out)
}

/// The creep forces `[U_a, S_a, U_b, S_b]` (N) of wheelset `w`'s two wheels (front: wheels
/// 1 and 4; rear: 2 and 3), with their derivatives along `[y, psi, y', psi', V]`.
fn wheelset(model: &NonlinearModel, v: f64, x: &State, w: usize) -> Result<[D5; 4]> {
    let p = &model.p;
    let k = components(w);
    let [y, psi, dy, dpsi] = std::array::from_fn(|i| D5::var(x[k[i]], i));
    let v = D5::var(v, 4);
    let c = D5::constant;
    let (s, d0, r0) = (p.s, p.delta0, p.r0);
    let l = model.law.creepage.lever(p.l);
    let front = w == 0;
    // The rolling radii (NonlinearModel::wheel_radii): r0 -+ delta0 (y +- l psi / 2).
    let lever = if front {
        c(d0) * (y + c(0.5 * l) * psi)
    } else {
        c(d0) * (y - c(0.5 * l) * psi)
    };
    let radius = [c(r0) - lever, c(r0) + lever];
    // eq 5a-5d with the lever l_c (wheel a: 1 or 2, b: 4 or 3), as the right-hand side
    // writes them.
    let two_v = c(2.0) * v;
    let (xi_a, xi_b, lat) = if front {
        (
            c(-s) * dpsi / two_v - c(d0) * y / c(r0) - c(l * d0) * psi / c(2.0 * r0),
            c(s) * dpsi / two_v + c(d0) * y / c(r0) + c(l * d0) * psi / c(2.0 * r0),
            dy / v + c(l) * dpsi / two_v - psi,
        )
    } else {
        (
            c(-s) * dpsi / two_v - c(d0) * y / c(r0) + c(l * d0) * psi / c(2.0 * r0),
            c(s) * dpsi / two_v + c(d0) * y / c(r0) - c(l * d0) * psi / c(2.0 * r0),
            dy / v - c(l) * dpsi / two_v - psi,
        )
    };
    let spin = dpsi / v;
    let coef = match &model.source {
        Source::Kalker(contact) => {
            range::check_radii(&[radius[0].re, radius[0].re, radius[1].re, radius[1].re])?;
            if !crate::contact::yaw_in_range(psi.re) {
                range::check_yaw(psi.re)?;
            }
            [
                patch(contact, radius[0], psi)?,
                patch(contact, radius[1], psi)?,
            ]
        }
        Source::Simplified { creep, centred } => {
            range::check_yaw(psi.re)?;
            let (a, b) = centred.map_or((f64::NAN, f64::NAN), |p| (p.a, p.b));
            [[creep.f11, creep.f22, creep.f23, a, b].map(c); 2]
        }
    };
    let mut out = [c(0.0); 4];
    for (i, xi_x) in [xi_a, xi_b].into_iter().enumerate() {
        let [f11, f22, f23, a, b] = coef[i];
        let wheel = WheelCreep {
            xi_x,
            xi_y: lat,
            phi: spin,
            f11,
            f22,
            f23,
            a,
            b,
            normal_load: c(p.Q),
            friction: c(p.friction),
        };
        [out[2 * i], out[2 * i + 1]] = forces(model.law.creep_law, &wheel);
    }
    Ok(out)
}

/// `[f11, f22, f23, a, b]` of the contact at the rolling radius `radius` (m) and the yaw
/// `psi` (rad) with their derivatives: the steps of [`ContactModel::patches_on`] with the
/// tabulated Hertz coefficients.
fn patch(contact: &ContactModel, radius: D5, psi: D5) -> Result<[D5; 5]> {
    let (rail_curvature, g, load_term, method, kalker) = contact.constants();
    let c = D5::constant;
    // cos(2 psi), the wheelset's shared cosine (eq 14).
    let twice = c(2.0) * psi;
    let cos_2yaw = twice.lift(twice.re.cos(), || -twice.re.sin());
    // Eqs 12 and 14 (ContactModel::curvatures).
    let aw = c(1.0) / radius;
    let ar = c(rail_curvature);
    let k3 = c(0.5) * (aw + ar);
    let k4_sq = aw * aw + ar * ar - c(2.0) * aw * ar * cos_2yaw;
    let k4 = c(0.5) * if k4_sq.re > 0.0 { k4_sq } else { c(0.0) }.sqrt();
    let ratio = (k3 + k4) / (k3 - k4);
    let ratio = if ratio.re > 1.0 { ratio } else { c(1.0) };
    hertz::check_ratio(ratio.re)?;
    let (m, n) = match method {
        HertzMethod::Exact => {
            let s = ratio.ln();
            let table = HertzTable::get();
            let (m, n) = table.mn_at_log(ratio.re, s.re)?;
            let (dm, dn) = table.mn_slopes_at_log(ratio.re, s.re)?;
            (s.lift(m, || dm), s.lift(n, || dn))
        }
        HertzMethod::Shabana => {
            let (m, n) = hertz::mn(method, ratio.re)?;
            let (dm, dn) = mn_shabana_of(Dual::var(ratio.re));
            (ratio.lift(m, || dm.du), ratio.lift(n, || dn.du))
        }
    };
    let cc = (c(load_term) / (c(4.0) * k3)).cbrt(); // eq 11
    let (a, b) = if 1.0 / radius.re <= rail_curvature {
        (m * cc, n * cc)
    } else {
        (n * cc, m * cc)
    };
    let [c11, c22, c23] = kalker_coefficients(kalker, (a / b).ln());
    let ab = a * b;
    let gab = c(g) * ab;
    Ok([gab * c11, gab * c22, gab * ab.sqrt() * c23, a, b])
}

/// Kalker's `(C11, C22, C23)` at `ln(a/b)` with their derivatives.
fn kalker_coefficients(kalker: &KalkerAtNu, ln_a_over_b: D5) -> [D5; 3] {
    let values = kalker.coefficients_at_log(ln_a_over_b.re);
    let slopes = kalker.slopes_at_log(ln_a_over_b.re);
    std::array::from_fn(|i| ln_a_over_b.lift(values[i], || slopes[i]))
}

/// The creep forces `[Fx, Fy]` of one wheel under `law` ([`creep_forces_of`]), with the
/// derivative at zero creepage of the module docs: the linear slope for SHE, the partial
/// derivatives along the creepage axes for Polach.
fn forces<T: Real>(law: CreepLaw, w: &WheelCreep<T>) -> [T; 2] {
    let mu_n = (w.friction * w.normal_load).value();
    match law {
        CreepLaw::She => {
            let [fx, fy] = linear(w);
            // she's resultant hypot(fx, fy) is 0: F = F' there, to first order.
            if mu_n != 0.0 && (fx * fx + fy * fy).value() == 0.0 {
                [fx, fy]
            } else {
                she(fx, fy, w.normal_load, w.friction)
            }
        }
        CreepLaw::Polach(o) => {
            // Polach's s_C = hypot(xi_x, s_yC) is 0 only where xi_x = xi_y = phi a = 0
            // (to the squares' underflow).
            let (xx, xy, spin) = (w.xi_x.value(), w.xi_y.value(), (w.phi * w.a).value());
            let s_yc = if (xy + spin).abs() > xy.abs() {
                xy + spin
            } else {
                xy
            };
            if mu_n != 0.0 && xx * xx + s_yc * s_yc == 0.0 {
                let factor = T::from(0.5 * (o.k_a + o.k_s));
                [
                    factor * w.f11 * w.xi_x,
                    factor * w.f22 * w.xi_y + w.f23 * w.phi,
                ]
            } else {
                creep_forces_of(law, w)
            }
        }
        CreepLaw::Linear => creep_forces_of(law, w),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::creep_law::PolachOptions;
    use crate::contact::law::{contact_model, state_matrices_for, Coefficients, ContactLaw};
    use crate::model::{self, Creep, Creepage};
    use crate::params::testing::uniform;
    use crate::params::BogieParams;
    use crate::rounding::{gamma, EPS};

    /// The flange stiffness and clearance of a bogie that meets its flanges (N/m, m).
    const K0: f64 = 1.46e7;

    fn params() -> BogieParams {
        BogieParams {
            flange_stiffness: K0,
            ..BogieParams::default()
        }
    }

    fn laws() -> Vec<ContactLaw> {
        let mut out = Vec::new();
        for coefficients in [
            Coefficients::Kalker(HertzMethod::Exact),
            Coefficients::Kalker(HertzMethod::Shabana),
            Coefficients::Simplified,
        ] {
            for creepage in [Creepage::Paper, Creepage::Classical] {
                for creep_law in [
                    CreepLaw::Linear,
                    CreepLaw::She,
                    CreepLaw::Polach(PolachOptions::default()),
                    CreepLaw::Polach(PolachOptions::new(0.6, 0.3).unwrap()),
                ] {
                    out.push(ContactLaw {
                        coefficients,
                        creepage,
                        creep_law,
                    });
                }
            }
        }
        out
    }

    /// A state of a hunting motion: `|y| < 12 mm`, `|psi| < 5 mrad`, velocities of those
    /// amplitudes at the kinematic frequency of a speed `v` (m/s) (wavelength about 20 m).
    fn state(unif: &mut impl FnMut() -> f64, v: f64) -> State {
        let omega = 2.0 * std::f64::consts::PI * v / 20.0;
        let mut s = || 2.0 * unif() - 1.0;
        State::from_column_slice(&[
            12e-3 * s(),
            12e-3 * s(),
            5e-3 * s(),
            5e-3 * s(),
            12e-3 * omega * s(),
            12e-3 * omega * s(),
            5e-3 * omega * s(),
            5e-3 * omega * s(),
        ])
    }

    /// The magnitudes of the terms that rows 4..8 of the right-hand side sum (m/s^2,
    /// rad/s^2): suspension, the linear creep forces (each term of each creepage times its
    /// coefficient) plus the friction bound, the flange force.
    fn terms(m: &NonlinearModel, v: f64, x: &State) -> [f64; 4] {
        let p = &m.p;
        let c = m.contacts(v, x).unwrap();
        let l = m.law.creepage.lever(p.l);
        let mu_n = p.friction * p.Q;
        let mut out = [0.0; 4];
        for i in 0..4 {
            let w = i % 2;
            let [y, psi, dy, dpsi] = components(w).map(|k| x[k].abs());
            let xi_x = p.s * dpsi / (2.0 * v) + p.delta0 * y / p.r0 + l * p.delta0 * psi / p.r0;
            let xi_y = dy / v + l * dpsi / (2.0 * v) + psi;
            let wheels = if w == 0 { [0, 3] } else { [1, 2] };
            let creep: f64 = wheels
                .iter()
                .map(|&k| {
                    let wc = &c.wheels[k];
                    if i < 2 {
                        wc.f22.abs() * xi_y + wc.f23.abs() * dpsi / v + mu_n
                    } else {
                        0.5 * p.s * (wc.f11.abs() * xi_x + mu_n)
                    }
                })
                .sum();
            let susp: f64 = (0..4)
                .map(|k| (m.k_susp[(i, k)] * x[k]).abs() + (m.c0[(i, k)] * x[4 + k]).abs())
                .sum();
            let flange = if i < 2 { c.flange[i].abs() } else { 0.0 };
            out[i] = (susp + creep + flange) * m.inv_m[i];
        }
        out
    }

    /// Checks `jacobian` against central differences of the right-hand side at `x`, with
    /// the flange held on `on` or not. The tolerance is the differences' own error: the
    /// truncation (second order) estimated from the step 2h, twice `|D(2h) - D(h)|` (three
    /// times the asymptotic estimate `|D(2h) - D(h)| / 3`, for the next order and the
    /// C^1 joins of the tables), and the rounding of the values, each within `gamma(256)`
    /// (a bound on the operations of one wheel's chain) of its row's terms, over the step;
    /// plus the Jacobian's own rounding, `gamma(256)` of its entry and of the terms over
    /// the step's scale.
    fn check(m: &NonlinearModel, v: f64, x: &State, on: Option<[Branch; 2]>, what: &str) {
        let f = |v: f64, x: &State| match on {
            Some(b) => m.rhs_on(v, x, b).unwrap(),
            None => m.rhs(v, x).unwrap(),
        };
        let (j, fv) = jacobian(m, v, x, on).unwrap();
        let t = terms(m, v, x);
        let floors = [1e-3, 1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2, 1e-2];
        for col in 0..9 {
            let scale = if col < 8 {
                x[col].abs().max(floors[col])
            } else {
                v
            };
            let h = EPS.cbrt() * scale;
            let diff = |h: f64| {
                let (mut up, mut down) = (*x, *x);
                let (mut vu, mut vd) = (v, v);
                let width = if col < 8 {
                    up[col] += h;
                    down[col] -= h;
                    up[col] - down[col]
                } else {
                    vu += h;
                    vd -= h;
                    vu - vd
                };
                (f(vu, &up) - f(vd, &down)) / width
            };
            let (d1, d2) = (diff(h), diff(2.0 * h));
            for i in 4..8 {
                let exact = if col < 8 { j[(i, col)] } else { fv[i] };
                let susp = if col >= 8 {
                    0.0
                } else if col < 4 {
                    m.k_susp[(i - 4, col)]
                } else {
                    m.c0[(i - 4, col - 4)]
                };
                let noise = 3.0 * gamma(256) * t[i - 4] / h;
                let own =
                    gamma(256) * (exact.abs() + m.inv_m[i - 4] * susp.abs() + t[i - 4] / scale);
                let tol = 2.0 * (d2[i] - d1[i]).abs() + noise + own;
                assert!(
                    (exact - d1[i]).abs() <= tol,
                    "{what}: J[{i},{col}] = {exact:e}, differences {:e} (2h: {:e}), tol {tol:e}",
                    d1[i],
                    d2[i]
                );
            }
            if col < 8 {
                for i in 0..4 {
                    // dq/dt = q': exactly [0, I].
                    assert_eq!(j[(i, col)], if col == 4 + i { 1.0 } else { 0.0 });
                    assert_eq!(d1[i], j[(i, col)], "{what}: row {i}, column {col}");
                }
            }
        }
    }

    #[test]
    fn jacobian_is_the_derivative_of_the_right_hand_side() {
        let mut unif = uniform(11);
        let p = params();
        let delta = p.flange_clearance;
        for law in laws() {
            for width in [0.0, 1e-3] {
                let m = NonlinearModel::new(&p, law, width).unwrap();
                for k in 0..24 {
                    let v = 30.0 + 90.0 * unif();
                    let mut x = state(&mut unif, v);
                    if k % 4 == 0 {
                        // Into the flange (or its blend), on either side.
                        x[0] = (delta + 2e-3 * unif()) * if k % 8 == 0 { 1.0 } else { -1.0 };
                    }
                    let what = format!("{law:?}, width {width}, x = {x:?}, V = {v}");
                    check(&m, v, &x, None, &what);
                    if width == 0.0 {
                        // Held on its own branches and on others (the continuation of a
                        // piece beyond its kink).
                        check(&m, v, &x, Some(m.branches(&x)), &what);
                        check(&m, v, &x, Some([Branch::Above, Branch::Below]), &what);
                        check(&m, v, &x, Some([Branch::Clear, Branch::Above]), &what);
                    }
                }
            }
        }
    }

    #[test]
    fn values_carried_are_the_right_hand_sides_bitwise() {
        // The function differentiated is the one rhs computes: the creep terms' values,
        // put together as rhs does, give its result bit for bit.
        let mut unif = uniform(3);
        let p = params();
        for law in laws() {
            let m = NonlinearModel::new(&p, law, 1e-3).unwrap();
            for _ in 0..20 {
                let v = 30.0 + 90.0 * unif();
                let x = state(&mut unif, v);
                let c = creep_terms(&m, v, &x).unwrap();
                let creep = nalgebra::Vector4::from_fn(|i, _| c[i].re);
                let q = x.fixed_rows::<4>(0);
                let qd = x.fixed_rows::<4>(4);
                let mut force = -(m.c0 * qd) - m.k_susp * q - creep;
                let flange = m.flange(&x, None);
                force[0] -= flange[0];
                force[1] -= flange[1];
                let f = m.rhs(v, &x).unwrap();
                for i in 0..4 {
                    let value = force[i] * m.inv_m[i];
                    assert_eq!(value.to_bits(), f[4 + i].to_bits(), "{law:?} {x:?} {i}");
                }
            }
        }
    }

    #[test]
    fn jacobian_at_rest_is_the_linear_state_matrix() {
        // At x = 0 the creepages vanish: the derivative is the creep law's slope at zero
        // creepage times the coefficients at the centred position, the linear model. The
        // equations of motion take Hertz's m, n from the table: for the exact method the
        // comparison is with the linear model of the tabulated centred coefficients.
        for k0 in [0.0, K0] {
            let p = BogieParams {
                flange_stiffness: k0,
                ..BogieParams::default()
            };
            for law in laws() {
                let sm = match law.coefficients {
                    Coefficients::Kalker(HertzMethod::Exact) => {
                        let patch = contact_model(&p, HertzMethod::Exact)
                            .unwrap()
                            .patch_fast(p.r0, 0.0)
                            .unwrap();
                        let factor = law.linear_factor();
                        let creep = Creep {
                            f11: patch.f11 * factor,
                            f22: patch.f22 * factor,
                            f23: patch.f23,
                        };
                        model::state_matrices(&model::system_matrices_read(
                            &p,
                            &creep,
                            law.creepage,
                        ))
                    }
                    _ => state_matrices_for(&p, law).unwrap(),
                };
                for width in [0.0, 1e-3] {
                    let m = NonlinearModel::new(&p, law, width).unwrap();
                    for v in [30.0, 59.0, 120.0] {
                        let a = sm.at(v);
                        for on in [None, Some([Branch::Clear; 2])] {
                            let (j, fv) = jacobian(&m, v, &State::zeros(), on).unwrap();
                            for i in 0..8 {
                                for c in 0..8 {
                                    // Rounding: a few dozen operations on each side, of
                                    // the entry and of the suspension term it holds.
                                    let susp = if i < 4 {
                                        0.0
                                    } else if c < 4 {
                                        m.k_susp[(i - 4, c)].abs()
                                    } else {
                                        m.c0[(i - 4, c - 4)].abs()
                                    };
                                    let inv_m = if i < 4 { 0.0 } else { m.inv_m[i - 4] };
                                    let tol = gamma(64) * (a[(i, c)].abs() + 2.0 * inv_m * susp);
                                    assert!(
                                        (j[(i, c)] - a[(i, c)]).abs() <= tol,
                                        "{law:?} V {v}: J[{i},{c}] = {:e} vs A = {:e}",
                                        j[(i, c)],
                                        a[(i, c)]
                                    );
                                }
                            }
                            // No creepage, so nothing moves with the speed.
                            assert_eq!(fv, State::zeros(), "{law:?}");
                        }
                    }
                }
            }
        }
    }

    /// The central differences of `f` at `x` with the steps `h` and `2h` (over the
    /// widths the steps make in floating point).
    fn central(f: impl Fn(f64) -> f64, x: f64, h: f64) -> (f64, f64) {
        let d = |h: f64| (f(x + h) - f(x - h)) / ((x + h) - (x - h));
        (d(h), d(2.0 * h))
    }

    /// Whether `slope` is the derivative that the differences `(d1, d2)` of a function of
    /// size `size` with the step `h` estimate: within their truncation (twice
    /// `|D(2h) - D(h)|`, as in `check`) and the rounding of the values (`noise`, relative
    /// to `size`) over the step, plus the slope's own `gamma(32)`.
    fn agrees(slope: f64, (d1, d2): (f64, f64), size: f64, noise: f64, h: f64) -> bool {
        let tol = 2.0 * (d2 - d1).abs() + 3.0 * noise * size / h + gamma(32) * slope.abs();
        (slope - d1).abs() <= tol
    }

    #[test]
    fn table_slopes_are_the_derivatives_of_the_tables() {
        let mut unif = uniform(7);
        // Hertz's m, n in s = ln(B/A): near the circle, across the table and beyond its
        // end at ln 1e6 (there the exact solution, whose root search stops within 1e-15
        // of ln w, which moves ln m and ln n by less than that).
        let table = HertzTable::get();
        let end = 1e6_f64.ln();
        for i in 0..600 {
            let s = if i % 4 == 0 {
                1e-3 + 0.05 * unif()
            } else {
                15.0 * unif()
            };
            let h = EPS.cbrt() * s.max(0.1);
            if (s - end).abs() < 4.0 * h || s < 4.0 * h {
                continue; // the switch to the exact solution, a jump of the table's error
            }
            let (dm, dn) = table.mn_slopes_at_log(s.exp(), s).unwrap();
            let (m, n) = table.mn_at_log(s.exp(), s).unwrap();
            let noise = if s > end {
                gamma(64) + 2e-15
            } else {
                gamma(32)
            };
            let fm = central(|s| table.mn_at_log(s.exp(), s).unwrap().0, s, h);
            let fn_ = central(|s| table.mn_at_log(s.exp(), s).unwrap().1, s, h);
            assert!(agrees(dm, fm, m, noise, h), "m at s = {s}: {dm} vs {fm:?}");
            assert!(
                agrees(dn, fn_, n, noise, h),
                "n at s = {s}: {dn} vs {fn_:?}"
            );
        }
        // Kalker's spline in ln(a/b), inside the table and in its clamped ends.
        let kalker = crate::contact::kalker::KalkerTable::get()
            .at_nu(0.3)
            .unwrap();
        let (lo, hi) = (0.1_f64.ln(), 10_f64.ln());
        for _ in 0..600 {
            let x = 1.5 * (lo + (hi - lo) * unif());
            let h = EPS.cbrt();
            if (x - lo).abs() < 4.0 * h || (x - hi).abs() < 4.0 * h {
                continue; // the kinks of the clamp
            }
            let slopes = kalker.slopes_at_log(x);
            let values = kalker.coefficients_at_log(x);
            for c in 0..3 {
                let d = central(|x| kalker.coefficients_at_log(x)[c], x, h);
                let size = values[c].abs();
                assert!(agrees(slopes[c], d, size, gamma(32), h), "C{c} at {x}");
            }
            if x < lo || x > hi {
                assert_eq!(slopes, [0.0; 3]);
            }
        }
    }

    #[test]
    fn the_kinks_take_the_documented_side() {
        // The exact dead band at y = delta: the clear side's slope 0 unless a branch is
        // held, then the branch's.
        let p = params();
        let m = NonlinearModel::new(&p, ContactLaw::kalker(HertzMethod::Exact), 0.0).unwrap();
        let mut x = State::zeros();
        x[0] = p.flange_clearance;
        x[1] = -p.flange_clearance;
        let (free, _) = jacobian(&m, 60.0, &x, None).unwrap();
        let (clear, _) = jacobian(&m, 60.0, &x, Some([Branch::Clear; 2])).unwrap();
        let (held, _) = jacobian(&m, 60.0, &x, Some([Branch::Above, Branch::Below])).unwrap();
        assert_eq!(free, clear);
        for w in 0..2 {
            let jump = clear[(4 + w, w)] - held[(4 + w, w)];
            let expect = K0 * m.inv_m[w];
            assert!((jump - expect).abs() <= gamma(4) * (expect + clear[(4 + w, w)].abs()));
        }
    }

    #[test]
    fn a_refused_state_gives_the_right_hand_sides_error() {
        let p = params();
        for law in [
            ContactLaw::kalker(HertzMethod::Exact),
            ContactLaw::SIMPLIFIED,
        ] {
            let m = NonlinearModel::new(&p, law, 0.0).unwrap();
            let mut x = State::zeros();
            x[3] = 1.0; // a yaw beyond pi/4
            assert_eq!(
                jacobian(&m, 60.0, &x, None).unwrap_err(),
                m.rhs(60.0, &x).unwrap_err()
            );
            x[3] = 0.0;
            x[1] = 20.0; // a rolling radius below 0 (Kalker's coefficients need it)
            if let Coefficients::Kalker(_) = law.coefficients {
                assert_eq!(
                    jacobian(&m, 60.0, &x, None).unwrap_err(),
                    m.rhs(60.0, &x).unwrap_err()
                );
            }
            // A NaN displacement: an error of Kalker's radius check, a NaN of the
            // simplified model, either way as the right-hand side.
            x[1] = f64::NAN;
            assert_eq!(jacobian(&m, 60.0, &x, None).err(), m.rhs(60.0, &x).err());
        }
    }
}
