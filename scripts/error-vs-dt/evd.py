#!/usr/bin/env python3
"""error-vs-dt: make the data files and decks, and analyse the runs (scripts/error-vs-dt.sh).

    evd.py gen WORK                   data files, decks and the run list WORK/runs.txt
    evd.py analyse WORK CSV SUMMARY   errors and costs -> CSV (docs/accuracy/error-vs-dt.csv),
                                      the fitted orders (slopes.csv beside CSV) and a summary

Standard library only. The physical set-up (report section 4.2, table 4.1): kn = 5200,
gamma_n = 5.2, xmu = 0.5, kt = 2/7 kn (1485.714...), no tangential damping (dampflag 0),
beads d = 1, density 1 (m = pi/6), g = 1.

Each case is run with NCOPY independent copies (bead, collide) or NREAL realizations (pile),
because one contact's error depends on where the contact starts within a step: for one copy
the error jumps around as dt is halved, and no order can be read. The copies of a run start
their contacts at NCOPY evenly spaced places within one step of that run, and the error of a
case at a dt is the root mean square over the copies.
"""
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

KN, GAMMA_N, XMU, G = 5200.0, 5.2, 0.5, 1.0
KT = KN * 2.0 / 7.0
MASS = math.pi / 6.0          # d = 1, density 1
R = 0.5

# timesteps: the brief's five (4e-3 ... 2.5e-4), then halvings until every measure is in its
# asymptotic range: down to 3.90625e-6 for the bead (against the exact solution) and the
# collision (against a reference at 1e-3/4096 = 2.4e-7, 16 times finer), to 1.5625e-5 for the
# pile (reference 1e-3/1024 = 9.8e-7, 16 times finer; the pile costs 100 times more per step)
DTS_ALL = [4e-3 / 2 ** k for k in range(11)]
DTS = {"bead": DTS_ALL, "bead0": DTS_ALL, "collide": DTS_ALL, "pile": DTS_ALL[:9]}
# bead0 (the control: the bead with gamma_n = 0) is compared with the exact solution only
DT_REF = {"bead": 1e-3 / 4096, "bead0": None, "collide": 1e-3 / 4096, "pile": 1e-3 / 1024}
CASES = ("bead", "bead0", "collide", "pile")
GAMMA_CASE = {"bead": GAMMA_N, "bead0": 0.0}
ASYMPTOTIC = 1.25e-4          # the order is fitted over dt <= 1.25e-4 (every measure is in its
                              # asymptotic range there) and over the brief's 4e-3 ... 2.5e-4
T_END = {"bead": 0.6, "bead0": 0.6, "collide": 0.3, "pile": 0.8}
REPS = 3                      # each run but the references is repeated; its cost is the fastest
COST_STEPS = 1000             # the 10,000-bead cost run: 1000 steps at dt = 1e-3
COST_DT = 1e-3

NCOPY = 64                    # copy i starts its contact (i - 0.5) / NCOPY of a step early

# collision geometry: relative position at first touch (|r| = 1), velocities and spins
COL_B = (0.45, 0.15)          # impact offset (y, z): sin(impact angle) = |b| = 0.474
COL_VA = (0.5, 0.0, 0.0)
COL_VB = (-0.5, 0.0, 0.0)
COL_WA = (0.0, 0.0, 4.5)      # spins: the tangential force reaches the Coulomb cap after
COL_WB = (1.5, -3.0, -4.5)    # ~4e-3 s and the contact slides for the rest (~80%)
COL_T0 = 0.056                # first touch, on the step grid of every dt (14 x 4e-3)

# the pile: NX x NY x NZ beads on a jittered lattice of spacing PILE_A, periodic in x and y
PILE_N = (5, 5, 4)
PILE_A = 1.05
PILE_Z0 = 0.52                # bottom layer 0.02-0.04 above touching the floor
NREAL = 8                     # realizations (jitter seeds)
PERT_ATOM, PERT = 38, 1e-10   # the chaos check: this bead of realization 1 moved by PERT in x


