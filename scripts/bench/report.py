#!/usr/bin/env python3
"""The report of scripts/bench.sh: reads WORKDIR/{pour,vibrate}/*/ (run.env, log.lammps, time.txt,
written by bench.sh) and WORKDIR/machine.env, prints the table, writes WORKDIR/bench.md and
WORKDIR/bench.csv.   usage: report.py WORKDIR"""
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import SECTIONS, read_env, secs  # noqa: E402

WORK = sys.argv[1]


def parse_log(path):
    """Loop times, steps, atoms, OpenMP threads, timing breakdown (seconds, summed over the
    deck's runs), neighbor builds, thermo rows (step, atoms), version line, pair style lines."""
    r = dict(loop=0.0, steps=0, atoms=None, omp=None, sec={s: 0.0 for s in SECTIONS},
             builds=0, dangerous=0, thermo=[], version=None, pair_styles=[], nruns=0)
    lines = open(path, errors="replace").read().splitlines()
    i = 0
    in_thermo = False
    while i < len(lines):
        line = lines[i]
        w = line.split()
        if r["version"] is None and line.startswith("LAMMPS ("):
            r["version"] = line.strip()
        m = re.match(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
        if m:
            in_thermo = False
            r["loop"] += float(m.group(1))
            r["steps"] += int(m.group(3))
            r["atoms"] = int(m.group(4))
            r["nruns"] += 1
        m = re.search(r"MPI tasks x (\d+) OpenMP threads", line)
        if m:
            r["omp"] = int(m.group(1))
        if line.startswith("MPI task timing breakdown"):
            j = i + 1
            while j < len(lines) and lines[j].strip():
                f = [x.strip() for x in lines[j].split("|")]
                if len(f) >= 3 and f[0] in SECTIONS:
                    r["sec"][f[0]] += float(f[2])
                j += 1
            i = j
            continue
        m = re.match(r"Neighbor list builds = (\d+)", line)
        if m:
            r["builds"] += int(m.group(1))
        m = re.match(r"Dangerous builds = (\d+)", line)
        if m:
            r["dangerous"] += int(m.group(1))
        m = re.match(r"\s*\(\d+\) pair ([^\s,]+)", line)
        if m:
            r["pair_styles"].append(m.group(1))
        if len(w) >= 2 and w[0] == "Step" and w[1] == "Atoms":
            in_thermo = True
        elif in_thermo and len(w) >= 2 and w[0].isdigit() and w[1].isdigit():
            r["thermo"].append((int(w[0]), int(w[1])))
        i += 1
    return r


def atom_steps(thermo, steps, final_atoms):
    """Time-integrated atom count over the runs: trapezoid over the thermo rows (the pour prints
    every 1000 steps). Returns (atom-steps, basis)."""
    rows = sorted(set(thermo))
    if len(rows) >= 2 and rows[-1][0] - rows[0][0] == steps:
        total = sum((s1 - s0) * (a0 + a1) / 2 for (s0, a0), (s1, a1) in zip(rows, rows[1:]))
        if rows[0][1] != rows[-1][1]:
            return total, "time-integrated atoms (thermo rows, trapezoid)"
        return total, "atoms x steps"
    return final_atoms * steps, "final atoms x steps"


def collect():
    runs = []
    for phase in ("pour", "vibrate", "plan"):
        base = os.path.join(WORK, phase)
        if not os.path.isdir(base):
            continue
        for name in os.listdir(base):
            d = os.path.join(base, name)
            if not os.path.isfile(os.path.join(d, "done")):
                continue
            env = read_env(os.path.join(d, "run.env"))
            log = parse_log(os.path.join(d, "log.lammps"))
            tv = {}
            for line in open(os.path.join(d, "time.txt")):
                if "Elapsed (wall clock)" in line:
                    tv["wall"] = secs(line.split()[-1])
                if "Maximum resident set size" in line:
                    tv["rss"] = int(line.split()[-1]) / 1024
                if "Percent of CPU this job got" in line:
                    tv["cpu"] = line.split()[-1]
            bs, basis = atom_steps(log["thermo"], log["steps"], log["atoms"])
            runs.append(dict(name=name, dir=d, env=env, log=log, wall=tv.get("wall"),
                             rss=tv.get("rss"), cpu=tv.get("cpu", ""), atom_steps=bs, basis=basis))
    order = {("pour", "sable", "1"): 0, ("pour", "sable", "2"): 1,
             ("pour", "lammps", "1"): 2, ("pour", "lammps", "2"): 3}
    vorder = ["sable-1t", "sable-2t", "sable-1t-neigh0.2", "sable-1t-pair-a", "sable-1t-pair-b",
              "lammps-1t", "lammps-omp2",
              "lammps-1t-neigh0.2", "lammps-omp2-neigh0.2"]

    def key(r):
        e = r["env"]
        if e["phase"] == "pour":
            return (0, order.get((e["phase"], e["program"], e["threads"]), 9), r["name"])
        if e["phase"] == "plan":
            d, item = r["name"].split("--")
            return (2, ["aswritten", "frictionless", "nve"].index(d) if d in
                    ("aswritten", "frictionless", "nve") else 9, item != "none", r["name"])
        return (1, vorder.index(r["name"]) if r["name"] in vorder else 99, r["name"])
    return sorted(runs, key=key)


runs = collect()
machine = read_env(os.path.join(WORK, "machine.env"))
by = {(r["env"]["phase"], r["name"]): r for r in runs}
reused = machine.get("reuse_pour") == "1"


def get(phase, name):
    return by.get((phase, name))


# --- the table ---------------------------------------------------------------------------------
cols = ["phase", "program", "threads", "threads (log)", "deck variant", "steps", "atoms",
        "loop time (s)", "ms/step", "bead-steps/s", "bead-steps basis", "wall (s)", "peak RSS (MB)",
        "neigh builds"] + [f"{s} %" for s in SECTIONS] + ["CPU %", "load before/after"]
rows = []
for r in runs:
    e, L = r["env"], r["log"]
    loop = L["loop"]
    row = {
        "phase": e["phase"] + (" (reused)" if reused and e["phase"] == "pour" else ""),
        "program": e["program"],
        "threads": e["threads"],
        "threads (log)": "" if L["omp"] is None else str(L["omp"]),
        "deck variant": e["variant"],
        "steps": str(L["steps"]),
        "atoms": str(L["atoms"]),
        "loop time (s)": f"{loop:.2f}",
        "ms/step": f"{1000 * loop / L['steps']:.3f}",
        "bead-steps/s": f"{r['atom_steps'] / loop:.3e}",
        "bead-steps basis": r["basis"],
        "wall (s)": "" if r["wall"] is None else f"{r['wall']:.1f}",
        "peak RSS (MB)": "" if r["rss"] is None else f"{r['rss']:.1f}",
        "neigh builds": str(L["builds"]),
        "CPU %": r["cpu"].rstrip("%"),
        "load before/after": f"{e.get('loadavg_before', '?')}/{e.get('loadavg_after', '?')}",
    }
    for s in SECTIONS:
        row[f"{s} %"] = f"{100 * L['sec'][s] / loop:.1f}" if loop > 0 else ""
    rows.append(row)

# --- ratios ------------------------------------------------------------------------------------
ratios = []  # (what, value or None, target text, verdict)


def ratio(what, num, den, attr, target=None, sense=">="):
    if num is None or den is None:
        ratios.append((what, None, None if target is None else f"{sense} {target:g}",
                       "n/a (run missing)"))
        return
    v = num[attr] / den[attr]
    if target is None:
        verdict = "info"
    else:
        ok = v >= target if sense == ">=" else v <= target
        verdict = "PASS" if ok else "FAIL"
    ratios.append((what, v, None if target is None else f"{sense} {target:g}", verdict))


def loop_of(r):
    return None if r is None else {"t": r["log"]["loop"]}


def wall_of(r):
    return None if r is None or r["wall"] is None else {"t": r["wall"]}


def rss_of(r):
    return None if r is None or r["rss"] is None else {"m": r["rss"]}


V = lambda n: get("vibrate", n)
P = lambda n: get("pour", n)
ratio("in.vibrate: LAMMPS 1T with neighbor 0.2 bin / sable 1T as written (loop time)",
      loop_of(V("lammps-1t-neigh0.2")), loop_of(V("sable-1t")), "t", 4)
ratio("in.vibrate: LAMMPS 1T as written / sable 1T as written (loop time; 18 follows from the 4)",
      loop_of(V("lammps-1t")), loop_of(V("sable-1t")), "t", 18)
ratio("in.vibrate: sable 1T / sable 2T, as written (loop time)",
      loop_of(V("sable-1t")), loop_of(V("sable-2t")), "t", 1.8)
ratio("in.pour as a whole: LAMMPS 1T / sable 1T (wall time)",
      wall_of(P("lammps-1t")), wall_of(P("sable-1t")), "t", 5)
for ph, a, b, label in [
        ("vibrate", "sable-1t", "lammps-1t", "in.vibrate 1T as written"),
        ("vibrate", "sable-2t", "lammps-omp2", "in.vibrate 2T as written"),
        ("vibrate", "sable-1t-neigh0.2", "lammps-1t-neigh0.2", "in.vibrate 1T neighbor 0.2 bin"),
        ("pour", "sable-1t", "lammps-1t", "in.pour 1T"),
        ("pour", "sable-2t", "lammps-omp2", "in.pour 2T")]:
    ratio(f"peak RSS sable / LAMMPS, {label}", rss_of(get(ph, a)), rss_of(get(ph, b)), "m", 1, "<=")
pa, pb = V("sable-1t-pair-a"), V("sable-1t-pair-b")
if pa and pb and V("sable-1t"):
    both_t = {"t": (pa["log"]["loop"] + pb["log"]["loop"]) / 2}
    alone = loop_of(V("sable-1t"))
    ceiling = {"t": 2 * alone["t"] / both_t["t"]}
    ratios.append(("two sable 1T runs at once: 2 x t(1T alone) / t(each, together): the ceiling "
                   "of a 2-thread speed-up on this machine", ceiling["t"], None, "info"))
    s2 = V("sable-2t")
    if s2:
        ratios.append(("sable 2T speed-up / that ceiling (the threading's own efficiency)",
                       alone["t"] / s2["log"]["loop"] / ceiling["t"], None, "info"))
# for information, no target
ratio("in.vibrate: LAMMPS 2T OpenMP as written / sable 2T as written (loop time)",
      loop_of(V("lammps-omp2")), loop_of(V("sable-2t")), "t")
ratio("in.vibrate: LAMMPS 1T / LAMMPS 2T OpenMP, as written (loop time)",
      loop_of(V("lammps-1t")), loop_of(V("lammps-omp2")), "t")
ratio("in.vibrate: LAMMPS 1T / LAMMPS 2T OpenMP, neighbor 0.2 bin (loop time)",
      loop_of(V("lammps-1t-neigh0.2")), loop_of(V("lammps-omp2-neigh0.2")), "t")
ratio("in.vibrate: sable 1T as written / sable 1T neighbor 0.2 bin (loop time)",
      loop_of(V("sable-1t")), loop_of(V("sable-1t-neigh0.2")), "t")
ratio("in.pour: LAMMPS 1T / sable 1T (loop time, both runs of the deck)",
      loop_of(P("lammps-1t")), loop_of(P("sable-1t")), "t")
ratio("in.pour: sable 1T / sable 2T (wall time)",
      wall_of(P("sable-1t")), wall_of(P("sable-2t")), "t")
ratio("in.pour: LAMMPS 1T / LAMMPS 2T OpenMP (wall time)",
      wall_of(P("lammps-1t")), wall_of(P("lammps-omp2")), "t")

# --- what the plan saves -----------------------------------------------------------------------
PLAN_DECKS = {"aswritten": "in.vibrate as written (its compute stress/atom read by nobody)",
              "frictionless": "in.vibrate with xmu = 0 (pair and wall)",
              "nve": "in.vibrate with fix nve instead of nve/sphere"}
PLAN_ITEMS = {"stress": "per-atom stress (virial) on every step",
              "tangential": "pair tangential force, shear history, pair torques",
              "wall": "wall shear history and tangential force",
              "rotation": "torques (pair and wall)"}
plan_body = []
for r in runs:
    if r["env"]["phase"] != "plan" or r["name"].endswith("--none"):
        continue
    d, item = r["name"].split("--")
    base = get("plan", f"{d}--none")
    if base is None:
        continue
    t, t0 = r["log"]["loop"], base["log"]["loop"]
    plan_body.append([PLAN_DECKS.get(d, d), PLAN_ITEMS.get(item, item),
                      f"{1000 * t0 / base['log']['steps']:.3f}",
                      f"{1000 * t / r['log']['steps']:.3f}", f"{t / t0:.2f}",
                      f"{100 * (t - t0) / t:.1f}"])
plan_cols = ["deck", "left out by the plan", "ms/step as planned", "ms/step computing it",
             "ratio", "saved (% of the time computing it)"]

# --- notes: threads and styles -----------------------------------------------------------------
notes = []
for r in runs:
    e, L = r["env"], r["log"]
    if e["program"] == "sable" and L["omp"] is not None and str(L["omp"]) != e["threads"]:
        notes.append(f"sable {e['phase']} {e['threads']}T ({e['variant']}): run with "
                     f"OMP_NUM_THREADS={e['threads']}, its log says {L['omp']} OpenMP thread(s).")
help_path = os.path.join(WORK, "lmp-help.txt")
lmp_help = set(re.findall(r"\S+", open(help_path).read())) if os.path.isfile(help_path) else set()
for r in runs:
    e = r["env"]
    if e["program"] != "lammps" or "-sf omp" not in e["variant"]:
        continue
    deck = [f for f in os.listdir(r["dir"]) if f.startswith("in.")][0]
    styles = []
    for line in open(os.path.join(r["dir"], deck)):
        w = line.split()
        if len(w) >= 2 and w[0] == "pair_style":
            styles.append(("pair", w[1]))
        elif len(w) >= 4 and w[0] in ("fix", "compute"):
            styles.append((w[0], w[3]))
    omp = [f"{k} {s}/omp" for k, s in styles if f"{s}/omp" in lmp_help]
    plain = [f"{k} {s}" for k, s in styles if f"{s}/omp" not in lmp_help]
    notes.append(f"LAMMPS {e['phase']} 2T ({e['variant']}): log says {r['log']['omp']} OpenMP "
                 f"threads; neighbor list pair style {', '.join(r['log']['pair_styles']) or '?'}; "
                 f"with -sf omp: {', '.join(omp) or 'none'}; no /omp version in this LAMMPS, "
                 f"so kept plain: {', '.join(plain) or 'none'}.")
loads = [float(r["env"][k]) for r in runs for k in ("loadavg_before", "loadavg_after")
         if r["env"].get(k, "").replace(".", "", 1).isdigit()]
if loads:
    notes.append(f"1-minute load average around the runs: {min(loads):.2f} to {max(loads):.2f} on "
                 f"{machine.get('cores')} cores. It counts every process of the machine, this "
                 "script's own runs included (the average lags: a 2-thread run leaves about 2); "
                 "more than that means other work shared the cores and the timings are noisy, "
                 "the 2-thread runs most.")
if machine.get("steps") != "6300":
    notes.append(f"BENCH_STEPS={machine.get('steps')}: the vibration ran {machine.get('steps')} steps, "
                 "not the period of 6300 (a debugging run).")
if reused:
    notes.append("--reuse-pour: the pour rows are from an earlier invocation (same work dir).")
lv = next((r["log"]["version"] for r in runs if r["env"]["program"] == "lammps" and r["log"]["version"]), "?")


# --- output ------------------------------------------------------------------------------------
def md_table(header, body):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(b) + " |" for b in body]
    return "\n".join(out)


