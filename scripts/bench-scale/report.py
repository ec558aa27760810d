#!/usr/bin/env python3
"""The report of scripts/bench-scale.sh: reads WORKDIR/runs/<size>-<T>t/rep<k>/ (run.env,
log.lammps, time.txt) and WORKDIR/machine.env, prints a markdown table and writes
WORKDIR/scale.md and WORKDIR/scale.csv.   usage: report.py WORKDIR"""
import csv
import glob
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
from common import SECTIONS, read_env, secs  # noqa: E402

WORK = sys.argv[1]
TARGET_RATIO = 1.5
ROOM = 0.5  # "room to spare": peak RSS of the largest pile under this share of the memory


def parse_log(path):
    r = dict(loop=None, steps=None, atoms=None, omp=None, sec={}, builds=None, neighs=None,
             mem_mb=None, last_thermo=None)
    lines = open(path, errors="replace").read().splitlines()
    in_thermo = False
    for line in lines:
        w = line.split()
        m = re.match(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms", line)
        if m:
            r["loop"], r["steps"], r["atoms"] = float(m[1]), int(m[2]), int(m[3])
            in_thermo = False
            continue
        if w[:1] == ["Step"]:
            in_thermo = True
            continue
        if in_thermo and w and re.match(r"^-?\d+$", w[0]):
            r["last_thermo"] = w
            continue
        m = re.search(r"x (\d+) OpenMP threads", line)
        if m:
            r["omp"] = int(m[1])
        m = re.match(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| \S+ \| (\S+) Mbytes", line)
        if m:
            r["mem_mb"] = float(m[1])
        if w and w[0] in SECTIONS and len(w) > 2 and w[1] == "|":
            cells = [c.strip() for c in line.split("|")]
            try:
                r["sec"][w[0]] = float(cells[2])  # avg time
            except (ValueError, IndexError):
                pass
        m = re.match(r"Neighbor list builds = (\d+)", line)
        if m:
            r["builds"] = int(m[1])
        m = re.match(r"Ave neighs/atom = (\S+)", line)
        if m:
            r["neighs"] = float(m[1])
    return r


def parse_time(path):
    t = {}
    for line in open(path, errors="replace"):
        line = line.strip()
        if line.startswith("Maximum resident set size (kbytes):"):
            t["rss_kb"] = int(line.split(":")[1])
        elif line.startswith("Elapsed (wall clock) time"):
            t["wall"] = secs(line.rsplit(" ", 1)[1])
        elif line.startswith("User time (seconds):"):
            t["user"] = float(line.split(":")[1])
        elif line.startswith("System time (seconds):"):
            t["sys"] = float(line.split(":")[1])
    return t


machine = read_env(os.path.join(WORK, "machine.env"))
mem_total = int(machine["mem_kb"]) * 1024
SIZE_ORDER = machine["sizes"].split()

groups = {}
for d in sorted(glob.glob(os.path.join(WORK, "runs", "*", "rep*"))):
    if not os.path.exists(os.path.join(d, "done")):
        continue
    env = read_env(os.path.join(d, "run.env"))
    log = parse_log(os.path.join(d, "log.lammps"))
    tv = parse_time(os.path.join(d, "time.txt"))
    groups.setdefault((env["size"], int(env["threads"])), []).append((env, log, tv))

rows = []
for (size, threads), runs in groups.items():
    env0, log0, _ = runs[0]
    atoms = log0["atoms"]
    steps = log0["steps"]
    loop = sum(l["loop"] for _, l, _ in runs)
    bead_steps = sum(l["atoms"] * l["steps"] for _, l, _ in runs)
    rss = max(t["rss_kb"] for _, _, t in runs) * 1024
    sec = {s: sum(l["sec"].get(s, 0.0) for _, l, _ in runs) for s in SECTIONS}
    loads = [float(e["loadavg_before"]) for e, _, _ in runs]
    info = dict(kv.split("=", 1) for kv in env0["pile_info"].split())
    last = log0["last_thermo"]
    rows.append(dict(
        size=size, atoms=atoms, box=info.get("box", "?"), tiles=info.get("tiles", "?"),
        removed=int(info.get("removed", 0)), threads=threads, omp=log0["omp"], steps=steps,
        repeats=len(runs), loop=loop, ns=1e9 * loop / bead_steps,
        ms_step=1e3 * loop / (steps * len(runs)), rss=rss, rss_bead=rss / atoms,
        mem_mb=log0["mem_mb"], builds=log0["builds"], neighs=log0["neighs"],
        ke_bead=float(last[2]) / atoms if last and len(last) > 2 else float("nan"),
        wall=sum(t["wall"] for _, _, t in runs),
        cpu=100 * sum(t["user"] + t["sys"] for _, _, t in runs) / max(1e-9, sum(t["wall"] for _, _, t in runs)),
        load_min=min(loads), load_max=max(loads),
        pct={s: 100 * sec[s] / loop if loop > 0 else 0.0 for s in SECTIONS}))
rows.sort(key=lambda r: (r["threads"], SIZE_ORDER.index(r["size"]) if r["size"] in SIZE_ORDER else 99))
if not rows:
    sys.exit("report: no finished runs in " + os.path.join(WORK, "runs"))

out = []
P = out.append
P("# Scale benchmark (issue 5, item 5)")
P("")
P(f"sable {machine.get('sable_version', '?')} ({machine.get('sable_git', '?')}); {machine.get('cpu', '?')}, "
  f"{machine.get('cores', '?')} cores, {mem_total / 2**30:.1f} GiB; {machine.get('kernel', '?')}; {machine.get('date', '?')}.")
P(f"Deck: scripts/bench-scale/in.scale (in.vibrate's settings, read_data, thermo 100, no dumps, no "
  f"neighbor command), {machine['steps']} steps per run from the settled pile, the same steps at every "
  f"size; small piles run several times (repeats) to reach {int(machine['min_beadsteps']):.3g} bead-steps, loop times summed.")
P(f"The machine is shared: the 1-minute load average before each run is in the table "
  f"(start of the script {machine.get('loadavg_start', '?')}, end {machine.get('loadavg_end', '?')}); "
  f"total time of the script {int(machine['wall_total'])} s.")
P("")
P("| pile | beads | box | tiles | threads | steps x repeats | loop time (s) | ns per bead-step | ms per step | "
  "Pair / Neigh / Modify % | neigh builds per run | neighs per bead | KE per bead at end | peak RSS (MB) | "
  "RSS per bead (B) | sable's memory estimate (MB) | CPU % | load avg before |")
P("|---|---:|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---|")
for r in rows:
    thr = f"{r['threads']}" + ("" if r["omp"] == r["threads"] else f" (log: {r['omp']})")
    load = f"{r['load_min']:.2f}" if r["load_min"] == r["load_max"] else f"{r['load_min']:.2f}-{r['load_max']:.2f}"
    tiles = r["tiles"] + (f", {r['removed']} removed at the seam" if r["removed"] else "")
    P(f"| {r['size']} | {r['atoms']:,} | {r['box']} | {tiles} | {thr} | {r['steps']} x {r['repeats']} | "
      f"{r['loop']:.3f} | {r['ns']:.1f} | {r['ms_step']:.3f} | "
      f"{r['pct']['Pair']:.0f} / {r['pct']['Neigh']:.0f} / {r['pct']['Modify']:.0f} | {r['builds']} | "
      f"{r['neighs']:.3f} | {r['ke_bead']:.6g} | {r['rss'] / 1e6:.1f} | {r['rss_bead']:.0f} | "
      f"{r['mem_mb'] if r['mem_mb'] is not None else '?'} | {r['cpu']:.0f} | {load} |")
P("")
P("ns per bead-step = summed loop time / (beads x steps x repeats); RSS per bead = peak RSS "
  "(`/usr/bin/time -v`, whole process: binary, the data file being read, everything) / beads; "
  "CPU % = (user + system time) / wall time of the whole process (read_data included), from "
  "`/usr/bin/time -v`: near 100 for a 2-thread run means the second thread found no free core.")
P("")

# ratios
P("| check | threads | value | target | |")
P("|---|---:|---:|---|---|")
checks = []
for t in sorted({r["threads"] for r in rows}):
    rs = [r for r in rows if r["threads"] == t]
    if len(rs) < 2:
        continue
    small, large = min(rs, key=lambda r: r["atoms"]), max(rs, key=lambda r: r["atoms"])
    ratio = large["ns"] / small["ns"]
    ok = "PASS" if ratio <= TARGET_RATIO else "FAIL"
    P(f"| ns per bead-step, {large['size']} / {small['size']} (largest / smallest) | {t} | {ratio:.2f} | <= {TARGET_RATIO} | {ok} |")
    checks.append((f"ratio {large['size']}/{small['size']}", t, ratio, ok))
    seamless = [r for r in rs if not r["removed"]]
    if seamless and min(seamless, key=lambda r: r["atoms"]) is not small:
        s2 = min(seamless, key=lambda r: r["atoms"])
        ratio2 = large["ns"] / s2["ns"]
        ok2 = "PASS" if ratio2 <= TARGET_RATIO else "FAIL"
        P(f"| ns per bead-step, {large['size']} / {s2['size']} (largest / smallest seamless) | {t} | {ratio2:.2f} | <= {TARGET_RATIO} | {ok2} |")
        checks.append((f"ratio {large['size']}/{s2['size']}", t, ratio2, ok2))
    hi, lo = max(rs, key=lambda r: r["ns"]), min(rs, key=lambda r: r["ns"])
    ratio3 = hi["ns"] / lo["ns"]
    P(f"| ns per bead-step, slowest ({hi['size']}) / fastest ({lo['size']}) | {t} | {ratio3:.2f} | (spread) | |")
    by_atoms = sorted(rs, key=lambda r: r["atoms"])
    a, b = by_atoms[-2], by_atoms[-1]
    marg = (b["rss"] - a["rss"]) / (b["atoms"] - a["atoms"])
    P(f"| RSS per added bead, {a['size']} -> {b['size']} | {t} | {marg:.0f} B | (reported) | |")
    checks.append((f"marginal RSS per bead {a['size']}->{b['size']}", t, marg, ""))
for t in sorted({r["threads"] for r in rows}):
    rs = [r for r in rows if r["threads"] == t]
    large = max(rs, key=lambda r: r["atoms"])
    share = large["rss"] / mem_total
    ok = "PASS" if share < ROOM else "FAIL"
    P(f"| peak RSS of {large['size']} vs the machine's {mem_total / 2**30:.1f} GiB | {t} | "
      f"{large['rss'] / 2**30:.2f} GiB ({100 * share:.1f}%) | < {int(100 * ROOM)}% | {ok} |")
    checks.append((f"peak RSS {large['size']} / memory", t, share, ok))
ts = sorted({r["threads"] for r in rows})
if 1 in ts and len(ts) > 1:
    for t in ts[1:]:
        for r1 in [r for r in rows if r["threads"] == 1]:
            rt = [r for r in rows if r["threads"] == t and r["size"] == r1["size"]]
            if rt:
                P(f"| speed-up {t} threads / 1 thread, {r1['size']} | {t} | {r1['ns'] / rt[0]['ns']:.2f} | (reported) | |")
P("")
text = "\n".join(out)
print(text)
open(os.path.join(WORK, "scale.md"), "w").write(text + "\n")

with open(os.path.join(WORK, "scale.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["pile", "beads", "box", "tiles", "removed_at_seam", "threads", "omp_threads_in_log",
                "steps", "repeats", "loop_s", "ns_per_bead_step", "ms_per_step", "pair_pct",
                "neigh_pct", "modify_pct", "other_pct", "neigh_builds_per_run", "neighs_per_bead",
                "ke_per_bead_end", "peak_rss_bytes", "rss_per_bead_bytes", "sable_mem_estimate_mb",
                "wall_s", "cpu_pct", "loadavg_before_min", "loadavg_before_max"])
    for r in rows:
        w.writerow([r["size"], r["atoms"], r["box"], r["tiles"], r["removed"], r["threads"], r["omp"],
                    r["steps"], r["repeats"], f"{r['loop']:.6g}", f"{r['ns']:.4g}", f"{r['ms_step']:.4g}",
                    f"{r['pct']['Pair']:.2f}", f"{r['pct']['Neigh']:.2f}", f"{r['pct']['Modify']:.2f}",
                    f"{r['pct']['Other']:.2f}", r["builds"], r["neighs"], f"{r['ke_bead']:.6g}", r["rss"],
                    f"{r['rss_bead']:.1f}", r["mem_mb"], f"{r['wall']:.2f}", f"{r['cpu']:.0f}", r["load_min"], r["load_max"]])
