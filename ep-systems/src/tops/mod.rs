//! Rigid bodies with a fixed point in gravity.

mod heavy;
mod heavy_in_space;
mod kovalevskaya;
mod lagrange;

pub use heavy::HeavyTop;
pub use heavy_in_space::HeavyTopInSpace;
pub use kovalevskaya::KovalevskayaTop;
pub use lagrange::LagrangeTop;
