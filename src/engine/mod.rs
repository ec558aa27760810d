//! The DEM engine: the state it steps ([`system`]), the neighbor lists, the pair forces, the
//! spatial sort of the atoms, and the velocity-Verlet run loop ([`verlet`]) with, apart from
//! it, the stability checks ([`stability`]), the signals that stop a run ([`signals`]) and the
//! progress line ([`progress`]).

pub mod force;
pub mod neighbor;
pub mod progress;
pub mod signals;
pub mod sort;
pub mod stability;
pub mod system;
pub mod verlet;

/// Time spent per section, as LAMMPS's "MPI task timing breakdown".
#[derive(Clone, Debug, Default)]
pub struct Timers {
    pub pair: f64,
    pub neigh: f64,
    pub comm: f64,
    pub output: f64,
    pub modify: f64,
}
