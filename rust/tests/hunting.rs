//! The nonlinear critical speed by brute force (`bogie_rs::hunting`): on the default bogie
//! with Kalker's contact, SHE saturation and the flange the sweep and the ramp find the
//! fold of the hunting branch near the linear critical speed and agree; the linear creep
//! law without the flange has no bounded hunting branch; bad arguments are refused by
//! name; an interrupt returns what was done.

use std::cell::Cell;

use bogie_rs::contact::creep_law::CreepLaw;
use bogie_rs::contact::law::{state_matrices_for, ContactLaw};
use bogie_rs::contact::HertzMethod;
use bogie_rs::hopf::critical_speed;
use bogie_rs::hunting::{ramp, sweep, RampOptions, Setup, SweepOptions};
use bogie_rs::{BogieError, BogieParams};

fn flanged() -> BogieParams {
    BogieParams {
        flange_stiffness: 1.46e7,
        ..BogieParams::default()
    }
}

fn kalker(creep_law: CreepLaw) -> ContactLaw {
    ContactLaw::kalker(HertzMethod::Exact).with_creep_law(creep_law)
}

fn setup(p: &BogieParams, creep_law: CreepLaw) -> Setup<'_> {
    Setup {
        params: p,
        law: kalker(creep_law),
        flange_width: 1e-4,
        dt: 1e-3,
    }
}

/// The Hopf point of the linearised model, m/s.
fn linear_critical_speed(p: &BogieParams, creep_law: CreepLaw) -> f64 {
    let sm = state_matrices_for(p, kalker(creep_law)).unwrap();
    critical_speed(&sm, 200.0).unwrap()
}

#[test]
fn sweep_and_ramp_find_the_fold_of_the_default_bogie_and_agree() {
    let p = flanged();
    let s = setup(&p, CreepLaw::She);
    let v_cr = linear_critical_speed(&p, CreepLaw::She);
    let swept = sweep(&s, &SweepOptions::new(62.0, 50.0), &|| false).unwrap();
    let step = 0.5;
    // The hunting branch ends within one step of the Hopf point of the linearised model
    // (measured: hunting at 59.5 m/s, 5.9 mm; decaying at 59.0 m/s).
    assert!(
        swept.speed > v_cr - step && swept.speed <= v_cr + step,
        "{swept:?}"
    );
    assert!(swept.down.iter().rev().skip(1).all(|r| r.hunting));
    assert!(!swept.down.last().unwrap().hunting);
    // Back up, it hunts again no higher than where it started.
    assert!(swept.up_speed >= swept.speed && swept.up_speed <= 62.0);
    assert_eq!(swept.runs(), swept.down.len() + swept.up.len());
    let hunting = swept.down.iter().filter(|r| r.hunting);
    assert!(hunting
        .clone()
        .all(|r| r.amplitude > 5e-3 && r.amplitude < p.flange_clearance));
    assert!(hunting
        .clone()
        .all(|r| r.frequency > 5.0 && r.frequency < 7.0));

    let opts = RampOptions {
        rate: -0.2,
        tol: 0.25,
        ..RampOptions::new(62.0, 50.0)
    };
    let ramped = ramp(&s, &opts, &|| false).unwrap();
    assert!(ramped.converged, "{ramped:?}");
    // A deceleration lags behind the branch: the speeds rise as the rate halves.
    let speeds: Vec<f64> = ramped.runs.iter().map(|r| r.speed).collect();
    assert!(speeds.windows(2).all(|w| w[1] > w[0]), "{speeds:?}");
    // Within the sweep's resolution of it, plus the tail of differences shrinking by
    // 2^-1/2 a halving after the last one <= tol: tol (1 / (1 - 2^-1/2) - 1) < 2.5 tol.
    assert!(ramped.speed <= swept.speed, "{ramped:?}");
    assert!(
        ramped.speed >= swept.speed - step - 2.5 * opts.tol,
        "{ramped:?}"
    );
    assert!(
        (ramped.extrapolated - swept.speed).abs() <= step,
        "{ramped:?}"
    );
}

#[test]
fn the_linear_law_without_flange_has_no_bounded_hunting_branch() {
    let p = BogieParams::default();
    let s = setup(&p, CreepLaw::Linear);
    let v_cr = linear_critical_speed(&p, CreepLaw::Linear);
    let v = 1.2 * v_cr;
    let swept = sweep(&s, &SweepOptions::new(v, 50.0), &|| false).unwrap();
    assert!(swept.speed.is_nan(), "{swept:?}");
    assert_eq!(swept.left_range.as_ref().map(|l| l.0), Some(v));
    assert!(swept.down.is_empty());
    let ramped = ramp(&s, &RampOptions::new(v, 50.0), &|| false).unwrap();
    assert!(
        ramped.speed.is_nan() && ramped.runs.is_empty(),
        "{ramped:?}"
    );
    assert_eq!(ramped.left_range.as_ref().map(|l| l.0), Some(v));
}

