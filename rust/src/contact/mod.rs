//! Wheel/rail contact of the paper's section 4: Hertz ellipse (eqs 11-14) and Kalker's
//! linear creep coefficients.
//!
//! Geometry (docs/model.md, "Contact geometry"): the wheel is a pure cone (transverse
//! curvature 0) with rolling radius `r_w`; the rail is straight (rolling curvature 0) with
//! transverse head radius `r'_r`; `phi` is the wheelset's yaw angle. Then eq 12 gives
//! `K3 = (1/r_w + 1/r'_r) / 2` and the corrected eq 14
//! `K4 = 1/2 sqrt(1/r_w^2 + 1/r'_r^2 - 2 cos(2 phi) / (r_w r'_r))`;
//! `A = K3 - K4 <= B = K3 + K4`. The semi-axis `m c` lies along the direction of the
//! smaller relative curvature: the rolling direction when `r_w >= r'_r` (the default).
//!
//! Creep forces in the sign convention of eqs 1-4: `U = f11 xi_x`,
//! `S = f22 xi_y + f23 xi_s` with `f11 = G a b C11`, `f22 = G a b C22`,
//! `f23 = G (a b)^(3/2) C23` (Kalker's form; the paper's `a b G C23` lacks the
//! `sqrt(a b)`), `G = E / (2 (1 + nu))`.

pub mod creep_law;
pub mod elliptic;
pub mod flange;
pub mod hertz;
pub mod kalker;
pub mod law;

use std::f64::consts::PI;

use crate::dual::Real;
use crate::error::{BogieError, Result};
pub use hertz::HertzMethod;
use hertz::HertzTable;
use kalker::{KalkerAtNu, KalkerTable};

/// The contact ellipse and creep coefficients of one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPatch {
    /// Semi-axis in the rolling direction, m.
    pub a: f64,
    /// Lateral semi-axis, m.
    pub b: f64,
    /// Hertz coefficient m (of the longer semi-axis), -.
    pub m: f64,
    /// Hertz coefficient n, -.
    pub n: f64,
    /// `acos(K4 / K3)`, rad (NaN from [`ContactModel::patch_fast`], which skips it).
    pub theta: f64,
    /// Kalker's C11, -.
    pub c11: f64,
    /// Kalker's C22, -.
    pub c22: f64,
    /// Kalker's C23, -.
    pub c23: f64,
    /// Longitudinal creep coefficient `G a b C11`, N.
    pub f11: f64,
    /// Lateral creep coefficient `G a b C22`, N.
    pub f22: f64,
    /// Lateral/spin creep coefficient `G (a b)^(3/2) C23`, N m.
    pub f23: f64,
}

fn check(name: &str, value: f64, ok: bool, allowed: &str) -> Result<()> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(BogieError::argument(name, value, allowed))
    }
}

/// Whether a wheelset yaw (rad) is within the small-angle range of the contact geometry:
/// finite and `|yaw| < pi/4`.
pub fn yaw_in_range(yaw: f64) -> bool {
    yaw.is_finite() && yaw.abs() < PI / 4.0
}

#[cold]
fn yaw_beyond_range(yaw: f64) -> BogieError {
    BogieError::NonFinite {
        what: format!(
            "the contact geometry: wheelset yaw {yaw} rad is beyond pi/4, outside the model's small-angle range (the response blew up)"
        ),
    }
}

/// Validated material and load data shared by all wheels.
#[derive(Debug, Clone)]
pub struct ContactModel {
    rail_curvature: f64,
    /// Shear modulus, Pa.
    g: f64,
    /// `3 pi Q (K1 + K2)` with `K1 + K2 = 2 (1 - nu^2) / (pi E)`: the numerator of eq 11
    /// (in that order of evaluation), m^2.
    load_term: f64,
    hertz: HertzMethod,
    kalker: KalkerAtNu,
}

impl ContactModel {
    /// Contact data for the load `q` (N), rail head radius (m), Young's modulus (Pa) and
    /// Poisson's ratio, with the given Hertz method.
    pub fn new(q: f64, rail_head_radius: f64, e: f64, nu: f64, hertz: HertzMethod) -> Result<Self> {
        check("Q", q, q > 0.0, "finite and > 0 (N)")?;
        check(
            "rail_head_radius",
            rail_head_radius,
            rail_head_radius > 0.0,
            "finite and > 0 (m)",
        )?;
        check("E", e, e > 0.0, "finite and > 0 (Pa)")?;
        check("nu", nu, (0.0..0.5).contains(&nu), "finite and in [0, 0.5)")?;
        let k12 = 2.0 * (1.0 - nu * nu) / (PI * e);
        Ok(ContactModel {
            rail_curvature: 1.0 / rail_head_radius,
            load_term: 3.0 * PI * q * k12,
            g: e / (2.0 * (1.0 + nu)),
            hertz,
            kalker: KalkerTable::get().at_nu(nu)?,
        })
    }

