//! Every run is bounded in time (the step budget `max_steps`) and memory (the recording budget
//! `max_recorded`), with errors that name the setting to change. The two cases below (an
//! undeliverable tolerance, a stiff run) go through the library API; the peak heap of each run
//! is measured with a byte-counting allocator (`ep_tests::alloc_count`, per thread, as the
//! harness runs tests in parallel).

use std::cell::Cell;

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_core::simulation::{default_max_recorded, DEFAULT_MAX_STEPS, MIN_RTOL};
use ep_core::FnField;
use ep_systems::HeavyTop;
use ep_tests::alloc_count::peak_bytes_during;

const MIB: usize = 1 << 20;

fn top_state() -> SVector<f64, 6> {
    SVector::<f64, 6>::new(0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964)
}

/// Case 1 (`--method dopri5 --rtol 1e-30 --atol 5e-324`): a tolerance below what double
/// precision can deliver is refused before any work, with the bound in the message.
#[test]
fn an_undeliverable_tolerance_is_refused_up_front() {
    let top = HeavyTop::default();
    let (r, peak) = peak_bytes_during(|| {
        Simulation::new(&top, top_state())
            .method(Method::Dopri5)
            .tolerance(1e-30, 5e-324)
            .t_end(1.0)
            .run()
    });
    let err = r.unwrap_err();
    assert!(
        matches!(err, Error::InvalidSetting { name: "rtol", .. }),
        "{err}"
    );
    let msg = err.to_string();
    assert!(msg.contains(&format!("{MIN_RTOL:e}")), "{msg}");
    assert!(peak < MIB, "peak {peak} bytes");
    // The bound itself is accepted, and so is the subnormal atol (pure relative control), and
    // the run then ends with a clean error or a result, within the budgets.
    let (r, peak) = peak_bytes_during(|| {
        Simulation::new(&top, top_state())
            .method(Method::Dopri5)
            .tolerance(MIN_RTOL, 5e-324)
            .t_end(1.0)
            .run()
    });
    match r {
        Ok(traj) => assert_eq!(traj.last_time(), 1.0),
        Err(e) => assert!(
            matches!(
                e,
                Error::StepSizeTooSmall { .. }
                    | Error::TooManySteps { .. }
                    | Error::RecordingBudgetExceeded { .. }
            ),
            "{e}"
        ),
    }
    assert!(peak < 400 * MIB, "peak {} MiB", peak / MIB);
}

