//! Per-atom data, as columns (structure of arrays).
//!
//! LAMMPS's `atom_style sphere` carries: tag (id), type, mask (group bits), x, v, f, image,
//! radius, rmass, omega, torque. sable keeps exactly those, each in its own flat `Vec`, so that hot
//! loops touch only the columns they need and atoms can be reordered (spatial sort) or deleted
//! (lost through a fixed face) by one permutation applied to every column, including the per-atom
//! arrays owned by fixes (the wall contact history of `fix wall/gran`, the reference positions of
//! `compute displace/atom`), which live in [`Atoms::extra`] for that reason.

use nalgebra::Vector3;

/// A 3-vector of `f64` (nalgebra's `Vector3`): positions, velocities, forces, ... of the columns.
pub type V3 = Vector3<f64>;

/// The handle of a per-atom column of a fix or compute: what [`Atoms::register_column`]
/// returns and what the style reaches its column by (LAMMPS's `grow_arrays` / `atom->add_callback`
/// pair, where the fix keeps a pointer to its own array).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ColumnId(u32);

/// A per-atom array owned by a fix or compute, moved with the atoms.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraArray {
    /// the handle of this column
    pub id: ColumnId,
    /// `fix:<ID>` or `compute:<ID>`: who owns it (the name restart files keep it by).
    pub owner: String,
    /// values per atom
    pub width: usize,
    /// `width` values per atom, atom after atom (atom `i` at `i * width .. (i + 1) * width`)
    pub data: Vec<f64>,
}

impl ExtraArray {
    /// A column not yet in any [`Atoms`] (read from a restart file before its fix exists).
    pub fn detached(owner: String, width: usize, data: Vec<f64>) -> ExtraArray {
        ExtraArray {
            id: ColumnId(0),
            owner,
            width,
            data,
        }
    }
}

/// Every atom of the simulation, one column per quantity of LAMMPS's `atom_style sphere`
/// (LAMMPS `Atom`): atom `i` is entry `i` of every column, the per-atom arrays of [`Atoms::extra`]
/// included.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Atoms {
    /// atom IDs (LAMMPS `tag`): what dumps, restart files and [`Atoms::tag_map`] know atoms by
    pub tag: Vec<i64>,
    /// atom types, 1 to the number of types (LAMMPS `type`)
    pub type_: Vec<i32>,
    /// group membership bits; bit 0 is group `all`
    pub mask: Vec<u32>,
    /// positions (wrapped into the periodic box by [`crate::domain::Domain::pbc`] on
    /// reneighboring steps)
    pub x: Vec<V3>,
    /// velocities
    pub v: Vec<V3>,
    /// forces
    pub f: Vec<V3>,
    /// angular velocities (LAMMPS `omega`)
    pub omega: Vec<V3>,
    /// torques
    pub torque: Vec<V3>,
    /// radii
    pub radius: Vec<f64>,
    /// per-atom masses (LAMMPS `rmass`)
    pub rmass: Vec<f64>,
    /// periodic image counts (LAMMPS `image` flags)
    pub image: Vec<[i32; 3]>,
    /// the per-atom arrays of fixes and computes, kept in step with the atoms by [`Atoms::push`],
    /// [`Atoms::retain`] and [`Atoms::permute`]
    pub extra: Vec<ExtraArray>,
    /// the handle the next new column gets
    next_column: u32,
}

/// What a new atom needs; everything else starts at zero.
#[derive(Clone, Debug, PartialEq)]
pub struct NewAtom {
    /// atom ID
    pub tag: i64,
    /// atom type
    pub type_: i32,
    /// position
    pub x: V3,
    /// velocity
    pub v: V3,
    /// angular velocity
    pub omega: V3,
    /// radius
    pub radius: f64,
    /// per-atom mass (`rmass`)
    pub rmass: f64,
    /// image flags
    pub image: [i32; 3],
}