    /// The constants of [`ContactModel::patch_on`], for the derivatives of the patch:
    /// the rail head's curvature `1/r'_r` (1/m), the shear modulus `G` (Pa), eq 11's
    /// numerator `3 pi Q (K1 + K2)` (m^2), the Hertz method and Kalker's coefficients at
    /// the model's Poisson's ratio.
    pub(crate) fn constants(&self) -> (f64, f64, f64, HertzMethod, &KalkerAtNu) {
        let c = self;
        (c.rail_curvature, c.g, c.load_term, c.hertz, &c.kalker)
    }

    /// Curvature sums `(K3, K4)` of eqs 12 and 14 (corrected), 1/m, with `cos_2yaw` the
    /// cosine of twice the wheelset's yaw angle.
    fn curvatures(&self, wheel_radius: f64, cos_2yaw: f64) -> (f64, f64) {
        let aw = 1.0 / wheel_radius;
        let ar = self.rail_curvature;
        let k3 = 0.5 * (aw + ar); // eq 12
        let k4 = 0.5
            * (aw * aw + ar * ar - 2.0 * aw * ar * cos_2yaw)
                .max(0.0)
                .sqrt(); // eq 14
        (k3, k4)
    }

    fn patch_with(&self, wheel_radius: f64, yaw: f64, tabulated: bool) -> Result<ContactPatch> {
        self.patch_on(wheel_radius, yaw, (2.0 * yaw).cos(), tabulated)
    }

    /// The patch of [`ContactModel::patch`] (`tabulated` false) or
    /// [`ContactModel::patch_fast`] (true) with `cos_2yaw = cos(2 yaw)` given, so that the
    /// two wheels of a wheelset share it (bitwise the same patch).
    pub(crate) fn patch_on(
        &self,
        wheel_radius: f64,
        yaw: f64,
        cos_2yaw: f64,
        tabulated: bool,
    ) -> Result<ContactPatch> {
        check(
            "wheel_radius",
            wheel_radius,
            wheel_radius > 0.0,
            "finite and > 0 (m)",
        )?;
        if !yaw_in_range(yaw) {
            return Err(yaw_beyond_range(yaw));
        }
        let (k3, k4) = self.curvatures(wheel_radius, cos_2yaw);
        let ratio = ((k3 + k4) / (k3 - k4)).max(1.0);
        // The angle is reported only: the equations of motion (the tabulated form) skip it.
        let theta = if tabulated {
            f64::NAN
        } else {
            (k4 / k3).clamp(0.0, 1.0).acos()
        };
        let (m, n) = match (self.hertz, tabulated) {
            (HertzMethod::Exact, true) => HertzTable::get().mn(ratio)?,
            (method, _) => hertz::mn(method, ratio)?,
        };
        let c = (self.load_term / (4.0 * k3)).cbrt(); // eq 11
        let (a, b) = if 1.0 / wheel_radius <= self.rail_curvature {
            (m * c, n * c)
        } else {
            (n * c, m * c)
        };
        let [c11, c22, c23] = self.kalker.coefficients(a / b);
        let ab = a * b;
        Ok(ContactPatch {
            a,
            b,
            m,
            n,
            theta,
            c11,
            c22,
            c23,
            f11: self.g * ab * c11,
            f22: self.g * ab * c22,
            f23: self.g * ab * ab.sqrt() * c23,
        })
    }

