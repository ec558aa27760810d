//! Groups: up to 32 named sets of atoms, one bit each in the per-atom mask (LAMMPS `group.cpp`).
//! Group `all` is bit 0 and always exists. A static group's membership is set by the `group`
//! commands: bits assigned to the atoms present when it is issued; atoms created later join `all`
//! and whatever group their creator says. A dynamic group (`group ID dynamic`) has the rule of
//! LAMMPS's `FixGroup` instead, which the run applies ([`Dynamic`]).

use crate::error::{Diag, Result};

pub(crate) const MAX_GROUPS: usize = 32;

#[derive(Clone, Debug, PartialEq)]
pub struct Groups {
    /// name of each bit; None for a free slot
    pub names: Vec<Option<String>>,
    /// the rule of each dynamic group, by bit; None for a static group
    pub dynamic: Vec<Option<Dynamic>>,
}

/// The rule of a dynamic group (`group ID dynamic PARENT ...`, LAMMPS `FixGroup`): at each
/// run's setup and on the steps that are multiples of `every`, after the forces and before
/// the `post_force` fixes, an atom is in the group when it is in the parent group, inside the
/// region, and the atom-style variable is not zero (those given).
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamic {
    pub parent: String,
    pub region: Option<String>,
    pub var: Option<String>,
    pub every: i64,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; MAX_GROUPS];
        names[0] = Some("all".to_string());
        Groups {
            names,
            dynamic: vec![None; MAX_GROUPS],
        }
    }
}

impl Groups {
    pub fn bit(&self, name: &str) -> Option<u32> {
        self.names
            .iter()
            .position(|n| n.as_deref() == Some(name))
            .map(|k| 1u32 << k)
    }

    /// The bit of a group that must exist.
    pub(crate) fn require(&self, name: &str) -> Result<u32> {
        self.bit(name).ok_or_else(|| {
            let known: Vec<&str> = self.names.iter().flatten().map(|s| s.as_str()).collect();
            let mut d = Diag::new(format!(
                "no group with this ID: defined groups are {}",
                known.join(", ")
            ))
            .word(name);
            if let Some(h) = crate::error::did_you_mean(name, known.iter().copied()) {
                d = d.help(h);
            }
            d
        })
    }

    /// The bit of `name`, creating the group if needed.
    pub(crate) fn find_or_create(&mut self, name: &str) -> Result<u32> {
        if let Some(b) = self.bit(name) {
            return Ok(b);
        }
        let slot =
            self.names.iter().position(|n| n.is_none()).ok_or_else(|| {
                Diag::new("too many groups: LAMMPS and sable allow 32").word(name)
            })?;
        self.names[slot] = Some(name.to_string());
        Ok(1 << slot)
    }

    pub fn delete(&mut self, name: &str) -> Result<u32> {
        if name == "all" {
            return Err(Diag::new("group all cannot be deleted").word(name));
        }
        let b = self.require(name)?;
        self.names[b.trailing_zeros() as usize] = None;
        self.dynamic[b.trailing_zeros() as usize] = None;
        Ok(b)
    }

    /// The rule of group `bit` (one bit), if it is dynamic.
    pub fn dynamic_rule(&self, bit: u32) -> Option<&Dynamic> {
        self.dynamic
            .get(bit.trailing_zeros() as usize)
            .and_then(|d| d.as_ref())
    }

    /// Is group `bit` (one bit) dynamic?
    pub fn is_dynamic(&self, bit: u32) -> bool {
        self.dynamic_rule(bit).is_some()
    }
}

/// The atoms of a group (and region) with LAMMPS's `Group` sums over them, in atom order:
/// `mass`, `xcm`, `vcm`, `angmom`, `inertia`, `omega` (used by the formula functions and by
/// `velocity ... mom/rot`, `zero`).
pub(crate) struct Members<'a> {
    atoms: &'a crate::atoms::Atoms,
    domain: Option<&'a crate::domain::Domain>,
    pub index: Vec<usize>,
}

