//! Floquet multipliers of a periodic orbit: the eigenvalues of its monodromy matrix.

use num_complex::Complex64;

use crate::eigen::eigenvalues8;
use crate::error::Result;
use crate::model::Mat8;

/// The multipliers of a monodromy matrix, split into the trivial one and the others.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Multipliers {
    /// The multiplier of the direction along the orbit: 1 for the exact flow (the one of
    /// the eight closest to 1).
    pub trivial: Complex64,
    /// The other seven, by decreasing modulus.
    pub others: [Complex64; 7],
}

impl Multipliers {
    /// The multipliers of the monodromy matrix `m`.
    pub fn of(m: &Mat8) -> Result<Self> {
        let values = eigenvalues8(m)?;
        let one = Complex64::new(1.0, 0.0);
        let t = (0..8)
            .min_by(|&a, &b| {
                (values[a] - one)
                    .norm()
                    .total_cmp(&(values[b] - one).norm())
            })
            .unwrap_or(0);
        let mut others = [Complex64::new(0.0, 0.0); 7];
        let mut k = 0;
        for (i, v) in values.iter().enumerate() {
            if i != t {
                others[k] = *v;
                k += 1;
            }
        }
        others.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
        Ok(Multipliers {
            trivial: values[t],
            others,
        })
    }

    /// The largest modulus of the nontrivial multipliers.
    pub fn largest(&self) -> f64 {
        self.others[0].norm()
    }

    /// Whether the orbit is (linearly) stable: every nontrivial multiplier inside the unit
    /// circle.
    pub fn stable(&self) -> bool {
        self.largest() < 1.0
    }

    /// The number of nontrivial multipliers outside the unit circle.
    pub fn unstable_count(&self) -> usize {
        self.others.iter().filter(|m| m.norm() > 1.0).count()
    }
}
