//! Molecule templates (`molecule ID file`, doc `molecule.rst`, LAMMPS `src/molecule.cpp`): the
//! atoms of a small granular body, as `fix rigid/small mol` and `fix pour mol` use them.
//!
//! The file: a title line, header lines (`N atoms`, and `0 bonds` ... for the topology sable does
//! not have; `M mass`, `x y z com`, `ixx iyy izz ixy ixz iyz inertia` set the derived values
//! instead of computing them), then the sections `Coords`, `Types`, `Diameters`, `Masses`,
//! `Molecules`. Bonds, angles, charges, dipoles, bodies, fragments and shake sections are refused
//! (atom style sphere has none of them).
//!
//! The derived quantities are computed as LAMMPS computes them, operation for operation
//! (`compute_center`, `compute_mass`, `compute_com`, `compute_inertia`): the geometric center
//! and `molradius` (the farthest atom surface from it, what fix pour's volume and overlap
//! margins use), the total mass, the center of mass, the atom nearest to it (`comatom`, which
//! owns the body) and the distance from it to the farthest atom (`maxextent`), the inertia
//! tensor with the spheres' own 2/5 m r^2, its principal moments and axes (`jacobi3`, largest
//! moment first), the orientation quaternion and each atom's displacement in the body frame.

use crate::error::{Diag, Result};
use crate::rigid_math::{self as mx, Quat, Vec3, SINERTIA};

/// A molecule template with its derived quantities.
#[derive(Clone, Debug, PartialEq)]
pub struct Molecule {
    pub id: String,
    pub file: String,
    /// the first line of the file, trimmed (LAMMPS prints it)
    pub title: String,
    pub x: Vec<Vec3>,
    pub types: Vec<i32>,
    /// radii (half the Diameters), if the file has them
    pub radius: Option<Vec<f64>>,
    /// per-atom masses, if the file has them
    pub rmass: Option<Vec<f64>>,
    /// molecule IDs within the template (`Molecules`), if any
    pub molecule: Option<Vec<i64>>,
    /// the number of molecules in the template (1 without a Molecules section)
    pub nmolecules: i64,
    /// the largest atom type
    pub ntypes: i32,
    // derived
    pub center: Vec3,
    /// displacement of each atom from the geometric center
    pub dx: Vec<Vec3>,
    pub molradius: f64,
    pub masstotal: f64,
    pub com: Vec3,
    /// the atom nearest the center of mass, 1-based
    pub comatom: usize,
    pub maxextent: f64,
    /// Ixx Iyy Izz Iyz Ixz Ixy about the center of mass
    pub itensor: [f64; 6],
    pub inertia: Vec3,
    pub ex: Vec3,
    pub ey: Vec3,
    pub ez: Vec3,
    pub quat: Quat,
    /// displacement of each atom from the center of mass, in the body frame
    pub dxbody: Vec<Vec3>,
    /// set by the file (`mass`, `com`, `inertia` header lines) rather than computed
    pub set_mass: bool,
    pub set_com: bool,
    pub set_inertia: bool,
}

/// The words after the file name that sable reads: `offset Toff Boff Aoff Doff Ioff`, `toff`,
/// `boff`, `aoff`, `doff`, `ioff` (the type offsets; only the atom type one matters here),
/// `scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoleculeOptions {
    pub toffset: i32,
    pub scale: f64,
}

impl Default for MoleculeOptions {
    fn default() -> Self {
        MoleculeOptions {
            toffset: 0,
            scale: 1.0,
        }
    }
}

fn err(file: &str, line: usize, msg: impl Into<String>) -> Diag {
    Diag::new(format!("{file}:{line}: {}", msg.into())).word(file.to_string())
}

/// Strip a `#` comment and surrounding blanks.
fn clean(l: &str) -> &str {
    l.split('#').next().unwrap_or("").trim()
}

