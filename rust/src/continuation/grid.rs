//! Nonlinear stability maps: the nonlinear critical speed over a grid of parameter sets.
//!
//! At every point of a [`ParamGrid`] the linear critical speed `V_cr` comes first (the
//! Hopf pencil, [`crate::hopf::critical_speed`], bitwise the linear map's), then the
//! bifurcation diagram over `(lo V_cr, hi V_cr)` ([`bifurcation_diagram`]) and from it the
//! nonlinear critical speed `V_nl` ([`super::Diagram::nonlinear_critical_speed`]), the type of the
//! Hopf bifurcation at `V_cr` and the peak `|y_f|` of the orbit at `V_nl`.
//!
//! The points run on worker threads, each point alone from its own parameter set, so the
//! results are bitwise the same for any number of threads. The calling thread does no
//! point itself: it collects the results and asks the caller's stop request every
//! [`POLL`], raising a flag that the workers' continuations check between Newton
//! iterations (a Python binding's stop request answers only on the thread that called it).
//! A point whose continuation fails (no convergence, the orbit leaving the model's range)
//! is marked [`PointKind::Failed`] with NaN speeds beyond `V_cr`; the map goes on.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use super::{bifurcation_diagram, ContinuationOptions, HopfType};
use crate::contact::law::{state_matrices_for, ContactLaw};
use crate::error::{BogieError, Result};
use crate::hopf::critical_speed;
use crate::nonlinear::NonlinearModel;
use crate::params::BogieParams;
use crate::sweep::ParamGrid;

/// How often the calling thread asks the stop request while the workers compute.
pub const POLL: Duration = Duration::from_millis(10);

/// What a point of a nonlinear map is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointKind {
    /// The branch at `V_cr` leaves the Hopf point on the unstable side.
    Supercritical,
    /// The branch at `V_cr` leaves the Hopf point on the stable side: hunting can start
    /// below `V_cr`.
    Subcritical,
    /// No Hopf point to start from: stable up to `v_max` (`V_cr` infinite) or unstable at
    /// arbitrarily low speed (`V_cr` = 0).
    NoHopf,
    /// The continuation failed (no convergence, or the orbit left the model's range).
    Failed,
}

impl PointKind {
    /// The code in results: 0 supercritical, 1 subcritical, 2 no Hopf point, 3 failed.
    pub fn code(self) -> i8 {
        match self {
            PointKind::Supercritical => 0,
            PointKind::Subcritical => 1,
            PointKind::NoHopf => 2,
            PointKind::Failed => 3,
        }
    }
}

/// The result at one point of a nonlinear map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    /// The linear critical speed, m/s (infinite: stable up to `v_max`; 0: unstable at
    /// arbitrarily low speed; NaN where its computation failed).
    pub linear_speed: f64,
    /// The nonlinear critical speed, m/s (NaN: no stable orbit in the range, no Hopf
    /// point, or a failed continuation).
    pub nonlinear_speed: f64,
    /// The kind of point.
    pub kind: PointKind,
    /// The peak `|y_f|` of the orbit at `V_nl`, m (0 at a Hopf point; NaN without `V_nl`).
    pub amplitude: f64,
}

/// The options of a nonlinear map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapOptions {
    /// The contact law.
    pub law: ContactLaw,
    /// The smoothing width of the flange law, m (0: the exact dead band).
    pub flange_width: f64,
    /// The upper end of the linear critical speed's search, m/s.
    pub v_max: f64,
    /// The factors `(lo, hi)` of `V_cr` that bound each point's speed range.
    pub factors: (f64, f64),
    /// The continuation options.
    pub continuation: ContinuationOptions,
}

impl MapOptions {
    /// Checks the options.
    pub fn check(&self) -> Result<()> {
        let (lo, hi) = self.factors;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < 1.0 && hi > 1.0) {
            return Err(BogieError::argument(
                "v_factors",
                format!("({lo}, {hi})"),
                "finite factors 0 < lo < 1 < hi of V_cr",
            ));
        }
        if !(self.flange_width.is_finite() && self.flange_width >= 0.0) {
            return Err(BogieError::argument(
                "flange_width",
                self.flange_width,
                "finite and >= 0 (m)",
            ));
        }
        if !(self.v_max.is_finite() && self.v_max > 0.0) {
            return Err(BogieError::argument(
                "v_max",
                self.v_max,
                "finite and > 0 (m/s)",
            ));
        }
        self.continuation.check()
    }
}

