//! `pair_style gran/hertz/history` (LAMMPS `PairGranHertzHistory`): Hertzian contacts (the
//! stiffness and damping scaled by the square root of the overlap) with shear history. The
//! struct is [`GranPair`], as LAMMPS's class derives from `PairGranHookeHistory`.

use super::gran::GranLaw;
use super::gran_hooke_history::GranPair;
use super::PairEntry;
use crate::style::{Status, StyleInfo};

pub const ENTRY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "gran/hertz/history",
        status: Status::Done,
        summary: "Hertzian contact with tangential shear history",
        usage: "pair_style gran/hertz/history Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]",
        notes: "",
    },
    create: |a, ntypes| GranPair::create(GranLaw::HertzHistory, a, ntypes),
};
