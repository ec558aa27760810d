#!/usr/bin/env python3
"""Frames of a vibrated pile as the report's deck dumps them, for measuring `sable analyze`
(docs/analysis.md, "Memory and time"): `dump custom ... id type x y z vx vy vz`, one gzip file
per period (dump_vib_STEP.gz, 6300 steps apart), 6 significant digits, no image flags. N beads
in layers of 400 in a periodic 20 x 20 box (z from 0.5, 0.95 apart), each moving by Student's t
steps (nu = 4) that grow with height. Synthetic: for sizes and speed, not for physics.

    python3 scripts/analysis-frames.py FOLDER [FRAMES [BEADS]]   (defaults 100, 10000)
"""
import gzip, math, os, random, sys

out = sys.argv[1]
nf = int(sys.argv[2]) if len(sys.argv) > 2 else 100
na = int(sys.argv[3]) if len(sys.argv) > 3 else 10000
os.makedirs(out, exist_ok=True)
random.seed(1)
L = 20.0
x = []
for i in range(na):
    k, lay = i % 400, i // 400
    x.append([k % 20 + 0.5 + random.uniform(-.1, .1), k // 20 + 0.5 + random.uniform(-.1, .1),
              0.5 + lay * 0.95 + random.uniform(-.05, .05)])


def student4():
    z = random.gauss(0, 1)
    c = sum(random.gauss(0, 1) ** 2 for _ in range(4))
    return z / math.sqrt(c / 4)


for f in range(nf):
    step = f * 6300
    rows = []
    for i, p in enumerate(x):
        rows.append(f"{i+1} 1 {(p[0] % L) - 10:.6g} {(p[1] % L) - 10:.6g} {p[2]:.6g} 0 0 0")
        s = 0.01 * (1 + p[2] / 10)
        p[0] += s * student4()
        p[1] += s * student4()
    head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{na}\nITEM: BOX BOUNDS pp pp fm\n"
            f"-10 10\n-10 10\n-0.5 200\nITEM: ATOMS id type x y z vx vy vz\n")
    with gzip.open(f"{out}/dump_vib_{step}.gz", "wt", compresslevel=1) as g:
        g.write(head + "\n".join(rows) + "\n")
