//! The DEM engine: neighbor list, pair forces, spatial sort of the atoms, and the
//! velocity-Verlet run loop.

pub mod force;
pub mod neighbor;
pub mod sort;
pub mod stability;
pub mod system;
pub mod verlet;
