//! The special points of a branch of periodic orbits: folds, the multipliers' crossings of
//! the unit circle, and where the orbit starts touching the flange.

use crate::orbit::Orbit;

/// What kind of special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpecialKind {
    /// The Hopf point the branch starts from (amplitude 0).
    Hopf,
    /// A fold (turning point in the speed) of the branch: a multiplier crosses +1 there.
    Fold,
    /// A real multiplier crosses -1.
    PeriodDoubling,
    /// A complex pair of multipliers crosses the unit circle (Neimark-Sacker).
    Torus,
    /// A real multiplier crosses +1 without a fold (a pitchfork of cycles: the motion stops
    /// being symmetric, `x(t + T/2) = -x(t)`).
    SymmetryBreaking,
    /// The largest lateral displacement of a wheelset passes the start of the flange
    /// force, `flange_clearance - flange_width / 2`.
    FlangeContact,
}

impl SpecialKind {
    /// The name used in results.
    pub fn name(self) -> &'static str {
        match self {
            SpecialKind::Hopf => "hopf",
            SpecialKind::Fold => "fold",
            SpecialKind::PeriodDoubling => "period_doubling",
            SpecialKind::Torus => "torus",
            SpecialKind::SymmetryBreaking => "symmetry_breaking",
            SpecialKind::FlangeContact => "flange_contact",
        }
    }
}

/// A special point of a diagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpecialPoint {
    /// The kind.
    pub kind: SpecialKind,
    /// Speed, m/s (interpolated between the diagram's points, or extrapolated to zero
    /// amplitude for a Hopf point).
    pub speed: f64,
    /// The index of the diagram point nearest to it.
    pub row: usize,
    /// The peak `|y_f|` there, m.
    pub amplitude: f64,
    /// The branch it lies on.
    pub branch: usize,
}

/// Folds of a branch: interior points where the speed turns, by more than `resolution`
/// (m/s) on both sides (a branch along which the speed is constant to the solver's
/// tolerance, as the neutral family of a linear model, turns at random). Each is located
/// at the vertex of the parabola `V(s)` through the point and its neighbours (`s`, the
/// cumulative arclength `arc`), with the amplitude interpolated there.
pub fn folds(
    orbits: &[Orbit],
    arc: &[f64],
    resolution: f64,
    first_row: usize,
    branch: usize,
) -> Vec<SpecialPoint> {
    let mut out = Vec::new();
    for k in 1..orbits.len().saturating_sub(1) {
        let (v0, v1, v2) = (orbits[k - 1].speed, orbits[k].speed, orbits[k + 1].speed);
        if (v1 - v0) * (v2 - v1) >= 0.0
            || (v1 - v0).abs() <= resolution
            || (v2 - v1).abs() <= resolution
        {
            continue;
        }
        let (s0, s1, s2) = (arc[k - 1], arc[k], arc[k + 1]);
        // The vertex of the parabola through the three points (divided differences).
        let d01 = (v1 - v0) / (s1 - s0);
        let d12 = (v2 - v1) / (s2 - s1);
        let c2 = (d12 - d01) / (s2 - s0);
        let (speed, s_star) = if c2 != 0.0 {
            let s_star = 0.5 * (s0 + s1) - d01 / (2.0 * c2);
            let s_star = s_star.clamp(s0, s2);
            (
                v0 + d01 * (s_star - s0) + c2 * (s_star - s0) * (s_star - s1),
                s_star,
            )
        } else {
            (v1, s1)
        };
        let amplitude = interpolate(arc, orbits, s_star, |o| o.peaks[0]);
        out.push(SpecialPoint {
            kind: SpecialKind::Fold,
            speed,
            row: first_row + k,
            amplitude,
            branch,
        });
    }
    out
}

