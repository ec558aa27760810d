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


# ----------------------------------------------------------------- vibrating floors
def episodes(steps):
    """Runs of consecutive steps: list of [first, last]."""
    out = []
    for s in steps:
        if out and s == out[-1][1] + 1:
            out[-1][1] = s
        else:
            out.append([s, s])
    return out


def wiggle_z(step, lo=0.0, amp=1.0, period=6.3, dt=0.001):
    """Lower plane position and velocity of `zplane lo ... wiggle z amp period` (fix defined at step 0)."""
    omega = 2.0 * math.pi / period
    arg = omega * step * dt
    return lo + amp - amp * math.cos(arg), amp * omega * math.sin(arg)


def cap_pattern(r, normal=(0, 0, 1), gravity=(0, 0, -1.0)):
    """'S' if the wall force of dump row r is at the Coulomb cap, 's' below it, '.' if zero."""
    fw = [r["fx"] - BEAD_M * gravity[0], r["fy"] - BEAD_M * gravity[1], r["fz"] - BEAD_M * gravity[2]]
    fn = sum(fw[k] * normal[k] for k in range(3))
    ft = norm([fw[k] - fn * normal[k] for k in range(3)])
    if fn == 0 and ft == 0:
        return "."
    return "S" if ft > 0 and ft >= MU * abs(fn) * (1 - SLIDE_TOL) else "s"