def fmt(x):
    return repr(float(x))


def dt_tag(dt):
    return "%.6e" % dt


def nsteps(case, dt):
    n = T_END[case] / dt
    if abs(n - round(n)) > 1e-6:
        raise SystemExit("T_END/dt not an integer for %s dt=%g" % (case, dt))
    return int(round(n))


def write_data(path, title, box, atoms, vels):
    """atoms: (id, diameter, density, x, y, z); vels: (id, vx, vy, vz, wx, wy, wz)"""
    with open(path, "w") as f:
        f.write("LAMMPS data file: %s (scripts/error-vs-dt/evd.py)\n\n" % title)
        f.write("%d atoms\n1 atom types\n\n" % len(atoms))
        for (lo, hi), n in zip(box, "xyz"):
            f.write("%s %s %slo %shi\n" % (fmt(lo), fmt(hi), n, n))
        f.write("\nAtoms # sphere\n\n")
        for a in atoms:
            f.write("%d 1 %s\n" % (a[0], " ".join(fmt(v) for v in a[1:])))
        f.write("\nVelocities\n\n")
        for v in vels:
            f.write("%d %s\n" % (v[0], " ".join(fmt(c) for c in v[1:])))


def dt_list(case):
    return DTS[case] + ([DT_REF[case]] if DT_REF[case] else [])


def bead_setup(dt):
    """bead i (1..NCOPY) starts on the free fall from rest at z = 1 at time 0.5 + s_i, s_i =
    (i - 0.5) dt / NCOPY: every bead touches the floor (z = R) at speed 1, bead i at
    t = 0.5 - s_i (0.5 is on the step grid). (Starting the beads at rest side by side instead
    trips sable's energy-growth guard at dt <= 7.8e-6: docs/accuracy.md.)"""
    atoms, vels = [], []
    for i in range(1, NCOPY + 1):
        s = 0.5 + (i - 0.5) * dt / NCOPY
        atoms.append((i, 1.0, 1.0, -(NCOPY - 1) + 2.0 * (i - 1), 0.0, 1.0 - 0.5 * G * s * s))
        vels.append((i, 0.0, 0.0, -G * s, 0.0, 0.0, 0.0))
    box = ((-(NCOPY + 1.0), NCOPY + 1.0), (-2.0, 2.0), (-0.5, 5.0))
    return box, atoms, vels


