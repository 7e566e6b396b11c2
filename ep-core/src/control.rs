//! Systems pushed by inputs or by time: `#[euler_poincare(.., input = [u1, ..], force = [..])]`
//! with forces that read the inputs `u` or the time `t`.
//!
//! Such a system has no autonomous right-hand side, so it is not a [`LiePoisson`](crate::LiePoisson):
//! the macro implements [`ControlSystem<N, U>`] instead, whose methods take `(t, x, u)`, and
//! [`ControlParamJacobian<N, U, P>`] for the parameters. To integrate it, close the loop with a
//! [`ControlLaw`] `u = k(t, x)` (a feedback law, a schedule, or [`NoInput`] when the force reads
//! only `t`): [`ClosedLoop`] is then a [`VectorField`](crate::VectorField) that every integrator
//! and the sensitivities take.
//!
//! ```
//! use ep_core::prelude::*;
//! use ep_core::control::{ClosedLoop, LinearFeedback};
//!
//! // A spherical body with one torque input about its first axis.
//! #[euler_poincare(
//!     algebra = so3,
//!     velocity = [w1, w2, w3],
//!     momentum = [p1, p2, p3],
//!     input = [u],
//!     lagrangian = 0.5 * i * (w1 * w1 + w2 * w2 + w3 * w3),
//!     force = [u, 0, 0],
//! )]
//! struct Sphere { i: f64 }
//!
//! let sphere = Sphere { i: 2.0 };
//! let x = SVector::<f64, 3>::new(1.0, 0.0, 0.0);
//! // B = df/du: the torque drives p1 alone.
//! let b: SMatrix<f64, 3, 1> = sphere.input_jacobian(0.0, &x, &SVector::<f64, 1>::zeros());
//! assert_eq!(b, SMatrix::<f64, 3, 1>::new(1.0, 0.0, 0.0));
//! // The law u = -k p1 makes dp1/dt = -k p1: exponential decay.
//! let k = 0.5;
//! let law = LinearFeedback::new(SMatrix::<f64, 1, 3>::new(k, 0.0, 0.0));
//! let closed = ClosedLoop::new(&sphere, law);
//! let traj = Simulation::new(&closed, x).method(Method::Gauss6).dt(0.01).t_end(2.0).run().unwrap();
//! assert!((traj.last()[0] - (-k * 2.0f64).exp()).abs() < 1e-12);
//! ```

mod closed_loop;
mod law;
mod sensitivity;
mod system;

pub use closed_loop::ClosedLoop;
pub use law::{ControlLaw, LinearFeedback, NoInput};
pub use system::{ControlParamJacobian, ControlSystem};