def vib_bead(case, d):
    zs = read_dump(os.path.join(d, "dump.z.gz"))
    rows = {step: r[0] for step, box, r in zs}
    steps = sorted(rows)
    contact = []
    disagree = 0
    for s in steps:
        w, vw = wiggle_z(s)
        touching = rows[s]["z"] - w < BEAD_R
        # -m*g exactly (gravity only) <=> no wall force
        forced = rows[s]["fz"] != -BEAD_M
        disagree += touching != forced
        if touching:
            contact.append(s)
    eps = episodes(contact)
    n = len(steps)
    print("From `dump.z.gz` (every step %d..%d): the floor is at z_w = 1 - cos(2 pi step dt/6.3), moving"
          % (steps[0], steps[-1]))
    print("at v_w = (2 pi/6.3) sin(2 pi step dt/6.3); contact = z - z_w < 0.5 (the same steps as fz != -m:")
    print("%d disagreements)." % disagree)
    print()
    print("- contact steps: **%d** of %d dumped steps (%d in flight), in **%d** contacts"
          % (len(contact), n, n - len(contact), len(eps)))
    last = eps[-1]
    if last[1] == steps[-1]:
        print("- the last contact starts at step %d and lasts to the end of the run (%d steps): the bead"
              % (last[0], last[1] - last[0] + 1))
        print("  then rides the floor (peak floor acceleration 0.9947 < g)")
        fmin = min((rows[t]["fz"] + BEAD_M, t) for t in range(last[0], last[1] + 1))
        print("- smallest wall normal force in it: fz + m g = %s at step %d (floor top at steps 3150 + 6300 k;"
              " a rigid bead would keep m (g - 0.9947) = %.6g)" % (g(fmin[0]), fmin[1],
                                                                  BEAD_M * (1 - (2 * math.pi / 6.3) ** 2)))
    zmax = max(zs, key=lambda t: t[2][0]["z"])
    print("- highest centre: z = %s at step %d" % (g(zmax[2][0]["z"]), zmax[0]))
    print()
    print("Each contact: floor z_w and v_w at its first step; the bead's vz on the step before and")
    print("after it (\"after\" is empty for the last contact if it lasts to the end), and e =")
    print("-(vz - v_w)_after/(vz - v_w)_before, the relative normal speed ratio.")
    print()
    print("| # | first | last | steps | z_w first | v_w first | vz before | vz after | e |")
    print("|---|---|---|---|---|---|---|---|---|")
    for k, (a, b) in enumerate(eps, 1):
        w, vw = wiggle_z(a)
        vb = rows[a - 1]["vz"] if a - 1 in rows else float("nan")
        rel_b = vb - wiggle_z(a - 1)[1]
        if b + 1 in rows:
            va = rows[b + 1]["vz"]
            rel_a = va - wiggle_z(b + 1)[1]
            after, e = g(va), "%.6f" % (-rel_a / rel_b)
        else:
            after, e = "", ""
        print("| %d | %d | %d | %d | %.6f | %.6f | %s | %s | %s |" % (k, a, b, b - a + 1, w, vw, g(vb), after, e))
    print()
    snaps = read_dump(os.path.join(d, "dump.bead"))
    pat = {".": 0, "s": 0, "S": 0}
    for step, box, r in snaps:
        if step in rows and rows[step]["z"] - wiggle_z(step)[0] < BEAD_R:
            pat[cap_pattern(r[0])] += 1
    print("- `dump.bead` (every 10 steps, %d snapshots): %d snapshots in contact, %d of them with the"
          % (len(snaps), pat["s"] + pat["S"] + pat["."], pat["S"]))
    print("  wall force at the Coulomb cap (sliding), %d below it (sticking)" % pat["s"])
    step, box, r = snaps[-1]
    r = r[0]
    print("- final state (step %d): %s" % (step, ", ".join("%s = %s" % (c, g(r[c])) for c in
          ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"))))
    thermo(d)


def vib_bead_flat(case, d):
    snaps = read_dump(os.path.join(d, "dump.bead"))
    pat = ""
    zmin = min(r[0]["z"] for s, b, r in snaps)
    zmax = max(r[0]["z"] for s, b, r in snaps)
    for step, box, r in snaps:
        pat += cap_pattern(r[0])
    print("- `dump.bead`: %d snapshots (every 10 steps, %d..%d); the bead never leaves the floor: centre"
          % (len(snaps), snaps[0][0], snaps[-1][0]))
    print("  z between %s and %s, wall force non-zero in %d of them" % (g(zmin), g(zmax), len(pat) - pat.count(".")))
    print("- wall force at the Coulomb cap |Ft| = 0.5 |Fn| (sliding) in %d snapshots, below it (sticking)"
          " in %d; per snapshot, 100 a line (`S` slide, `s` stick, `.` no force):" % (pat.count("S"), pat.count("s")))
    print()
    print("```")
    for k in range(0, len(pat), 100):
        print("%5d %s" % (snaps[k][0], pat[k:k + 100]))
    print("```")
    print()
    half = [r[0] for s, b, r in snaps if s >= snaps[-1][0] // 2]
    for c in ("vx", "vy", "omegax", "omegay", "omegaz"):
        vals = [r[0][c] for s, b, r in snaps]
        print("- %s: min %s, max %s, mean over the second half %.12g"
              % (c, g(min(vals)), g(max(vals)), sum(r[c] for r in half) / len(half)))
    if case == "vib_bead_shear":
        print("- a sphere dragged from rest by a belt at 0.3 ends up rolling at (2/7)*0.3 = %.12g" % (0.3 * 2 / 7))
    print()
    print("| step | x | y | vx | vy | omegax | omegay | fx | fy | fz |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for step, box, r in snaps:
        if step % 1000 == 0:
            r = r[0]
            print("| %d | %s |" % (step, " | ".join("%.10g" % r[c] for c in
                  ("x", "y", "vx", "vy", "omegax", "omegay", "fx", "fy", "fz"))))
    print()
    step, box, r = snaps[-1]
    r = r[0]
    print("- final state (step %d), %%.17g: %s" % (step, ", ".join("%s = %s" % (c, g(r[c])) for c in
          ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"))))
    thermo(d)


# ----------------------------------------------------------------- the pile and what reads it
def read_data_file(path):
    """Header dict and sections {name: {id: [words]}} of a LAMMPS data file."""
    with open(path) as f:
        lines = f.read().split("\n")
    head = {"title": lines[0]}
    sections = {}
    cur = None
    for l in lines[1:]:
        w = l.split()
        if not w:
            continue
        if w[0] in ("Atoms", "Velocities"):
            cur = w[0]
            sections[cur] = {}
            continue
        if cur is None:
            if len(w) >= 4 and w[2].endswith("lo"):
                head[w[2]] = (float(w[0]), float(w[1]))
            else:
                head[" ".join(w[1:])] = w[0]
        else:
            sections[cur][int(w[0])] = w
    return head, sections


def make_pile(case, d):
    pour_events(d)
    final_thermo(d)
    head, sec = read_data_file(os.path.join(d, "pile.data"))
    atoms, vel = sec["Atoms"], sec["Velocities"]
    print("- `pile.data`: `%s`" % head["title"])
    print("- %s atoms, box x %s, y %s, z %s; Atoms (sphere: id type diameter density x y z ix iy iz), "
          "Velocities (id vx vy vz omegax omegay omegaz), %d and %d rows, in memory order"
          % (head.get("atoms"), head["xlo"], head["ylo"], head["zlo"], len(atoms), len(vel)))
    diam = set(w[2] for w in atoms.values())
    dens = set(w[3] for w in atoms.values())
    print("- diameters written: %s; densities written: %s" % (sorted(diam), sorted(dens)))
    zs = [float(w[6]) for w in atoms.values()]
    print("- centre z min/max: %s / %s; mean %.12g" % (g(min(zs)), g(max(zs)), sum(zs) / len(zs)))
    ims = [tuple(int(x) for x in w[7:10]) for w in atoms.values()]
    print("- image flags: ix %d..%d, iy %d..%d, iz %d..%d"
          % (min(i[0] for i in ims), max(i[0] for i in ims), min(i[1] for i in ims),
             max(i[1] for i in ims), min(i[2] for i in ims), max(i[2] for i in ims)))
    ref = os.path.join(d, "..", "pour_small", "final.dump.gz")
    if os.path.exists(ref):
        step, box, rows = read_dump(ref)[-1]
        same = diff = 0
        notes = []
        for r in rows:
            i = int(r["id"])
            a, v = atoms[i], vel[i]
            mine = [float(x) for x in a[4:7] + v[1:4]]
            for k, c in enumerate(("x", "y", "z", "vx", "vy", "vz")):
                if r[c] == mine[k]:
                    same += 1
                else:
                    L = box[k][1] - box[k][0] if k < 3 else 0
                    wrapped = k < 3 and abs(abs(r[c] - mine[k]) - L) < 1e-9
                    diff += 1
                    notes.append("id %d %s: final.dump.gz %s, pile.data %s%s" % (
                        i, c, g(r[c]), g(mine[k]), " (the same position wrapped by one box length)" if wrapped else ""))
        print("- against `../pour_small/final.dump.gz` (step %d): %d of %d x, y, z, vx, vy, vz values equal"
              % (step, same, same + diff))
        for n in notes:
            print("  - %s" % n)


def vib_small(case, d):
    blocks = read_log(os.path.join(d, "log.lammps"))
    cols, rows = blocks[0]
    ke = [(int(r[0]), float(r[2]), float(r[3])) for r in rows]
    print("- thermo `%s` every 630 steps (10 per period): %d rows" % (" ".join(cols), len(rows)))
    kmax = max(ke, key=lambda t: t[1])
    M = 2000 * BEAD_M
    print("- largest ke: %s at step %d; for comparison 1/2 M v_w^2 at the floor's peak speed 0.9973 is %.6g"
          " (M = 2000 m)" % (g(kmax[1]), kmax[0], 0.5 * M * (2 * math.pi / 6.3) ** 2))
    ratios = []
    for s_, k_, c_ in ke:
        vw = wiggle_z(s_)[1]
        if abs(vw) > 0.5:
            ratios.append(k_ / (0.5 * M * vw * vw))
    print("- ke / (1/2 M v_w^2) on the thermo rows where |v_w| > 0.5: min %.4f, max %.4f (1 for a pile moving"
          " rigidly with the floor: it rings on it)" % (min(ratios), max(ratios)))
    print("- final: step %d, ke = %s, c_1 (rotational ke) = %s" % (ke[-1][0], g(ke[-1][1]), g(ke[-1][2])))
    for l in log_lines(os.path.join(d, "log.lammps"), r"^(Loop time|Neighbor list builds|Dangerous builds|Per MPI rank memory)"):
        print("- `%s`" % l.strip())
    print()
    print("Once a period (floor at rest at its lowest, z_w = 0): thermo and the per-period dump.")
    print()
    print("| period | step | atoms | ke | c_1 | mean z | max z | min z | dump file |")
    print("|---|---|---|---|---|---|---|---|---|")
    byk = {s: (k, c) for s, k, c in ke}
    step = 0
    while True:
        path = os.path.join(d, "dump_vib_%d.gz" % step)
        if not os.path.exists(path):
            break
        snap = read_dump(path)
        st, box, rws = snap[-1]
        zs = [r["z"] for r in rws]
        k, c = byk.get(step, (float("nan"), float("nan")))
        print("| %d | %d | %d | %s | %s | %.10g | %.10g | %.10g | `dump_vib_%d.gz` |" % (
            step // 6300, step, len(rws), g(k), g(c), sum(zs) / len(zs), max(zs), min(zs), step))
        step += 6300
    print()


def step0_check(d, snap, kn=5200.0, gamman=5.2):
    """Recompute c_spa at step 0 from ../make_pile/pile.data: normal force only (the data file
    holds no shear history, so the tangential spring is zero at setup, and dampflag 0)."""
    path = os.path.join(d, "..", "make_pile", "pile.data")
    if not os.path.exists(path):
        return
    head, sec = read_data_file(path)
    L = [head["xlo"][1] - head["xlo"][0], head["ylo"][1] - head["ylo"][0]]
    ids = sorted(sec["Atoms"])
    pos = {i: [float(x) for x in sec["Atoms"][i][4:7]] for i in ids}
    vel = {i: [float(x) for x in sec["Velocities"][i][1:4]] for i in ids}
    rad = {i: 0.5 * float(sec["Atoms"][i][2]) for i in ids}
    mass = {i: float(sec["Atoms"][i][3]) * 4.0 / 3.0 * math.pi * rad[i] ** 3 for i in ids}
    # cell list (cells >= 1 in x, y; z open)
    cells = {}
    for i in ids:
        x, y, z = pos[i]
        cells.setdefault((int((x + 5) // 1) % 10, int((y + 5) // 1) % 10, int(z // 1)), []).append(i)
    vir = {i: [0.0] * 6 for i in ids}
    npair = 0
    for (cx, cy, cz), members in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    other = cells.get(((cx + dx) % 10, (cy + dy) % 10, cz + dz), [])
                    for i in members:
                        for j in other:
                            if j <= i:
                                continue
                            dd = [pos[i][k] - pos[j][k] for k in range(3)]
                            for k in range(2):
                                if dd[k] > 0.5 * L[k]:
                                    dd[k] -= L[k]
                                elif dd[k] < -0.5 * L[k]:
                                    dd[k] += L[k]
                            r = norm(dd)
                            if r >= rad[i] + rad[j]:
                                continue
                            npair += 1
                            n = [c / r for c in dd]
                            vn = sum((vel[i][k] - vel[j][k]) * n[k] for k in range(3))
                            meff = mass[i] * mass[j] / (mass[i] + mass[j])
                            f = kn * (rad[i] + rad[j] - r) - meff * gamman * vn
                            F = [f * c for c in n]
                            v6 = [dd[0] * F[0], dd[1] * F[1], dd[2] * F[2], dd[0] * F[1], dd[0] * F[2], dd[1] * F[2]]
                            for k in range(6):
                                vir[i][k] -= 0.5 * v6[k]
                                vir[j][k] -= 0.5 * v6[k]
    step, box, rows = snap
    worst = 0.0
    scale = max(abs(r["c_spa[%d]" % (k + 1)]) for r in rows for k in range(6))
    for r in rows:
        i = int(r["id"])
        for k in range(6):
            worst = max(worst, abs(r["c_spa[%d]" % (k + 1)] - vir[i][k]))
    print("- step-0 check: c_spa recomputed from `../make_pile/pile.data` with the normal force only"
          " (k_n delta - m_eff gamma_n v_n, %d touching pairs; no tangential force at setup since the data"
          " file holds no shear history): max |difference| %.3g, largest |c_spa| %.6g" % (npair, worst, scale))


def stress_frame(case, d):
    snaps = read_dump(os.path.join(d, "dump.stress.gz"))
    m = 2000 * BEAD_M
    for step, box, rows in snaps:
        n = len(rows)
        print("- step %d: %d atoms" % (step, n))
        sums = [sum(r["c_spa[%d]" % k] for r in rows) for k in range(1, 7)]
        print("  - sum over atoms of c_spa[1..6] (xx yy zz xy xz yz, N m): %s" % ", ".join("%.12g" % v for v in sums))
        zero = sum(all(r["c_spa[%d]" % k] == 0 for k in range(1, 7)) for r in rows)
        print("  - atoms with all six c_spa zero (no pair contact): %d" % zero)
        zc = sum(r["z"] for r in rows) / n
        print("  - for comparison, -M g (z_com - 0.5) = %.12g, the sum of c_spa[3] if every bead were in static"
              " equilibrium with every floor contact at z = 0.5 (they are not: ke is not 0, and at step 0 the"
              " friction forces are missing)" % (-m * (zc - 0.5)))
        kin = max(max(abs(r["c_spafull[%d]" % k] - r["c_spa[%d]" % k]) for k in range(1, 7)) for r in rows)
        print("  - max |c_spafull - c_spa| (the kinetic term -m v_a v_b): %.6g" % kin)
        dmax = max(rows, key=lambda r: r["c_dqm[4]"])
        print("  - max c_dqm[4] (|displacement|): %s (id %d)" % (g(dmax["c_dqm[4]"]), int(dmax["id"])))
        bad = max(abs(r["c_dqm[4]"] - math.sqrt(r["c_dqm[1]"] ** 2 + r["c_dqm[2]"] ** 2 + r["c_dqm[3]"] ** 2)) for r in rows)
        print("  - max |c_dqm[4] - |(c_dqm[1..3])||: %.3g" % bad)
    step0_check(d, snaps[0])
    a = {int(r["id"]): r for r in snaps[0][2]}
    b = {int(r["id"]): r for r in snaps[-1][2]}
    ch = max(max(abs(b[i]["c_spa[%d]" % k] - a[i]["c_spa[%d]" % k]) for k in range(1, 7)) for i in a)
    print("- largest change of a c_spa component between step %d and %d: %.6g"
          % (snaps[0][0], snaps[-1][0], ch))
    final_thermo(d)


def readers(case, d):
    snaps = read_dump(os.path.join(d, "dump.readers.gz"))
    for step, box, rows in snaps:
        tq = max(math.sqrt(sum(r["c_tq[%d]" % k] ** 2 for k in (1, 2, 3))) for r in rows)
        print("- step %d: largest |torque| %.6g (0 in a run that left torques out), sum of c_s[3] %.12g"
              % (step, tq, sum(r["c_s[3]"] for r in rows)))
    for f in ("print.txt", "avt.txt"):
        lines = [l for l in open(os.path.join(d, f)).read().splitlines() if not l.startswith("#")]
        print(f"- `{f}`: {len(lines)} rows, the last: `{lines[-1]}`")


def control_flow(case, d):
    lines = open(os.path.join(d, "prints.txt")).read().splitlines()
    print(f"`prints.txt`: {len(lines)} lines, the deck's whole output (compared byte for byte):")
    print()
    print("```")
    for l in lines:
        print(l)
    print("```")


def loop_amplitudes(case, d):
    prints = log_lines(os.path.join(d, "log.lammps"), r"^amplitude ")
    print("The print line of each pass (ke, highest bead, steps of the pass):")
    print()
    for l in prints:
        print(f"- `{l}`")
    print()
    for amp in ("0.5", "1.0", "1.5"):
        step, _, rows = read_dump(os.path.join(d, f"dump_A{amp}_1260.gz"))[-1]
        zmax = max(r["z"] for r in rows)
        print(f"- `dump_A{amp}_1260.gz`: step {step}, {len(rows)} beads, highest z {zmax:.6f}")


def analysis(case, d):
    for f in ("avt.txt", "avv.txt", "print.txt"):
        lines = open(os.path.join(d, f)).read().splitlines()
        print(f"`{f}` ({len(lines)} lines):")
        print()
        print("```")
        for l in lines:
            print(l)
        print("```")
        print()
    for f in ("layers.txt", "slabs.txt"):
        lines = open(os.path.join(d, f)).read().splitlines()
        blocks = [l for l in lines if l and not l.startswith(("#", " "))]
        print(f"- `{f}`: {len(blocks)} outputs; block lines: " + "; ".join(f"`{b}`" for b in blocks))
    final_thermo(d)


# ----------------------------------------------------------------- new styles (temp/sphere, viscous, addforce, setforce)
KB_SI = 1.3806504e-23   # force->boltz of units si in LAMMPS 2025 (CODATA 2006; mvv2e = 1)
DT_BEADS = 5e-4         # timestep of the four decks
G_BEADS = 1.0           # gravity of viscous and setforce


def thermo_rows(d):
    """Thermo rows of every run as dicts {column: float}, in log order (a run's first row repeats
    the previous run's last step)."""
    out = []
    for cols, rows in read_log(os.path.join(d, "log.lammps")):
        out.append([{c: float(v) for c, v in zip(cols, r)} for r in rows])
    return out


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def pbc_contacts(rows, box):
    """ids of the atoms that overlap another (centre distance < r_i + r_j, minimum image)."""
    L = [box[k][1] - box[k][0] for k in range(3)]
    touching = set()
    deepest = 0.0
    for i in range(len(rows)):
        a = rows[i]
        for j in range(i + 1, len(rows)):
            b = rows[j]
            dv = [a[c] - b[c] for c in "xyz"]
            dv = [dv[k] - L[k] * round(dv[k] / L[k]) for k in range(3)]
            gap = norm(dv) - a["radius"] - b["radius"]
            if gap < 0:
                touching.add(int(a["id"]))
                touching.add(int(b["id"]))
                deepest = max(deepest, -gap)
    return touching, deepest


def temp_sphere(case, d):
    runs = thermo_rows(d)
    snaps = read_dump(os.path.join(d, "dump.beads"))
    print("Every dump step's thermo recomputed from the dump (v, omega, mass, radius; kB = %s, I = 0.4 m r^2),"
          " with the degrees of freedom LAMMPS counts (N atoms, Ns of type 2):" % KB_SI)
    print()
    print("- c_T (temp/sphere, dof all): 6N - 3 (extra/dof 3); c_Trot (dof rotate): 3N - 0 in run 1"
          " (dof rotate sets extra/dof to 0), 3N - 3 in run 2 (compute_modify extra/dof 3);"
          " c_Tp (temp): 3N - 3; c_Ts (temp/sphere of the type-2 group, extra/dof 0): 6Ns;"
          " temp = c_T and ke = 1/2 sum(m v^2 + I w^2) through thermo_modify temp T")
    print()
    print("| step | N | dof T / Trot / Tp / Ts | max relative difference of temp, ke, c_T, c_Trot, c_Tp, c_Ts, c_T[1..6], c_Trot[1], c_Trot[4] |")
    print("|---|---|---|---|")
    worst = 0.0
    for step, box, rows in snaps:
        k = 0 if step <= 1000 else 1
        th = [r for r in runs[k] if int(r["Step"]) == step][0]
        n = len(rows)
        small = [r for r in rows if int(r["type"]) == 2]
        dof_t, dof_rot, dof_p, dof_s = 6 * n - 3, 3 * n - (3 if k else 0), 3 * n - 3, 6 * len(small)

        def tr(r):
            return r["mass"] * (r["vx"] ** 2 + r["vy"] ** 2 + r["vz"] ** 2)

        def ro(r):
            return 0.4 * r["mass"] * r["radius"] ** 2 * (r["omegax"] ** 2 + r["omegay"] ** 2 + r["omegaz"] ** 2)
        tsum = sum(tr(r) + ro(r) for r in rows)
        want = {
            "Temp": tsum / (dof_t * KB_SI),
            "KinEng": 0.5 * tsum,
            "c_T": tsum / (dof_t * KB_SI),
            "c_Trot": sum(ro(r) for r in rows) / (dof_rot * KB_SI),
            "c_Tp": sum(tr(r) for r in rows) / (dof_p * KB_SI),
            "c_Ts": sum(tr(r) + ro(r) for r in small) / (dof_s * KB_SI),
        }
        for idx, (p, q) in enumerate([("x", "x"), ("y", "y"), ("z", "z"), ("x", "y"), ("x", "z"), ("y", "z")], 1):
            want["c_T[%d]" % idx] = sum(r["mass"] * r["v" + p] * r["v" + q]
                                        + 0.4 * r["mass"] * r["radius"] ** 2 * r["omega" + p] * r["omega" + q] for r in rows)
        want["c_Trot[1]"] = sum(0.4 * r["mass"] * r["radius"] ** 2 * r["omegax"] ** 2 for r in rows)
        want["c_Trot[4]"] = sum(0.4 * r["mass"] * r["radius"] ** 2 * r["omegax"] * r["omegay"] for r in rows)
        m = max(rel(th[c], v) for c, v in want.items())
        worst = max(worst, m)
        print("| %d | %d | %d / %d / %d / %d | %.2e |" % (step, n, dof_t, dof_rot, dof_p, dof_s, m))
    print()
    print("- largest relative difference: %.2e (sums in another order: a few ulps)" % worst)
    contacts = [(s, len(pbc_contacts(rows, box)[0])) for s, box, rows in snaps]
    print("- atoms in contact at the dump steps: " + ", ".join("%d: %d" % c for c in contacts))
    thermo(d)


def viscous(case, d):
    snaps = read_dump(os.path.join(d, "dump.viscous"))
    gamma = {1: 2.0 * 0.5, 2: 2.0 * 3.0, 3: 2.0}
    print("Check of the dumped forces of the atoms touching nobody (pair force zero): f = -m g z"
          " - gamma_type v_half for the group `damped` (ids 4..27), f = -m g z for `free` (ids 1..3),"
          " where v_half = v - (dt/2) f/m is the velocity the fix saw (after the first half-kick;"
          " the dump has the velocity after the second). gamma_type = 1.0, 6.0, 2.0 for types 1, 2, 3.")
    print()
    print("| step | atoms in contact | checked (damped / free) | max abs residual |")
    print("|---|---|---|---|")
    for step, box, rows in snaps:
        for r in rows:
            r["radius"] = {1: 0.5, 2: 0.4, 3: 0.45}[int(r["type"])]
        touching, _ = pbc_contacts(rows, box)
        res = 0.0
        nd = nf = 0
        for r in rows:
            i = int(r["id"])
            if i in touching:
                continue
            m = r["mass"]
            f = [r["fx"], r["fy"], r["fz"]]
            if step == 0:
                vh = [r["vx"], r["vy"], r["vz"]]     # setup: the fix sees the initial velocity
            else:
                vh = [r["v" + c] - 0.5 * DT_BEADS * f[k] / m for k, c in enumerate("xyz")]
            want = [0.0, 0.0, -m * G_BEADS]
            if i > 3:
                want = [want[k] - gamma[int(r["type"])] * vh[k] for k in range(3)]
                nd += 1
            else:
                nf += 1
            res = max(res, max(abs(f[k] - want[k]) for k in range(3)))
        print("| %d | %d | %d / %d | %.3g |" % (step, len(touching), nd, nf, res))
    print()
    step, box, rows = snaps[-1]
    for t in (1, 2, 3):
        sel = [r for r in rows if int(r["type"]) == t and int(r["id"]) > 3]
        m = sel[0]["mass"]
        print("- step %d, type %d (m = %.6g, gamma %g): mean vz of the damped atoms %.6g; terminal -m g/gamma = %.6g"
              % (step, t, m, gamma[t], sum(r["vz"] for r in sel) / len(sel), -m * G_BEADS / gamma[t]))
    print("- step %d, free atoms 1..3: vz = %s" % (step, ", ".join("%.6g" % r["vz"] for r in rows if int(r["id"]) <= 3)))
    thermo(d)


def addforce(case, d):
    snaps = read_dump(os.path.join(d, "dump.addforce"))
    runs = thermo_rows(d)
    th = {int(r["Step"]): r for r in runs[0]}
    fixes = {"push": (1, lambda s: (0.3, 0.0, -0.2), 1), "wave": (2, lambda s: (0.1 * math.sin(s * 0.01), 0.05, 0.0), 1),
             "kick": (3, lambda s: (0.0, 0.1, 0.0), 3)}
    print("Each fix's scalar and vector recomputed at the dump steps from the dump (unwrapped x = x + i L;"
          " pair force of the group = sum of the dumped f minus n F): scalar = -sum(F . x_unwrapped), vector ="
          " sum of the group's force before the fix adds F. `kick` (every 3) adds its force only on steps"
          " divisible by 3; on the others the dumped f has no kick and the thermo shows the values of the"
          " last step it acted on.")
    print()
    print("| step | fix | applied | scalar (thermo) | recomputed | vector (thermo) | recomputed |")
    print("|---|---|---|---|---|---|---|")
    worst_e = worst_v = 0.0
    for step, box, rows in snaps:
        if step not in th:
            continue                     # run 2 (norm yes)
        L = [box[k][1] - box[k][0] for k in range(3)]
        for name, (t, F, every) in fixes.items():
            sel = [r for r in rows if int(r["type"]) == t]
            on = step % every == 0
            Fs = F(step) if on else (0.0, 0.0, 0.0)
            xu = [[r[c] + r["i" + c] * L[k] for k, c in enumerate("xyz")] for r in sel]
            e = -sum(sum(Fs[k] * u[k] for k in range(3)) for u in xu)
            vec = [sum(r["f" + c] for r in sel) - len(sel) * Fs[k] for k, c in enumerate("xyz")]
            tv = [th[step]["f_%s[%d]" % (name, k)] for k in (1, 2, 3)]
            if on:
                worst_e = max(worst_e, abs(th[step]["f_" + name] - e))
                worst_v = max(worst_v, max(abs(tv[k] - vec[k]) for k in range(3)))
            if step > 300 and step != 1000:
                continue
            if on:
                print("| %d | %s | yes | %s | %s | %s | %s |" % (step, name, g(th[step]["f_" + name]), g(e),
                      " ".join(g(v) for v in tv), " ".join("%.12g" % v for v in vec)))
            else:
                print("| %d | %s | no | %s | (stale) | %s | (stale) |" % (step, name, g(th[step]["f_" + name]),
                      " ".join(g(v) for v in tv)))
    print()
    print("- (table: dump steps up to 300 and 1000) over all dump steps of run 1 where the fix acted: largest"
          " abs difference scalar %.3g, vector %.3g (sums in another order)" % (worst_e, worst_v))
    last1 = runs[0][-1]
    first2 = runs[1][0]
    print("- run 2 (`thermo_modify norm yes`), step %d: f_push %s = %s / 27; v_fx %s unchanged"
          % (int(first2["Step"]), g(first2["f_push"]), g(last1["f_push"]), g(first2["v_fx"])))
    print("- pe = f_push (fix_modify push energy yes; granular pairs have no energy): %s"
          % all(r["PotEng"] == r["f_push"] for run in runs for r in run))
    thermo(d)


def setforce(case, d):
    snaps = read_dump(os.path.join(d, "dump.setforce"))
    runs = thermo_rows(d)
    th = {int(r["Step"]): r for r in runs[0]}
    freeze = {5, 14, 23}
    print("Checks on the dump: the frozen beads (ids 5 14 23, at rest, `setforce 0.0 0.0 0.0`, then"
          " viscous 1.0 adds -1.0*0) keep f = 0 and v = 0 exactly and never move; the held beads (the other"
          " type-2 atoms, `setforce 0.0 NULL v_fz`, v_fz = -0.3 cos(0.02 step)) have fx = -1.0 vx_half and"
          " fz = v_fz - 1.0 vz_half (viscous is defined after setforce; at step 0 the fix sees the initial v),"
          " fy their own pair + viscous force.")
    print()
    print("| step | frozen: max abs f, v | held: max abs residual of fx, fz | f_freeze[1..3] | f_hold[1..3] |")
    print("|---|---|---|---|---|")
    x0 = {int(r["id"]): (r["x"], r["y"], r["z"]) for r in snaps[0][2]}
    moved = 0.0
    for step, box, rows in snaps:
        fz_var = -0.3 * math.cos(step * 0.02)
        fr = 0.0
        hr = 0.0
        for r in rows:
            i = int(r["id"])
            if i in freeze:
                fr = max(fr, max(abs(r[c]) for c in ("fx", "fy", "fz", "vx", "vy", "vz")))
                moved = max(moved, max(abs(r[c] - x0[i][k]) for k, c in enumerate("xyz")))
            elif int(r["type"]) == 2:
                m = r["mass"]
                vh = {c: r["v" + c] - (0.0 if step == 0 else 0.5 * DT_BEADS * r["f" + c] / m) for c in "xz"}
                hr = max(hr, abs(r["fx"] + 1.0 * vh["x"]), abs(r["fz"] - (fz_var - 1.0 * vh["z"])))
        print("| %d | %.3g | %.3g | %s | %s |" % (step, fr, hr, " ".join(g(th[step]["f_freeze[%d]" % k]) for k in (1, 2, 3)),
                                                " ".join(g(th[step]["f_hold[%d]" % k]) for k in (1, 2, 3))))
    print()
    print("- largest displacement of a frozen bead: %.3g" % moved)
    for name, n in (("freeze", 3), ("hold", 6)):
        w = -n * math.pi / 6 * 0.8 ** 3 * G_BEADS
        hit = [int(r["Step"]) for r in runs[0]
               if abs(r["f_%s[3]" % name] - w) > 1e-9 or abs(r["f_%s[1]" % name]) > 1e-9 or abs(r["f_%s[2]" % name]) > 1e-9]
        print("- thermo steps where the group `%s` is touched (its force before setforce is not its weight): %s"
              % (name, " ".join(map(str, hit)) or "none"))
    m2 = math.pi / 6 * 0.8 ** 3
    print("- with no contact on the group, f_freeze[3] = -3 m2 g = %s and f_hold[3] = -6 m2 g = %s (m2 = pi/6 0.8^3)"
          % (g(-3 * m2 * G_BEADS), g(-6 * m2 * G_BEADS)))
    thermo(d)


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
    "vib_bead": vib_bead,
    "vib_bead_x": vib_bead_flat,
    "vib_bead_shear": vib_bead_flat,
    "make_pile": make_pile,
    "vib_small": vib_small,
    "stress_frame": stress_frame,
    "control_flow": control_flow,
    "loop_amplitudes": loop_amplitudes,
    "velocity_create": control_flow,
    "create_random": lambda c, d: print("Atoms created:", sum(1 for _ in read_dump(os.path.join(d, "dump.atoms"))[-1][2])),
    "create_lattice": control_flow,
    "regions": control_flow,
    "regions_move": control_flow,
    "deck_edit": control_flow,
    "regions_cone": control_flow,
    "atomfile": control_flow,
    "msd_average": control_flow,
    "ave_outputs": control_flow,
    "create_subset": control_flow,
    "set_values": control_flow,
    "chunk_shells": lambda c, d: print("\n".join(f"{f}: {sum(1 for l in open(os.path.join(d, f)) if l.startswith('  '))} chunks" for f in sorted(os.listdir(d)) if f.startswith("dump."))),
    "analysis": analysis,
    "readers": readers,
    "deck_build": lambda c, d: print("\n".join(l.rstrip() for l in open(os.path.join(d, "log.lammps")) if l.startswith(("Created ", "Deleted ")))),
    "temp_sphere": temp_sphere,
    "viscous": viscous,
    "addforce": addforce,
    "setforce": setforce,
}


def main():
    case, d = sys.argv[1], sys.argv[2]
    HANDLERS[case](case, d)


if __name__ == "__main__":
    main()
