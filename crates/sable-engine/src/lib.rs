//! The engine and physics layers of sable (issue 18), below the styles and the deck: what a run
//! steps ([`system::System`]: LAMMPS's `Atom`, `Domain`, `Neighbor` and `Update` parts), the
//! neighbor lists rebuilt by the skin criterion with the contact history that survives the
//! rebuilds ([`neighbor`]), the pair force passes ([`force`], and [`lubricate`] for the
//! lubrication), the spatial sort ([`sort`]), and
//! the contact laws as kernels over per-atom columns ([`physics`]). A crate of its own, on
//! sable-core only, so that the compiler refuses an import of a style, an output or the deck.
//!
//! The root crate `sable` re-exports these modules under their old paths (`sable::engine::
//! neighbor`, `sable::pair::gran`, ...).

// Errors are `Diag` values carrying file, line, command, word and help: large, but only on the
// cold path (hot loops never return `Result`), so boxing them would buy nothing.
#![allow(clippy::result_large_err)]
// Component loops `for d in 0..3` index several arrays at once; iterators would hide that.
#![allow(clippy::needless_range_loop)]
// Every public item says what it is (issue 18, point 7).
#![warn(missing_docs)]

pub(crate) use sable_core::{atoms, domain, error, threads};

pub mod force;
pub mod lubricate;
pub mod neighbor;
pub mod physics;
pub mod sort;
pub mod system;
pub mod timer;
