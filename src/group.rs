//! Groups: up to 32 named sets of atoms, one bit each in the per-atom mask (LAMMPS `group.cpp`).
//! Group `all` is bit 0 and always exists. Membership is static: `group` assigns bits to the atoms
//! present when it is issued; atoms created later join `all` and whatever group their creator says.

use crate::error::{Diag, Result};

pub const MAX_GROUPS: usize = 32;

#[derive(Clone, Debug, PartialEq)]
pub struct Groups {
    /// name of each bit; None for a free slot
    pub names: Vec<Option<String>>,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; MAX_GROUPS];
        names[0] = Some("all".to_string());
        Groups { names }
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
    pub fn require(&self, name: &str) -> Result<u32> {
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
    pub fn find_or_create(&mut self, name: &str) -> Result<u32> {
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
        Ok(b)
    }
}

/// The group and region functions of formulas (doc `variable.rst`, "Group and Region
/// Functions"; LAMMPS `Group::count`, `mass`, `xcm`, `vcm`, `fcm`, `bounds`, `gyration`, `ke`,
/// `angmom`, `torque`, `inertia`, `omega`): `args` is `[group]` or `[group, dim]`, the
/// dimension already checked by the parser; `region` restricts them to the atoms inside it.
/// Centres of mass and the moments about them use unwrapped coordinates, as LAMMPS's.
pub fn function(
    sim: &crate::sim::Sim,
    func: &str,
    args: &[&str],
    region: Option<&str>,
) -> std::result::Result<f64, String> {
    use crate::atoms::V3;
    if sim.domain.is_none() {
        return Err(format!(
            "{func}() needs the simulation box: define it first (LAMMPS: Variable evaluation before simulation box is defined)"
        ));
    }
    let gname = args.first().copied().unwrap_or("");
    let bit = sim
        .groups
        .bit(gname)
        .ok_or_else(|| format!("group {gname} in a formula does not exist"))?;
    let reg = match region {
        None => None,
        Some(r) => Some(
            sim.regions
                .get(r)
                .ok_or_else(|| format!("region {r} in a formula does not exist"))?,
        ),
    };
    let a = &sim.atoms;
    let members: Vec<usize> = (0..a.len())
        .filter(|&i| a.mask[i] & bit != 0 && reg.is_none_or(|r| r.contains(&a.x[i])))
        .collect();
    let dim = args.get(1).copied().unwrap_or("");
    let axis = |d: &str| match d.as_bytes().first() {
        Some(b'x') => 0,
        Some(b'y') => 1,
        _ => 2,
    };
    let unwrapped = |i: usize| match &sim.domain {
        Some(d) => d.unmap(&a.x[i], &a.image[i]),
        None => a.x[i],
    };
    let masstotal: f64 = members.iter().map(|&i| a.rmass[i]).sum();
    let xcm = || -> V3 {
        let mut s = V3::zeros();
        for &i in &members {
            s += a.rmass[i] * unwrapped(i);
        }
        if masstotal > 0.0 {
            s / masstotal
        } else {
            s
        }
    };
    let inertia = |c: V3| -> [[f64; 3]; 3] {
        let mut t = [[0.0; 3]; 3];
        for &i in &members {
            let d = unwrapped(i) - c;
            let m = a.rmass[i];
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
    };
    let angmom = |c: V3| -> V3 {
        let mut l = V3::zeros();
        for &i in &members {
            l += a.rmass[i] * (unwrapped(i) - c).cross(&a.v[i]);
        }
        l
    };
    Ok(match func {
        "count" => members.len() as f64,
        "mass" => masstotal,
        "charge" => return Err("atom_style sphere has no charge".into()),
        "xcm" => xcm()[axis(dim)],
        "vcm" => {
            let mut p = V3::zeros();
            for &i in &members {
                p += a.rmass[i] * a.v[i];
            }
            if masstotal > 0.0 {
                p[axis(dim)] / masstotal
            } else {
                0.0
            }
        }
        "fcm" => members.iter().map(|&i| a.f[i][axis(dim)]).sum(),
        "bound" => {
            // LAMMPS starts from +-1e20: an empty group gives xmin = 1e20, xmax = -1e20
            let k = axis(dim);
            let xs = members.iter().map(|&i| a.x[i][k]);
            if dim.ends_with("min") {
                xs.fold(1.0e20, f64::min)
            } else {
                xs.fold(-1.0e20, f64::max)
            }
        }
        "gyration" => {
            let c = xcm();
            let s: f64 = members
                .iter()
                .map(|&i| a.rmass[i] * (unwrapped(i) - c).norm_squared())
                .sum();
            if masstotal > 0.0 {
                (s / masstotal).sqrt()
            } else {
                0.0
            }
        }
        "ke" => {
            let s: f64 = members
                .iter()
                .map(|&i| a.rmass[i] * a.v[i].norm_squared())
                .sum();
            // mvv2e = 1 in lj and si, the unit systems sable supports
            0.5 * s
        }
        "angmom" => angmom(xcm())[axis(dim)],
        "torque" => {
            let c = xcm();
            let mut t = V3::zeros();
            for &i in &members {
                t += (unwrapped(i) - c).cross(&a.f[i]);
            }
            t[axis(dim)]
        }
        "inertia" => {
            let t = inertia(xcm());
            let b = dim.as_bytes();
            let ax = |c: u8| (c - b'x') as usize;
            t[ax(b[0])][ax(b[1])]
        }
        "omega" => {
            let c = xcm();
            let i3 = nalgebra::Matrix3::from_fn(|r, k| inertia(c)[r][k]);
            let det = i3.determinant();
            if det <= 1.0e-6 {
                return Err(format!(
                    "omega() of group {gname}: its inertia tensor is singular (a point, a line or a plane of atoms), which sable does not handle yet"
                ));
            }
            let inv = i3.try_inverse().ok_or("singular inertia tensor")?;
            (inv * angmom(c))[axis(dim)]
        }
        other => return Err(format!("group function {other}() is not known to sable")),
    })
}
