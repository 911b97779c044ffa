//! Forward-mode dual numbers `a + b eps` (`eps^2 = 0`) for exact first derivatives.
//!
//! Code written once over [`Real`] runs on `f64` (values) and on [`Dual`] (value and the
//! derivative along one direction): the model matrices of eqs 7-10, Carlson's elliptic
//! integrals and Kalker's spline are differentiated this way, so the sensitivities of
//! [`crate::sensitivity`] carry no finite-difference error.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic that the differentiated code uses; implemented for `f64` and [`Dual`].
pub trait Real:
    Copy
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + From<f64>
{
    /// The value (the real part of a dual number).
    fn value(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Cube root.
    fn cbrt(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Tangent.
    fn tan(self) -> Self;
    /// Arc tangent.
    fn atan(self) -> Self;
    /// `self^k` for a constant exponent `k`.
    fn powf(self, k: f64) -> Self;
    /// A function value `f(self)` given `f(self.value())` and `f'(self.value())` (the
    /// chain rule for functions computed outside this trait, e.g. by a root search);
    /// `slope` is evaluated only when a derivative is carried.
    fn lift(self, value: f64, slope: impl FnOnce() -> f64) -> Self;
    /// The derivative carried (0 for `f64`, which carries none).
    fn derivative(self) -> f64;
    /// `self h^2` for a constant `h`. The rounding follows the code each type has always
    /// served, so that both stay bitwise: `(self h) h` for `f64` (the linear model's
    /// Kalker spline, [`crate::contact::kalker::KalkerAtNu::coefficients`]) and
    /// `self (h h)` for [`Dual`] (the sensitivities).
    fn times_square(self, h: f64) -> Self;
}

impl Real for f64 {
    fn value(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn cbrt(self) -> Self {
        f64::cbrt(self)
    }
    fn ln(self) -> Self {
        f64::ln(self)
    }
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn tan(self) -> Self {
        f64::tan(self)
    }
    fn atan(self) -> Self {
        f64::atan(self)
    }
    fn powf(self, k: f64) -> Self {
        f64::powf(self, k)
    }
    fn lift(self, value: f64, _slope: impl FnOnce() -> f64) -> Self {
        value
    }
    fn derivative(self) -> f64 {
        0.0
    }
    fn times_square(self, h: f64) -> Self {
        self * h * h
    }
}

/// A dual number: value `re` and derivative `du` along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    /// Value.
    pub re: f64,
    /// Derivative.
    pub du: f64,
}

impl Dual {
    /// The independent variable `x` (derivative 1).
    pub fn var(x: f64) -> Self {
        Dual { re: x, du: 1.0 }
    }
    /// A constant (derivative 0).
    pub fn constant(x: f64) -> Self {
        Dual { re: x, du: 0.0 }
    }
}

impl From<f64> for Dual {
    fn from(x: f64) -> Self {
        Dual::constant(x)
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            re: self.re - o.re,
            du: self.du - o.du,
        }
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            re: self.re * o.re,
            du: self.du * o.re + self.re * o.du,
        }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let q = self.re / o.re;
        Dual {
            re: q,
            du: (self.du - q * o.du) / o.re,
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
}

impl Real for Dual {
    fn value(self) -> f64 {
        self.re
    }
    fn sqrt(self) -> Self {
        // A constant stays a constant, also at 0 where the slope is infinite (Carlson's
        // integrals take square roots of a constant 0 argument).
        let r = self.re.sqrt();
        Dual {
            re: r,
            du: if self.du == 0.0 {
                0.0
            } else {
                self.du / (2.0 * r)
            },
        }
    }
    fn cbrt(self) -> Self {
        let r = self.re.cbrt();
        Dual {
            re: r,
            du: if self.du == 0.0 {
                0.0
            } else {
                self.du / (3.0 * r * r)
            },
        }
    }
    fn ln(self) -> Self {
        Dual {
            re: self.re.ln(),
            du: self.du / self.re,
        }
    }
    fn exp(self) -> Self {
        let e = self.re.exp();
        Dual {
            re: e,
            du: self.du * e,
        }
    }
    fn sin(self) -> Self {
        Dual {
            re: self.re.sin(),
            du: self.du * self.re.cos(),
        }
    }
    fn tan(self) -> Self {
        let t = self.re.tan();
        Dual {
            re: t,
            du: self.du * (1.0 + t * t),
        }
    }
    fn atan(self) -> Self {
        Dual {
            re: self.re.atan(),
            du: self.du / (1.0 + self.re * self.re),
        }
    }
    fn powf(self, k: f64) -> Self {
        Dual {
            re: self.re.powf(k),
            du: if self.du == 0.0 {
                0.0
            } else {
                self.du * k * self.re.powf(k - 1.0)
            },
        }
    }
    fn lift(self, value: f64, slope: impl FnOnce() -> f64) -> Self {
        let du = if self.du == 0.0 {
            0.0
        } else {
            slope() * self.du
        };
        Dual { re: value, du }
    }
    fn derivative(self) -> f64 {
        self.du
    }
    fn times_square(self, h: f64) -> Self {
        self * Dual::constant(h * h)
    }
}

/// A dual number with `N` directions: value `re` and the derivatives `du` along `N`
/// independent directions at once (`eps_i eps_j = 0`), so that one evaluation gives a
/// whole Jacobian row block where [`Dual`] would take `N` passes.
///
/// Every operation computes the value exactly as `f64` does (so a generic function's value
/// is bitwise its `f64` result) and applies the chain rule to each direction.
/// [`Real::derivative`] returns the first direction's derivative; [`DualN::du`] holds all.
/// The special cases of [`Dual`] carry over per number: `sqrt`, `cbrt`, `powf` and `lift`
/// of a constant (all derivatives 0) stay constants, also where the slope is infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualN<const N: usize> {
    /// Value.
    pub re: f64,
    /// Derivatives along the `N` directions.
    pub du: [f64; N],
}

impl<const N: usize> DualN<N> {
    /// The independent variable `x` of direction `k` (derivative 1 along `k`, 0 along the
    /// others).
    pub fn var(x: f64, k: usize) -> Self {
        let mut du = [0.0; N];
        du[k] = 1.0;
        DualN { re: x, du }
    }
    /// A constant (all derivatives 0).
    pub fn constant(x: f64) -> Self {
        DualN {
            re: x,
            du: [0.0; N],
        }
    }
    /// Whether all derivatives are 0.
    pub fn is_constant(&self) -> bool {
        self.du.iter().all(|d| *d == 0.0)
    }
    /// The value `value` with the derivatives `slope * du` (the chain rule), or a
    /// constant if `self` is one.
    fn chain(self, value: f64, slope: impl FnOnce() -> f64) -> Self {
        if self.is_constant() {
            return DualN::constant(value);
        }
        let k = slope();
        DualN {
            re: value,
            du: self.du.map(|d| k * d),
        }
    }
}

impl<const N: usize> From<f64> for DualN<N> {
    fn from(x: f64) -> Self {
        DualN::constant(x)
    }
}

impl<const N: usize> Add for DualN<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        DualN {
            re: self.re + o.re,
            du: std::array::from_fn(|i| self.du[i] + o.du[i]),
        }
    }
}

