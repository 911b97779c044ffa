//! Meshes of periodic orbits: RK4 steps in scaled time spread over the period so that each
//! makes about the same local error.
//!
//! The local error of an RK4 step of length `h` is about `C h^5`, where `C` depends on the
//! solution's fifth derivatives there. With the errors `e_k` of the steps of a mesh (each
//! pair of steps against one double step from the orbit's states,
//! [`crate::orbit::flow::Flow::local_errors`]) the density
//! `c_k = e_k^(1/5) / h_k` estimates `C^(1/5)`; a mesh with the steps `h` where
//! `h c = local_tol^(1/5)` makes each step's error about `local_tol`. Its number of steps
//! is `I / local_tol^(1/5)` with `I` the integral of `c` over the period, clamped to
//! `[min_steps, max_steps]`. With several shooting segments each keeps its span and gets
//! the same number of steps, those its segment of largest `I` needs. The density is
//! kept above a tenth of its mean, so that no part of the orbit is left with few steps
//! where the estimate happened to be small.
//!
//! Where the creep law makes the right-hand side only once differentiable (SHE's force
//! at a small resultant creepage bends with a curvature that grows as the creepage goes to
//! zero), equal steps leave the orbit's derivatives (the monodromy matrix) inaccurate
//! although its states are accurate; the adapted mesh puts the steps there.

use crate::error::{BogieError, Result};

/// Options of the mesh adaptation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// The fewest steps per period.
    pub min_steps: usize,
    /// The most steps per period.
    pub max_steps: usize,
    /// The local error aimed at per step (each state component relative to the orbit's
    /// size).
    pub local_tol: f64,
}

impl MeshOptions {
    /// Checks the options.
    pub fn check(&self) -> Result<()> {
        if self.min_steps < 16 || self.max_steps > 1 << 20 || self.min_steps > self.max_steps {
            return Err(BogieError::argument(
                "max_steps",
                self.max_steps,
                &format!(
                    "an integer in {}..=1048576 (at least steps = {}, which must be >= 16)",
                    self.min_steps.max(16),
                    self.min_steps
                ),
            ));
        }
        if !(self.local_tol.is_finite() && self.local_tol > 0.0 && self.local_tol < 1e-3) {
            return Err(BogieError::argument(
                "local_tol",
                self.local_tol,
                "finite, in (0, 1e-3)",
            ));
        }
        Ok(())
    }
}

/// The mesh (steps in scaled time, summing to the same total as `mesh`) that spreads the
/// local errors `errors` of the steps of `mesh` evenly (module docs), cut into `segments`
/// segments of equal numbers of steps (`mesh.len()` is a multiple of `segments`) that keep
/// their spans: the segments' ends stay where they are, and with them the multiple
/// shooting's start states. Each segment gets the steps its worst segment needs.
pub fn equidistribute(
    mesh: &[f64],
    errors: &[f64],
    opts: &MeshOptions,
    segments: usize,
) -> Vec<f64> {
    let total: f64 = mesh.iter().sum();
    let density: Vec<f64> = mesh
        .iter()
        .zip(errors)
        .map(|(h, e)| e.max(0.0).powf(0.2) / h)
        .collect();
    let integral: f64 = density.iter().zip(mesh).map(|(c, h)| c * h).sum();
    let floor = 0.1 * integral / total;
    let density: Vec<f64> = density.iter().map(|c| c.max(floor)).collect();
    let per = mesh.len() / segments;
    let parts: Vec<(&[f64], &[f64])> = (0..segments)
        .map(|j| {
            (
                &mesh[j * per..(j + 1) * per],
                &density[j * per..(j + 1) * per],
            )
        })
        .collect();
    let worst = parts
        .iter()
        .map(|(h, c)| c.iter().zip(*h).map(|(c, h)| c * h).sum::<f64>())
        .fold(0.0_f64, f64::max);
    let wanted = if worst.is_finite() && worst > 0.0 {
        (worst / opts.local_tol.powf(0.2)).ceil()
    } else {
        (opts.min_steps / segments) as f64
    };
    let n = (wanted as usize).clamp(
        opts.min_steps.div_ceil(segments),
        (opts.max_steps / segments).max(1),
    );
    let mut out = Vec::with_capacity(n * segments);
    for (h, c) in parts {
        out.extend(place(h, c, n));
    }
    out
}