/// Case 2 (`--set g=1e10 --method dopri5 --t-end 100`): the explicit method is held to
/// its stability limit h ~ 1/sqrt(m g |chi|) ~ 1e-5, i.e. millions of steps. With the default
/// budgets the run ends with an error naming a budget, with the heap below the recording budget
/// (256 MiB, plus what one reallocation holds twice); with small budgets it ends at once.
#[test]
fn a_stiff_top_with_an_explicit_method_stops_within_the_budgets() {
    let top = HeavyTop {
        g: 1e10,
        ..HeavyTop::default()
    };
    let sim = Simulation::new(&top, top_state())
        .method(Method::Dopri5)
        .t_end(100.0);
    let (r, peak) = peak_bytes_during(|| sim.max_steps(20_000).run());
    let err = r.unwrap_err();
    assert!(
        matches!(
            err,
            Error::TooManySteps {
                max_steps: 20_000,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains(".max_steps("), "{err}");
    assert!(peak < 4 * MIB, "peak {peak} bytes");

    let (r, peak) = peak_bytes_during(|| sim.max_recorded(1000).run());
    let err = r.unwrap_err();
    assert!(
        matches!(
            err,
            Error::RecordingBudgetExceeded {
                max_recorded: 1000,
                needed: None,
                ..
            }
        ),
        "{err}"
    );
    let msg = err.to_string();
    for setting in [".max_recorded(", ".record_every(", "t_end"] {
        assert!(msg.contains(setting), "{msg}");
    }
    assert!(peak < MIB, "peak {peak} bytes");
}

/// The same stiff run with the default budgets ends with the recording budget, and never holds
/// more than that budget of states.
#[test]
fn the_default_budgets_bound_the_stiff_run() {
    let top = HeavyTop {
        g: 1e10,
        ..HeavyTop::default()
    };
    let (r, peak) = peak_bytes_during(|| {
        Simulation::new(&top, top_state())
            .method(Method::Dopri5)
            .t_end(100.0)
            .run()
    });
    let bytes_per_state = 8 * (6 + 1);
    let budget = default_max_recorded(6) * bytes_per_state;
    assert!(budget <= 256 * MIB);
    assert!(peak <= budget + MIB, "peak {} MiB", peak / MIB);
    // Measured: the budget (4.79e6 states) is full at t = 3.19, long before the default step
    // budget (1e7 steps, t ~ 6.7) would stop it.
    match r {
        Err(Error::RecordingBudgetExceeded {
            max_recorded,
            needed: None,
            t,
        }) => {
            assert_eq!(max_recorded, default_max_recorded(6));
            assert!(t > 0.0 && t < 100.0, "{t}");
        }
        other => panic!("expected the recording budget, got {other:?}"),
    }
}

/// A fixed-step run knows its step count and its recorded count before it starts: both budgets
/// are checked before any evaluation of the field.
#[test]
fn fixed_step_budgets_are_checked_before_any_work() {
    let calls = Cell::new(0usize);
    let osc = FnField::new(|_t, x: &SVector<f64, 2>| {
        calls.set(calls.get() + 1);
        SVector::<f64, 2>::new(x[1], -x[0])
    });
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    // A closure field has no coadjoint generator: Rkmk4 refuses it before any work too.
    for m in Method::ALL
        .into_iter()
        .filter(|m| !m.is_adaptive() && !m.steps_on_coadjoint_orbit())
    {
        let sim = Simulation::new(&osc, x0).method(m).dt(1e-4).t_end(10.0);
        let (r, peak) = peak_bytes_during(|| sim.max_recorded(50_000).run());
        assert!(
            matches!(
                r,
                Err(Error::RecordingBudgetExceeded {
                    needed: Some(100_001),
                    max_recorded: 50_000,
                    ..
                })
            ),
            "{m}: {r:?}"
        );
        assert!(peak < 4096, "{m}: peak {peak} bytes");
        let r = sim.max_steps(99_999).run();
        assert!(
            matches!(
                r,
                Err(Error::TooManySteps {
                    max_steps: 99_999,
                    ..
                })
            ),
            "{m}: {r:?}"
        );
        assert_eq!(calls.get(), 0, "{m}");
        // Exactly at the budgets it runs.
        let traj = sim.max_steps(100_000).max_recorded(100_001).run().unwrap();
        assert_eq!(traj.len(), 100_001);
        calls.set(0);
    }
}

/// Raising the budgets lets a long run through: 2e7 RK4 steps (twice the default step
/// budget), keeping every 10^4-th state.
#[test]
fn raising_the_step_budget_lets_a_long_run_through() {
    let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    let n = 2 * DEFAULT_MAX_STEPS;
    let h = 1e-6;
    let sim = Simulation::new(&osc, x0)
        .method(Method::Rk4)
        .dt(h)
        .t_end(n as f64 * h)
        .record_every(10_000);
    assert!(matches!(sim.run(), Err(Error::TooManySteps { .. })));
    let (r, peak) = peak_bytes_during(|| sim.max_steps(n).run());
    let traj = r.unwrap();
    assert_eq!(traj.stats().steps, n);
    assert_eq!(traj.len(), n / 10_000 + 1);
    assert!(peak < MIB, "peak {peak} bytes");
    // Against the closed form cos t (RK4's global error ~ t h^4 / 120, negligible here; what
    // remains is round-off, kept small by the compensated sum).
    let t = traj.last_time();
    assert!(
        (traj.last()[0] - t.cos()).abs() < 1e-9,
        "{}",
        traj.last()[0]
    );
}

/// The budgets' own domains.
#[test]
fn budget_settings_are_validated() {
    let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    let sim = Simulation::new(&osc, x0).method(Method::Dop853).t_end(1.0);
    for bad in [0, 1] {
        let r = sim.max_recorded(bad).run();
        assert!(
            matches!(
                r,
                Err(Error::InvalidSetting {
                    name: "max_recorded",
                    ..
                })
            ),
            "{r:?}"
        );
    }
    for bad in [1e-16, 5e-324, MIN_RTOL * 0.99] {
        let r = sim.tolerance(bad, 1e-12).run();
        assert!(
            matches!(r, Err(Error::InvalidSetting { name: "rtol", .. })),
            "{r:?}"
        );
    }
    assert!(sim.tolerance(MIN_RTOL, 1e-12).run().is_ok());
}
