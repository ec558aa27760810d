//! The table of compute styles (LAMMPS's `ComputeStyle(name, class)` registry): every style's
//! entry, from its own file, the computes thermo output creates, and the styles LAMMPS has that
//! sable does not. The `compute` command, thermo, `sable commands` and docs/commands.md read
//! it; no style does.

use super::*;
use crate::error::Result;
use indexmap::IndexMap;
use std::sync::OnceLock;

/// Every compute style of sable, in the order of docs/commands.md.
pub const ENTRIES: &[&ComputeEntry] = &[
    &temp::ENTRY,
    &temp_sphere::ENTRY,
    &pe::ENTRY,
    &pressure::ENTRY,
    &ke::ENTRY,
    &erotate_sphere::ENTRY,
    &stress_atom::ENTRY,
    &displace_atom::ENTRY,
    &msd::ENTRY,
    &com::ENTRY,
    &reduce::ENTRY,
    &property_atom::ENTRY,
    &contact_atom::ENTRY,
    &coord_atom::ENTRY,
    &pair_local::ENTRY,
    &property_local::ENTRY,
    &chunk_atom::ENTRY,
];

/// The compute styles by name, gathered from the entries of their files.
pub fn styles() -> &'static IndexMap<&'static str, &'static ComputeEntry> {
    static T: OnceLock<IndexMap<&'static str, &'static ComputeEntry>> = OnceLock::new();
    T.get_or_init(|| ENTRIES.iter().map(|e| (e.info.name, *e)).collect())
}

/// The computes LAMMPS creates at start (with its Output class), which thermo output uses:
/// `thermo_temp` (temp), `thermo_press` (pressure on thermo_temp) and `thermo_pe` (pe), on
/// group `all`.
pub fn defaults() -> [Compute; 3] {
    let make = |id: &str, style: &str, state: Box<dyn ComputeStyle>| Compute {
        info: ComputeInfo {
            id: id.to_string(),
            group: "all".into(),
            groupbit: 1,
            style: style.to_string(),
        },
        state,
    };
    [
        make("thermo_temp", "temp", Box::<temp::Temp>::default()),
        make(
            "thermo_press",
            "pressure",
            Box::new(pressure::Pressure::new("thermo_temp")),
        ),
        make("thermo_pe", "pe", Box::new(pe::Pe)),
    ]
}

/// The entry of compute style `style`, or the error LAMMPS users get for a style sable does not
/// have ("does not support ... yet") or does not know (with the closest name).
pub fn entry(style: &str) -> Result<&'static ComputeEntry> {
    styles().get(style).copied().ok_or_else(|| {
        let known: Vec<&str> = styles().keys().copied().collect();
        crate::style::unknown_style("compute", style, &known, NOT_YET, "see docs/commands.md")
    })
}

