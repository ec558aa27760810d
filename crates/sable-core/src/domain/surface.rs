//! The surface of a region as a granular wall sees it: LAMMPS's `Region::surface` and the
//! `surface_interior` / `surface_exterior` of its block, cylinder, cone, plane, sphere, union
//! and intersect regions (region.cpp, region_block.cpp, region_cylinder.cpp, region_cone.cpp,
//! region_plane.cpp, region_sphere.cpp, region_union.cpp, region_intersect.cpp of LAMMPS 22 Jul
//! 2025), operation for operation so
//! that the contact vectors agree to the bit.
//!
//! LAMMPS flips a sub-region's `interior` flag while a union or intersect looks for its outer
//! surface; here the side a region is searched with is an argument ([`Region::surface_as`],
//! [`Region::matches_as`]) and the regions are never changed.

use super::{Contact, Region, Shape};
use crate::atoms::V3;

/// LAMMPS's `BIG` in the region files: the starting distance of the nearest-face searches.
const BIG: f64 = 1.0e20;

/// LAMMPS `Region::point_on_line_segment`: the point of the segment a-b nearest to c.
fn point_on_line_segment(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> [f64; 3] {
    let ba = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ca = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let t = (ca[0] * ba[0] + ca[1] * ba[1] + ca[2] * ba[2])
        / (ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2]);
    if t <= 0.0 {
        *a
    } else if t >= 1.0 {
        *b
    } else {
        [a[0] + t * ba[0], a[1] + t * ba[1], a[2] + t * ba[2]]
    }
}

/// LAMMPS `RegCone::closest`: `near` becomes `nearest` when it is closer to x than `dsq`.
fn closest(x: &[f64; 3], near: &[f64; 3], nearest: &mut [f64; 3], dsq: f64) -> f64 {
    let dx = x[0] - near[0];
    let dy = x[1] - near[1];
    let dz = x[2] - near[2];
    let rsq = dx * dx + dy * dy + dz * dz;
    if rsq >= dsq {
        return dsq;
    }
    *nearest = *near;
    rsq
}

/// LAMMPS `Region::add_contact`: the contact from surface point p to x (flat, wall 0 until the
/// caller says otherwise).
fn contact_to(x: &[f64; 3], p: &[f64; 3]) -> Contact {
    let del = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
    Contact {
        r: (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt(),
        del,
        radius: 0.0,
        iwall: 0,
    }
}

/// A flat face at distance `delta`, the vector along `dim` with `sign`.
fn flat(dim: usize, delta: f64, sign: f64, iwall: i32) -> Contact {
    let mut del = [0.0; 3];
    del[dim] = sign * delta;
    Contact {
        r: delta,
        del,
        radius: 0.0,
        iwall,
    }
}

/// The four corners of face `i` of a block (LAMMPS `RegBlock::corners`, in its order) and
/// its outward normal (`face`).
fn block_face(lo: &[f64; 3], hi: &[f64; 3], i: usize) -> ([[f64; 3]; 4], [f64; 3]) {
    let (xlo, ylo, zlo) = (lo[0], lo[1], lo[2]);
    let (xhi, yhi, zhi) = (hi[0], hi[1], hi[2]);
    let c0 = [
        [xlo, ylo, zlo],
        [xlo, ylo, zhi],
        [xlo, yhi, zhi],
        [xlo, yhi, zlo],
    ];
    let c1 = [
        [xhi, ylo, zlo],
        [xhi, ylo, zhi],
        [xhi, yhi, zhi],
        [xhi, yhi, zlo],
    ];
    let corners = match i {
        0 => c0,
        1 => c1,
        2 => [c0[0], c1[0], c1[1], c0[1]],
        3 => [c0[3], c0[2], c1[2], c1[3]],
        4 => [c0[0], c0[3], c1[3], c1[0]],
        _ => [c0[1], c1[1], c1[2], c0[2]],
    };
    let mut n = [0.0; 3];
    n[i / 2] = if i.is_multiple_of(2) { -1.0 } else { 1.0 };
    (corners, n)
}

/// LAMMPS `RegBlock::find_closest_point`: the squared distance from x to face `i` of the block
/// and the nearest point (on the face if x projects inside it, else on its nearest edge).
fn block_closest_point(lo: &[f64; 3], hi: &[f64; 3], i: usize, x: &[f64; 3]) -> (f64, [f64; 3]) {
    let (corners, face) = block_face(lo, hi, i);
    let c = corners[0];
    let xr = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    let dot = face[0] * xr[0] + face[1] * xr[1] + face[2] * xr[2];
    let xproj = [
        xr[0] - dot * face[0],
        xr[1] - dot * face[1],
        xr[2] - dot * face[2],
    ];
    // RegBlock::inside_face: the projection strictly within the face
    let within = |a: usize, b: usize| {
        xproj[a] > 0.0 && xproj[a] < hi[a] - lo[a] && xproj[b] > 0.0 && xproj[b] < hi[b] - lo[b]
    };
    let inside_face = match i {
        0 | 1 => within(1, 2),
        2 | 3 => within(0, 2),
        _ => within(0, 1),
    };
    let mut d2min = BIG;
    let mut near = [f64::NAN; 3];
    if inside_face {
        d2min = dot * dot;
        near = [xproj[0] + c[0], xproj[1] + c[1], xproj[2] + c[2]];
    } else {
        for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 0)] {
            let p = point_on_line_segment(&corners[a], &corners[b], x);
            let d2 = (p[0] - x[0]) * (p[0] - x[0])
                + (p[1] - x[1]) * (p[1] - x[1])
                + (p[2] - x[2]) * (p[2] - x[2]);
            if d2 < d2min {
                d2min = d2;
                near = p;
            }
        }
    }
    (d2min, near)
}