fn interpolate(arc: &[f64], orbits: &[Orbit], s: f64, of: impl Fn(&Orbit) -> f64) -> f64 {
    for k in 1..orbits.len() {
        if s <= arc[k] || k + 1 == orbits.len() {
            let t = if arc[k] > arc[k - 1] {
                ((s - arc[k - 1]) / (arc[k] - arc[k - 1])).clamp(0.0, 1.0)
            } else {
                0.0
            };
            return of(&orbits[k - 1]) + t * (of(&orbits[k]) - of(&orbits[k - 1]));
        }
    }
    orbits.first().map_or(f64::NAN, of)
}

/// Crossings of the unit circle by the nontrivial multipliers between consecutive points
/// that are not folds (those are reported by [`folds`]): the kind from the crossing
/// multiplier (the one of the point with more multipliers outside that lies closest to the
/// circle), the speed interpolated linearly in `log |mu|`.
pub fn crossings(
    orbits: &[Orbit],
    fold_rows: &[usize],
    first_row: usize,
    branch: usize,
) -> Vec<SpecialPoint> {
    let mut out = Vec::new();
    for k in 1..orbits.len() {
        let (a, b) = (&orbits[k - 1], &orbits[k]);
        let (na, nb) = (
            a.multipliers.unstable_count(),
            b.multipliers.unstable_count(),
        );
        if na == nb {
            continue;
        }
        let near_fold = fold_rows
            .iter()
            .any(|&r| r + 1 >= first_row + k && r <= first_row + k);
        let outer = if nb > na { b } else { a };
        let mu = outer
            .multipliers
            .others
            .iter()
            .filter(|m| m.norm() > 1.0)
            .min_by(|x, y| x.norm().total_cmp(&y.norm()))
            .copied();
        let Some(mu) = mu else { continue };
        let real = mu.im.abs() <= 1e-6 * mu.norm();
        let kind = if !real {
            SpecialKind::Torus
        } else if mu.re < 0.0 {
            SpecialKind::PeriodDoubling
        } else if near_fold {
            continue;
        } else {
            SpecialKind::SymmetryBreaking
        };
        // The crossing multiplier's modulus at both ends: log |mu| is about linear in V.
        let inner = if nb > na { a } else { b };
        let m_in = inner
            .multipliers
            .others
            .iter()
            .map(|m| m.norm())
            .filter(|&r| r <= 1.0)
            .fold(0.0_f64, f64::max);
        let (l_out, l_in) = (mu.norm().ln(), m_in.max(f64::MIN_POSITIVE).ln());
        let t_out = if l_out - l_in > 0.0 {
            (0.0 - l_in) / (l_out - l_in)
        } else {
            0.5
        };
        let (v_in, v_out) = (inner.speed, outer.speed);
        let speed = v_in + t_out * (v_out - v_in);
        let (y_in, y_out) = (inner.peaks[0], outer.peaks[0]);
        out.push(SpecialPoint {
            kind,
            speed,
            row: first_row + if t_out < 0.5 && nb > na { k - 1 } else { k },
            amplitude: y_in + t_out * (y_out - y_in),
            branch,
        });
    }
    out
}

/// Where the largest lateral displacement of a wheelset (`y_f` or `y_r`) passes `threshold`
/// (m) between consecutive points, speed and amplitude interpolated linearly in it.
pub fn flange_contacts(
    orbits: &[Orbit],
    threshold: f64,
    first_row: usize,
    branch: usize,
) -> Vec<SpecialPoint> {
    let mut out = Vec::new();
    for k in 1..orbits.len() {
        for w in 0..2 {
            let (a, b) = (orbits[k - 1].peaks[w], orbits[k].peaks[w]);
            if (a - threshold) * (b - threshold) < 0.0 || (b == threshold && a != threshold) {
                let t = (threshold - a) / (b - a);
                let (o0, o1) = (&orbits[k - 1], &orbits[k]);
                out.push(SpecialPoint {
                    kind: SpecialKind::FlangeContact,
                    speed: o0.speed + t * (o1.speed - o0.speed),
                    row: first_row + if t < 0.5 { k - 1 } else { k },
                    amplitude: o0.peaks[0] + t * (o1.peaks[0] - o0.peaks[0]),
                    branch,
                });
            }
        }
    }
    out
}