/// The result at one parameter set, its continuation checking `check`.
pub fn map_point(
    p: &BogieParams,
    opts: &MapOptions,
    check: &dyn Fn() -> Result<()>,
) -> Result<MapPoint> {
    let failed = |linear_speed: f64| MapPoint {
        linear_speed,
        nonlinear_speed: f64::NAN,
        kind: PointKind::Failed,
        amplitude: f64::NAN,
    };
    let sm = state_matrices_for(p, opts.law)?;
    let v_cr = match critical_speed(&sm, opts.v_max) {
        Ok(v) => v,
        Err(BogieError::NoConvergence { .. } | BogieError::NonFinite { .. }) => {
            return Ok(failed(f64::NAN))
        }
        Err(e) => return Err(e),
    };
    if !(v_cr.is_finite() && v_cr > 0.0) {
        return Ok(MapPoint {
            linear_speed: v_cr,
            nonlinear_speed: f64::NAN,
            kind: PointKind::NoHopf,
            amplitude: f64::NAN,
        });
    }
    let model = NonlinearModel::new(p, opts.law, opts.flange_width)?;
    let range = (opts.factors.0 * v_cr, opts.factors.1 * v_cr);
    let diagram = match bifurcation_diagram(&model, range, &opts.continuation, check) {
        Ok(d) => d,
        Err(BogieError::NoConvergence { .. } | BogieError::NonFinite { .. }) => {
            return Ok(failed(v_cr))
        }
        Err(e) => return Err(e),
    };
    // The branch from the Hopf point at V_cr (the one whose linear speed is nearest).
    let Some(branch) = diagram.branches.iter().min_by(|a, b| {
        (a.linear_speed - v_cr)
            .abs()
            .total_cmp(&(b.linear_speed - v_cr).abs())
    }) else {
        return Ok(failed(v_cr));
    };
    // The map's diagrams have no seeds: every branch starts at a Hopf point.
    let kind = match branch.hopf_type {
        Some(HopfType::Subcritical) => PointKind::Subcritical,
        Some(HopfType::Supercritical) | None => PointKind::Supercritical,
    };
    let (nonlinear_speed, amplitude) = diagram
        .nonlinear_critical_speed()
        .map_or((f64::NAN, f64::NAN), |s| (s.speed, s.amplitude));
    Ok(MapPoint {
        linear_speed: v_cr,
        nonlinear_speed,
        kind,
        amplitude,
    })
}