impl Region {
    /// Most contacts the region can report for one sphere (LAMMPS `cmax`): 6 for a block, 3 for
    /// a cylinder or cone (the side and both ends), the sum of its regions' for a union or
    /// intersect; the offset between the wall numbers of a union's regions.
    pub fn cmax(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } | Shape::Prism { .. } => 6,
            Shape::Cylinder { .. } | Shape::Cone { .. } => 3,
            Shape::Union(rs) | Shape::Intersect(rs) => rs.iter().map(Region::cmax).sum(),
            _ => 1,
        }
    }

    /// Most contacts one sphere may touch at once (LAMMPS `tmax`): a block's corner inside (3),
    /// a cylinder's or cone's rim inside (side and one end, 2), one from outside; a union or
    /// intersect the sum of its regions' inside, one per region outside.
    pub fn tmax(&self) -> usize {
        match (&self.shape, self.inside) {
            (Shape::Block { .. }, true) => 3,
            (Shape::Cylinder { .. } | Shape::Cone { .. }, true) => 2,
            (Shape::Union(rs) | Shape::Intersect(rs), true) => rs.iter().map(Region::tmax).sum(),
            (Shape::Union(rs) | Shape::Intersect(rs), false) => rs.len(),
            _ => 1,
        }
    }

    /// Does the region or any region inside it move (LAMMPS `dynamic_check`)?
    pub fn dynamic(&self) -> bool {
        self.motion.is_some()
            || matches!(&self.shape, Shape::Union(rs) | Shape::Intersect(rs) if rs.iter().any(Region::dynamic))
    }

    /// The motions of the region and of the regions inside it, outermost first.
    pub fn motions(&self) -> Vec<&super::Motion> {
        let mut v: Vec<&super::Motion> = self.motion.as_deref().into_iter().collect();
        if let Shape::Union(rs) | Shape::Intersect(rs) = &self.shape {
            v.extend(rs.iter().flat_map(Region::motions));
        }
        v
    }

    /// Copy the displacements and angles last evaluated (`d`, `theta`) from `other`, the same
    /// region as defined, into this region and the regions inside it.
    pub fn take_motion_state(&mut self, other: &Region) {
        if let (Some(m), Some(o)) = (self.motion.as_mut(), other.motion.as_ref()) {
            m.d = o.d;
            m.theta = o.theta;
        }
        if let (Shape::Union(rs) | Shape::Intersect(rs), Shape::Union(os) | Shape::Intersect(os)) =
            (&mut self.shape, &other.shape)
        {
            for (r, o) in rs.iter_mut().zip(os) {
                r.take_motion_state(o);
            }
        }
    }

    /// The region, or the first region inside it, whose surface sable cannot give a wall; a
    /// region of blocks, cylinders, cones, planes and spheres (and unions and intersects of
    /// them) gives None.
    pub fn unsupported_wall(&self) -> Option<&Region> {
        match &self.shape {
            Shape::Block { .. }
            | Shape::Cylinder { .. }
            | Shape::Cone { .. }
            | Shape::Plane { .. }
            | Shape::Sphere { .. } => None,
            Shape::Union(rs) | Shape::Intersect(rs) => rs.iter().find_map(Region::unsupported_wall),
            _ => Some(self),
        }
    }

    /// LAMMPS `Region::match` with the region's `interior` flag set to `inside`.
    pub fn matches_as(&self, p: &V3, inside: bool) -> bool {
        if self.openflag() {
            return true;
        }
        match &self.motion {
            Some(m) => self.inside_shape(&m.inverse(p)) == inside,
            None => self.inside_shape(p) == inside,
        }
    }

    /// The contacts of a sphere of radius `cutoff` centred at `x` with the region's surface
    /// (LAMMPS `Region::surface`): `out` is cleared and filled, and the count returned. With an
    /// open face both the exterior and the interior searches run, as LAMMPS does (one finds
    /// none). A moving region finds them at the point moved back ([`super::Motion::inverse`]);
    /// a rotating one then moves each contact point forward and takes `del` from it (`r` stays
    /// the unmoved distance, as in LAMMPS).
    pub fn surface(&self, x: &V3, cutoff: f64, out: &mut Vec<Contact>) -> usize {
        out.clear();
        self.surface_as(x, cutoff, self.inside, out)
    }

    /// [`Region::surface`] with the region's `interior` flag set to `inside`, appending to
    /// `out`; returns how many were appended.
    pub fn surface_as(&self, x: &V3, cutoff: f64, inside: bool, out: &mut Vec<Contact>) -> usize {
        let start = out.len();
        let xnear = match &self.motion {
            Some(m) => m.inverse(x),
            None => *x,
        };
        let xa = [xnear.x, xnear.y, xnear.z];
        if !self.openflag() {
            if inside {
                self.surface_interior(&xa, cutoff, out);
            } else {
                self.surface_exterior(&xa, cutoff, out);
            }
        } else {
            self.surface_exterior(&xa, cutoff, out);
            self.surface_interior(&xa, cutoff, out);
        }
        if let Some(m) = self.motion.as_ref().filter(|m| m.theta_var.is_some()) {
            for c in &mut out[start..] {
                let xs = m.forward(&V3::new(
                    xnear[0] - c.del[0],
                    xnear[1] - c.del[1],
                    xnear[2] - c.del[2],
                ));
                c.del = [x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]];
            }
        }
        out.len() - start
    }

    /// Contacts with the inner faces (LAMMPS `surface_interior`): one per face closer than
    /// `cutoff`, none if `x` is outside.
    fn surface_interior(&self, x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        match &self.shape {
            Shape::Block { lo, hi } => {
                if (0..3).any(|d| x[d] < lo[d] || x[d] > hi[d]) {
                    return;
                }
                for d in 0..3 {
                    let delta = x[d] - lo[d];
                    if delta < cutoff && !self.open[2 * d] {
                        out.push(flat(d, delta, 1.0, 2 * d as i32));
                    }
                    let delta = hi[d] - x[d];
                    if delta < cutoff && !self.open[2 * d + 1] {
                        out.push(flat(d, delta, -1.0, 2 * d as i32 + 1));
                    }
                }
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                let (ax, (a, b)) = (*axis, Shape::across(*axis));
                let del1 = x[a] - c1;
                let del2 = x[b] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                if r > *radius || x[ax] < *lo || x[ax] > *hi {
                    return;
                }
                let delta = radius - r;
                if delta < cutoff && r > 0.0 && !self.open[2] {
                    // the nearest point of the curved side lies on the ray from the axis
                    let mut del = [0.0; 3];
                    del[a] = del1 * (1.0 - radius / r);
                    del[b] = del2 * (1.0 - radius / r);
                    out.push(Contact {
                        r: delta,
                        del,
                        radius: -2.0 * radius,
                        iwall: 2,
                    });
                }
                let delta = x[ax] - lo;
                if delta < cutoff && !self.open[0] {
                    out.push(flat(ax, delta, 1.0, 0));
                }
                let delta = hi - x[ax];
                if delta < cutoff && !self.open[1] {
                    out.push(flat(ax, delta, -1.0, 1));
                }
            }
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => {
                let (ax, (a, b)) = (*axis, Shape::across(*axis));
                let (c1, c2, radlo, radhi, lo, hi) = (*c1, *c2, *radlo, *radhi, *lo, *hi);
                let del1 = x[a] - c1;
                let del2 = x[b] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                let current = radlo + (x[ax] - lo) * (radhi - radlo) / (hi - lo);
                if r > current || x[ax] < lo || x[ax] > hi {
                    return;
                }
                if r > 0.0 && !self.open[2] {
                    // the nearest point of the slanted side, on the generatrix in x's plane
                    let (mut slo, mut shi) = ([0.0; 3], [0.0; 3]);
                    slo[ax] = lo;
                    slo[a] = c1 + del1 * radlo / r;
                    slo[b] = c2 + del2 * radlo / r;
                    shi[ax] = hi;
                    shi[a] = c1 + del1 * radhi / r;
                    shi[b] = c2 + del2 * radhi / r;
                    let xs = point_on_line_segment(&slo, &shi, x);
                    let del = [x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]];
                    let dist = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
                    if dist < cutoff {
                        out.push(Contact {
                            r: dist,
                            del,
                            radius: -2.0 * (radlo + (xs[ax] - lo) * (radhi - radlo) / (hi - lo)),
                            iwall: 2,
                        });
                    }
                }
                // the ends: LAMMPS's cone along y puts their vector along z (region_cone.cpp,
                // as written), kept so that the walls agree
                let end = if ax == 1 { 2 } else { ax };
                let delta = x[ax] - lo;
                if delta < cutoff && !self.open[0] {
                    out.push(flat(end, delta, 1.0, 0));
                }
                let delta = hi - x[ax];
                if delta < cutoff && !self.open[1] {
                    out.push(flat(end, delta, -1.0, 1));
                }
            }
            Shape::Plane { p, n } => {
                // on the normal's side, closer than the cutoff (or on the plane)
                let dot = (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2];
                if dot < cutoff && dot >= 0.0 {
                    out.push(Contact {
                        r: dot,
                        del: [dot * n[0], dot * n[1], dot * n[2]],
                        radius: 0.0,
                        iwall: 0,
                    });
                }
            }
            Shape::Sphere { c, radius } => {
                // none outside or at the centre; the wall's radius negative (concave)
                let (d0, d1, d2) = (x[0] - c[0], x[1] - c[1], x[2] - c[2]);
                let r = (d0 * d0 + d1 * d1 + d2 * d2).sqrt();
                if r > *radius || r == 0.0 {
                    return;
                }
                let delta = radius - r;
                if delta < cutoff {
                    let k = 1.0 - radius / r;
                    out.push(Contact {
                        r: delta,
                        del: [d0 * k, d1 * k, d2 * k],
                        radius: -radius,
                        iwall: 0,
                    });
                }
            }
            Shape::Union(rs) => self.combined(rs, x, cutoff, out, true, true),
            Shape::Intersect(rs) => self.combined(rs, x, cutoff, out, false, true),
            // the walls take the shapes above only (Region::unsupported_wall)
            _ => {}
        }
    }

    /// The one contact with the outer surface (LAMMPS `surface_exterior`): the nearest surface
    /// point of the closed faces, if closer than `cutoff`; none if `x` is strictly inside.
    fn surface_exterior(&self, x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        let (p, crad) = match &self.shape {
            Shape::Plane { p, n } => {
                // on the other side of the plane, closer than the cutoff (or on it)
                let dot = (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2];
                let dot = -dot;
                if dot < cutoff && dot >= 0.0 {
                    out.push(Contact {
                        r: dot,
                        del: [-dot * n[0], -dot * n[1], -dot * n[2]],
                        radius: 0.0,
                        iwall: 0,
                    });
                }
                return;
            }
            Shape::Sphere { c, radius } => {
                let (d0, d1, d2) = (x[0] - c[0], x[1] - c[1], x[2] - c[2]);
                let r = (d0 * d0 + d1 * d1 + d2 * d2).sqrt();
                if r < *radius {
                    return;
                }
                let delta = r - radius;
                if delta < cutoff {
                    let k = 1.0 - radius / r;
                    out.push(Contact {
                        r: delta,
                        del: [d0 * k, d1 * k, d2 * k],
                        radius: *radius,
                        iwall: 0,
                    });
                }
                return;
            }
            Shape::Block { lo, hi } => {
                if (0..3).any(|d| x[d] <= lo[d] - cutoff || x[d] >= hi[d] + cutoff) {
                    return;
                }
                if (0..3).all(|d| x[d] > lo[d] && x[d] < hi[d]) {
                    return;
                }
                let mut p = [0.0; 3];
                if !self.openflag() {
                    for d in 0..3 {
                        p[d] = if x[d] < lo[d] {
                            lo[d]
                        } else if x[d] > hi[d] {
                            hi[d]
                        } else {
                            x[d]
                        };
                    }
                } else {
                    // the nearest point of the closed faces (RegBlock::find_closest_point)
                    let mut mindist = BIG;
                    let mut found = false;
                    for i in (0..6).filter(|&i| !self.open[i]) {
                        let (dist, c) = block_closest_point(lo, hi, i, x);
                        if dist < mindist {
                            p = c;
                            mindist = dist;
                            found = true;
                        }
                    }
                    if !found {
                        return;
                    }
                }
                (p, 0.0)
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                let (ax, (a, b)) = (*axis, Shape::across(*axis));
                let (c1, c2, radius, lo, hi) = (*c1, *c2, *radius, *lo, *hi);
                let del1 = x[a] - c1;
                let del2 = x[b] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                if r >= radius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
                    return;
                }
                if r < radius && x[ax] > lo && x[ax] < hi {
                    return;
                }
                let mut p = [0.0; 3];
                let mut crad = 0.0;
                let on_side = |p: &mut [f64; 3]| {
                    p[a] = c1 + del1 * radius / r;
                    p[b] = c2 + del2 * radius / r;
                };
                if !self.openflag() {
                    if r > radius {
                        on_side(&mut p);
                        crad = 2.0 * radius;
                    } else {
                        p[a] = x[a];
                        p[b] = x[b];
                    }
                    p[ax] = if x[ax] < lo {
                        lo
                    } else if x[ax] > hi {
                        hi
                    } else {
                        x[ax]
                    };
                } else {
                    // the nearest of the closed faces; LAMMPS gives these contacts no curvature
                    let dr = r - radius;
                    let dr2 = dr * dr;
                    let mut d2prev = BIG;
                    if !self.open[2] {
                        on_side(&mut p);
                        let dx = if x[ax] < lo {
                            p[ax] = lo;
                            lo - x[ax]
                        } else if x[ax] > hi {
                            p[ax] = hi;
                            x[ax] - hi
                        } else {
                            p[ax] = x[ax];
                            0.0
                        };
                        d2prev = dr2 + dx * dx;
                    }
                    for (face, cap) in [(0, lo), (1, hi)] {
                        if self.open[face] {
                            continue;
                        }
                        let dx = cap - x[ax];
                        let d2 = if r < radius { dx * dx } else { dr2 + dx * dx };
                        if d2 < d2prev {
                            p[ax] = cap;
                            if r < radius {
                                p[a] = x[a];
                                p[b] = x[b];
                            } else {
                                on_side(&mut p);
                            }
                            d2prev = d2;
                        }
                    }
                }
                (p, crad)
            }
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => {
                let (ax, (a, b)) = (*axis, Shape::across(*axis));
                let (c1, c2, radlo, radhi, lo, hi) = (*c1, *c2, *radlo, *radhi, *lo, *hi);
                let del1 = x[a] - c1;
                let del2 = x[b] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                let current = radlo + (x[ax] - lo) * (radhi - radlo) / (hi - lo);
                let maxradius = if radlo > radhi { radlo } else { radhi };
                if r >= maxradius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
                    return;
                }
                if r < current && x[ax] > lo && x[ax] < hi {
                    return;
                }
                // the half trapezoid of the cone's section in x's plane: the side (1-2) and
                // the ends (1-3, 2-4); the nearest point of its closed faces
                let (mut k1, mut k2, mut k3, mut k4) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
                k1[ax] = lo;
                k1[a] = c1 + del1 * radlo / r;
                k1[b] = c2 + del2 * radlo / r;
                k2[ax] = hi;
                k2[a] = c1 + del1 * radhi / r;
                k2[b] = c2 + del2 * radhi / r;
                k3[ax] = lo;
                k3[a] = c1;
                k3[b] = c2;
                k4[ax] = hi;
                k4[a] = c1;
                k4[b] = c2;
                let mut nearest = [f64::NAN; 3];
                let mut distsq = BIG;
                let mut crad = 0.0;
                if !self.open[2] {
                    let xp = point_on_line_segment(&k1, &k2, x);
                    distsq = closest(x, &xp, &mut nearest, distsq);
                    // LAMMPS's sign, as written: the outer side of a cone counts as concave
                    crad = -2.0 * (radlo + (nearest[ax] - lo) * (radhi - radlo) / (hi - lo));
                }
                for (face, (e1, e2)) in [(0, (&k1, &k3)), (1, (&k2, &k4))] {
                    if !self.open[face] {
                        let xp = point_on_line_segment(e1, e2, x);
                        let prev = distsq;
                        distsq = closest(x, &xp, &mut nearest, distsq);
                        if distsq < prev {
                            crad = 0.0;
                        }
                    }
                }
                // all three faces open: LAMMPS checks this along x only (and reads an unset
                // point along y and z); no contact
                if distsq == BIG {
                    return;
                }
                (nearest, crad)
            }
            Shape::Union(rs) => return self.combined(rs, x, cutoff, out, true, false),
            Shape::Intersect(rs) => return self.combined(rs, x, cutoff, out, false, false),
            // the walls take the shapes above only (Region::unsupported_wall)
            _ => return,
        };
        let mut c = contact_to(x, &p);
        c.radius = crad;
        if c.r < cutoff {
            out.push(c);
        }
    }

    /// The surface of a union or intersect (LAMMPS `RegUnion` / `RegIntersect`
    /// `surface_interior` and `surface_exterior`): each region's contacts, searched on its own
    /// side (`interior`) or on the other (`!interior`), kept where the contact point belongs
    /// to the combined surface: inside a union, not matched by another closed region; inside
    /// an intersect, matched by all the others; outside, the same with the others' sides
    /// flipped too. Inside, a contact's wall is its region's plus the `cmax` of the regions
    /// before it; outside, the region's index.
    fn combined(
        &self,
        rs: &[Region],
        x: &[f64; 3],
        cutoff: f64,
        out: &mut Vec<Contact>,
        union: bool,
        interior: bool,
    ) {
        let xv = V3::new(x[0], x[1], x[2]);
        let mut walloffset = 0;
        for (i, sub) in rs.iter().enumerate() {
            let start = out.len();
            let side = |r: &Region| if interior { r.inside } else { !r.inside };
            sub.surface_as(&xv, cutoff, side(sub), out);
            let mut keep = start;
            for m in start..out.len() {
                let c = out[m];
                let xs = V3::new(x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]);
                let others = rs.iter().enumerate().filter(|&(j, _)| j != i);
                let drop = match (union, interior) {
                    (true, true) => others
                        .map(|(_, o)| o)
                        .any(|o| o.matches_as(&xs, o.inside) && !o.openflag()),
                    (false, true) => others.map(|(_, o)| o).any(|o| !o.matches_as(&xs, o.inside)),
                    (true, false) => others
                        .map(|(_, o)| o)
                        .any(|o| !o.matches_as(&xs, !o.inside)),
                    (false, false) => others.map(|(_, o)| o).any(|o| o.matches_as(&xs, !o.inside)),
                };
                if drop {
                    continue;
                }
                out[keep] = Contact {
                    iwall: if interior {
                        c.iwall + walloffset as i32
                    } else {
                        i as i32
                    },
                    // RegUnion::surface_exterior stores the flag where the distance goes
                    // (`contact[n].r = ...varflag`): LAMMPS 22 Jul 2025's union seen from
                    // outside has its contacts at distance 0 (the walls refuse it)
                    r: if union && !interior { 0.0 } else { c.r },
                    ..c
                };
                keep += 1;
            }
            out.truncate(keep);
            walloffset += sub.cmax();
        }
    }
}
