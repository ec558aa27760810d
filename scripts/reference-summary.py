#!/usr/bin/env python3
"""Print the key numbers of one LAMMPS reference case as Markdown.

Usage: reference-summary.py CASE DIR

Called by scripts/make-reference.sh when it writes DIR/SOURCE.md; reads only
the outputs in DIR (log.lammps, dumps).  Standard library only.
"""
import gzip
import math
import os
import re
import sys

MU = 0.5            # friction coefficient of every case
SLIDE_TOL = 1e-9    # |Ft| >= MU*|Fn|*(1-SLIDE_TOL) counts as "at the Coulomb cap"


# ----------------------------------------------------------------- readers
def read_log(path):
    """Thermo blocks of a LAMMPS log: list of (columns, rows), rows as lists of strings."""
    blocks = []
    cols = None
    rows = []
    with open(path) as f:
        for line in f:
            words = line.split()
            if words and words[0] == "Step":
                cols = words
                rows = []
                continue
            if cols is not None:
                if line.startswith("Loop time"):
                    blocks.append((cols, rows))
                    cols = None
                    continue
                if len(words) == len(cols) and re.fullmatch(r"-?\d+", words[0]):
                    rows.append(words)
    return blocks


def log_lines(path, pattern):
    with open(path) as f:
        return [l.rstrip("\n") for l in f if re.search(pattern, l)]


def read_dump(path):
    """Custom dump: list of (step, box, rows) with rows as dicts of floats."""
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = f.read().split("\n")
    snaps = []
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            box = [tuple(float(v) for v in lines[i + 5 + k].split()[:2]) for k in range(3)]
            cols = lines[i + 8].split()[2:]
            rows = []
            for k in range(n):
                vals = lines[i + 9 + k].split()
                rows.append({c: float(v) for c, v in zip(cols, vals)})
            snaps.append((step, box, rows))
            i += 9 + n
        else:
            i += 1
    return snaps


def g(x):
    return "%.17g" % x


def norm(v):
    return math.sqrt(sum(c * c for c in v))


# ----------------------------------------------------------------- collide
COLLIDE_R = {1: 0.5, 2: 0.35}