    /// The patches of [`ContactModel::patch_on`] for four wheels, bitwise the same and
    /// with the same error (the first wheel's, in order): computed stage by stage across
    /// the wheels (curvatures, Hertz's m and n, eq 11, Kalker's coefficients), so that the
    /// four independent chains of divisions, roots and logarithms run side by side; any
    /// wheel that would be refused sends all four through [`ContactModel::patch_on`] one
    /// after the other, which reports the first refusal.
    pub(crate) fn patches_on(
        &self,
        wheel_radius: &[f64; 4],
        yaw: &[f64; 4],
        cos_2yaw: &[f64; 4],
        tabulated: bool,
    ) -> Result<[ContactPatch; 4]> {
        let one_by_one = || -> Result<[ContactPatch; 4]> {
            let mut out = [self.patch_on(wheel_radius[0], yaw[0], cos_2yaw[0], tabulated)?; 4];
            for i in 1..4 {
                out[i] = self.patch_on(wheel_radius[i], yaw[i], cos_2yaw[i], tabulated)?;
            }
            Ok(out)
        };
        // The checks of patch_on, all four at once.
        let valid = (0..4).all(|i| {
            let (r, y) = (wheel_radius[i], yaw[i]);
            r.is_finite() && r > 0.0 && yaw_in_range(y)
        });
        if !valid {
            return one_by_one();
        }
        let mut k3 = [0.0; 4];
        let mut k4 = [0.0; 4];
        let mut ratio = [0.0; 4];
        for i in 0..4 {
            (k3[i], k4[i]) = self.curvatures(wheel_radius[i], cos_2yaw[i]);
            ratio[i] = ((k3[i] + k4[i]) / (k3[i] - k4[i])).max(1.0);
        }
        let mut mn = [(0.0, 0.0); 4];
        if let (HertzMethod::Exact, true) = (self.hertz, tabulated) {
            // HertzTable::mn in two stages: the checks and logarithms, then the table.
            if ratio.iter().any(|&r| hertz::check_ratio(r).is_err()) {
                return one_by_one();
            }
            let log_ratio = ratio.map(f64::ln);
            let table = HertzTable::get();
            for i in 0..4 {
                match table.mn_at_log(ratio[i], log_ratio[i]) {
                    Ok(v) => mn[i] = v,
                    Err(_) => return one_by_one(),
                }
            }
        } else {
            for i in 0..4 {
                match hertz::mn(self.hertz, ratio[i]) {
                    Ok(v) => mn[i] = v,
                    Err(_) => return one_by_one(),
                }
            }
        }
        let mut c = [0.0; 4];
        for i in 0..4 {
            c[i] = (self.load_term / (4.0 * k3[i])).cbrt(); // eq 11
        }
        let mut ab = [(0.0, 0.0); 4];
        for i in 0..4 {
            let (m, n) = mn[i];
            ab[i] = if 1.0 / wheel_radius[i] <= self.rail_curvature {
                (m * c[i], n * c[i])
            } else {
                (n * c[i], m * c[i])
            };
        }
        let log_a_over_b = ab.map(|(a, b)| (a / b).ln());
        let coef = log_a_over_b.map(|x| self.kalker.coefficients_at_log(x));
        Ok(std::array::from_fn(|i| {
            let (a, b) = ab[i];
            let (m, n) = mn[i];
            let [c11, c22, c23] = coef[i];
            let ab = a * b;
            // The angle is reported only: the equations of motion (the tabulated form)
            // skip it.
            let theta = if tabulated {
                f64::NAN
            } else {
                (k4[i] / k3[i]).clamp(0.0, 1.0).acos()
            };
            ContactPatch {
                a,
                b,
                m,
                n,
                theta,
                c11,
                c22,
                c23,
                f11: self.g * ab * c11,
                f22: self.g * ab * c22,
                f23: self.g * ab * ab.sqrt() * c23,
            }
        }))
    }

    /// The contact patch of a wheel with rolling radius `wheel_radius` (m) on a wheelset
    /// yawed by `yaw` (rad), with the Hertz coefficients solved exactly.
    pub fn patch(&self, wheel_radius: f64, yaw: f64) -> Result<ContactPatch> {
        self.patch_with(wheel_radius, yaw, false)
    }

    /// As [`ContactModel::patch`] but with exact Hertz coefficients from [`HertzTable`]
    /// (relative error < 1e-12), and without the angle `theta` (NaN): the form used inside
    /// the equations of motion.
    pub fn patch_fast(&self, wheel_radius: f64, yaw: f64) -> Result<ContactPatch> {
        self.patch_with(wheel_radius, yaw, true)
    }
}