impl<'a> Members<'a> {
    pub fn of(
        atoms: &'a crate::atoms::Atoms,
        domain: Option<&'a crate::domain::Domain>,
        bit: u32,
        region: Option<&crate::domain::Region>,
    ) -> Self {
        let a = atoms;
        let index = (0..a.len())
            .filter(|&i| a.mask[i] & bit != 0 && region.is_none_or(|r| r.contains(&a.x[i])))
            .collect();
        Members {
            atoms,
            domain,
            index,
        }
    }
    /// Position with the image flags applied (LAMMPS `Domain::unmap`).
    pub fn unwrapped(&self, i: usize) -> crate::atoms::V3 {
        let a = self.atoms;
        match self.domain {
            Some(d) => d.unmap(&a.x[i], &a.image[i]),
            None => a.x[i],
        }
    }
    pub fn mass(&self) -> f64 {
        self.index.iter().map(|&i| self.atoms.rmass[i]).sum()
    }
    /// Centre of mass of the unwrapped positions (zero for no mass, as LAMMPS leaves it).
    pub fn xcm(&self, masstotal: f64) -> crate::atoms::V3 {
        let mut s = crate::atoms::V3::zeros();
        for &i in &self.index {
            s += self.atoms.rmass[i] * self.unwrapped(i);
        }
        if masstotal > 0.0 {
            s / masstotal
        } else {
            s
        }
    }
    pub(crate) fn vcm(&self, masstotal: f64) -> crate::atoms::V3 {
        let a = self.atoms;
        let mut p = crate::atoms::V3::zeros();
        for &i in &self.index {
            p += a.v[i] * a.rmass[i];
        }
        if masstotal > 0.0 {
            p / masstotal
        } else {
            p
        }
    }
    /// Angular momentum about `c`.
    pub(crate) fn angmom(&self, c: crate::atoms::V3) -> crate::atoms::V3 {
        let a = self.atoms;
        let mut l = crate::atoms::V3::zeros();
        for &i in &self.index {
            l += a.rmass[i] * (self.unwrapped(i) - c).cross(&a.v[i]);
        }
        l
    }
    /// Inertia tensor about `c` (point masses, as LAMMPS's `Group::inertia`).
    pub(crate) fn inertia(&self, c: crate::atoms::V3) -> [[f64; 3]; 3] {
        let mut t = [[0.0; 3]; 3];
        for &i in &self.index {
            let d = self.unwrapped(i) - c;
            let m = self.atoms.rmass[i];
            t[0][0] += m * (d.y * d.y + d.z * d.z);
            t[1][1] += m * (d.x * d.x + d.z * d.z);
            t[2][2] += m * (d.x * d.x + d.y * d.y);
            t[0][1] -= m * d.x * d.y;
            t[1][2] -= m * d.y * d.z;
            t[0][2] -= m * d.x * d.z;
        }
        t[1][0] = t[0][1];
        t[2][1] = t[1][2];
        t[2][0] = t[0][2];
        t
    }
}

/// Angular velocity from angular momentum and inertia (LAMMPS `Group::omega`: the inverse by
/// cofactors over the determinant). A singular tensor (all atoms on a line or at a point,
/// determinant <= 1e-6), which LAMMPS treats through its principal axes, is an error here.
pub fn omega(
    l: crate::atoms::V3,
    t: &[[f64; 3]; 3],
) -> std::result::Result<crate::atoms::V3, String> {
    let det =
        t[0][0] * t[1][1] * t[2][2] + t[0][1] * t[1][2] * t[2][0] + t[0][2] * t[1][0] * t[2][1]
            - t[0][0] * t[1][2] * t[2][1]
            - t[0][1] * t[1][0] * t[2][2]
            - t[2][0] * t[1][1] * t[0][2];
    if det <= 1.0e-6 {
        return Err(
            "the group's inertia tensor is singular (its atoms on a line or at a point), which sable does not handle yet".into(),
        );
    }
    let mut inv = [[0.0; 3]; 3];
    inv[0][0] = t[1][1] * t[2][2] - t[1][2] * t[2][1];
    inv[0][1] = -(t[0][1] * t[2][2] - t[0][2] * t[2][1]);
    inv[0][2] = t[0][1] * t[1][2] - t[0][2] * t[1][1];
    inv[1][0] = -(t[1][0] * t[2][2] - t[1][2] * t[2][0]);
    inv[1][1] = t[0][0] * t[2][2] - t[0][2] * t[2][0];
    inv[1][2] = -(t[0][0] * t[1][2] - t[0][2] * t[1][0]);
    inv[2][0] = t[1][0] * t[2][1] - t[1][1] * t[2][0];
    inv[2][1] = -(t[0][0] * t[2][1] - t[0][1] * t[2][0]);
    inv[2][2] = t[0][0] * t[1][1] - t[0][1] * t[1][0];
    for row in &mut inv {
        for v in row {
            *v /= det;
        }
    }
    Ok(crate::atoms::V3::new(
        inv[0][0] * l.x + inv[0][1] * l.y + inv[0][2] * l.z,
        inv[1][0] * l.x + inv[1][1] * l.y + inv[1][2] * l.z,
        inv[2][0] * l.x + inv[2][1] * l.y + inv[2][2] * l.z,
    ))
}

