//! `units`: what changes with the unit system for a granular deck (doc `units.rst`).
//! sable supports `lj` and `si`; granular decks use one of them (the report uses `si` with
//! dimensionless values: d = 1, rho = 1, g = 1).

/// The `units` style of a deck.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    /// `lj`: reduced units (Boltzmann constant 1)
    Lj,
    /// `si`: kilograms, metres, seconds
    Si,
}

impl Units {
    /// The word of the `units` command.
    pub fn name(self) -> &'static str {
        match self {
            Units::Lj => "lj",
            Units::Si => "si",
        }
    }
    /// Boltzmann constant (for `temp`)
    pub fn boltz(self) -> f64 {
        match self {
            Units::Lj => 1.0,
            Units::Si => 1.3806504e-23, // LAMMPS still uses the CODATA 2006 value
        }
    }
    /// default `timestep`
    pub fn default_dt(self) -> f64 {
        match self {
            Units::Lj => 0.005,
            Units::Si => 1.0e-8,
        }
    }
    /// default `neighbor` skin (LAMMPS: 0.3 sigma in lj, 0.001 m in si)
    pub fn default_skin(self) -> f64 {
        match self {
            Units::Lj => 0.3,
            Units::Si => 0.001,
        }
    }
    /// default `thermo_modify norm`
    pub fn default_norm(self) -> bool {
        matches!(self, Units::Lj)
    }
}

/// Unit systems LAMMPS has that sable does not (for a clear message).
pub const NOT_YET: &[&str] = &["real", "metal", "cgs", "electron", "micro", "nano"];
