//! Long-time behaviour on the Hairer–Lubich–Wanner benchmark (GNI IV.1 and VII.5): the free
//! rigid body `I = (2, 1, 2/3)`, `Pi0 = (cos 1.1, 0, sin 1.1)`, 10^6 steps of h = 0.1
//! (t in [0, 10^5]), with the implicit midpoint rule and with RK4.
//!
//! Prints, for each method, the largest deviation of the energy and of the Casimir `|Pi|^2`
//! from their initial values, and the drift rate: the least-squares slope of the deviation
//! against time, over the whole run and over its first and second halves (equal for a linear
//! drift, of either sign and at round-off for none). Run it with
//!
//! ```text
//! cargo run --release -p ep-systems --example long_time
//! ```
//!
//! The figures it printed are quoted in the docs of `ep_systems::rigid_body`.

use ep_core::prelude::*;
use ep_systems::FreeRigidBody;

const H: f64 = 0.1;
const STEPS: usize = 1_000_000;

/// Least-squares slope of `e` against `t`.
fn slope(samples: &[(f64, f64)]) -> f64 {
    let n = samples.len() as f64;
    let (mt, me) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, e)| (a + t / n, b + e / n));
    let (num, den) = samples.iter().fold((0.0, 0.0), |(num, den), &(t, e)| {
        (num + (t - mt) * (e - me), den + (t - mt) * (t - mt))
    });
    num / den
}

fn main() -> Result<(), Error> {
    let body = FreeRigidBody::default();
    let pi0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
    println!(
        "HLW benchmark: I = ({}, {}, {}), Pi0 = (cos 1.1, 0, sin 1.1), h = {H}, {STEPS} steps",
        body.i1, body.i2, body.i3
    );
    println!(
        "{:<18} {:<8} {:>12} {:>14} {:>14} {:>14}",
        "method", "quantity", "max |dev|", "drift / time", "1st half", "2nd half"
    );
    for method in [Method::ImplicitMidpoint, Method::Rk4] {
        let traj = Simulation::new(&body, pi0)
            .method(method)
            .dt(H)
            .t_end(H * STEPS as f64)
            .run()?;
        assert_eq!(traj.stats().steps, STEPS);
        // The energy (`None`) and the declared Casimir `|Pi|^2` (invariant 0).
        for (name, which) in [("energy", None), ("casimir", Some(0))] {
            let q = |x: &SVector<f64, 3>| match which {
                None => body.energy(x),
                Some(k) => body.conserved(x)[k],
            };
            let q0 = q(&pi0);
            let dev: Vec<(f64, f64)> = traj.iter().map(|(t, x)| (t, q(x) - q0)).collect();
            let worst = dev.iter().map(|&(_, d)| d.abs()).fold(0.0, f64::max);
            let half = dev.len() / 2;
            println!(
                "{:<18} {:<8} {:>12.3e} {:>14.3e} {:>14.3e} {:>14.3e}",
                method.name(),
                name,
                worst,
                slope(&dev),
                slope(&dev[..half]),
                slope(&dev[half..])
            );
        }
        println!(
            "{:<18} ({} steps, {} evaluations)",
            "",
            traj.stats().steps,
            traj.stats().evaluations
        );
    }
    Ok(())
}
