//! sable: runs LAMMPS input decks for granular matter on a native DEM engine.
//!
//! The pipeline follows LAMMPS: [`input`] reads a deck into commands; [`commands`] holds the one
//! table of commands and validates each into the state of [`sim::Sim`]; at each `run`,
//! [`run::plan::Plan`] decides what must be computed and [`run::verlet`] runs LAMMPS's Verlet
//! loop: the styles' hooks ([`fix`], [`compute`], [`pair`]) and the [`engine`] (the crate
//! sable-engine) over the per-atom columns of [`atoms::Atoms`]; [`io`] writes thermo, dumps and
//! restart files. docs/architecture.md has the layers.

// Errors are `Diag` values carrying file, line, command, word and help: large, but only on the
// cold path (hot loops never return `Result`), so boxing them would buy nothing.
#![allow(clippy::result_large_err)]
// Component loops `for d in 0..3` index several arrays at once; iterators would hide that.
#![allow(clippy::needless_range_loop)]

pub mod commands;
pub mod compute;
pub mod engine;
pub mod fix;
pub mod group;
pub mod input;
pub mod io;
pub mod molecule;
pub mod pair;
pub mod pointers;
pub mod rigid_math;
pub mod run;
pub mod scales;
pub mod sim;
pub mod tools;

// The layers below and beside this crate, each a crate of its own so that the compiler refuses an
// upward import (issue 18): the primitives (crates/sable-core) and `sable analyze`
// (crates/sable-analysis, on the primitives only). Re-exported under their old paths.
pub use sable_analysis as analyze;
pub use sable_core::{
    atoms, domain, error, files, lattice, printf, random, scratch, style, threads, units,
};

pub use error::{Diag, Result};
pub use sim::Sim;

/// The version line printed at start.
pub fn banner() -> String {
    format!(
        "sable {} (reads LAMMPS 22 Jul 2025 decks and the 2013 granular forms)",
        env!("CARGO_PKG_VERSION")
    )
}

/// Run a deck given as text, capturing all output; for tests and library users.
pub fn run_deck_text(name: &str, text: &str) -> (Sim, Result<()>) {
    run_deck_text_with_budget(name, text, None)
}

/// [`run_deck_text`] stopping with an error after `budget` commands, each run cut to 10 steps
/// (for made-up decks, whose loops may never end and whose runs may be long).
pub fn run_deck_text_with_budget(name: &str, text: &str, budget: Option<u64>) -> (Sim, Result<()>) {
    let mut sim = Sim::new(io::output::Output::capturing());
    sim.control.budget = budget;
    if budget.is_some() {
        sim.max_run_steps = Some(10);
    }
    let r = input::run_source(&mut sim, name, text);
    io::dump::close_all(&mut sim);
    (sim, r)
}