/// Compute styles LAMMPS has that sable does not implement yet.
/// (LAMMPS 22 Jul 2025, from its documentation lists and `lmp -h`; accelerated variants such as
/// `/omp` or `/kk` and styles LAMMPS itself has removed are left out.)
pub const NOT_YET: &[&str] = &[
    "ackland/atom",
    "adf",
    "aggregate/atom",
    "angle",
    "angle/local",
    "angmom/chunk",
    "ave/sphere/atom",
    "basal/atom",
    "body/local",
    "bond",
    "bond/local",
    "born/matrix",
    "centro/atom",
    "centroid/stress/atom",
    "chunk/spread/atom",
    "cluster/atom",
    "cna/atom",
    "cnp/atom",
    "com/chunk",
    "composition/atom",
    "count/type",
    "damage/atom",
    "dihedral",
    "dihedral/local",
    "dilatation/atom",
    "dipole",
    "dipole/chunk",
    "dipole/tip4p",
    "dipole/tip4p/chunk",
    "dpd",
    "dpd/atom",
    "edpd/temp/atom",
    "efield/atom",
    "efield/wolf/atom",
    "entropy/atom",
    "erotate/asphere",
    "erotate/rigid",
    "erotate/sphere/atom",
    "event/displace",
    "fabric",
    "fep",
    "fep/ta",
    "force/tally",
    "fragment/atom",
    "gaussian/grid/local",
    "global/atom",
    "group/group",
    "gyration",
    "gyration/chunk",
    "gyration/shape",
    "gyration/shape/chunk",
    "heat/flux",
    "heat/flux/tally",
    "heat/flux/virial/tally",
    "hexorder/atom",
    "hma",
    "improper",
    "improper/local",
    "inertia/chunk",
    "ke/atom",
    "ke/atom/eff",
    "ke/eff",
    "ke/rigid",
    "mliap",
    "momentum",
    "msd/chunk",
    "msd/nongauss",
    "nbond/atom",
    "omega/chunk",
    "orientorder/atom",
    "pace",
    "pair",
    "pe/atom",
    "pe/mol/tally",
    "pe/tally",
    "plasticity/atom",
    "pod/atom",
    "pod/global",
    "pod/local",
    "podd/atom",
    "pressure/alchemy",
    "pressure/cylinder",
    "pressure/uef",
    "property/chunk",
    "property/grid",
    "ptm/atom",
    "rattlers/atom",
    "rdf",
    "reaxff/atom",
    "reduce/chunk",
    "reduce/region",
    "rheo/property/atom",
    "rigid/local",
    "saed",
    "slcsa/atom",
    "slice",
    "smd/contact/radius",
    "smd/damage",
    "smd/hourglass/error",
    "smd/internal/energy",
    "smd/plastic/strain",
    "smd/plastic/strain/rate",
    "smd/rho",
    "smd/tlsph/defgrad",
    "smd/tlsph/dt",
    "smd/tlsph/num/neighs",
    "smd/tlsph/shape",
    "smd/tlsph/strain",
    "smd/tlsph/strain/rate",
    "smd/tlsph/stress",
    "smd/triangle/vertices",
    "smd/ulsph/effm",
    "smd/ulsph/num/neighs",
    "smd/ulsph/strain",
    "smd/ulsph/strain/rate",
    "smd/ulsph/stress",
    "smd/vol",
    "sna/atom",
    "sna/grid",
    "sna/grid/local",
    "snad/atom",
    "snap",
    "snav/atom",
    "sph/e/atom",
    "sph/rho/atom",
    "sph/t/atom",
    "spin",
    "stress/cartesian",
    "stress/cylinder",
    "stress/mop",
    "stress/mop/profile",
    "stress/spherical",
    "stress/tally",
    "tdpd/cc/atom",
    "temp/asphere",
    "temp/body",
    "temp/chunk",
    "temp/com",
    "temp/cs",
    "temp/deform",
    "temp/deform/eff",
    "temp/drude",
    "temp/eff",
    "temp/partial",
    "temp/profile",
    "temp/ramp",
    "temp/region",
    "temp/region/eff",
    "temp/rotate",
    "temp/uef",
    "ti",
    "torque/chunk",
    "vacf",
    "vacf/chunk",
    "vcm/chunk",
    "viscosity/cos",
    "voronoi/atom",
    "xrd",
];

/// Create `compute ID group style args` from its table entry (`a`: the words from the style
/// on); errors in the words of a known style name the style: "compute stress/atom: ...".
pub fn create(
    sim: &mut dyn Pointers,
    id: &str,
    group: &str,
    groupbit: u32,
    a: &Args,
) -> Result<Compute> {
    let style = a.word(0, "a compute style")?;
    let entry = entry(style)?;
    let ca = ComputeArgs {
        id,
        group,
        groupbit,
        args: &a.from(1),
        origin: a.origin,
    };
    let state = (entry.create)(sim, &ca)
        .map_err(|e| e.in_command(a.origin, &format!("compute {style}")))?;
    Ok(Compute {
        info: ComputeInfo {
            id: id.to_string(),
            group: group.to_string(),
            groupbit,
            style: style.to_string(),
        },
        state,
    })
}
