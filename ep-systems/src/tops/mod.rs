//! Rigid bodies with a fixed point in gravity.

mod heavy;
mod kovalevskaya;
mod lagrange;

pub use heavy::HeavyTop;
pub use kovalevskaya::KovalevskayaTop;
pub use lagrange::LagrangeTop;
