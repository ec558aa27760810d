//! `pair_style gran/hooke` (LAMMPS `PairGranHooke`): Hookean contacts with tangential damping
//! only, no shear history. The struct is [`GranPair`], as LAMMPS's class derives from
//! `PairGranHookeHistory`.

use super::gran::GranLaw;
use super::gran_hooke_history::GranPair;
use super::PairEntry;
use crate::style::{Status, StyleInfo};

pub const ENTRY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "gran/hooke",
        status: Status::Done,
        summary: "Hookean contact, tangential damping only (no shear history)",
        usage: "pair_style gran/hooke Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]",
        notes: "`Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]`",
    },
    create: |a, ntypes| GranPair::create(GranLaw::Hooke, a, ntypes),
};
