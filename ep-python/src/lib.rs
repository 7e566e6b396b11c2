//! The Python package `ep` (`pip install ./ep-python`; built by maturin, module `ep`): the
//! systems of the `ep` program from Python, every integration method, NumPy arrays out, LaTeX
//! equations for notebooks.
//!
//! This crate is a thin layer over ep-cli used as a library (without its command line, so no
//! clap): each function fills the typed request of the matching `ep` subcommand
//! (`ep_cli::commands`) from its keywords and converts the typed result, so the systems, the
//! defaults, the checks, the numbers and the error kinds are the command line's and Python
//! cannot disagree with it. The modules, each depending only on those before it:
//!
//! - [`errors`] (ep-cli's two error kinds as `ValueError` and [`errors::NumericalError`]),
//!   [`arguments`] (Python arguments into the requests' plain values);
//! - [`equations`] (`ep.equations` and the LaTeX object), [`catalogue`] (`ep.systems`),
//!   [`result`] (`SimulationResult`);
//! - [`declared`] (`ep.declare`: a system declared at run time, through ep-declare);
//! - [`simulate`] (`ep.simulate`, of a built-in or declared system), [`g2`] (`ep.g2`);
//! - [`export`] (`ep.step_map`, `ep.casadi`: for optimal control).

pub mod arguments;
pub mod catalogue;
pub mod declared;
pub mod ensemble;
pub mod equations;
pub mod errors;
pub mod events;
pub mod export;
pub mod expression;
pub mod g2;
pub mod plotting;
pub mod result;
pub mod runner;
pub mod section;
pub mod sensitivity;
pub mod simulate;
pub mod stability;
pub mod system_arg;
pub mod watch;

use pyo3::prelude::*;

/// Euler-Poincare mechanics from Python: `systems()` lists the built-in systems,
/// `simulate(system, ...)` integrates one (NumPy arrays out), `declare(text, params)` derives a
/// new system from the attribute language at run time, `equations(name)` gives LaTeX, `g2(...)`
/// measures the anomalous spin precession. Bad input raises ValueError, a failed run
/// NumericalError (a RuntimeError).
#[pymodule]
#[pyo3(name = "ep")]
fn ep_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(catalogue::systems, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(equations::equations, m)?)?;
    m.add_function(wrap_pyfunction!(g2::g2, m)?)?;
    m.add_function(wrap_pyfunction!(declared::declare, m)?)?;
    m.add_function(wrap_pyfunction!(declared::declared_again, m)?)?;
    m.add_function(wrap_pyfunction!(section::section, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity::sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(stability::stability, m)?)?;
    m.add_class::<section::Section>()?;
    m.add_function(wrap_pyfunction!(ensemble::ensemble, m)?)?;
    m.add_class::<ensemble::Ensemble>()?;
    m.add_class::<declared::DeclaredSystem>()?;
    m.add_function(wrap_pyfunction!(export::step_map, m)?)?;
    m.add_function(wrap_pyfunction!(export::casadi, m)?)?;
    m.add_class::<export::StepMap>()?;
    m.add(
        "DeclarationError",
        m.py().get_type::<declared::DeclarationError>(),
    )?;
    m.add_class::<result::SimulationResult>()?;
    m.add_class::<events::Event>()?;
    m.add_class::<events::EventHit>()?;
    m.add_class::<equations::Equations>()?;
    m.add(
        "NumericalError",
        m.py().get_type::<errors::NumericalError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