main_cols = ["phase", "program", "threads", "threads (log)", "deck variant", "steps", "atoms",
             "loop time (s)", "ms/step", "bead-steps/s", "wall (s)", "peak RSS (MB)", "CPU %",
             "load before/after"]
pct_cols = ["phase", "program", "threads", "deck variant", "loop time (s)", "neigh builds"] + \
    [f"{s} %" for s in SECTIONS]
ratio_body = [[w, "" if v is None else f"{v:.2f}", t or "", verdict] for w, v, t, verdict in ratios]
basis = sorted({(r["env"]["phase"], r["basis"]) for r in runs})
wall_total = int(machine.get("wall_total", "0"))

md = []
md.append("# scripts/bench.sh results\n")
md.append(f"- date: {machine.get('date')}")
md.append(f"- machine: {machine.get('cpu')}, {machine.get('cores')} cores "
          f"({machine.get('sockets')} socket x {machine.get('cores_per_socket')} cores, "
          f"{machine.get('threads_per_core')} thread per core), AVX2 {machine.get('avx2')}, "
          f"AVX-512 {machine.get('avx512')}, {machine.get('mem_gb')} GB, {machine.get('kernel')}")
md.append(f"- sable: {machine.get('sable_version')} ({machine.get('sable_git')})")
md.append(f"- LAMMPS: {lv}")
md.append(f"- total wall time of the script: {wall_total} s ({wall_total / 60:.1f} min)")
md.append(f"- load average (1, 5, 15 min; the whole machine, other work included): "
          f"{machine.get('loadavg_start')} at the start, {machine.get('loadavg_end')} at the end")