#[test]
fn below_the_critical_speed_nothing_hunts() {
    let p = flanged();
    let s = setup(&p, CreepLaw::She);
    let swept = sweep(&s, &SweepOptions::new(50.0, 40.0), &|| false).unwrap();
    assert!(swept.speed.is_nan() && swept.down.len() == 1 && swept.up.is_empty());
    assert!(!swept.down[0].hunting);
    let ramped = ramp(&s, &RampOptions::new(50.0, 40.0), &|| false).unwrap();
    assert!(ramped.speed.is_nan() && ramped.runs.is_empty());
    assert!(!ramped.start.unwrap().hunting);
}

#[test]
fn an_interrupt_returns_the_runs_done() {
    let p = flanged();
    let s = setup(&p, CreepLaw::She);
    let calls = Cell::new(0);
    let after_two = || {
        calls.set(calls.get() + 1);
        calls.get() > 2
    };
    let swept = sweep(&s, &SweepOptions::new(62.0, 50.0), &after_two).unwrap();
    assert!(swept.interrupted);
    assert_eq!((swept.down.len(), swept.speed), (2, 61.5));
    calls.set(0);
    let ramped = ramp(&s, &RampOptions::new(62.0, 50.0), &after_two).unwrap();
    assert!(ramped.interrupted && ramped.start.is_some());
    assert_eq!(ramped.runs.len(), 1);
    // A slow ramp is interrupted between its 10 s pieces and left out.
    calls.set(0);
    let slow = RampOptions {
        rate: -0.05,
        ..RampOptions::new(62.0, 50.0)
    };
    let ramped = ramp(&s, &slow, &after_two).unwrap();
    assert!(ramped.interrupted && ramped.runs.is_empty() && ramped.speed.is_nan());
}

#[test]
fn bad_arguments_are_refused_by_name() {
    let p = flanged();
    let s = setup(&p, CreepLaw::She);
    let name = |e: BogieError| match e {
        BogieError::InvalidArgument { name, .. } => name,
        other => panic!("{other:?}"),
    };
    let swept = |o: SweepOptions| name(sweep(&s, &o, &|| false).unwrap_err());
    let base = SweepOptions::new(62.0, 50.0);
    assert_eq!(
        swept(SweepOptions {
            v_high: 0.0,
            ..base
        }),
        "v_high"
    );
    assert_eq!(
        swept(SweepOptions {
            v_high: f64::NAN,
            ..base
        }),
        "v_high"
    );
    assert_eq!(
        swept(SweepOptions {
            v_low: 62.0,
            ..base
        }),
        "v_low"
    );
    assert_eq!(swept(SweepOptions { step: 0.0, ..base }), "step");
    assert_eq!(swept(SweepOptions { step: 1e-9, ..base }), "step");
    assert_eq!(
        swept(SweepOptions {
            step: f64::INFINITY,
            ..base
        }),
        "step"
    );
    assert_eq!(
        swept(SweepOptions {
            settle: 1.0,
            ..base
        }),
        "settle"
    );
    assert_eq!(
        swept(SweepOptions {
            measure: -1.0,
            ..base
        }),
        "measure"
    );
    let ramped = |o: RampOptions| name(ramp(&s, &o, &|| false).unwrap_err());
    let base = RampOptions::new(62.0, 50.0);
    assert_eq!(ramped(RampOptions { rate: 0.0, ..base }), "rate");
    assert_eq!(ramped(RampOptions { rate: 1.0, ..base }), "rate");
    assert_eq!(
        ramped(RampOptions {
            rate: f64::NAN,
            ..base
        }),
        "rate"
    );
    assert_eq!(
        ramped(RampOptions {
            v_end: 62.0,
            ..base
        }),
        "v_end"
    );
    assert_eq!(
        ramped(RampOptions {
            v_start: -1.0,
            ..base
        }),
        "v_start"
    );
    assert_eq!(ramped(RampOptions { tol: 0.0, ..base }), "tol");
    assert_eq!(
        ramped(RampOptions {
            max_halvings: 31,
            ..base
        }),
        "max_halvings"
    );
    let bad_dt = Setup { dt: 0.0, ..s };
    let e = sweep(&bad_dt, &SweepOptions::new(62.0, 50.0), &|| false).unwrap_err();
    assert_eq!(name(e), "dt");
}
