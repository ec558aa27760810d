//! The subcommands beside running a deck: `sable translate`, `sable compare`, `sable check`.
//! Each takes the words after its name and returns the process exit status.

pub mod check;
pub mod compare;
pub mod translate;
