//! The contact laws, as kernels over per-atom columns: the granular laws of
//! `pair_style gran/*` and of the walls ([`gran`], four pairs at a time in [`lanes`]), and the
//! lubrication of `pair_style lubricate` eight pairs at a time ([`lubricate_lanes`]). No list,
//! no style, no deck: the engine's passes and the styles call them.

pub mod gran;
pub mod granular;
pub mod lanes;
pub mod lubricate_lanes;
