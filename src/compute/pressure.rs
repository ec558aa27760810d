//! `compute ID group pressure TEMP-ID` (doc `compute_pressure.rst`, LAMMPS
//! `ComputePressure`): the scalar pressure (dof kB T + tr W) / (3 V), T and dof from its
//! temperature compute, W the pair virial (walls and gravity add none).

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::engine::force::Needs;
use crate::error::{Diag, Result};
use crate::fix::Reads;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "pressure",
        status: Status::Done,
        summary: "pressure from a temperature compute, global scalar",
        usage: "compute ID group pressure temp-ID",
        notes: "scalar; the pair virial is summed only on the steps where a reader reads it \
        (thermo, dumps, fix ave/*, fix print, through variables at any depth: plan::readers); a \
        read on another step is refused, as LAMMPS refuses it",
    },
    create,
};

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let temp = c.args.word(0, "the ID of a temperature compute")?;
    if !sim.computes().contains_key(temp) {
        return Err(c.plain(
            Diag::new("no compute with this ID (the temperature compute of pressure)").word(temp),
        ));
    }
    Ok(Box::new(Pressure {
        temp: temp.to_string(),
    }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pressure {
    /// the temperature compute of the kinetic term
    pub temp: String,
}

impl Pressure {
    /// The pressure of the default compute `thermo_press`, on `thermo_temp`.
    pub fn new(temp: &str) -> Pressure {
        Pressure {
            temp: temp.to_string(),
        }
    }
}

impl ComputeStyle for Pressure {
    fn shape(&self) -> Shape {
        Shape::scalar(true)
    }
    fn reset_temperature(&mut self, id: &str) -> bool {
        self.temp = id.to_string();
        true
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        // LAMMPS ComputePressure::compute_scalar: (dof kB T + tr W) / 3 / V; walls and gravity
        // add no virial
        let t = super::eval::scalar(sim, &self.temp)?;
        let dof = super::eval::dof(sim, &self.temp);
        let id = &c.id;
        let w = sim.virial().ok_or_else(|| {
            Diag::new(format!(
                "the pair virial of compute {id} (pressure) was not computed at step {}: it is summed on the steps where thermo, a dump, fix ave/* or fix print reads it, and this read is none of them (LAMMPS stops too: 'Virial was not tallied on needed timestep')",
                sim.sys().step
            ))
            .word(format!("c_{id}"))
        })?;
        // as LAMMPS rounds it: times the inverse volume (nktv2p = 1 in the units sable has)
        let inv_volume = 1.0 / sim.sys().domain()?.volume();
        if sim.dimension() == 2 {
            // 2d: the area, and the xx + yy trace over 2
            return Ok((dof * sim.units().boltz() * t + w[0] + w[1]) / 2.0 * inv_volume);
        }
        Ok((dof * sim.units().boltz() * t + w[0] + w[1] + w[2]) / 3.0 * inv_volume)
    }
    fn needs(&self) -> Needs {
        Needs {
            virial: true,
            ..Needs::default()
        }
    }
    fn reads(&self) -> Vec<Reads<'_>> {
        vec![Reads::Compute(&self.temp)]
    }
}
