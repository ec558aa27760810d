#!/usr/bin/env python3
"""Piles for scripts/bench-scale.sh, made from the settled 2,000-bead pile
reference/lammps/make_pile/pile.data (box -5..5 x -5..5 periodic, z -0.5..200, floor at z = 0,
atom style sphere: id type diameter density x y z ix iy iz, plus a Velocities section).

  make_pile.py SRC OUT tile NX NY   NX x NY copies of the pile, shifted by 10 in x and y: box
                                    -5..-5+10*NX x -5..-5+10*NY; ids renumbered 1..N tile by
                                    tile (in the source's row order), velocities and angular
                                    velocities copied, image flags 0 (positions wrapped into
                                    the box first). Periodic copies of a periodic pile: no seam,
                                    every bead has the contacts it had in the source.
  make_pile.py SRC OUT half         the half x < 0 of the pile, box -5..0 x -5..5 (about 1,000
                                    beads). Cutting the periodic pile makes a seam at x = 0 /
                                    x = -5: beads just below x = 0 face, across the new periodic
                                    boundary, beads just above x = -5 that were never their
                                    neighbours. Where two such beads would overlap (centre
                                    distance < the sum of radii) beads are removed, greedily,
                                    the one with the most new overlaps first, so that no new
                                    contact starts with a spring force; the holes left along
                                    the seam are the only change from the settled structure.

Prints one line: atoms, box, tiles, beads removed at the seam (half only). Python 3 stdlib."""
import math
import sys


def read_data(path):
    lines = open(path).read().splitlines()
    box = {}
    atoms, vels = [], {}
    section = None
    for line in lines[1:]:
        s = line.split("#")[0].strip()
        if not s:
            continue
        w = s.split()
        if len(w) == 4 and w[2] in ("xlo", "ylo", "zlo"):
            box[w[2][0]] = (float(w[0]), float(w[1]))
            continue
        if w[0] in ("Atoms", "Velocities"):
            section = w[0]
            continue
        if w[0][0].isalpha():
            section = "other"
            continue
        if section == "Atoms":
            if len(w) != 10:
                sys.exit(f"make_pile: {path}: Atoms row is not 'id type diameter density x y z ix iy iz': {line}")
            atoms.append(dict(id=int(w[0]), type=int(w[1]), d=float(w[2]), rho=float(w[3]),
                              x=[float(w[4]), float(w[5]), float(w[6])]))
        elif section == "Velocities":
            vels[int(w[0])] = [float(v) for v in w[1:7]]
    if set(box) != {"x", "y", "z"}:
        sys.exit(f"make_pile: {path}: no complete box in the header")
    if vels and len(vels) != len(atoms):
        sys.exit(f"make_pile: {path}: {len(atoms)} atoms but {len(vels)} velocities")
    for a in atoms:
        a["v"] = vels.get(a["id"], [0.0] * 6)
    return box, atoms


def wrap(x, lo, hi):
    L = hi - lo
    while x < lo:
        x += L
    while x >= hi:
        x -= L
    return x


def write_data(path, atoms, box, title):
    with open(path, "w") as f:
        f.write(f"LAMMPS data file: {title}\n\n{len(atoms)} atoms\n1 atom types\n\n")
        f.write(f"{box['x'][0]!r} {box['x'][1]!r} xlo xhi\n{box['y'][0]!r} {box['y'][1]!r} ylo yhi\n"
                f"{box['z'][0]!r} {box['z'][1]!r} zlo zhi\n\nAtoms # sphere\n\n")
        f.writelines(f"{i} {t} {d!r} {rho!r} {x!r} {y!r} {z!r} 0 0 0\n"
                     for i, t, d, rho, x, y, z, _ in atoms)
        f.write("\nVelocities\n\n")
        f.writelines(f"{i} {v[0]!r} {v[1]!r} {v[2]!r} {v[3]!r} {v[4]!r} {v[5]!r}\n"
                     for i, _, _, _, _, _, _, v in atoms)


def tile(src, out, nx, ny):
    box, atoms = read_data(src)
    (xlo, xhi), (ylo, yhi) = box["x"], box["y"]
    Lx, Ly = xhi - xlo, yhi - ylo
    base = [(a["type"], a["d"], a["rho"], wrap(a["x"][0], xlo, xhi), wrap(a["x"][1], ylo, yhi),
             a["x"][2], a["v"]) for a in atoms]
    rows = []
    n = 0
    for j in range(ny):
        for i in range(nx):
            dx, dy = i * Lx, j * Ly
            for t, d, rho, x, y, z, v in base:
                n += 1
                rows.append((n, t, d, rho, x + dx, y + dy, z, v))
    nbox = dict(x=(xlo, xlo + nx * Lx), y=(ylo, ylo + ny * Ly), z=box["z"])
    write_data(out, rows, nbox, f"{nx} x {ny} tiles of {src} (scripts/bench-scale/make_pile.py)")
    print(f"atoms={len(rows)} box={nbox['x'][1]-nbox['x'][0]:g}x{nbox['y'][1]-nbox['y'][0]:g} "
          f"tiles={nx}x{ny} removed=0")


def half(src, out):
    box, atoms = read_data(src)
    (xlo, xhi), (ylo, yhi) = box["x"], box["y"]
    xcut = 0.5 * (xlo + xhi)
    Lx, Ly = xcut - xlo, yhi - ylo
    keep = []
    for a in atoms:
        x, y = wrap(a["x"][0], xlo, xhi), wrap(a["x"][1], ylo, yhi)
        if x < xcut:
            keep.append([a, x, y, a["x"][2]])
    dmax = max(a["d"] for a, *_ in keep)
    # new pairs: one bead near the cut (x > xcut - dmax), the other near xlo (x < xlo + dmax),
    # seen across the new periodic boundary in x (and any image in y)
    hi_side = [k for k, r in enumerate(keep) if r[1] > xcut - dmax]
    lo_side = [k for k, r in enumerate(keep) if r[1] < xlo + dmax]
    new = {k: set() for k in hi_side + lo_side}
    for p in hi_side:
        ap, xp, yp, zp = keep[p]
        for q in lo_side:
            aq, xq, yq, zq = keep[q]
            dx = xq + Lx - xp
            dy = yq - yp
            dy -= Ly * round(dy / Ly)
            dz = zq - zp
            if math.sqrt(dx * dx + dy * dy + dz * dz) < 0.5 * (ap["d"] + aq["d"]):
                new[p].add(q)
                new[q].add(p)
    removed = set()
    while True:
        k = max(new, key=lambda k: (len(new[k]), -k), default=None)
        if k is None or not new[k]:
            break
        for q in new[k]:
            new[q].discard(k)
        new[k] = set()
        removed.add(k)
    rows = []
    for k, (a, x, y, z) in enumerate(keep):
        if k not in removed:
            rows.append((len(rows) + 1, a["type"], a["d"], a["rho"], x, y, z, a["v"]))
    nbox = dict(x=(xlo, xcut), y=(ylo, yhi), z=box["z"])
    write_data(out, rows, nbox, f"the half x < {xcut:g} of {src}, {len(removed)} beads removed "
               f"at the seam (scripts/bench-scale/make_pile.py)")
    print(f"atoms={len(rows)} box={Lx:g}x{Ly:g} tiles=half removed={len(removed)}")


if __name__ == "__main__":
    a = sys.argv[1:]
    if len(a) == 5 and a[2] == "tile":
        tile(a[0], a[1], int(a[3]), int(a[4]))
    elif len(a) == 3 and a[2] == "half":
        half(a[0], a[1])
    else:
        sys.exit(__doc__)
