//! `lattice` (doc `lattice.rst`, LAMMPS `src/lattice.cpp`): the command's words; the lattice
//! itself is `crate::lattice`.

use crate::domain::Lattice;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;
use crate::units::Units;

pub fn lattice(sim: &mut Sim, a: &Args) -> Result<()> {
    let style = a.word(0, "a lattice style")?;
    let scale = a.positive(1, "the lattice scale")?;
    if style == "none" && a.len() > 2 {
        return Err(Diag::new("lattice none takes only its scale").word(a.w[2].text.clone()));
    }
    let mut o = crate::lattice::LatticeArgs::new();
    let three = |k: usize, what: &str| -> Result<[f64; 3]> {
        Ok([a.f64(k, what)?, a.f64(k + 1, what)?, a.f64(k + 2, what)?])
    };
    let fraction = |v: [f64; 3], k: usize, what: &str| -> Result<[f64; 3]> {
        for (d, x) in v.iter().enumerate() {
            if !(0.0..1.0).contains(x) {
                return Err(Diag::new(format!(
                    "{what} coordinates are fractions of the cell: expected 0 <= x < 1"
                ))
                .word(a.w[k + d].text.clone()));
            }
        }
        Ok(v)
    };
    let mut k = 2;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "origin" => {
                o.origin = Some(fraction(
                    three(k + 1, "an origin coordinate")?,
                    k + 1,
                    "origin",
                )?);
                k += 4;
            }
            "orient" => {
                let d = match a.choice(k + 1, "the orient dimension", &["x", "y", "z"])? {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                for c in 0..3 {
                    o.orient[d][c] = a.int(k + 2 + c, "an integer orient component")?;
                }
                k += 5;
            }
            "spacing" => {
                o.spacing = Some(three(k + 1, "a lattice spacing")?);
                k += 4;
            }
            w @ ("a1" | "a2" | "a3") => {
                let i = (w.as_bytes()[1] - b'1') as usize;
                o.a[i] = Some(three(k + 1, "a primitive vector component")?);
                k += 4;
            }
            "basis" => {
                o.basis.push(fraction(
                    three(k + 1, "a basis coordinate")?,
                    k + 1,
                    "basis",
                )?);
                k += 4;
            }
            "triclinic/general" => {
                return Err(Diag::new("sable has no triclinic boxes").word("triclinic/general"))
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &["origin", "orient", "spacing", "a1", "a2", "a3", "basis"],
                ))
            }
        }
    }
    sim.lattice = Lattice::new(style, scale, sim.units == Units::Lj, sim.dimension, &o)?;
    if style != "none" {
        // LAMMPS prints {:.8}: 8 significant digits
        let mut line = String::from("Lattice spacing in x,y,z =");
        for v in sim.lattice.spacing {
            line.push(' ');
            crate::printf::push_g(&mut line, v, 8);
        }
        sim.out.line(&line);
    }
    Ok(())
}