/// `n` steps over the span of the steps `mesh`, each with the same integral of the
/// piecewise-constant density `density` (per step of `mesh`): the inverse of its cumulative
/// integral at `n` equal parts.
fn place(mesh: &[f64], density: &[f64], n: usize) -> Vec<f64> {
    let total: f64 = mesh.iter().sum();
    let integral: f64 = density.iter().zip(mesh).map(|(c, h)| c * h).sum();
    let piece = integral / n as f64;
    let mut out = Vec::with_capacity(n);
    let (mut k, mut below, mut start) = (0usize, 0.0_f64, 0.0_f64);
    let mut last = 0.0_f64;
    for i in 1..n {
        let target = piece * i as f64;
        while k + 1 < mesh.len() && below + density[k] * mesh[k] < target {
            below += density[k] * mesh[k];
            start += mesh[k];
            k += 1;
        }
        let at = (start + (target - below) / density[k]).min(start + mesh[k]);
        out.push(at - last);
        last = at;
    }
    out.push(total - last);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mesh options of the tests: 16 to 4096 steps, local errors of 1e-12.
    fn options() -> MeshOptions {
        MeshOptions {
            min_steps: 16,
            max_steps: 4096,
            local_tol: 1e-12,
        }
    }

    /// Equal errors keep the mesh's shape; errors concentrated on one step put more steps
    /// there; the total span and the count rules hold.
    #[test]
    fn steps_go_where_the_errors_are() {
        let (opts, mesh) = (options(), vec![1.0 / 32.0; 32]);
        let flat = equidistribute(&mesh, &[1e-12; 32], &opts, 4);
        assert_eq!(flat.len() % 4, 0);
        let sum: f64 = flat.iter().sum();
        assert!((sum - 1.0).abs() <= 64.0 * f64::EPSILON);
        let spread = flat
            .iter()
            .fold(0.0_f64, |a, h| a.max((h * flat.len() as f64 - 1.0).abs()));
        assert!(spread <= 1e-9, "{spread}");
        // Error 1e5 times larger on step 10: its density is 10 times larger.
        let mut errors = vec![1e-12; 32];
        errors[10] = 1e-7;
        let fine = equidistribute(&mesh, &errors, &opts, 1);
        let inside = fine
            .iter()
            .scan(0.0, |t, h| {
                *t += h;
                Some(*t)
            })
            .filter(|&t| t > 10.0 / 32.0 && t <= 11.0 / 32.0)
            .count();
        let outside_step = fine[0];
        assert!(inside >= 8, "{inside} steps in the interval");
        assert!(outside_step > 5.0 * (1.0 / 32.0) / inside as f64);
        let sum: f64 = fine.iter().sum();
        assert!((sum - 1.0).abs() <= 4.0 * fine.len() as f64 * f64::EPSILON);
    }

    /// With segments, errors concentrated in one segment refine it and leave the others'
    /// spans (the segments' ends) where they were, with as many steps each.
    #[test]
    fn segments_keep_their_spans() {
        let (opts, mesh) = (options(), vec![1.0 / 32.0; 32]);
        let mut errors = vec![1e-12; 32];
        errors[3] = 1e-7;
        let out = equidistribute(&mesh, &errors, &opts, 4);
        let per = out.len() / 4;
        assert_eq!(out.len(), 4 * per);
        assert!(per > 8, "{per} steps a segment");
        for j in 0..4 {
            let span: f64 = out[j * per..(j + 1) * per].iter().sum();
            assert!(
                (span - 0.25).abs() <= 4.0 * per as f64 * f64::EPSILON,
                "{j}: {span}"
            );
        }
        // The refined step lies in segment 0: its smallest step is smaller than the others'.
        let smallest = |j: usize| {
            out[j * per..(j + 1) * per]
                .iter()
                .copied()
                .fold(1.0, f64::min)
        };
        assert!(smallest(0) < 0.5 * smallest(1));
    }
}
