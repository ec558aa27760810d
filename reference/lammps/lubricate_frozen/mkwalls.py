#!/usr/bin/env python3
"""The lubrication study's walls made of beads, for LAMMPS (whose pair lubricate refuses every
fix wall/gran): reads the poured pile (pile.data, from in.pile) and writes vibpile.data with
  type 1: the grains, as poured (positions and velocities);
  type 2: the side wall, rings of beads (d = 1) centred at r = 5.5, so that their inner surface
          is the cylinder r = 5 of in.pile, 0.85 apart around and in height, every other ring
          turned by half a spacing, from z = -1 to the given top (18);
  type 3: the floor, concentric rings of beads 0.9 apart (outer ring at r = 4.5) centred at
          z = -0.5, so that their top is the plane z = 0 of in.pile.
Usage: mkwalls.py [pile.data [ztop]]"""
import math
import sys

src = sys.argv[1] if len(sys.argv) > 1 else "pile.data"
ztop = float(sys.argv[2]) if len(sys.argv) > 2 else 18.0
text = open(src).read().split("\n")


def section(name):
    """The rows of a data-file section, split in words."""
    k = next(i for i, l in enumerate(text) if l.strip().startswith(name))
    rows = []
    for line in text[k + 2:]:
        if not line.strip():
            break
        rows.append(line.split())
    return rows


grains = section("Atoms")  # id type diameter density x y z ...
vel = {r[0]: r[1:4] + r[4:7] for r in section("Velocities")}
beads = [(1, float(r[2]), float(r[3]), float(r[4]), float(r[5]), float(r[6]), r[0]) for r in grains]
walls = []
R, step = 5.5, 0.85
around = int(2 * math.pi * R / step)
for kz in range(int((ztop + 1.0) / step) + 1):
    z = -1.0 + kz * step
    turn = 0.5 * (kz % 2)
    for m in range(around):
        th = 2 * math.pi * (m + turn) / around
        walls.append((2, 1.0, 1.0, R * math.cos(th), R * math.sin(th), z, None))
for kr in range(6):
    r = 0.9 * kr
    n = 1 if kr == 0 else int(math.ceil(2 * math.pi * r / 0.9))
    for m in range(n):
        th = 2 * math.pi * m / n
        walls.append((3, 1.0, 1.0, r * math.cos(th), r * math.sin(th), -0.5, None))
every = beads + walls
out = [
    "sable reference/lammps/lubricate_frozen: grains (type 1) and walls of beads (types 2 side, 3 floor)",
    "",
    f"{len(every)} atoms",
    "3 atom types",
    "",
    "-6.5 6.5 xlo xhi",
    "-6.5 6.5 ylo yhi",
    f"-1.5 {ztop + 4.0} zlo zhi",
    "",
    "Atoms # sphere",
    "",
]
for n, b in enumerate(every, 1):
    out.append(f"{n} {b[0]} {b[1]} {b[2]} {b[3]:.8f} {b[4]:.8f} {b[5]:.8f}")
out += ["", "Velocities", ""]
for n, b in enumerate(every, 1):
    v = vel[b[6]] if b[6] is not None else ["0"] * 6
    out.append(f"{n} " + " ".join(v))
open("vibpile.data", "w").write("\n".join(out) + "\n")
print(f"vibpile.data: {len(beads)} grains, {len(walls)} wall beads")