/// The creep coefficients `[f11, f22, f23]` (N, N, N m) of a wheel at the centred
/// position (rolling radius `r0`, no yaw) over any [`Real`] scalar: the same steps as
/// [`ContactModel::patch`] (eqs 11, 12, corrected 14, Hertz's m and n by `hertz`, Kalker's
/// table), written once for `f64` and dual numbers so that the derivatives with respect to
/// the load `q`, `r0`, the rail head radius, `e` and `nu` are exact. With `f64` the result
/// is bitwise that of `ContactModel::patch(r0, 0.0)`.
///
/// Refused where a derivative with respect to `r0` or the rail head radius is asked for
/// and does not exist: `r0` equal to the rail head radius (a circular contact, where the
/// ellipse's axes swap and `K4 = |1/r0 - 1/r'_r| / 2` has a kink). Without derivatives
/// (`f64`) the circle is computed, as [`ContactModel::patch`] does.
pub fn centred_creep_of<T: Real>(
    q: T,
    r0: T,
    rail_head_radius: T,
    e: T,
    nu: T,
    hertz: HertzMethod,
) -> Result<[T; 3]> {
    // Validation on the values, as ContactModel::new and patch do.
    let model = ContactModel::new(
        q.value(),
        rail_head_radius.value(),
        e.value(),
        nu.value(),
        hertz,
    )?;
    check(
        "wheel_radius",
        r0.value(),
        r0.value() > 0.0,
        "finite and > 0 (m)",
    )?;
    let c = |v: f64| T::from(v);
    let rail_curvature = c(1.0) / rail_head_radius;
    let k12 = c(2.0) * (c(1.0) - nu * nu) / (c(PI) * e);
    let g = e / (c(2.0) * (c(1.0) + nu));
    let aw = c(1.0) / r0;
    let ar = rail_curvature;
    let k3 = c(0.5) * (aw + ar); // eq 12
    let k4_sq = aw * aw + ar * ar - c(2.0) * aw * ar; // eq 14 at zero yaw (cos 0 = 1)
    let circular = k4_sq.value() <= 0.0;
    if circular && (r0.derivative() != 0.0 || rail_head_radius.derivative() != 0.0) {
        return Err(BogieError::argument(
            "r0",
            format!("{} = rail_head_radius", r0.value()),
            "different from rail_head_radius for a derivative of the contact (a circular contact is a kink of the Hertz solution)",
        ));
    }
    let k4 = if circular {
        c(0.0)
    } else {
        c(0.5) * k4_sq.sqrt()
    };
    let ratio = (k3 + k4) / (k3 - k4);
    let ratio = if ratio.value() < 1.0 { c(1.0) } else { ratio };
    let (m, n) = hertz::mn_of(hertz, ratio)?;
    let cc = (c(3.0 * PI) * q * k12 / (c(4.0) * k3)).cbrt(); // eq 11
    let (a, b) = if 1.0 / r0.value() <= model.rail_curvature {
        (m * cc, n * cc)
    } else {
        (n * cc, m * cc)
    };
    let [c11, c22, c23] = KalkerTable::get().coefficients_of(a / b, nu);
    let ab = a * b;
    Ok([g * ab * c11, g * ab * c22, g * ab * ab.sqrt() * c23])
}

/// The contact patch for one wheel: load `q` (N), wheel rolling radius and rail head
/// radius (m), Young's modulus `e` (Pa), Poisson's ratio `nu`, yaw angle (rad).
pub fn contact_patch(
    q: f64,
    wheel_radius: f64,
    rail_head_radius: f64,
    e: f64,
    nu: f64,
    yaw: f64,
    hertz: HertzMethod,
) -> Result<ContactPatch> {
    ContactModel::new(q, rail_head_radius, e, nu, hertz)?.patch(wheel_radius, yaw)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(p: &ContactPatch) -> [u64; 11] {
        [
            p.a, p.b, p.m, p.n, p.theta, p.c11, p.c22, p.c23, p.f11, p.f22, p.f23,
        ]
        .map(f64::to_bits)
    }

    #[test]
    fn four_patches_at_once_are_bitwise_the_wheel_by_wheel_ones() {
        for hertz in [HertzMethod::Exact, HertzMethod::Shabana] {
            // Wheels smaller and larger than the rail head radius (the axes swap), a
            // circular contact (r = rail head radius at zero yaw) and yaws of both signs.
            let model = ContactModel::new(6.0e4, 0.46, 2.1e11, 0.3, hertz).unwrap();
            let radii: [[f64; 4]; 2] = [[0.45, 0.46, 0.47, 0.9], [0.3, 0.2, 0.46, 0.46]];
            let yaws = [
                [0.0, 0.0, 0.0, 0.0],
                [0.01, -0.2, -0.2, 0.01],
                [0.7, 0.5, 0.5, 0.7],
            ];
            for (r, y) in radii.iter().flat_map(|r| yaws.iter().map(move |y| (r, y))) {
                let cos = y.map(|v: f64| (2.0 * v).cos());
                for tabulated in [false, true] {
                    let four = model.patches_on(r, y, &cos, tabulated).unwrap();
                    for i in 0..4 {
                        let one = model.patch_on(r[i], y[i], cos[i], tabulated).unwrap();
                        assert_eq!(bits(&four[i]), bits(&one), "{hertz:?} {r:?} {y:?} {i}");
                    }
                }
            }
            // A refusal: the first refused wheel's error, as one by one.
            let r = [0.45, 0.45, -1.0, 0.45];
            let y = [0.0, 0.9, 0.0, f64::NAN];
            let cos = y.map(|v: f64| (2.0 * v).cos());
            let four = model.patches_on(&r, &y, &cos, true).unwrap_err();
            let one = model.patch_on(r[1], y[1], cos[1], true).unwrap_err();
            assert_eq!(four, one);
            // (wheel 2's yaw, not wheel 3's radius, which a later check would name)
            assert_ne!(four, model.patch_on(r[2], y[2], cos[2], true).unwrap_err());
        }
    }
}