md.append("")
md.append("## Runs\n")
md.append(md_table(main_cols, [[row[c] for c in main_cols] for row in rows]))
md.append("")
md.append("bead-steps/s = " + "; ".join(f"{ph}: {b} / loop time" for ph, b in basis) + ". "
          "loop time = the log's `Loop time of X` (summed over the deck's runs: the pour has two); "
          "wall = /usr/bin/time elapsed; peak RSS = /usr/bin/time `Maximum resident set size`; "
          "CPU % = /usr/bin/time `Percent of CPU this job got`; load = 1-minute load average "
          "of the machine before and after the run (above the run's own threads, other work "
          "was running and the timings are noisy).")
md.append("")
md.append("## Ratios\n")
md.append(md_table(["ratio", "value", "target", "verdict"], ratio_body))
md.append("")
if plan_body:
    md.append("## What the plan saves (sable 1T, one period; SABLE_PLAN=ITEM computes the item anyway)\n")
    md.append(md_table(plan_cols, plan_body))
    md.append("")
md.append("## Where the time goes (the log's MPI task timing breakdown, % of loop time)\n")
md.append(md_table(pct_cols, [[row[c] for c in pct_cols] for row in rows]))
md.append("")
if notes:
    md.append("## Notes\n")
    md += [f"- {n}" for n in notes]
    md.append("")