/// The results at the flat indices `start..stop` of `grid`, in order, on `threads` worker
/// threads (>= 1), the calling thread asking `check` every [`POLL`] (module docs). The
/// first error that is not a failed continuation (an invalid argument, a stop request)
/// ends the map with it.
pub fn nonlinear_map(
    grid: &ParamGrid,
    start: usize,
    stop: usize,
    opts: &MapOptions,
    threads: usize,
    check: &dyn Fn() -> Result<()>,
) -> Result<Vec<MapPoint>> {
    if start > stop || stop > grid.len() {
        return Err(BogieError::argument(
            "range",
            format!("{start}..{stop}"),
            &format!("within 0..{}", grid.len()),
        ));
    }
    if threads == 0 {
        return Err(BogieError::argument("threads", threads, "an integer >= 1"));
    }
    opts.check()?;
    let total = stop - start;
    let next = AtomicUsize::new(0);
    let halt = AtomicBool::new(false);
    let stop_requested = || -> Result<()> {
        if halt.load(Ordering::Relaxed) {
            Err(BogieError::Interrupted)
        } else {
            Ok(())
        }
    };
    let mut out: Vec<Option<MapPoint>> = vec![None; total];
    let mut first_error: Option<(usize, BogieError)> = None;
    let mut interrupted = false;
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<(usize, Result<MapPoint>)>();
        for _ in 0..threads.min(total) {
            let tx = tx.clone();
            let (next, halt, stop_requested) = (&next, &halt, &stop_requested);
            scope.spawn(move || loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= total || halt.load(Ordering::Relaxed) {
                    break;
                }
                let result = map_point(&grid.point(start + k), opts, stop_requested);
                if result.is_err() {
                    halt.store(true, Ordering::Relaxed);
                }
                if tx.send((k, result)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        loop {
            match rx.recv_timeout(POLL) {
                Ok((k, Ok(point))) => out[k] = Some(point),
                Ok((k, Err(e))) => {
                    // The lowest index's error, whatever the order the threads finish in
                    // (a stop request's Interrupted only if nothing else went wrong).
                    let replace = match &first_error {
                        None => true,
                        Some((j, BogieError::Interrupted)) => {
                            e != BogieError::Interrupted || k < *j
                        }
                        Some((j, _)) => e != BogieError::Interrupted && k < *j,
                    };
                    if replace {
                        first_error = Some((k, e));
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            if !interrupted && check().is_err() {
                interrupted = true;
                halt.store(true, Ordering::Relaxed);
            }
        }
    });
    if interrupted {
        return Err(BogieError::Interrupted);
    }
    if let Some((_, e)) = first_error {
        return Err(e);
    }
    Ok(out
        .into_iter()
        .map(|p| p.expect("every point computed when nothing failed"))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::creep_law::CreepLaw;
    use crate::contact::HertzMethod;
    use crate::orbit::OrbitOptions;
    use crate::params::PARAMS;

    fn never() -> Result<()> {
        Ok(())
    }

    fn index(name: &str) -> usize {
        PARAMS.iter().position(|s| s.name == name).unwrap()
    }

    fn options() -> MapOptions {
        MapOptions {
            law: ContactLaw::kalker(HertzMethod::Exact).with_creep_law(CreepLaw::She),
            flange_width: 0.0,
            v_max: 300.0,
            factors: (0.7, 1.3),
            continuation: ContinuationOptions {
                orbit: OrbitOptions {
                    steps: 128,
                    max_steps: 1024,
                    local_tol: 1e-9,
                    tol: 1e-8,
                    ..OrbitOptions::default()
                },
                ..ContinuationOptions::default()
            },
        }
    }

    /// Two points (subcritical k_y = 1e5, supercritical 5e5): the same bits on 1 and 2
    /// threads, each that of the point computed alone; the subcritical point's V_nl lies
    /// below its V_cr, the supercritical one's at it.
    #[test]
    fn any_thread_count_gives_each_point_computed_alone() {
        let grid =
            ParamGrid::new(BogieParams::default(), vec![(index("k_y"), vec![1e5, 5e5])]).unwrap();
        let opts = options();
        let one = nonlinear_map(&grid, 0, 2, &opts, 1, &never).unwrap();
        let two = nonlinear_map(&grid, 0, 2, &opts, 2, &never).unwrap();
        for (k, (a, b)) in one.iter().zip(&two).enumerate() {
            let alone = map_point(&grid.point(k), &opts, &never).unwrap();
            for p in [a, b] {
                assert_eq!(p.kind, alone.kind);
                for (x, y) in [
                    (p.linear_speed, alone.linear_speed),
                    (p.nonlinear_speed, alone.nonlinear_speed),
                    (p.amplitude, alone.amplitude),
                ] {
                    assert_eq!(x.to_bits(), y.to_bits(), "point {k}");
                }
            }
        }
        assert_eq!(one[0].kind, PointKind::Subcritical);
        assert!(one[0].nonlinear_speed < one[0].linear_speed - 0.1);
        assert_eq!(one[1].kind, PointKind::Supercritical);
        assert!((one[1].nonlinear_speed - one[1].linear_speed).abs() < 1e-3);
    }

    /// A stop request seen on the calling thread ends the map with Interrupted; bad
    /// factors, thread counts and ranges are refused by name.
    #[test]
    fn a_stop_request_and_bad_input() {
        let grid = ParamGrid::new(
            BogieParams::default(),
            vec![(index("k_y"), vec![1e5, 2e5, 5e5])],
        )
        .unwrap();
        let opts = options();
        let stop = || -> Result<()> { Err(BogieError::Interrupted) };
        assert_eq!(
            nonlinear_map(&grid, 0, 3, &opts, 2, &stop).unwrap_err(),
            BogieError::Interrupted
        );
        for factors in [(1.0, 1.3), (0.0, 1.3), (0.7, 1.0), (0.7, f64::INFINITY)] {
            let bad = MapOptions { factors, ..opts };
            let err = nonlinear_map(&grid, 0, 3, &bad, 1, &never).unwrap_err();
            assert!(
                matches!(err, BogieError::InvalidArgument { ref name, .. } if name == "v_factors"),
                "{factors:?}"
            );
        }
        let err = nonlinear_map(&grid, 0, 3, &opts, 0, &never).unwrap_err();
        assert!(matches!(err, BogieError::InvalidArgument { ref name, .. } if name == "threads"));
        let err = nonlinear_map(&grid, 2, 4, &opts, 1, &never).unwrap_err();
        assert!(matches!(err, BogieError::InvalidArgument { ref name, .. } if name == "range"));
    }

    /// Stable up to v_max: no Hopf point, NaN V_nl, V_cr infinite.
    #[test]
    fn a_point_without_a_hopf_point() {
        let opts = MapOptions {
            v_max: 1.0,
            ..options()
        };
        let p = map_point(&BogieParams::default(), &opts, &never).unwrap();
        assert_eq!(p.kind, PointKind::NoHopf);
        assert!(p.linear_speed.is_infinite() && p.nonlinear_speed.is_nan());
    }
}
