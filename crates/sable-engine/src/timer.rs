//! Time spent per section of a run (LAMMPS `Timer`), for the "MPI task timing breakdown" a run
//! prints at its end.

/// Seconds spent in each section of the run loop.
#[derive(Clone, Debug, Default)]
pub struct Timers {
    /// pair forces (LAMMPS `Pair`)
    pub pair: f64,
    /// neighbor decisions and list builds (`Neigh`)
    pub neigh: f64,
    /// the periodic wrap, shrink-wrap, lost atoms and the sort (`Comm`)
    pub comm: f64,
    /// thermo, dumps and restart files (`Output`)
    pub output: f64,
    /// the fixes' hooks (`Modify`)
    pub modify: f64,
}
