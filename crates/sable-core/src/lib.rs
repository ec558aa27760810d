//! The bottom layer of sable (issue 18): the data and primitives every other layer uses, and the
//! file readers `sable analyze` needs, with nothing above them. A crate of its own so that the
//! compiler refuses an import of anything above (the deck, the engine, the styles, the tools).
//!
//! The root crate `sable` re-exports these modules under their old paths (`sable::error`,
//! `sable::atoms`, `sable::io::dump_read`, ...).

// Errors are `Diag` values carrying file, line, command, word and help: large, but only on the
// cold path (hot loops never return `Result`), so boxing them would buy nothing.
#![allow(clippy::result_large_err)]
// Component loops `for d in 0..3` index several arrays at once; iterators would hide that.
#![allow(clippy::needless_range_loop)]
// Every public item says what it is (issue 18, point 7).
#![warn(missing_docs)]

pub mod atoms;
pub mod domain;
pub mod dump_read;
pub mod error;
pub mod files;
pub mod lattice;
pub mod patterns;
pub mod printf;
pub mod random;
pub mod restart_header;
pub mod scratch;
pub mod style;
pub mod threads;
pub mod units;