impl<const N: usize> Sub for DualN<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        DualN {
            re: self.re - o.re,
            du: std::array::from_fn(|i| self.du[i] - o.du[i]),
        }
    }
}

// The chain rule of the operation mixes the others.
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Mul for DualN<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        DualN {
            re: self.re * o.re,
            du: std::array::from_fn(|i| self.du[i] * o.re + self.re * o.du[i]),
        }
    }
}

// The chain rule of the operation mixes the others.
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Div for DualN<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        DualN {
            re: q,
            du: std::array::from_fn(|i| (self.du[i] - q * o.du[i]) / o.re),
        }
    }
}

impl<const N: usize> Neg for DualN<N> {
    type Output = Self;
    fn neg(self) -> Self {
        DualN {
            re: -self.re,
            du: self.du.map(|d| -d),
        }
    }
}

impl<const N: usize> Real for DualN<N> {
    fn value(self) -> f64 {
        self.re
    }
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.chain(r, || 1.0 / (2.0 * r))
    }
    fn cbrt(self) -> Self {
        let r = self.re.cbrt();
        self.chain(r, || 1.0 / (3.0 * r * r))
    }
    fn ln(self) -> Self {
        DualN {
            re: self.re.ln(),
            du: self.du.map(|d| d / self.re),
        }
    }
    fn exp(self) -> Self {
        let e = self.re.exp();
        DualN {
            re: e,
            du: self.du.map(|d| d * e),
        }
    }
    fn sin(self) -> Self {
        let c = self.re.cos();
        DualN {
            re: self.re.sin(),
            du: self.du.map(|d| d * c),
        }
    }
    fn tan(self) -> Self {
        let t = self.re.tan();
        DualN {
            re: t,
            du: self.du.map(|d| d * (1.0 + t * t)),
        }
    }
    fn atan(self) -> Self {
        let s = 1.0 + self.re * self.re;
        DualN {
            re: self.re.atan(),
            du: self.du.map(|d| d / s),
        }
    }
    fn powf(self, k: f64) -> Self {
        let x = self.re;
        self.chain(x.powf(k), || k * x.powf(k - 1.0))
    }
    fn lift(self, value: f64, slope: impl FnOnce() -> f64) -> Self {
        self.chain(value, slope)
    }
    /// The derivative along the first direction (0 for `N = 0`).
    fn derivative(self) -> f64 {
        self.du.first().copied().unwrap_or(0.0)
    }
    /// `self (h h)`, as [`Dual`] rounds.
    fn times_square(self, h: f64) -> Self {
        self * DualN::constant(h * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rounding::gamma;

    fn g<T: Real>(x: T, y: T) -> T {
        let two = T::from(2.0);
        (x * x + two * y).sqrt() / y.cbrt() + (x / y).ln() * x.exp().sin() - y.tan().atan()
            + x.powf(1.7)
            - (x * y).lift((x * y).value().cos(), || -(x * y).value().sin())
    }

    #[test]
    fn dual_n_carries_each_direction_as_a_dual_does() {
        // The value is bitwise f64's; each direction's derivative is the one-direction
        // dual's, to the rounding of the same chain (its operations, relative to the
        // terms, bounded here by the derivative's magnitude times a few dozen roundings).
        for (x, y) in [(0.3, 0.7), (0.9, 1.3), (1.4, 0.2)] {
            let d = g(DualN::<3>::var(x, 0), DualN::<3>::var(y, 2));
            assert_eq!(d.re.to_bits(), g(x, y).to_bits());
            let dx = g(Dual::var(x), Dual::constant(y)).du;
            let dy = g(Dual::constant(x), Dual::var(y)).du;
            assert!(
                (d.du[0] - dx).abs() <= gamma(64) * dx.abs(),
                "{} vs {dx}",
                d.du[0]
            );
            assert_eq!(d.du[1], 0.0);
            assert!(
                (d.du[2] - dy).abs() <= gamma(64) * dy.abs(),
                "{} vs {dy}",
                d.du[2]
            );
            assert_eq!(d.derivative(), d.du[0]);
        }
        // Constants stay constants, also where the slope is infinite.
        let zero = DualN::<2>::constant(0.0);
        assert_eq!(zero.sqrt(), zero);
        assert_eq!(zero.cbrt(), zero);
        assert_eq!(zero.powf(0.5), zero);
        assert!(DualN::<2>::var(0.0, 1).sqrt().du[1].is_infinite());
    }
}
