//! `compute ID group property/atom attr1 attr2 ...` (doc `compute_property_atom.rst`, LAMMPS
//! `ComputePropertyAtom`): per-atom attributes of atom_style sphere ([`super::attr`]), a
//! per-atom vector for one attribute, else one column each.

use super::attr::{self, Attr};
use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::engine::force::Needs;
use crate::error::{Diag, Result};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "property/atom",
        status: Status::Partial,
        summary: "per-atom attributes (id type mass x xu ix vx fx radius diameter omegax tqx ...): a vector for one, else columns",
        usage: "compute ID group property/atom input1 input2 ...",
        notes: "the attributes of atom_style sphere: `id type mass x y z xs ys zs xu yu zu ix iy \
        iz vx vy vz fx fy fz radius diameter omegax omegay omegaz tqx tqy tqz proc`",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let s = c.args;
    if s.is_empty() {
        return Err(Diag::new(
            "expected at least one attribute (id, x, vx, radius ...)",
        ));
    }
    let mut attrs = Vec::new();
    for k in 0..s.len() {
        let w = s.word(k, "an attribute")?;
        match Attr::parse(w) {
            Some(a) if !matches!(a, Attr::Element) => attrs.push(a),
            _ if attr::NOT_IN_SPHERE.contains(&w) => {
                return Err(Diag::new("atom_style sphere has no such per-atom property (LAMMPS: Compute property/atom for atom property that isn't allocated)").word(w))
            }
            _ => {
                let mut d = Diag::new("expected a per-atom attribute (id type mass x y z xu ix vx fx radius diameter omegax tqx ...)").word(w);
                if let Some(h) = crate::error::did_you_mean(w, attr::NAMES.iter().copied()) {
                    d = d.help(h);
                }
                return Err(d);
            }
        }
    }
    Ok(Box::new(PropertyAtom { attrs }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PropertyAtom {
    pub attrs: Vec<Attr>,
}

impl ComputeStyle for PropertyAtom {
    fn shape(&self) -> Shape {
        Shape {
            peratom: Some(Shape::columns(self.attrs.len())),
            ..Shape::scalar(false)
        }
    }
    fn needs(&self) -> Needs {
        Needs {
            torque: self.attrs.iter().any(|a| matches!(a, Attr::Torque(_))),
            ..Needs::default()
        }
    }
    fn compute_peratom(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        let d = sim.sys().domain()?;
        let a = &sim.sys().atoms;
        let n = a.len();
        let width = self.attrs.len();
        let mut data = vec![0.0; n * width];
        for i in 0..n {
            if a.mask[i] & c.groupbit != 0 {
                for (k, at) in self.attrs.iter().enumerate() {
                    data[i * width + k] = at.value(a, d, i);
                }
            }
        }
        Ok(data)
    }
}