def collide(case, d):
    periodic = case == "collide_periodic"
    snaps = read_dump(os.path.join(d, "dump.collide"))
    pattern = []
    contact_steps = []
    sliding = 0
    for step, box, rows in snaps:
        a, b = sorted(rows, key=lambda r: r["id"])
        dv = [a["x"] - b["x"], a["y"] - b["y"], a["z"] - b["z"]]
        if periodic:
            for k in range(3):
                L = box[k][1] - box[k][0]
                if dv[k] > 0.5 * L:
                    dv[k] -= L
                elif dv[k] < -0.5 * L:
                    dv[k] += L
        r = norm(dv)
        n = [c / r for c in dv]
        f = [a["fx"], a["fy"], a["fz"]]
        fn = sum(f[k] * n[k] for k in range(3))
        ft = norm([f[k] - fn * n[k] for k in range(3)])
        touching = r < COLLIDE_R[int(a["type"])] + COLLIDE_R[int(b["type"])]
        if touching:
            contact_steps.append(step)
            at_cap = ft > 0 and ft >= MU * abs(fn) * (1 - SLIDE_TOL)
            sliding += at_cap
            pattern.append("S" if at_cap else "s")
        else:
            pattern.append(".")
    print("- contact (centre distance < R1+R2 at the dumped positions) from step %d to %d: %d steps"
          % (contact_steps[0], contact_steps[-1], len(contact_steps)))
    print("- steps at the Coulomb cap |Ft| = 0.5|Fn| (sliding): %d; below it (sticking): %d"
          % (sliding, len(contact_steps) - sliding))
    print("- per step 0..%d (`.` apart, `s` stick, `S` slide):" % snaps[-1][0])
    print()
    print("```")
    s = "".join(pattern)
    for k in range(0, len(s), 100):
        print("%4d %s" % (k, s[k:k + 100]))
    print("```")
    print()
    step, box, rows = snaps[-1]
    print("- final state (step %d), %%.17g:" % step)
    print()
    print("| id | x | y | z | vx | vy | vz | omegax | omegay | omegaz |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: r["id"]):
        print("| %d | %s |" % (r["id"], " | ".join(g(r[c]) for c in
              ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"))))
    print()
    thermo(d, every_last=True)


def thermo(d, every_last=False):
    blocks = read_log(os.path.join(d, "log.lammps"))
    for cols, rows in blocks:
        if not rows:
            continue
        print("- thermo `%s`: first `%s`, last `%s`" % (" ".join(cols), " ".join(rows[0]), " ".join(rows[-1])))


# ----------------------------------------------------------------- walls
BEAD_M = 4.0 / 3.0 * math.pi * 0.5 ** 3   # d = 1, density 1
BEAD_R = 0.5


def wall_contacts(snaps, aid, gap, normal, gravity):
    """Contacts of atom aid with a flat wall.

    gap(row) = distance from centre to wall plane (contact if < R);
    normal = unit vector from wall into the box; gravity = acceleration vector.
    Returns list of dicts."""
    out = []
    prev = None
    cur = None
    for step, box, rows in snaps:
        r = next(x for x in rows if int(x["id"]) == aid)
        touching = gap(r) < BEAD_R
        if touching:
            fw = [r["fx"] - BEAD_M * gravity[0], r["fy"] - BEAD_M * gravity[1], r["fz"] - BEAD_M * gravity[2]]
            fn = sum(fw[k] * normal[k] for k in range(3))
            ft = norm([fw[k] - fn * normal[k] for k in range(3)])
            at_cap = ft > 0 and ft >= MU * abs(fn) * (1 - SLIDE_TOL)
            if cur is None:
                if prev is None or prev[0] != step - 1:
                    raise SystemExit("dump does not hold the step before contact at %d" % step)
                cur = {"first": step, "before": prev, "slide": 0, "n": 0, "pattern": ""}
            cur["n"] += 1
            cur["slide"] += at_cap
            cur["pattern"] += "S" if at_cap else "s"
            cur["last"] = step
        elif cur is not None:
            if step != cur["last"] + 1:
                raise SystemExit("dump does not hold the step after contact at %d" % cur["last"])
            cur["after"] = (step, r)
            out.append(cur)
            cur = None
        prev = (step, r)
    return out


def wall_drop(case, d):
    snaps = read_dump(os.path.join(d, "dump.bead"))
    cs = wall_contacts(snaps, 1, lambda r: r["z"] - 0.0, (0, 0, 1), (0, 0, -1.0))
    spin = case != "wall_drop_legacy"
    print("Contacts with the floor (centre z < 0.5). \"before\" = the last step out of contact")
    print("before it, \"after\" = the first step out of contact after it (both from dump.bead, every")
    print("step there). e = -vz_after/vz_before.")
    print()
    print("| # | first | last | steps | vz before | vz after | e | steps at Coulomb cap |")
    print("|---|---|---|---|---|---|---|---|")
    for k, c in enumerate(cs, 1):
        vb = c["before"][1]["vz"]
        va = c["after"][1]["vz"]
        print("| %d | %d | %d | %d | %s | %s | %.12f | %d |" % (
            k, c["first"], c["last"], c["n"], g(vb), g(va), -va / vb, c["slide"]))
    print()
    if spin:
        print("Tangential state before and after each contact:")
        print()
        print("| # | vx before | vy before | omegax before | omegay before | vx after | vy after | omegax after | omegay after | cap pattern |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for k, c in enumerate(cs, 1):
            b = c["before"][1]
            a = c["after"][1]
            print("| %d | %s | %s | %s | %s | %s | %s | %s | %s | `%s` |" % (
                k, g(b["vx"]), g(b["vy"]), g(b["omegax"]), g(b["omegay"]),
                g(a["vx"]), g(a["vy"]), g(a["omegax"]), g(a["omegay"]), c["pattern"]))
        print()
    step, box, rows = snaps[-1]
    r = rows[0]
    print("- final state (step %d): %s" % (step, ", ".join("%s = %s" % (c, g(r[c])) for c in
          ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"))))
    thermo(d)


def wall_xplane(case, d):
    snaps = read_dump(os.path.join(d, "dump.bead"))
    specs = [
        (1, "xplane -4.0 NULL (lower x wall)", lambda r: r["x"] - (-4.0), (1, 0, 0)),
        (2, "yplane NULL 4.0 (upper y wall)", lambda r: 4.0 - r["y"], (0, -1, 0)),
    ]
    print("| bead | wall | first | last | steps | v before | v after | omega after | steps at cap | pattern |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for aid, name, gap, n in specs:
        for c in wall_contacts(snaps, aid, gap, n, (0, 0, 0)):
            b = c["before"][1]
            a = c["after"][1]
            print("| %d | %s | %d | %d | %d | (%s, %s, %s) | (%s, %s, %s) | (%s, %s, %s) | %d | `%s` |" % (
                aid, name, c["first"], c["last"], c["n"],
                g(b["vx"]), g(b["vy"]), g(b["vz"]), g(a["vx"]), g(a["vy"]), g(a["vz"]),
                g(a["omegax"]), g(a["omegay"]), g(a["omegaz"]), c["slide"], c["pattern"]))
    print()
    thermo(d)


# ----------------------------------------------------------------- pours
def pour_events(d):
    """Per-event insertion counts from the thermo 'atoms' column."""
    log = os.path.join(d, "log.lammps")
    for l in log_lines(log, r"Particle insertion:"):
        print("- `%s`" % l.strip())
    m = None
    for l in log_lines(log, r"Particle insertion:"):
        m = re.search(r"(\d+) every (\d+) steps", l)
    nfreq = int(m.group(2)) if m else None
    blocks = read_log(log)
    cols, rows = blocks[0]
    ia = [c.lower() for c in cols].index("atoms")
    prev_step, prev_n = None, 0
    events = []
    for r in rows:
        s, n = int(r[0]), int(r[ia])
        if n != prev_n:
            events.append((prev_step, s, n - prev_n, n))
        prev_step, prev_n = s, n
    print("- insertion events (from thermo `Atoms`; events run at step 1 + k*%s):" % nfreq)
    print()
    print("| event | step | inserted | total |")
    print("|---|---|---|---|")
    for k, (a, b, dn, n) in enumerate(events):
        step = 1 + k * nfreq if nfreq else "%s..%s" % (a, b)
        print("| %d | %s | %d | %d |" % (k + 1, step, dn, n))
    print()
    fewer = log_lines(log, r"WARNING: Fewer insertions")
    print("- `WARNING: Fewer insertions than requested` printed %d times" % len(fewer))


def final_thermo(d):
    blocks = read_log(os.path.join(d, "log.lammps"))
    for k, (cols, rows) in enumerate(blocks, 1):
        print("- run %d thermo `%s`: first `%s`, last `%s`" % (k, " ".join(cols), " ".join(rows[0]), " ".join(rows[-1])))
    for l in log_lines(os.path.join(d, "log.lammps"), r"^Loop time"):
        print("- `%s`" % l.strip())
    for l in log_lines(os.path.join(d, "log.lammps"), r"^Per MPI rank memory"):
        print("- `%s`" % l.strip())
    for l in log_lines(os.path.join(d, "log.lammps"), r"^(Neighbor list builds|Dangerous builds)"):
        print("- `%s`" % l.strip())


def dump_stats(path, label):
    step, box, rows = read_dump(path)[-1]
    zs = [r["z"] for r in rows]
    top = max(rows, key=lambda r: r["z"] + r.get("radius", 0.5))
    print("- %s, step %d: %d atoms, max centre z = %s (id %d), min centre z = %s, box z %s..%s"
          % (label, step, len(rows), g(max(zs)), int(max(rows, key=lambda r: r["z"])["id"]), g(min(zs)),
             g(box[2][0]), g(box[2][1])))
    print("- max top of a bead (z + radius) = %s" % g(top["z"] + top.get("radius", 0.5)))
    if "radius" in rows[0]:
        rad = [r["radius"] for r in rows]
        print("- radius min/max: %s / %s" % (g(min(rad)), g(max(rad))))
    if "mass" in rows[0]:
        ms = [r["mass"] for r in rows]
        print("- mass min/max: %s / %s" % (g(min(ms)), g(max(ms))))
        rho = [r["mass"] / (4.0 / 3.0 * math.pi * r["radius"] ** 3) for r in rows]
        print("- density (mass / (4/3 pi r^3)) min/max: %.15g / %.15g" % (min(rho), max(rho)))


def pour_ranges(case, d):
    pour_events(d)
    final_thermo(d)
    path = os.path.join(d, "dump.pour.gz")
    snaps = read_dump(path)
    print("- dump.pour.gz: %d snapshots, steps %d..%d" % (len(snaps), snaps[0][0], snaps[-1][0]))
    dump_stats(path, "last snapshot")


def pour_big(case, d):
    pour_events(d)
    final_thermo(d)
    dump_stats(os.path.join(d, "final.dump.gz"), "final.dump.gz")


HANDLERS = {
    "collide_hooke_history": collide,
    "collide_hooke": collide,
    "collide_hertz_history": collide,
    "collide_hertz_history_limit": collide,
    "collide_periodic": collide,
    "wall_drop_legacy": wall_drop,
    "wall_drop_legacy_spin": wall_drop,
    "wall_drop_modern": wall_drop,
    "wall_xplane": wall_xplane,
    "pour_ranges": pour_ranges,
    "pour_small": pour_big,
    "pour_full": pour_big,
}


def main():
    case, d = sys.argv[1], sys.argv[2]
    HANDLERS[case](case, d)


if __name__ == "__main__":
    main()