impl Molecule {
    /// Read a molecule file's text (`file` names it in errors). `dimension` 2: every z must be 0;
    /// `ntypes`: the box's atom types (0: no box yet, not checked).
    pub fn parse(
        id: &str,
        file: &str,
        text: &str,
        opts: MoleculeOptions,
        dimension: usize,
        ntypes: usize,
    ) -> Result<Molecule> {
        let lines: Vec<&str> = text.lines().collect();
        if lines.is_empty() {
            return Err(err(
                file,
                1,
                "unexpected end of molecule file (LAMMPS: Unexpected end of molecule file)",
            ));
        }
        let title = lines[0].trim().to_string();
        let s = opts.scale;
        let mut natoms: Option<usize> = None;
        let mut masstotal = None;
        let mut com = None;
        let mut itensor = None;
        let mut k = 1;
        // header lines: until a line that is not one
        while k < lines.len() {
            let t = clean(lines[k]);
            if t.is_empty() {
                k += 1;
                continue;
            }
            let w: Vec<&str> = t.split_whitespace().collect();
            // finite decimal numbers only, as LAMMPS's utils::numeric (no nan, inf, 1e400)
            let num = |x: &str| crate::input::args::parse_f64(x);
            let last = *w.last().unwrap();
            let is_header = w.len() >= 2 && num(w[0]).is_some();
            if !is_header {
                break;
            }
            let want = |n: usize| -> Result<()> {
                if w.len() != n {
                    Err(err(
                        file,
                        k + 1,
                        format!("invalid header line format in molecule file: '{t}'"),
                    ))
                } else {
                    Ok(())
                }
            };
            match last {
                "atoms" => {
                    want(2)?;
                    let n: i64 = w[0].parse().map_err(|_| {
                        err(file, k + 1, format!("expected a count of atoms, got '{}'", w[0]))
                    })?;
                    if n < 1 {
                        return Err(err(file, k + 1, "no atoms or invalid atom count in molecule file"));
                    }
                    // (every atom takes a line of each section: more than the file has lines
                    // cannot be read, and is refused before anything is allocated for it)
                    if n as usize > lines.len() {
                        return Err(err(file, k + 1, format!("{n} atoms, but the molecule file has only {} lines", lines.len())));
                    }
                    natoms = Some(n as usize);
                }
                "bonds" | "angles" | "dihedrals" | "impropers" | "fragments" => {
                    want(2)?;
                    let n: i64 = w[0].parse().map_err(|_| {
                        err(file, k + 1, format!("expected a count of {last}, got '{}'", w[0]))
                    })?;
                    if n != 0 {
                        return Err(err(
                            file,
                            k + 1,
                            format!("{n} {last}: sable's molecules are granular bodies without topology (atom style sphere has no {last}); only '0 {last}' is accepted"),
                        ));
                    }
                }
                "mass" => {
                    want(2)?;
                    let m = num(w[0]).filter(|m| *m > 0.0).ok_or_else(|| {
                        err(file, k + 1, format!("expected a positive total mass, got '{}'", w[0]))
                    })?;
                    masstotal = Some(m * s * s * s);
                }
                "com" => {
                    want(4)?;
                    let mut c = [0.0; 3];
                    for d in 0..3 {
                        c[d] = num(w[d]).ok_or_else(|| {
                            err(file, k + 1, format!("expected a number, got '{}'", w[d]))
                        })? * s;
                    }
                    if dimension == 2 && c[2] != 0.0 {
                        return Err(err(file, k + 1, "the z center of mass must be 0.0 in 2d (LAMMPS: Molecule file z center-of-mass must be 0.0 for 2d systems)"));
                    }
                    com = Some(c);
                }
                "inertia" => {
                    want(7)?;
                    let mut it = [0.0; 6];
                    let s5 = s.powi(5);
                    for d in 0..6 {
                        it[d] = num(w[d]).ok_or_else(|| {
                            err(file, k + 1, format!("expected a number, got '{}'", w[d]))
                        })? * s5;
                    }
                    itensor = Some(it);
                }
                "body" => {
                    return Err(err(file, k + 1, "body particles need atom style body, which sable does not have (LAMMPS: Molecule file requires atom style body)"))
                }
                _ => {
                    return Err(err(
                        file,
                        k + 1,
                        format!("unknown keyword or incorrectly formatted header line: '{t}' (expected N atoms, N bonds, ..., M mass, x y z com, ixx iyy izz ixy ixz iyz inertia)"),
                    ))
                }
            }
            k += 1;
        }
        let natoms = natoms.ok_or_else(|| {
            err(
                file,
                k.min(lines.len()),
                "required \"atoms\" header keyword not found in molecule file",
            )
        })?;
        let mut x: Option<Vec<Vec3>> = None;
        let mut types: Option<Vec<i32>> = None;
        let mut radius: Option<Vec<f64>> = None;
        let mut rmass: Option<Vec<f64>> = None;
        let mut molecule: Option<Vec<i64>> = None;
        // sections
        while k < lines.len() {
            let t = clean(lines[k]);
            if t.is_empty() {
                k += 1;
                continue;
            }
            let kw_line = k + 1;
            let keyword = t.to_string();
            let known = ["Coords", "Types", "Diameters", "Masses", "Molecules"];
            if !known.contains(&keyword.as_str()) {
                let msg = match keyword.as_str() {
                    "Charges" | "Dipoles" => format!("section '{keyword}': atom style sphere has no charges or dipoles (sable reads Coords, Types, Diameters, Masses, Molecules)"),
                    "Bonds" | "Angles" | "Dihedrals" | "Impropers" | "Special Bond Counts"
                    | "Special Bonds" | "Shake Flags" | "Shake Atoms" | "Shake Bond Types"
                    | "Fragments" | "Body Integers" | "Body Doubles" => format!("section '{keyword}': sable's molecules are granular bodies without topology (it reads Coords, Types, Diameters, Masses, Molecules)"),
                    "Atoms" | "Velocities" | "Pair Coeffs" | "Bond Coeffs" | "Angle Coeffs"
                    | "Dihedral Coeffs" | "Improper Coeffs" => format!("found data file section '{keyword}' in molecule file"),
                    _ if keyword.chars().all(|c| c.is_ascii_alphabetic() || c == ' ') => format!("unknown section '{keyword}' in molecule file (expected Coords, Types, Diameters, Masses or Molecules)"),
                    _ => format!("unexpected line in molecule file while looking for the next section: '{keyword}'"),
                };
                return Err(err(file, kw_line, msg));
            }
            // the line after the keyword is skipped (LAMMPS: blank)
            k += 2;
            let mut seen = vec![false; natoms];
            let mut rows: Vec<(usize, Vec<&str>, usize)> = Vec::with_capacity(natoms);
            for _ in 0..natoms {
                if k >= lines.len() {
                    return Err(err(file, lines.len(), format!("unexpected end of molecule file in the {keyword} section ({natoms} lines expected)")));
                }
                let w: Vec<&str> = clean(lines[k]).split_whitespace().collect();
                let want = match keyword.as_str() {
                    "Coords" => 4,
                    _ => 2,
                };
                if w.len() != want {
                    return Err(err(file, k + 1, format!("invalid line in {keyword} section of molecule file: '{}' (expected {want} values)", lines[k].trim())));
                }
                let i: i64 = w[0].parse().map_err(|_| {
                    err(
                        file,
                        k + 1,
                        format!("expected an atom index, got '{}'", w[0]),
                    )
                })?;
                if i < 1 || i as usize > natoms {
                    return Err(err(file, k + 1, format!("invalid atom index {i} in {keyword} section of molecule file (1..{natoms})")));
                }
                seen[i as usize - 1] = true;
                rows.push((i as usize - 1, w, k + 1));
                k += 1;
            }
            if let Some(m) = seen.iter().position(|s| !s) {
                return Err(err(
                    file,
                    kw_line,
                    format!(
                        "atom {} missing in {keyword} section of molecule file",
                        m + 1
                    ),
                ));
            }
            let f = |w: &str, line: usize| -> Result<f64> {
                crate::input::args::parse_f64(w)
                    .ok_or_else(|| err(file, line, format!("expected a number, got '{w}'")))
            };
            match keyword.as_str() {
                "Coords" => {
                    let mut v = vec![[0.0; 3]; natoms];
                    for (i, w, line) in &rows {
                        for d in 0..3 {
                            v[*i][d] = f(w[d + 1], *line)? * s;
                        }
                    }
                    if dimension == 2 {
                        if let Some(i) = v.iter().position(|p| p[2] != 0.0) {
                            return Err(err(file, kw_line, format!("z coord in molecule file for atom {} must be 0.0 for a 2d simulation", i + 1)));
                        }
                    }
                    x = Some(v);
                }
                "Types" => {
                    let mut v = vec![0; natoms];
                    for (i, w, line) in &rows {
                        let t: i32 = w[1].parse().map_err(|_| {
                            err(file, *line, format!("expected an atom type, got '{}' (type labels are not supported)", w[1]))
                        })?;
                        v[*i] = t.checked_add(opts.toffset).ok_or_else(|| {
                            err(
                                file,
                                *line,
                                format!(
                                    "atom type {t} plus the offset {} is too large",
                                    opts.toffset
                                ),
                            )
                        })?;
                        if v[*i] <= 0 || (ntypes > 0 && v[*i] as usize > ntypes) {
                            return Err(err(file, *line, format!("invalid atom type {} for atom {} in molecule file (the box has {ntypes} types)", v[*i], i + 1)));
                        }
                    }
                    types = Some(v);
                }
                "Diameters" => {
                    let mut v = vec![0.0; natoms];
                    for (i, w, line) in &rows {
                        v[*i] = f(w[1], *line)? * s * 0.5;
                        if v[*i] < 0.0 {
                            return Err(err(
                                file,
                                *line,
                                format!(
                                    "invalid atom diameter {} for atom {} in molecule file",
                                    w[1],
                                    i + 1
                                ),
                            ));
                        }
                    }
                    radius = Some(v);
                }
                "Masses" => {
                    let mut v = vec![0.0; natoms];
                    for (i, w, line) in &rows {
                        v[*i] = f(w[1], *line)? * s * s * s;
                        if v[*i] <= 0.0 {
                            return Err(err(
                                file,
                                *line,
                                format!(
                                    "invalid atom mass {} for atom {} in molecule file",
                                    w[1],
                                    i + 1
                                ),
                            ));
                        }
                    }
                    rmass = Some(v);
                }
                _ => {
                    let mut v = vec![0; natoms];
                    for (i, w, line) in &rows {
                        v[*i] = w[1].parse().map_err(|_| {
                            err(
                                file,
                                *line,
                                format!("expected a molecule ID, got '{}'", w[1]),
                            )
                        })?;
                        if v[*i] <= 0 {
                            return Err(err(
                                file,
                                *line,
                                format!("invalid molecule ID {} in molecule file", v[*i]),
                            ));
                        }
                    }
                    molecule = Some(v);
                }
            }
        }
        let x = x.ok_or_else(|| err(file, 1, "the molecule file has no Coords section: fix rigid/small and fix pour need coordinates (LAMMPS: Fix pour molecule must have coordinates)"))?;
        let types = types.ok_or_else(|| err(file, 1, "the molecule file has no Types section: fix rigid/small and fix pour need atom types (LAMMPS: Fix pour molecule must have atom types)"))?;
        let ntypes_mol = types.iter().copied().max().unwrap_or(0);
        let nmolecules = molecule
            .as_ref()
            .map_or(1, |m| m.iter().copied().max().unwrap_or(1));
        let mut m = Molecule {
            id: id.to_string(),
            file: file.to_string(),
            title: if title.is_empty() {
                "(no title)".into()
            } else {
                title
            },
            x,
            types,
            radius,
            rmass,
            molecule,
            nmolecules,
            ntypes: ntypes_mol,
            center: [0.0; 3],
            dx: Vec::new(),
            molradius: 0.0,
            masstotal: masstotal.unwrap_or(0.0),
            com: com.unwrap_or([0.0; 3]),
            comatom: 1,
            maxextent: 0.0,
            itensor: itensor.unwrap_or([0.0; 6]),
            inertia: [0.0; 3],
            ex: [1.0, 0.0, 0.0],
            ey: [0.0, 1.0, 0.0],
            ez: [0.0, 0.0, 1.0],
            quat: [1.0, 0.0, 0.0, 0.0],
            dxbody: Vec::new(),
            set_mass: masstotal.is_some(),
            set_com: com.is_some(),
            set_inertia: itensor.is_some(),
        };
        m.compute_center();
        Ok(m)
    }