impl Atoms {
    /// The number of atoms.
    pub fn len(&self) -> usize {
        self.tag.len()
    }
    /// No atoms?
    pub fn is_empty(&self) -> bool {
        self.tag.is_empty()
    }

    /// Append an atom: in group `all` only (mask 1), force and torque zero, and zeros in every
    /// per-atom array of [`Atoms::extra`].
    pub fn push(&mut self, a: NewAtom) {
        self.tag.push(a.tag);
        self.type_.push(a.type_);
        self.mask.push(1);
        self.x.push(a.x);
        self.v.push(a.v);
        self.f.push(V3::zeros());
        self.omega.push(a.omega);
        self.torque.push(V3::zeros());
        self.radius.push(a.radius);
        self.rmass.push(a.rmass);
        self.image.push(a.image);
        for e in &mut self.extra {
            e.data.extend(std::iter::repeat_n(0.0, e.width));
        }
    }

    /// The largest atom ID, 0 with no atoms (new atoms are numbered from it).
    pub fn max_tag(&self) -> i64 {
        self.tag.iter().copied().max().unwrap_or(0)
    }

    /// Keep only the atoms for which `keep[i]` is true, preserving order (as LAMMPS's exchange
    /// would not; order matters only for memory layout, never for results).
    pub fn retain(&mut self, keep: &[bool]) {
        fn filt<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = 0;
            for i in 0..v.len() {
                if keep[i] {
                    v[k] = v[i];
                    k += 1;
                }
            }
            v.truncate(k);
        }
        filt(&mut self.tag, keep);
        filt(&mut self.type_, keep);
        filt(&mut self.mask, keep);
        filt(&mut self.x, keep);
        filt(&mut self.v, keep);
        filt(&mut self.f, keep);
        filt(&mut self.omega, keep);
        filt(&mut self.torque, keep);
        filt(&mut self.radius, keep);
        filt(&mut self.rmass, keep);
        filt(&mut self.image, keep);
        for e in &mut self.extra {
            let w = e.width;
            let mut k = 0;
            for i in 0..keep.len() {
                if keep[i] {
                    e.data.copy_within(i * w..(i + 1) * w, k * w);
                    k += 1;
                }
            }
            e.data.truncate(k * w);
        }
    }

    /// Reorder: new atom `k` is old atom `perm[k]`.
    pub fn permute(&mut self, perm: &[usize]) {
        fn p<T: Copy>(v: &mut Vec<T>, perm: &[usize]) {
            let old = std::mem::take(v);
            *v = perm.iter().map(|&i| old[i]).collect();
        }
        p(&mut self.tag, perm);
        p(&mut self.type_, perm);
        p(&mut self.mask, perm);
        p(&mut self.x, perm);
        p(&mut self.v, perm);
        p(&mut self.f, perm);
        p(&mut self.omega, perm);
        p(&mut self.torque, perm);
        p(&mut self.radius, perm);
        p(&mut self.rmass, perm);
        p(&mut self.image, perm);
        for e in &mut self.extra {
            let w = e.width;
            let old = std::mem::take(&mut e.data);
            e.data = Vec::with_capacity(old.len());
            for &i in perm {
                e.data.extend_from_slice(&old[i * w..(i + 1) * w]);
            }
        }
    }

    /// The per-atom array of `owner`, created (zeroed) if missing.
    pub fn extra_mut(&mut self, owner: &str, width: usize) -> &mut ExtraArray {
        let n = self.len();
        if let Some(k) = self.extra.iter().position(|e| e.owner == owner) {
            assert_eq!(
                self.extra[k].width, width,
                "per-atom array {owner} changed width"
            );
            return &mut self.extra[k];
        }
        let id = self.new_column_id();
        self.extra.push(ExtraArray {
            id,
            owner: owner.to_string(),
            width,
            data: vec![0.0; n * width],
        });
        self.extra.last_mut().unwrap()
    }

    fn new_column_id(&mut self) -> ColumnId {
        self.next_column += 1;
        ColumnId(self.next_column)
    }

    /// The column of `owner` (created, zeroed, if missing; kept if a restart file or a fix of
    /// the same ID left it): its handle.
    pub fn register_column(&mut self, owner: &str, width: usize) -> ColumnId {
        self.extra_mut(owner, width).id
    }

    /// A column read from a restart file ([`ExtraArray::detached`]), in place of any column of
    /// the same owner.
    pub fn adopt_column(&mut self, mut arr: ExtraArray) -> ColumnId {
        self.remove_extra(&arr.owner);
        arr.id = self.new_column_id();
        let id = arr.id;
        self.extra.push(arr);
        id
    }

    /// The column of handle `id`.
    pub fn column(&self, id: ColumnId) -> Option<&ExtraArray> {
        self.extra.iter().find(|e| e.id == id)
    }

    /// The column of handle `id`, to change.
    pub fn column_mut(&mut self, id: ColumnId) -> Option<&mut ExtraArray> {
        self.extra.iter_mut().find(|e| e.id == id)
    }

    /// The values of column `id`, taken out while a style works on them beside the atoms (put
    /// them back with [`Atoms::put_column`]); empty if there is no such column.
    pub fn take_column(&mut self, id: ColumnId) -> Vec<f64> {
        self.column_mut(id)
            .map(|e| std::mem::take(&mut e.data))
            .unwrap_or_default()
    }

    /// Put back the values of column `id` taken with [`Atoms::take_column`]; nothing if there is
    /// no such column.
    pub fn put_column(&mut self, id: ColumnId, data: Vec<f64>) {
        if let Some(e) = self.column_mut(id) {
            e.data = data;
        }
    }

    /// The per-atom array of `owner` (`fix:<ID>`, `compute:<ID>`), if there is one.
    pub fn extra(&self, owner: &str) -> Option<&ExtraArray> {
        self.extra.iter().find(|e| e.owner == owner)
    }

    /// Drop the per-atom array of `owner`, if any (`unfix`, `uncompute`, a fix defined again).
    pub fn remove_extra(&mut self, owner: &str) {
        self.extra.retain(|e| e.owner != owner);
    }

    /// Index of each tag, for lookups by id (LAMMPS's atom->map()).
    pub fn tag_map(&self) -> std::collections::HashMap<i64, usize> {
        self.tag.iter().enumerate().map(|(i, &t)| (t, i)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(tag: i64) -> NewAtom {
        NewAtom {
            tag,
            type_: 1,
            x: V3::new(tag as f64, 0.0, 0.0),
            v: V3::zeros(),
            omega: V3::zeros(),
            radius: 0.5,
            rmass: 1.0,
            image: [0; 3],
        }
    }

    #[test]
    fn retain_and_permute_move_extra_arrays_with_atoms() {
        let mut a = Atoms::default();
        for t in 1..=4 {
            a.push(atom(t));
        }
        let e = a.extra_mut("fix:w", 2);
        for i in 0..4 {
            e.data[2 * i] = i as f64 + 1.0;
            e.data[2 * i + 1] = -(i as f64 + 1.0);
        }
        a.retain(&[true, false, true, true]);
        assert_eq!(a.tag, [1, 3, 4]);
        assert_eq!(
            a.extra("fix:w").unwrap().data,
            [1.0, -1.0, 3.0, -3.0, 4.0, -4.0]
        );
        a.permute(&[2, 0, 1]);
        assert_eq!(a.tag, [4, 1, 3]);
        assert_eq!(a.x[0].x, 4.0);
        assert_eq!(
            a.extra("fix:w").unwrap().data,
            [4.0, -4.0, 1.0, -1.0, 3.0, -3.0]
        );
        a.push(atom(9));
        assert_eq!(a.extra("fix:w").unwrap().data.len(), 8);
    }
}
