#!/usr/bin/env python3
"""Run LAMMPS's own granular example decks and benchmark on sable and on LAMMPS, side by side,
and write the table of docs/migration.md (issue 19).

    scripts/lammps-examples.py [--examples DIR] [--legacy DIR] [--only NAME...] [--out FILE]

The benchmark decks (bench/in.chute, in.chute.scaled) come from the installed PyPI LAMMPS
(V/lib/python3.*/site-packages/lammps/share/lammps/bench/). The example decks are not in that
package and none is in this repository (LAMMPS's files are not committed here): --examples
names a folder laid out as LAMMPS's `examples/` (pour/in.pour, granregion/..., granular/...),
for instance a LAMMPS source checkout's examples/ folder; --legacy a folder of the 2013 forms
(pour/in.pour, pour/in.pour.2d), which LAMMPS 2025 refuses, so that only sable runs them.
Decks whose files are missing are listed as "not found".

Each deck runs in its own scratch folder (copies of the deck and the files it reads), once by
`target/release/sable` and once by `scripts/lmp` (LAMMPS 22 Jul 2025), each on one core
(OMP_NUM_THREADS=1), one after the other. Columns:

- runs unchanged: sable ran the deck to its end (exit status 0 and every `run` finished);
- thermo identical: the thermo rows equal LAMMPS's text, column for column, from the first
  row until the first that differs (its step and the run's last step);
- after that: the last thermo row of each (sable / LAMMPS), and whether each column's mean over
  the rows after the parting agrees within the larger of the two standard deviations;
- time: sable / LAMMPS wall time of the whole deck, with the CPU model.
"""

import argparse
import glob
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (name, folder, deck, files it reads, extra command-line words, compared with LAMMPS)
DECKS = [
    ("bench/in.chute", "bench", "in.chute", ["data.chute"], [], True),
    ("bench/in.chute.scaled -var x 2 -var y 2", "bench", "in.chute.scaled", ["data.chute"],
     ["-var", "x", "2", "-var", "y", "2"], True),
    ("examples/pour/in.pour", "pour", "in.pour", [], [], True),
    ("examples/pour/in.pour.2d", "pour", "in.pour.2d", [], [], True),
    ("examples/pour/in.pour.2d.molecule", "pour", "in.pour.2d.molecule", ["molecule.vshape"],
     [], True),
    ("examples/granregion/in.granregion.box", "granregion", "in.granregion.box", [], [], True),
    ("examples/granregion/in.granregion.funnel", "granregion", "in.granregion.funnel", [], [],
     True),
    ("examples/granregion/in.granregion.mixer", "granregion", "in.granregion.mixer", [], [],
     True),
    ("examples/granular/in.pour.flatwall", "granular", "in.pour.flatwall", [], [], True),
    ("examples/granular/in.pour.drum", "granular", "in.pour.drum", [], [], True),
    ("examples/granular/in.restitution", "granular", "in.restitution", [], [], True),
]
LEGACY = [
    ("examples/pour/in.pour (2013 form)", "pour", "in.pour", [], [], False),
    ("examples/pour/in.pour.2d (2013 form)", "pour", "in.pour.2d", [], [], False),
    ("examples/pour/in.pour.2d.molecule (2013 form)", "pour", "in.pour.2d.molecule",
     ["molecule.vshape"], [], False),
]


def bench_dir():
    hits = glob.glob(os.path.join(ROOT, "V/lib/python3*/site-packages/lammps/share/lammps/bench"))
    return hits[0] if hits else None


def cpu_model():
    """The CPU's model name, with its family (AMD: 23 is Zen 1/2, 25 is Zen 3/4) since virtual
    machines often report only "AMD EPYC"."""
    info = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if ":" in line:
                    k, v = line.split(":", 1)
                    info.setdefault(k.strip(), v.strip())
    except OSError:
        return "unknown CPU"
    name = info.get("model name", "unknown CPU")
    fam = info.get("cpu family")
    zen = {"23": "Zen 1/2", "25": "Zen 3/4", "26": "Zen 5"}
    if "AMD" in name and fam in zen:
        name += f" (family {fam}, {zen[fam]})"
    return name


def thermo_tables(text):
    """The thermo tables of a screen output: a list of (header words, rows of words)."""
    tables, cur = [], None
    for line in text.splitlines():
        w = line.split()
        if w and w[0] == "Step":
            cur = (w, [])
            tables.append(cur)
            continue
        if cur is not None:
            if w and re.fullmatch(r"-?\d+", w[0]) and len(w) == len(cur[0]):
                cur[1].append(w)
            elif line.startswith("Loop time") or (w and not w[0].startswith("WARNING")):
                cur = None
    return tables


def run(cmd, cwd):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env["LD_LIBRARY_PATH"] = os.path.join(ROOT, "V/lib") + ":" + env.get("LD_LIBRARY_PATH", "")
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr, time.perf_counter() - t0


def runs_in(deck_text):
    return sum(1 for l in deck_text.splitlines() if re.match(r"\s*run\s", l))


# thermo columns that time the run, not the physics: left out of the comparison
TIMING = {"CPU", "CPULeft", "T/CPU", "S/CPU", "Cpu", "CPUlft"}


def untimed(tables):
    """The rows of the tables, without the timing columns, and the last table's header."""
    rows, head = [], []
    for h, rs in tables:
        keep = [k for k, name in enumerate(h) if name not in TIMING]
        head = [h[k] for k in keep]
        rows += [[r[k] for k in keep] for r in rs]
    return rows, head