    pub fn natoms(&self) -> usize {
        self.x.len()
    }

    /// The summary LAMMPS prints after reading a template (`Molecule::stats`).
    pub fn stats(&self) -> String {
        format!(
            "Read molecule template {}:\n{}\n  {} molecules\n  0 fragments\n  0 bodies\n  {} atoms with max type {}\n  0 bonds with max type 0\n  0 angles with max type 0\n  0 dihedrals with max type 0\n  0 impropers with max type 0",
            self.id,
            self.title,
            self.nmolecules,
            self.natoms(),
            self.ntypes
        )
    }

    /// The radius of atom `i` (0.5 without Diameters, as LAMMPS's `create_atom`).
    pub fn radius_of(&self, i: usize) -> f64 {
        self.radius.as_ref().map_or(0.5, |r| r[i])
    }

    /// The mass of atom `i` as a created atom gets it (LAMMPS `add_molecule_atom`): the file's,
    /// else 4 pi / 3 r^3 (density 1).
    pub fn mass_of(&self, i: usize) -> f64 {
        match &self.rmass {
            Some(m) => m[i],
            None => {
                let r = self.radius_of(i);
                4.0 * std::f64::consts::PI / 3.0 * r * r * r
            }
        }
    }

    /// `Molecule::compute_center`: the geometric center, each atom's displacement from it, and
    /// `molradius` (the largest distance from it plus the atom's radius).
    fn compute_center(&mut self) {
        let n = self.natoms();
        let mut c = [0.0; 3];
        for p in &self.x {
            c[0] += p[0];
            c[1] += p[1];
            c[2] += p[2];
        }
        for v in &mut c {
            *v /= n as f64;
        }
        self.center = c;
        self.dx = self
            .x
            .iter()
            .map(|p| [p[0] - c[0], p[1] - c[1], p[2] - c[2]])
            .collect();
        let mut molradius: f64 = 0.0;
        for i in 0..n {
            let mut rad = mx::len3(&self.dx[i]);
            if let Some(r) = &self.radius {
                rad += r[i];
            }
            molradius = molradius.max(rad);
        }
        self.molradius = molradius;
    }