open(os.path.join(WORK, "bench.md"), "w").write("\n".join(md))

with open(os.path.join(WORK, "bench.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(cols + ["run dir"])
    for row, r in zip(rows, runs):
        w.writerow([row[c] for c in cols] + [os.path.relpath(r["dir"], WORK)])
    w.writerow([])
    w.writerow(["ratio", "value", "target", "verdict"])
    for b in ratio_body:
        w.writerow(b)


def text_table(header, body):
    wd = [max(len(h), *(len(b[i]) for b in body)) if body else len(h) for i, h in enumerate(header)]
    out = ["  ".join(h.ljust(wd[i]) for i, h in enumerate(header))]
    out.append("  ".join("-" * x for x in wd))
    out += ["  ".join(b[i].ljust(wd[i]) for i in range(len(header))) for b in body]
    return "\n".join(out)


print()
print("\n".join(md[:7]))
print()
print(text_table(main_cols, [[row[c] for c in main_cols] for row in rows]))
print()
print(text_table(["ratio", "value", "target", "verdict"], ratio_body))
print()
if plan_body:
    print(text_table(plan_cols, plan_body))
    print()
print(text_table(pct_cols, [[row[c] for c in pct_cols] for row in rows]))
for n in notes:
    print("- " + n)
print(f"\nwritten: {os.path.join(WORK, 'bench.md')}, {os.path.join(WORK, 'bench.csv')}")
