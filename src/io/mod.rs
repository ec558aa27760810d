//! Input and output files: thermo and log lines, dumps, data files, restart files.

pub mod data;
pub mod dump;
pub mod files;
pub mod frames;
pub mod output;
pub mod restart;
pub mod scratch;
pub mod thermo;

// the reader of LAMMPS dumps, in the primitives crate (crates/sable-core) as `sable analyze` reads
// dumps too
pub use sable_core::dump_read;
