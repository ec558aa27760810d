//! `run N`: the run loop (LAMMPS `Verlet::run` with `Output`): the plan of what the run
//! computes ([`plan`]), the velocity-Verlet loop over the engine, the styles and the outputs
//! ([`verlet`]), and, apart from it, the stability checks ([`stability`]), the signals that
//! stop a run ([`signals`]), the progress line ([`progress`]) and when the atoms are sorted
//! ([`sort`]). The engine it drives ([`crate::engine`]) names no style and no deck.

pub mod check;
pub mod plan;
pub mod progress;
pub mod signals;
pub mod sort;
pub mod stability;
pub mod verlet;
