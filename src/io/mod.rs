//! Input and output files: thermo and log lines, dumps, data files, restart files.

pub mod data;
pub mod dump;
pub mod dump_read;
pub mod files;
pub mod frames;
pub mod output;
pub mod restart;
pub mod scratch;
pub mod thermo;