    /// What fix rigid/small needs (LAMMPS `compute_mass`, `compute_com`, `compute_inertia`):
    /// an error when the template has no masses (atom style sphere has no per-type masses).
    pub fn compute_rigid(&mut self) -> Result<()> {
        let Some(rmass) = self.rmass.clone() else {
            return Err(Diag::new(format!(
                "molecule {} ({}) has no Masses section: a rigid body needs its atoms' masses (atom style sphere has no per-type masses)",
                self.id, self.file
            ))
            .word(self.id.clone()));
        };
        let n = self.natoms();
        if !self.set_mass {
            self.masstotal = 0.0;
            for m in &rmass {
                self.masstotal += m;
            }
        }
        if !self.set_com {
            let mut c = [0.0; 3];
            for i in 0..n {
                c[0] += self.x[i][0] * rmass[i];
                c[1] += self.x[i][1] * rmass[i];
                c[2] += self.x[i][2] * rmass[i];
            }
            if self.masstotal > 0.0 {
                for v in &mut c {
                    *v /= self.masstotal;
                }
            }
            self.com = c;
        }
        let com = self.com;
        let dxcom: Vec<Vec3> = self
            .x
            .iter()
            .map(|p| [p[0] - com[0], p[1] - com[1], p[2] - com[2]])
            .collect();
        let mut rsqmin = f64::MAX;
        let mut comatom = 0;
        for (i, d) in dxcom.iter().enumerate() {
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if rsq < rsqmin {
                comatom = i;
                rsqmin = rsq;
            }
        }
        let mut rsqmax: f64 = 0.0;
        for p in &self.x {
            let a = self.x[comatom];
            let (dx, dy, dz) = (a[0] - p[0], a[1] - p[1], a[2] - p[2]);
            rsqmax = rsqmax.max(dx * dx + dy * dy + dz * dz);
        }
        self.comatom = comatom + 1;
        self.maxextent = rsqmax.sqrt();
        if !self.set_inertia {
            let mut it = [0.0; 6];
            for i in 0..n {
                let m = rmass[i];
                let [dx, dy, dz] = dxcom[i];
                it[0] += m * (dy * dy + dz * dz);
                it[1] += m * (dx * dx + dz * dz);
                it[2] += m * (dx * dx + dy * dy);
                it[3] -= m * dy * dz;
                it[4] -= m * dx * dz;
                it[5] -= m * dx * dy;
            }
            if let Some(r) = &self.radius {
                for i in 0..n {
                    let add = SINERTIA * rmass[i] * r[i] * r[i];
                    it[0] += add;
                    it[1] += add;
                    it[2] += add;
                }
            }
            self.itensor = it;
        }
        let it = self.itensor;
        let (inertia, ex, ey, ez) = mx::principal_axes(&it, mx::Sort::Decreasing, false)
            .ok_or_else(|| {
                Diag::new(format!(
                    "molecule {}: insufficient Jacobi rotations for its inertia tensor (LAMMPS: Insufficient Jacobi rotations for rigid molecule)",
                    self.id
                ))
            })?;
        self.inertia = inertia;
        self.ex = ex;
        self.ey = ey;
        self.ez = ez;
        self.quat = mx::exyz_to_q(&ex, &ey, &ez);
        self.dxbody = dxcom
            .iter()
            .map(|d| mx::transpose_matvec_cols(&ex, &ey, &ez, d))
            .collect();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: &str = "# an L of five\n\n5 atoms\n\nCoords\n\n1 0 0 0\n2 1 0 0\n3 2 0 0\n4 2 1 0\n5 2 2 0\n\nTypes\n\n1 1\n2 1\n3 1\n4 1\n5 1\n\nDiameters\n\n1 1.0\n2 1.0\n3 1.0\n4 1.0\n5 1.0\n\nMasses\n\n1 0.5\n2 0.5\n3 0.5\n4 0.5\n5 0.5\n";

    #[test]
    fn derived_quantities() {
        let mut m = Molecule::parse("o", "l.mol", L, MoleculeOptions::default(), 2, 1).unwrap();
        assert_eq!(m.center, [1.4, 0.6, 0.0]);
        m.compute_rigid().unwrap();
        assert_eq!(m.masstotal, 2.5);
        // atoms 2 and 4 are nearest the center of mass; either is sqrt(5) from the farthest
        assert!(m.comatom == 2 || m.comatom == 4, "{}", m.comatom);
        assert_eq!(m.maxextent, 5f64.sqrt());
        // the z moment is the largest and comes first
        assert!(m.inertia[0] >= m.inertia[1] && m.inertia[1] >= m.inertia[2]);
        assert!(m.stats().contains("5 atoms with max type 1"));
    }

    #[test]
    fn refused_sections() {
        let t = L.replace("Masses", "Charges");
        let e = Molecule::parse("o", "l.mol", &t, MoleculeOptions::default(), 2, 1).unwrap_err();
        assert!(e.message.contains("charges"), "{}", e.message);
        let t = L.replace("5 atoms", "5 atoms\n2 bonds");
        let e = Molecule::parse("o", "l.mol", &t, MoleculeOptions::default(), 2, 1).unwrap_err();
        assert!(e.message.contains("0 bonds"), "{}", e.message);
    }
}
