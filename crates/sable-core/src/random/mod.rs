//! LAMMPS's random number generators, re-written so that the same seed gives the same beads.

pub mod mars;
pub mod park;
