//! The DEM engine: neighbor list, pair forces, and the velocity-Verlet run loop.

pub mod force;
pub mod neighbor;
pub mod verlet;
