//! The DEM engine, the crate sable-engine: the state it steps ([`system`]), the neighbor lists,
//! the pair forces and the spatial sort of the atoms. The run loop that drives it is
//! [`crate::run`].

pub use sable_engine::timer::Timers;
pub use sable_engine::{force, neighbor, physics, sort, system};