def compare(sab, lmp):
    """Rows identical from the start (timing columns left out): (identical rows, step of the
    last identical row, last step), and the statistics of the rows after the parting."""
    rs, _ = untimed(sab)
    rl, head = untimed(lmp)
    same = 0
    for a, b in zip(rs, rl):
        if a != b:
            break
        same += 1
    last_same = rl[same - 1][0] if same else "none"
    last = rl[-1][0] if rl else "none"
    stats = ""
    if rs and rl and same < min(len(rs), len(rl)):
        tail_s, tail_l = rs[same:], rl[same:]
        parts, agree = [], True
        for k, name in enumerate(head[1:], start=1):
            try:
                xs = [float(r[k]) for r in tail_s]
                ys = [float(r[k]) for r in tail_l]
            except (ValueError, IndexError):
                continue
            spread = max(statistics.pstdev(xs), statistics.pstdev(ys))
            ok = abs(statistics.fmean(xs) - statistics.fmean(ys)) <= spread
            agree &= ok
            parts.append(f"{name} {rs[-1][k]} / {rl[-1][k]}")
        stats = (f"last row ({rl[-1][0]}): " + ", ".join(parts) + "; means after the parting "
                 + ("agree within their spread" if agree else "do NOT agree within their spread"))
    return same, last_same, last, stats


def one(entry, folder_of, sable, lmp, keep):
    name, folder, deck, files, extra, compared = entry
    src = folder_of(folder)
    if src is None or not os.path.isfile(os.path.join(src, deck)):
        return [name, "not found", "", "", ""]
    work = tempfile.mkdtemp(prefix="lmpex-", dir=keep)
    out = {}
    for who, exe in (("sable", sable), ("lammps", lmp)):
        if who == "lammps" and not compared:
            continue
        d = os.path.join(work, who)
        os.makedirs(d)
        for f in [deck] + files:
            if os.path.isfile(os.path.join(src, f)):
                shutil.copy(os.path.join(src, f), d)
        code, text, secs = run([exe, "-in", deck] + extra, d)
        with open(os.path.join(d, "screen"), "w") as f:
            f.write(text)
        out[who] = (code, text, secs)
    code, text, secs = out["sable"]
    with open(os.path.join(src, deck)) as f:
        nruns = runs_in(f.read())
    loops = text.count("Loop time")
    ok = code == 0 and loops >= nruns
    if not ok:
        err = next((l for l in text.splitlines() if l.startswith("ERROR")), f"exit {code}")
        why = f"no: {err}"
        if "lammps" in out and out["lammps"][0] != 0:
            lerr = next((l for l in out["lammps"][1].splitlines() if l.startswith("ERROR")),
                        f"exit {out['lammps'][0]}")
            why += f"; LAMMPS 22 Jul 2025 stops too: {lerr}"
        return [name, why, "", "", f"{secs:.2f} s / "]
    if not compared:
        return [name, "yes", "LAMMPS 2025 refuses this form", "", f"{secs:.2f} s / (none)"]
    lcode, ltext, lsecs = out["lammps"]
    if lcode != 0:
        err = next((l for l in ltext.splitlines() if l.startswith("ERROR")), f"exit {lcode}")
        return [name, "yes", f"LAMMPS stops: {err}", "", f"{secs:.2f} s / {lsecs:.2f} s"]
    same, last_same, last, stats = compare(thermo_tables(text), thermo_tables(ltext))
    ident = f"{same} rows, through step {last_same} of {last}"
    return [name, "yes", ident, stats, f"{secs:.2f} s / {lsecs:.2f} s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--examples", help="a folder laid out as LAMMPS's examples/")
    ap.add_argument("--legacy", help="a folder of the 2013 forms (pour/in.pour, pour/in.pour.2d)")
    ap.add_argument("--only", nargs="*", help="run only decks whose name contains one of these")
    ap.add_argument("--out", help="write the table there (default: standard output)")
    ap.add_argument("--keep", help="keep the scratch folders under this folder")
    a = ap.parse_args()

    sable = os.path.join(ROOT, "target/release/sable")
    if subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT).returncode != 0:
        sys.exit("lammps-examples: cargo build --release failed")
    lmp = os.path.join(ROOT, "V/bin/lmp")
    if not os.path.exists(lmp):
        subprocess.run([os.path.join(ROOT, "scripts/install-lammps.sh")], check=True)
    bench = bench_dir()

    def folder_in(base):
        return lambda f: (bench if f == "bench" else
                          (os.path.join(base, f) if base else None))

    rows = []
    sets = [(DECKS, folder_in(a.examples))]
    if a.legacy:
        sets.append((LEGACY, folder_in(a.legacy)))
    keep = a.keep
    if keep:
        os.makedirs(keep, exist_ok=True)
    for entries, folder_of in sets:
        for e in entries:
            if a.only and not any(s in e[0] for s in a.only):
                continue
            print(f"lammps-examples: {e[0]} ...", file=sys.stderr, flush=True)
            rows.append(one(e, folder_of, sable, lmp, keep))
    head = ["deck", "runs unchanged", "thermo identical to LAMMPS", "after that",
            "sable / LAMMPS time (1 core)"]
    lines = [f"Measured on {cpu_model()}, one core each, one after the other "
             f"(scripts/lammps-examples.py).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
    text = "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    print(text)


if __name__ == "__main__":
    main()
