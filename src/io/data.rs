//! `read_data` and `write_data` for atom_style sphere (doc `read_data.rst`, `write_data.rst`;
//! docs/lammps-semantics/runtime.md 5.5-5.6).
//!
//! Atoms lines: `id type diameter density x y z [ix iy iz]`, mass = density * 4/3 pi r^3 (the
//! density column holds the mass when the diameter is 0). Velocities lines: `id vx vy vz wx wy wz`.

use crate::atoms::{NewAtom, V3};
use crate::domain::Domain;
use crate::error::{Diag, Result};
use crate::input::args::{parse_f64, parse_i64, Args};
use crate::io::OutputPointers;

/// An error at a line of the data file. The deck's file and line (of the read_data command) come
/// first, as for every command; the data file's place is the start of the message.
fn err_at(file: &str, line: usize, msg: impl Into<String>) -> Diag {
    Diag::new(format!("{file}:{line}: {}", msg.into()))
}

/// Shortest round-trip text of a number, with an exponent for very large or small magnitudes
/// (as the fmt `{}` LAMMPS uses).
pub fn shortest(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

pub(crate) fn read_data_cmd(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    let path = a.word(0, "a data file name")?.to_string();
    if a.len() > 1 {
        return Err(Diag::new(
            "sable does not support read_data keywords yet (add, offset, shift, extra/...)",
        )
        .word(a.w[1].text.clone()));
    }
    if sim.sys().domain.is_some() {
        return Err(Diag::new(
            "read_data into an existing box (add append/merge) is not supported yet",
        ));
    }
    if sim.atom_style().is_none() {
        *sim.parts().atom_style = Some("sphere".into());
    }
    // as LAMMPS: the title line and the comments may hold any byte, the rest must be text
    let text = crate::input::text::read(&path, "cannot read the data file")?;
    let lines = crate::input::text::commented_lines(&path, &text, 1)?;
    let lines: Vec<&str> = lines.iter().map(|l| l.as_str()).collect();
    sim.out().line("Reading data file ...");
    let mut natoms: Option<usize> = None;
    let mut ntypes: Option<usize> = None;
    let mut lo = [None; 3];
    let mut hi = [None; 3];
    // header: until the first section keyword
    let sections = [
        "Atoms",
        "Velocities",
        "Masses",
        "Pair Coeffs",
        "PairIJ Coeffs",
    ];
    let mut i = 1; // line 1 is a comment
    while i < lines.len() {
        let l = lines[i].split('#').next().unwrap().trim();
        if l.is_empty() {
            i += 1;
            continue;
        }
        if sections.iter().any(|s| l.starts_with(s)) {
            break;
        }
        let w: Vec<&str> = l.split_whitespace().collect();
        let ln = i + 1;
        match w.as_slice() {
            [n, "atoms"] => {
                natoms = Some(parse_i64(n).filter(|&v| v >= 0).ok_or_else(|| {
                    err_at(&path, ln, format!("expected a count of atoms, found '{n}'"))
                })? as usize)
            }
            [n, "atom", "types"] => {
                ntypes = Some(parse_i64(n).filter(|&v| v >= 1).ok_or_else(|| {
                    err_at(
                        &path,
                        ln,
                        format!("expected a count of atom types, found '{n}'"),
                    )
                })? as usize)
            }
            [a, b, lohi, hihi]
                if ["xlo", "ylo", "zlo"].contains(lohi)
                    && hihi[..] == format!("{}hi", &lohi[..1]) =>
            {
                let d = (lohi.as_bytes()[0] - b'x') as usize;
                lo[d] = Some(parse_f64(a).ok_or_else(|| {
                    err_at(
                        &path,
                        ln,
                        format!("expected a number for {lohi}, found '{a}'"),
                    )
                })?);
                hi[d] = Some(parse_f64(b).ok_or_else(|| {
                    err_at(
                        &path,
                        ln,
                        format!("expected a number for {hihi}, found '{b}'"),
                    )
                })?);
            }
            [_, _, _, "xy", "xz", "yz"] => {
                return Err(err_at(
                    &path,
                    ln,
                    "triclinic boxes are not supported by sable",
                ))
            }
            _ => {
                if w.iter().any(|x| {
                    [
                        "bonds",
                        "angles",
                        "dihedrals",
                        "impropers",
                        "ellipsoids",
                        "lines",
                        "triangles",
                        "bodies",
                    ]
                    .contains(x)
                }) {
                    return Err(err_at(
                        &path,
                        ln,
                        format!("'{l}': atom_style sphere data files have no such entries"),
                    ));
                }
                return Err(err_at(&path, ln, format!("unknown header line '{l}': expected 'N atoms', 'N atom types' or 'lo hi xlo xhi'")));
            }
        }
        i += 1;
    }
    let natoms = natoms.ok_or_else(|| err_at(&path, 1, "the header has no 'N atoms' line"))?;
    let ntypes = ntypes.ok_or_else(|| err_at(&path, 1, "the header has no 'N atom types' line"))?;
    let mut blo = [0.0; 3];
    let mut bhi = [0.0; 3];
    for d in 0..3 {
        blo[d] = lo[d].unwrap_or(-0.5);
        bhi[d] = hi[d].unwrap_or(0.5);
        if blo[d] >= bhi[d] {
            return Err(err_at(
                &path,
                1,
                format!("box bounds along {} are empty", ["x", "y", "z"][d]),
            ));
        }
    }
    if sim.dimension() == 2 {
        if sim.boundary()[2][0] != crate::domain::Bound::Periodic {
            return Err(Diag::new(
                "a 2d simulation needs a periodic z: boundary ... p (LAMMPS: Cannot run 2d simulation with nonperiodic Z dimension)",
            ));
        }
        if blo[2] >= 0.0 || bhi[2] <= 0.0 {
            return Err(err_at(&path, 1, format!(
                "in 2d the box's z bounds must straddle 0, where every atom sits; the file gives {} {} zlo zhi (LAMMPS: Read_data zlo/zhi for 2d simulation must straddle 0.0)",
                blo[2], bhi[2]
            )));
        }
    }
    let domain = Domain::new(blo, bhi, *sim.boundary()).with_dimension(sim.dimension());
    sim.out().line(&format!(
        "  orthogonal box = ({} {} {}) to ({} {} {})",
        blo[0], blo[1], blo[2], bhi[0], bhi[1], bhi[2]
    ));
    let mut atoms_read = 0usize;
    let mut vel_read = 0usize;
    // (the header's count is not trusted for the allocation: a file may announce more than it has)
    let mut new_atoms: Vec<NewAtom> = Vec::with_capacity(natoms.min(lines.len()));
    // the file line of each atom, for the error on a duplicate id
    let mut atom_lines: Vec<usize> = Vec::with_capacity(natoms.min(lines.len()));
    let mut vels: Vec<(i64, [f64; 6], usize)> = Vec::new();
    while i < lines.len() {
        let l = lines[i].trim();
        let head = l.split('#').next().unwrap().trim();
        if head.is_empty() {
            i += 1;
            continue;
        }
        let sec_line = i + 1;
        let hint = l.split('#').nth(1).map(|s| s.trim());
        i += 1;
        // skip the blank line after the section name, then read exactly the expected count
        let (count, kind) = match head {
            "Atoms" => {
                if let Some(h) = hint {
                    if h != "sphere" {
                        sim.warn(&format!("{path}:{sec_line}: Atoms section is marked '# {h}' but the atom style is sphere"));
                    }
                }
                (natoms, 0)
            }
            "Velocities" => (natoms, 1),
            "Masses" => {
                return Err(err_at(
                    &path,
                    sec_line,
                    "atom_style sphere has per-atom masses: a Masses section is not allowed",
                ))
            }
            "Pair Coeffs" | "PairIJ Coeffs" => {
                return Err(err_at(
                    &path,
                    sec_line,
                    "granular pair styles take no coefficients from a data file",
                ))
            }
            _ => {
                return Err(err_at(
                    &path,
                    sec_line,
                    format!("unknown section '{head}': expected Atoms or Velocities"),
                ))
            }
        };
        let mut got = 0;
        let mut image_flags: Option<bool> = None;
        while got < count && i < lines.len() {
            let raw = lines[i];
            let ln = i + 1;
            i += 1;
            let t = raw.split('#').next().unwrap().trim();
            if t.is_empty() {
                continue;
            }
            let w: Vec<&str> = t.split_whitespace().collect();
            let num = |k: usize, what: &str| -> Result<f64> {
                parse_f64(w[k]).ok_or_else(|| {
                    err_at(
                        &path,
                        ln,
                        format!("expected {what} (a number), found '{}'", w[k]),
                    )
                })
            };
            let int = |k: usize, what: &str| -> Result<i64> {
                parse_i64(w[k]).ok_or_else(|| {
                    err_at(
                        &path,
                        ln,
                        format!("expected {what} (an integer), found '{}'", w[k]),
                    )
                })
            };
            if kind == 0 {
                let with_image = match w.len() {
                    7 => false,
                    10 => true,
                    n => return Err(err_at(&path, ln, format!("an Atoms line of atom_style sphere has 7 or 10 words (id type diameter density x y z [ix iy iz]), this one has {n}"))),
                };
                if *image_flags.get_or_insert(with_image) != with_image {
                    return Err(err_at(
                        &path,
                        ln,
                        "image flags must be given on every Atoms line or on none",
                    ));
                }
                let tag = int(0, "the atom id")?;
                if tag <= 0 {
                    return Err(err_at(
                        &path,
                        ln,
                        format!("atom ids must be positive, found {tag}"),
                    ));
                }
                let ty = int(1, "the atom type")?;
                if ty < 1 || ty as usize > ntypes {
                    return Err(err_at(
                        &path,
                        ln,
                        format!("atom type {ty} is outside 1..{ntypes}"),
                    ));
                }
                let diam = num(2, "the diameter")?;
                let dens = num(3, "the density")?;
                if diam < 0.0 || dens <= 0.0 {
                    return Err(err_at(
                        &path,
                        ln,
                        "the diameter must be >= 0 and the density > 0",
                    ));
                }
                let mut x = V3::new(num(4, "x")?, num(5, "y")?, num(6, "z")?);
                if domain.dimension == 2 && x.z != 0.0 {
                    return Err(err_at(&path, ln, format!(
                        "atom {tag} has z = {}: in 2d every atom sits at z = 0 (LAMMPS: Read_data atom z coord is non-zero for 2d simulation)",
                        x.z
                    )));
                }
                let mut image = [0i32; 3];
                if with_image {
                    for d in 0..3 {
                        image[d] = int(7 + d, "an image flag")? as i32;
                    }
                }
                for d in 0..3 {
                    if domain.periodic(d) {
                        let l = bhi[d] - blo[d];
                        // into the periodic box a length at a time, as LAMMPS; over a million
                        // lengths away all at once, and a billion or more (or not a number) is
                        // an error: the loop would not end
                        let lengths = ((x[d] - blo[d]) / l).floor();
                        if !lengths.is_finite() || lengths.abs() > 1.0e9 {
                            return Err(err_at(&path, ln, format!(
                                "atom {tag} is at {} = {:e}, too far outside the periodic box to be put back in it",
                                ["x", "y", "z"][d], x[d]
                            )));
                        }
                        if lengths.abs() > 1.0e6 {
                            x[d] -= lengths * l;
                            image[d] = image[d].saturating_add(lengths as i32);
                        }
                        while x[d] < blo[d] {
                            x[d] += l;
                            image[d] -= 1;
                        }
                        while x[d] >= bhi[d] {
                            x[d] -= l;
                            image[d] += 1;
                        }
                    } else if x[d] < blo[d] || x[d] > bhi[d] {
                        return Err(err_at(&path, ln, format!("atom {tag} is outside the box along {} (LAMMPS: Did not assign all atoms correctly)", ["x", "y", "z"][d])));
                    }
                }
                let r = 0.5 * diam;
                let rmass = if r > 0.0 {
                    4.0 * std::f64::consts::PI / 3.0 * r * r * r * dens
                } else {
                    dens
                };
                atom_lines.push(ln);
                new_atoms.push(NewAtom {
                    tag,
                    type_: ty as i32,
                    x,
                    v: V3::zeros(),
                    omega: V3::zeros(),
                    radius: r,
                    rmass,
                    image,
                });
                atoms_read += 1;
            } else {
                if w.len() != 7 {
                    return Err(err_at(&path, ln, format!("a Velocities line of atom_style sphere has 7 words (id vx vy vz omegax omegay omegaz), this one has {}", w.len())));
                }
                let tag = int(0, "the atom id")?;
                let mut v = [0.0; 6];
                for k in 0..6 {
                    v[k] = num(1 + k, "a velocity component")?;
                }
                vels.push((tag, v, ln));
                vel_read += 1;
            }
            got += 1;
        }
        if got < count {
            return Err(err_at(
                &path,
                sec_line,
                format!("section {head} has {got} lines, the header announces {count}"),
            ));
        }
    }
    if atoms_read != natoms {
        return Err(err_at(
            &path,
            1,
            format!("the header announces {natoms} atoms but the file has {atoms_read}"),
        ));
    }
    // LAMMPS: "Duplicate atom IDs exist"; here with the lines of both
    let mut seen = std::collections::HashMap::new();
    for (a, &ln) in new_atoms.iter().zip(&atom_lines) {
        if let Some(first) = seen.insert(a.tag, ln) {
            return Err(err_at(
                &path,
                ln,
                format!(
                    "duplicate atom id {}: line {first} has it already (LAMMPS: Duplicate atom IDs exist)",
                    a.tag
                ),
            ));
        }
    }
    let mut index = std::collections::HashMap::new();
    for (k, a) in new_atoms.iter().enumerate() {
        index.insert(a.tag, k);
    }
    for (tag, v, ln) in vels {
        let k = *index.get(&tag).ok_or_else(|| {
            err_at(
                &path,
                ln,
                format!("Velocities line for atom {tag}, which is not in Atoms"),
            )
        })?;
        new_atoms[k].v = V3::new(v[0], v[1], v[2]);
        new_atoms[k].omega = V3::new(v[3], v[4], v[5]);
    }
    sim.sys_mut().domain = Some(domain);
    *sim.parts().ntypes = ntypes;
    let atoms = &mut sim.sys_mut().atoms;
    for a in new_atoms {
        atoms.push(a);
    }
    sim.sys_mut().natoms = sim.sys().atoms.len() as u64;
    // LAMMPS `ReadData::command`: a shrink-wrapped box is wrapped to the atoms read (what
    // `replicate` and the box keywords of thermo and variables see before a run)
    let sys = sim.sys_mut();
    if let Some(d) = sys.domain.as_mut() {
        d.reset_box(&sys.atoms);
    }
    sim.out().line("  reading atoms ...");
    sim.out().line(&format!("  {atoms_read} atoms"));
    if vel_read > 0 {
        sim.out().line("  reading velocities ...");
        sim.out().line(&format!("  {vel_read} velocities"));
    }
    Ok(())
}

pub(crate) fn write_data_cmd(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    let path = a
        .word(0, "a data file name")?
        .replace('*', &sim.sys().step.to_string());
    for k in 1..a.len() {
        match a.word(k, "a keyword")? {
            "nocoeff" | "nofix" | "nolabelmap" => {}
            "pair" => {
                a.choice(k + 1, "ii or ij", &["ii", "ij"])?;
            }
            "ii" | "ij" => {}
            w => {
                return Err(Diag::new(
                    "unknown write_data keyword: expected nocoeff, nofix, pair ii|ij",
                )
                .word(w))
            }
        }
    }
    // LAMMPS wraps atoms (pbc + shrink-wrap) before writing
    let sys = sim.sys_mut();
    let d = sys.domain.as_mut().unwrap();
    d.pbc(&mut sys.atoms);
    d.reset_box(&sys.atoms);
    let d = sim.sys().domain.clone().unwrap();
    crate::pointers::ensure_parent_dir(sim, &path, "the data file")?;
    let at = &sim.sys().atoms;
    let mut s = String::new();
    s.push_str(&format!(
        "LAMMPS data file via write_data, sable {}, timestep = {}, units = {}\n\n",
        env!("CARGO_PKG_VERSION"),
        sim.sys().step,
        sim.units().name()
    ));
    s.push_str(&format!(
        "{} atoms\n{} atom types\n\n",
        at.len(),
        sim.ntypes()
    ));
    for (k, n) in ["x", "y", "z"].iter().enumerate() {
        s.push_str(&format!(
            "{} {} {n}lo {n}hi\n",
            shortest(d.boxlo[k]),
            shortest(d.boxhi[k])
        ));
    }
    s.push_str("\nAtoms # sphere\n\n");
    let mut order: Vec<usize> = (0..at.len()).collect();
    order.sort_by_key(|&i| at.tag[i]);
    for &i in &order {
        let r = at.radius[i];
        let dens = if r > 0.0 {
            at.rmass[i] / (4.0 * std::f64::consts::PI / 3.0 * r * r * r)
        } else {
            at.rmass[i]
        };
        let x = at.x[i];
        let im = at.image[i];
        s.push_str(&format!(
            "{} {} {} {} {} {} {} {} {} {}\n",
            at.tag[i],
            at.type_[i],
            shortest(2.0 * r),
            shortest(dens),
            shortest(x.x),
            shortest(x.y),
            shortest(x.z),
            im[0],
            im[1],
            im[2]
        ));
    }
    s.push_str("\nVelocities\n\n");
    for &i in &order {
        let (v, w) = (at.v[i], at.omega[i]);
        s.push_str(&format!(
            "{} {} {} {} {} {} {}\n",
            at.tag[i],
            shortest(v.x),
            shortest(v.y),
            shortest(v.z),
            shortest(w.x),
            shortest(w.y),
            shortest(w.z)
        ));
    }
    crate::io::dump::write_whole_file(&path, s.as_bytes(), false)
        .map_err(|e| Diag::new(format!("cannot write the data file: {e}")).word(path.clone()))?;
    Ok(())
}