def collide_setup(dt):
    """copy k: beads 2k+1, 2k+2 on a y-z grid (spacing 4), first touch at
    COL_T0 - (k + 0.5) dt / NCOPY"""
    by, bz = COL_B
    dxc = math.sqrt(1.0 - by * by - bz * bz)
    u = [b - a for a, b in zip(COL_VA, COL_VB)]
    atoms, vels = [], []
    for k in range(NCOPY):
        t0 = COL_T0 - (k + 0.5) * dt / NCOPY
        rel = (dxc - u[0] * t0, by - u[1] * t0, bz - u[2] * t0)
        pa = (-0.5 * rel[0], -14.0 + 4.0 * (k % 8), -14.0 + 4.0 * (k // 8))
        pb = (pa[0] + rel[0], pa[1] + rel[1], pa[2] + rel[2])
        atoms.append((2 * k + 1, 1.0, 1.0) + pa)
        atoms.append((2 * k + 2, 1.0, 1.0) + pb)
        vels.append((2 * k + 1,) + COL_VA + COL_WA)
        vels.append((2 * k + 2,) + COL_VB + COL_WB)
    return ((-20.0, 20.0),) * 3, atoms, vels


def jitter(seed, i, k):
    """deterministic pseudo-random number in [-1, 1) for realization seed, atom i, component k"""
    x = math.sin(12.9898 * i + 78.233 * k + 37.719 * seed + 0.5) * 43758.5453
    return 2.0 * (x - math.floor(x)) - 1.0


def pile_setup(seed):
    """NX x NY x NZ beads on a lattice of spacing PILE_A jittered by up to 0.015 sideways and
    0.02 up, all gaps >= 0.02; small random velocities (0.05) and spins (0.5)"""
    nx, ny, nz = PILE_N
    a = PILE_A
    lx, ly = nx * a, ny * a
    atoms, vels = [], []
    i = 0
    for l in range(nz):
        for jy in range(ny):
            for jx in range(nx):
                i += 1
                x = -0.5 * lx + a * (jx + 0.5) + 0.015 * jitter(seed, i, 0)
                y = -0.5 * ly + a * (jy + 0.5) + 0.015 * jitter(seed, i, 1)
                z = PILE_Z0 + a * l + 0.01 * (1 + jitter(seed, i, 2))
                atoms.append((i, 1.0, 1.0, x, y, z))
                vels.append((i,) + tuple(0.05 * jitter(seed, i, k) for k in (3, 4, 5))
                            + tuple(0.5 * jitter(seed, i, k) for k in (6, 7, 8)))
    box = ((-0.5 * lx, 0.5 * lx), (-0.5 * ly, 0.5 * ly), (-0.5, 10.0))
    return box, atoms, vels


def pile10k_data(path):
    """the settled 2,000-bead pile of reference/lammps/make_pile (10 x 10, periodic) tiled
    5 times along x: a settled 10,000-bead pile, 50 x 10, for the cost per step"""
    src = os.path.join(ROOT, "reference/lammps/make_pile/pile.data")
    lines = open(src).read().split("\n")
    ia = lines.index("Atoms # sphere")
    iv = lines.index("Velocities")
    atoms = [l.split() for l in lines[ia + 2:iv] if l.strip()]
    vels = [l.split() for l in lines[iv + 2:] if l.strip()]
    n = len(atoms)
    with open(path, "w") as f:
        f.write("LAMMPS data file: reference/lammps/make_pile/pile.data tiled 5 x 1 "
                "(scripts/error-vs-dt/evd.py)\n\n%d atoms\n1 atom types\n\n" % (5 * n))
        f.write("-5 45 xlo xhi\n-5 5 ylo yhi\n-0.5 200 zlo zhi\n\nAtoms # sphere\n\n")
        for t in range(5):
            for w in atoms:
                x = float(w[4]) + 10.0 * t
                f.write("%d %s %s %s %s %s %s\n" % (int(w[0]) + t * n, w[1], w[2], w[3],
                                                    fmt(x), w[5], w[6]))
        f.write("\nVelocities\n\n")
        for t in range(5):
            for w in vels:
                f.write("%d %s\n" % (int(w[0]) + t * n, " ".join(w[1:])))


def pile_dirs():
    return ["r%d" % k for k in range(1, NREAL + 1)]


def gen(work):
    tmpl = {c: open(os.path.join(HERE, c + ".in")).read() for c in ("bead", "collide", "pile")}
    tmpl["bead0"] = tmpl["bead"]
    runs = []

    def deck(case, dt, n, data, d, name):
        text = tmpl[case].replace("@DT@", fmt(dt)).replace("@NSTEPS@", str(n))
        text = text.replace("@GAMMA_N@", repr(GAMMA_CASE.get(case, GAMMA_N)))
        open(os.path.join(d, name), "w").write(text.replace("@DATA@", data))

    for case in CASES:
        for dt in dt_list(case):
            reps = 1 if dt == DT_REF[case] else REPS
            subs = pile_dirs() if case == "pile" else [""]
            for k, sub in enumerate(subs, 1):
                d = os.path.join(work, case, dt_tag(dt), sub)
                os.makedirs(d, exist_ok=True)
                if case in ("bead", "bead0"):
                    box, a, v = bead_setup(dt)
                elif case == "collide":
                    box, a, v = collide_setup(dt)
                else:
                    box, a, v = pile_setup(k)
                name = "bead" if case == "bead0" else case
                write_data(os.path.join(d, "data." + name), "error-vs-dt %s %s" % (case, sub),
                           box, a, v)
                deck(case, dt, nsteps(case, dt), "data." + name, d, "in." + name)
                runs.append((os.path.relpath(d, work), "in." + name, reps))
    d = os.path.join(work, "pile10k", dt_tag(COST_DT))
    os.makedirs(d, exist_ok=True)
    pile10k_data(os.path.join(d, "data.pile10k"))
    deck("pile", COST_DT, COST_STEPS, "data.pile10k", d, "in.pile10k")
    runs.append((os.path.relpath(d, work), "in.pile10k", 1))
    # chaos check: realization 1 at dt = 1e-3 with one bead moved by PERT along x
    d = os.path.join(work, "pile_pert", dt_tag(1e-3))
    os.makedirs(d, exist_ok=True)
    box, a, v = pile_setup(1)
    p = a[PERT_ATOM - 1]
    a[PERT_ATOM - 1] = p[:3] + (p[3] + PERT,) + p[4:]
    write_data(os.path.join(d, "data.pile"), "error-vs-dt pile r1, atom %d moved by %g in x"
               % (PERT_ATOM, PERT), box, a, v)
    deck("pile", 1e-3, nsteps("pile", 1e-3), "data.pile", d, "in.pile")
    runs.append((os.path.relpath(d, work), "in.pile", 1))
    with open(os.path.join(work, "runs.txt"), "w") as f:
        for rel, name, reps in runs:
            f.write("%s %s %d\n" % (rel, name, reps))


# ------------------------------------------------------------------------------ analysis

def read_dump(path):
    """first and last frames of a sorted custom dump (id x y z vx vy vz wx wy wz rows)"""
    lines = open(path).read().split("\n")
    frames = []
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            n = int(lines[i + 3])
            frames.append([[float(x) for x in l.split()] for l in lines[i + 9:i + 9 + n]])
            i += 9 + n
        else:
            i += 1
    return frames[0], frames[-1]


def read_loop(d):
    """fastest (loop seconds, steps, atoms) over the logs log.* of a run folder, from
    'Loop time of T on P procs for N steps with M atoms'"""
    best = None
    for name in sorted(os.listdir(d)):
        if not name.startswith("log."):
            continue
        for line in open(os.path.join(d, name)):
            m = re.match(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms", line)
            if m:
                v = (float(m.group(1)), int(m.group(2)), int(m.group(3)))
                if best is None or v[0] < best[0]:
                    best = v
    if best is None:
        raise SystemExit("no Loop time line in " + d)
    return best


def oscillator(v_in, w0sq, gravity, gamma=GAMMA_N):
    """first bounce of delta'' + gamma delta' + w0sq delta = gravity, delta(0) = 0,
    delta'(0) = v_in: (restitution, contact time) at the first return to delta = 0"""
    beta = 0.5 * gamma
    w = math.sqrt(w0sq - beta * beta)
    deq = gravity / w0sq
    a = -deq
    b = (v_in + beta * a) / w

    def delta(t):
        return deq + math.exp(-beta * t) * (a * math.cos(w * t) + b * math.sin(w * t))

    def ddelta(t):
        c, s = math.cos(w * t), math.sin(w * t)
        return math.exp(-beta * t) * (-beta * (a * c + b * s) + w * (-a * s + b * c))

    lo, hi = 0.5 * math.pi / w, 1.5 * math.pi / w
    assert delta(lo) > 0 > delta(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if delta(mid) > 0:
            lo = mid
        else:
            hi = mid
    tc = 0.5 * (lo + hi)
    return -ddelta(tc) / v_in, tc


def bead_measures(first, last, t_end):
    """per bead: restitution and contact time, from the free flights before and after the
    contact (velocity-Verlet is exact for a constant force, so both flights are exact
    parabolas and their crossings of z = R are the contact's start and end)"""
    out = []
    for p, q in zip(first, last):
        z0, vz0, z1, vz1 = p[3], p[6], q[3], q[6]
        v_in = math.sqrt(vz0 * vz0 + 2 * G * (z0 - R))
        t0 = (v_in + vz0) / G
        v_out = math.sqrt(vz1 * vz1 + 2 * G * (z1 - R))
        t1 = t_end - (v_out - vz1) / G
        out.append({"restitution": v_out / v_in, "contact_time": t1 - t0})
    return out


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


def touch_time(r, u, t_at, last):
    """time when |r + u (t - t_at)| = 2R on the straight flight through (t_at, r): the first
    crossing, or the last one if last"""
    aa, bb, cc = dot(u, u), 2 * dot(r, u), dot(r, r) - 4 * R * R
    disc = math.sqrt(bb * bb - 4 * aa * cc)
    roots = sorted([(-bb - disc) / (2 * aa), (-bb + disc) / (2 * aa)])
    return t_at + (roots[1] if last else roots[0])


def collide_measures(first, last, t_end):
    """per copy: normal restitution (relative normal velocity along the normal at last touch
    over that along the normal at first touch), contact time, final angular velocities
    (both beads, 6 values) and final velocities tangential to the last-touch normal (6)"""
    out = []
    for k in range(0, len(first), 2):
        a0, b0, a1, b1 = first[k], first[k + 1], last[k], last[k + 1]
        r0, u0 = sub(b0[1:4], a0[1:4]), sub(b0[4:7], a0[4:7])
        r1, u1 = sub(b1[1:4], a1[1:4]), sub(b1[4:7], a1[4:7])
        t0 = touch_time(r0, u0, 0.0, False)
        t1 = touch_time(r1, u1, t_end, True)
        n0 = [(x + y * t0) / (2 * R) for x, y in zip(r0, u0)]
        n1 = [(x + y * (t1 - t_end)) / (2 * R) for x, y in zip(r1, u1)]
        vt = []
        for v in (a1[4:7], b1[4:7]):
            vn = dot(v, n1)
            vt += [x - vn * y for x, y in zip(v, n1)]
        out.append({"restitution_n": -dot(u1, n1) / dot(u0, n0), "contact_time": t1 - t0,
                    "omega": a1[7:10] + b1[7:10], "v_tangential": vt})
    return out


def pile_box():
    box, _, _ = pile_setup(1)
    return box[0][1] - box[0][0], box[1][1] - box[1][0]


def pile_energy(rows, lx, ly):
    """kinetic + rotational + gravitational + normal-spring energy (floor and pairs); the
    tangential springs' energy is left out (not in the dump)"""
    e = 0.0
    inertia = 0.4 * MASS * R * R
    for p in rows:
        e += 0.5 * MASS * dot(p[4:7], p[4:7]) + 0.5 * inertia * dot(p[7:10], p[7:10])
        e += MASS * G * p[3]
        if p[3] < R:
            e += 0.5 * KN * (R - p[3]) ** 2
    for i in range(len(rows)):
        for j in range(i + 1, len(rows)):
            d = sub(rows[j][1:4], rows[i][1:4])
            d[0] -= lx * round(d[0] / lx)
            d[1] -= ly * round(d[1] / ly)
            r = norm(d)
            if r < 2 * R:
                e += 0.5 * KN * (2 * R - r) ** 2
    return e


def pos_rms(a, b, lx, ly):
    """root mean square over beads of the distance between two frames (minimum image in x, y)"""
    s = 0.0
    for p, q in zip(a, b):
        d = sub(p[1:4], q[1:4])
        d[0] -= lx * round(d[0] / lx)
        d[1] -= ly * round(d[1] / ly)
        s += dot(d, d)
    return math.sqrt(s / len(a))


def fit_slope(dts, errs):
    """least-squares slope of log(err) against log(dt)"""
    xs = [math.log(d) for d in dts]
    ys = [math.log(e) for e in errs]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


PROGRAMS = ("sable", "lammps")
# the fits besides the asymptotic range: the brief's timesteps 4e-3 ... 2.5e-4
FITS = [("brief", 2.5e-4, 4e-3)]
REF_COLLIDE = "LAMMPS at dt = 1e-3/4096"
REF_PILE = "LAMMPS at dt = 1e-3/1024"
MEASURES = [
    # case, measure, what the error is against, how the error is formed
    ("bead", "restitution", "exact damped oscillator with gravity", "relative, RMS over 64 beads"),
    ("bead", "contact_time", "exact damped oscillator with gravity", "relative, RMS over 64 beads"),
    ("bead0", "restitution", "exact: 1 (gamma_n = 0)", "e - 1, RMS over 64 beads"),
    ("bead0", "contact_time", "exact undamped oscillator with gravity", "relative, RMS over 64 beads"),
    ("collide", "restitution_n", REF_COLLIDE, "relative, RMS over 64 copies"),
    ("collide", "contact_time", REF_COLLIDE, "relative, RMS over 64 copies"),
    ("collide", "omega", REF_COLLIDE, "|d omega| / |omega|, RMS over 64 copies"),
    ("collide", "v_tangential", REF_COLLIDE, "|d v_t| / |v_t|, RMS over 64 copies"),
    ("pile", "positions", REF_PILE, "RMS over beads of |dx| (m, d = 1), RMS over 8 piles"),
    ("pile", "e_lost", REF_PILE, "relative, RMS over 8 piles"),
]


def mean(xs):
    return sum(xs) / len(xs)


def vmean(vs):
    return [mean([v[i] for v in vs]) for i in range(len(vs[0]))]


def analyse(work, csv_path, summary_path):
    lx, ly = pile_box()
    res, cost = {}, {}     # (case, program, dt) -> measures / (loop, steps, atoms)
    for case in CASES:
        for dt in dt_list(case):
            for prog in PROGRAMS:
                if case == "pile":
                    reals, loops = [], []
                    for sub_dir in pile_dirs():
                        d = os.path.join(work, case, dt_tag(dt), sub_dir, prog)
                        first, last = read_dump(os.path.join(d, "dump.end"))
                        reals.append({"e_lost": pile_energy(first, lx, ly)
                                      - pile_energy(last, lx, ly), "pos": last})
                        loops.append(read_loop(d))
                    res[(case, prog, dt)] = reals
                    # the cost of the case: the sum over the piles (same steps and atoms each)
                    cost[(case, prog, dt)] = (sum(l[0] for l in loops), loops[0][1], loops[0][2])
                    continue
                d = os.path.join(work, case, dt_tag(dt), prog)
                first, last = read_dump(os.path.join(d, "dump.end"))
                cost[(case, prog, dt)] = read_loop(d)
                if case in ("bead", "bead0"):
                    res[(case, prog, dt)] = bead_measures(first, last, T_END[case])
                else:
                    res[(case, prog, dt)] = collide_measures(first, last, T_END[case])

    # exact and analytic values
    e_g, tc_g = oscillator(1.0, KN / MASS, G)
    e_0, tc_0 = oscillator(1.0, KN / MASS, 0.0)
    en_0, tcn_0 = oscillator(1.0, KN / (0.5 * MASS), 0.0)
    e_u, tc_u = oscillator(1.0, KN / MASS, G, 0.0)
    ref = {("bead", "restitution"): e_g, ("bead", "contact_time"): tc_g,
           ("bead0", "restitution"): 1.0, ("bead0", "contact_time"): tc_u}
    lref = res[("collide", "lammps", DT_REF["collide"])]
    for m in ("restitution_n", "contact_time"):
        ref[("collide", m)] = mean([c[m] for c in lref])
    for m in ("omega", "v_tangential"):
        ref[("collide", m)] = vmean([c[m] for c in lref])
    pref = res[("pile", "lammps", DT_REF["pile"])]
    ref[("pile", "e_lost")] = [p["e_lost"] for p in pref]
    ref[("pile", "positions")] = [p["pos"] for p in pref]

    def errors(case, measure, prog, dt):
        """(value, err_rms, err_mean, err_max, err_spread) over the copies (signed mean and
        spread = max - min of the signed errors: scalars only)"""
        r = res[(case, prog, dt)]
        rv = ref[(case, measure)]
        nan = float("nan")
        if case == "pile":
            if measure == "positions":
                errs = [pos_rms(p["pos"], q, lx, ly) for p, q in zip(r, rv)]
                value, signed, spread = nan, nan, nan
            else:
                errs = [(p[measure] - q) / q for p, q in zip(r, rv)]
                value, signed = mean([p[measure] for p in r]), mean(errs)
                spread = max(errs) - min(errs)
        elif measure in ("omega", "v_tangential"):
            errs = [norm(sub(c[measure], rv)) / norm(rv) for c in r]
            value, signed, spread = norm(vmean([c[measure] for c in r])), nan, nan
        else:
            errs = [(c[measure] - rv) / rv for c in r]
            value, signed = mean([c[measure] for c in r]), mean(errs)
            spread = max(errs) - min(errs)
        return (value, math.sqrt(mean([e * e for e in errs])), signed, max(abs(e) for e in errs),
                spread)

    def vs_lammps(case, measure, dt):
        """largest difference between sable and LAMMPS at the same dt, formed as the error"""
        s, l = res[(case, "sable", dt)], res[(case, "lammps", dt)]
        if case == "pile":
            if measure == "positions":
                return max(pos_rms(a["pos"], b["pos"], lx, ly) for a, b in zip(s, l))
            return max(abs(a[measure] - b[measure]) / abs(b[measure]) for a, b in zip(s, l))
        if measure in ("omega", "v_tangential"):
            return max(norm(sub(a[measure], b[measure])) / norm(b[measure]) for a, b in zip(s, l))
        return max(abs(a[measure] - b[measure]) / abs(b[measure]) for a, b in zip(s, l))

    rows, slopes = [], []
    for case, measure, against, how in MEASURES:
        for prog in PROGRAMS:
            series = []
            for dt in dt_list(case):
                loop, steps, atoms = cost[(case, prog, dt)]
                v, e_rms, e_mean, e_max, e_spread = errors(case, measure, prog, dt)
                rows.append([case, measure, prog, dt, steps, atoms, v, e_rms, e_mean, e_max,
                             e_spread, vs_lammps(case, measure, dt), loop, 1e6 * loop / steps,
                             "reference" if dt == DT_REF[case] else "", against + "; " + how])
                if dt != DT_REF[case]:
                    series.append((dt, e_rms))
            for name, lo, hi in [("asymptotic", min(DTS[case]), ASYMPTOTIC)] + FITS:
                pts = [(d, e) for d, e in series if lo * 0.999 <= d <= hi * 1.001 and e > 0]
                slopes.append((case, measure, prog, name, fit_slope(*zip(*pts)), lo, hi))
    for prog in PROGRAMS:
        loop, steps, atoms = read_loop(os.path.join(work, "pile10k", dt_tag(COST_DT), prog))
        nan = float("nan")
        rows.append(["pile10k", "cost", prog, COST_DT, steps, atoms, nan, nan, nan, nan, nan,
                     nan, loop, 1e6 * loop / steps, "",
                     "settled 10000-bead pile: reference/lammps/make_pile/pile.data tiled 5 x 1"])

    head = ["case", "measure", "program", "dt", "steps", "atoms", "value", "err_rms", "err_mean",
            "err_max", "err_spread", "diff_sable_lammps", "loop_s", "us_per_step", "role",
            "error_against"]
    with open(csv_path, "w") as f:
        f.write(",".join(head) + "\n")
        for r in rows:
            out = []
            for x in r:
                if isinstance(x, float):
                    out.append("" if math.isnan(x) else "%.6e" % x)
                else:
                    out.append(str(x).replace(",", ";"))
            f.write(",".join(out) + "\n")
    with open(os.path.join(os.path.dirname(csv_path), "slopes.csv"), "w") as f:
        f.write("case,measure,program,range,order,dt_min,dt_max\n")
        for case, measure, prog, name, s, lo, hi in slopes:
            f.write("%s,%s,%s,%s,%.3f,%g,%g\n" % (case, measure, prog, name, s, lo, hi))

    # chaos check of the pile window: realization 1 against its perturbed copy
    pert = {}
    for prog in PROGRAMS:
        first, last = read_dump(os.path.join(work, "pile_pert", dt_tag(1e-3), prog, "dump.end"))
        base = res[("pile", prog, 1e-3)][0]["pos"]
        pert[prog] = pos_rms(last, base, lx, ly) / (PERT / math.sqrt(len(last)))

    w = []
    w.append("bead: analytic, no gravity: e = %.8f, t_c = %.8f s" % (e_0, tc_0))
    w.append("bead: exact with gravity in the contact (v_in = 1): e = %.8f, t_c = %.8f s"
             % (e_g, tc_g))
    for prog in PROGRAMS:
        r = res[("bead", prog, DT_REF["bead"])]
        w.append("bead: %s at dt_ref (mean of %d): e = %.8f, t_c = %.8f s" % (
            prog, len(r), mean([c["restitution"] for c in r]), mean([c["contact_time"] for c in r])))
    w.append("collide: analytic (meff = m/2, fixed normal): e_n = %.8f, t_c = %.8f s" % (en_0, tcn_0))
    for prog in PROGRAMS:
        r = res[("collide", prog, DT_REF["collide"])]
        w.append("collide: %s at dt_ref (mean of %d): e_n = %.8f, t_c = %.8f s" % (
            prog, len(r), mean([c["restitution_n"] for c in r]), mean([c["contact_time"] for c in r])))
    w.append("collide: reference omega (A, B) = %s" % " ".join("%.6f" % x for x in ref[("collide", "omega")]))
    w.append("collide: reference v_t (A, B) = %s" % " ".join("%.6f" % x for x in ref[("collide", "v_tangential")]))
    w.append("pile: reference energy lost by t = %g (8 piles): %s" % (
        T_END["pile"], " ".join("%.6f" % x for x in ref[("pile", "e_lost")])))
    for prog in PROGRAMS:
        w.append("pile: chaos check (%s): a %g shift of one bead at t = 0 is x%.2f at t = %g"
                 % (prog, PERT, pert[prog], T_END["pile"]))
    worst = max(r[11] for r in rows if r[0] != "pile10k")
    w.append("sable vs LAMMPS: largest difference over all cases, dt and copies: %.3e" % worst)
    for prog in PROGRAMS:
        c = [r for r in rows if r[0] == "pile10k" and r[2] == prog][0]
        w.append("cost: settled 10,000-bead pile, %s: %.1f us per step (%.1f ns per bead-step)"
                 % (prog, c[13], 1e3 * c[13] / c[5]))
    w.append("")
    w.append("order (least-squares slope of log err_rms against log dt):")
    for case, measure, prog, name, s, lo, hi in slopes:
        w.append("  %-8s %-14s %-7s %-11s dt %-9g..%-7g %6.2f" % (case, measure, prog, name, lo, hi, s))
    w.append("")
    w.append("err_rms by dt (sable; LAMMPS where it differs):")
    w.append("  %-22s" % "" + "".join("%11.4g" % d for d in DTS_ALL))
    for case, measure, _, _ in MEASURES:
        line = "  %-22s" % (case + " " + measure)
        for dt in DTS[case]:
            es = errors(case, measure, "sable", dt)[1]
            el = errors(case, measure, "lammps", dt)[1]
            line += "%11.3e" % es + ("" if es == el else "(L %.3e)" % el)
        w.append(line)
    open(summary_path, "w").write("\n".join(w) + "\n")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "gen":
        gen(sys.argv[2])
    elif len(sys.argv) == 5 and sys.argv[1] == "analyse":
        analyse(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        raise SystemExit(__doc__)