/// The group and region functions of formulas (doc `variable.rst`, "Group and Region
/// Functions"; LAMMPS `Group::count`, `mass`, `xcm`, `vcm`, `fcm`, `bounds`, `gyration`, `ke`,
/// `angmom`, `torque`, `inertia`, `omega`): `args` is `[group]` or `[group, dim]`, the
/// dimension already checked by the parser; `region` restricts them to the atoms inside it.
/// Centres of mass and the moments about them use unwrapped coordinates, as LAMMPS's.
pub fn function(
    atoms: &crate::atoms::Atoms,
    domain: Option<&crate::domain::Domain>,
    groups: &Groups,
    regions: &indexmap::IndexMap<String, crate::domain::Region>,
    func: &str,
    args: &[&str],
    region: Option<&str>,
) -> std::result::Result<f64, String> {
    use crate::atoms::V3;
    if domain.is_none() {
        return Err(format!(
            "{func}() needs the simulation box: define it first (LAMMPS: Variable evaluation before simulation box is defined)"
        ));
    }
    let gname = args.first().copied().unwrap_or("");
    let bit = groups
        .bit(gname)
        .ok_or_else(|| format!("group {gname} in a formula does not exist"))?;
    let reg = match region {
        None => None,
        Some(r) => Some(
            regions
                .get(r)
                .ok_or_else(|| format!("region {r} in a formula does not exist"))?,
        ),
    };
    let g = Members::of(atoms, domain, bit, reg);
    let a = atoms;
    let dim = args.get(1).copied().unwrap_or("");
    let axis = |d: &str| match d.as_bytes().first() {
        Some(b'x') => 0,
        Some(b'y') => 1,
        _ => 2,
    };
    let masstotal = g.mass();
    Ok(match func {
        "count" => g.index.len() as f64,
        "mass" => masstotal,
        "charge" => return Err("atom_style sphere has no charge".into()),
        "xcm" => g.xcm(masstotal)[axis(dim)],
        "vcm" => g.vcm(masstotal)[axis(dim)],
        "fcm" => g.index.iter().map(|&i| a.f[i][axis(dim)]).sum(),
        "bound" => {
            // LAMMPS starts from +-1e20: an empty group gives xmin = 1e20, xmax = -1e20
            let k = axis(dim);
            let xs = g.index.iter().map(|&i| a.x[i][k]);
            if dim.ends_with("min") {
                xs.fold(1.0e20, f64::min)
            } else {
                xs.fold(-1.0e20, f64::max)
            }
        }
        "gyration" => {
            let c = g.xcm(masstotal);
            let s: f64 = g
                .index
                .iter()
                .map(|&i| (g.unwrapped(i) - c).norm_squared() * a.rmass[i])
                .sum();
            if masstotal > 0.0 {
                (s / masstotal).sqrt()
            } else {
                0.0
            }
        }
        "ke" => {
            let s: f64 = g
                .index
                .iter()
                .map(|&i| a.v[i].norm_squared() * a.rmass[i])
                .sum();
            // mvv2e = 1 in lj and si, the unit systems sable supports
            0.5 * s
        }
        "angmom" => g.angmom(g.xcm(masstotal))[axis(dim)],
        "torque" => {
            let c = g.xcm(masstotal);
            let mut t = V3::zeros();
            for &i in &g.index {
                t += (g.unwrapped(i) - c).cross(&a.f[i]);
            }
            t[axis(dim)]
        }
        "inertia" => {
            let t = g.inertia(g.xcm(masstotal));
            let b = dim.as_bytes();
            let ax = |c: u8| (c - b'x') as usize;
            t[ax(b[0])][ax(b[1])]
        }
        "omega" => {
            let c = g.xcm(masstotal);
            omega(g.angmom(c), &g.inertia(c))
                .map_err(|m| format!("omega() of group {gname}: {m}"))?[axis(dim)]
        }
        other => return Err(format!("group function {other}() is not known to sable")),
    })
}
