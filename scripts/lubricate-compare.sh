#!/usr/bin/env bash
# Issue 7, point 4: sable against LAMMPS 22 Jul 2025 on the lubricated vibration with walls of
# frozen beads (reference/lammps/lubricate_frozen/in.lubricate_frozen, mu = 1), three realizations
# each (the vx of grain 500 set to 0, 1e-6, 2e-6), PERIODS periods; then, per period, the MSD
# of layers 5, 6, 7 (the middle of the 12-diameter bed) in xyz, xy and z, with the layer's
# drift removed, and its mean height (sable analyze msd, layers of one diameter from the
# floor taken at the first frame), mean and spread over the realizations of each code, and the
# largest position difference between the two codes at each period.
#   scripts/lubricate-compare.sh [WORKDIR] [PERIODS]      (20 periods: about 30 minutes)
# With REBUILD=1 it first remakes the pile with LAMMPS (in.pile) and the walls (mkwalls.py).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/lubricate-compare}"
NPER="${2:-20}"
REF="$ROOT/reference/lammps/lubricate_frozen"
mkdir -p "$WORK"
cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
"$ROOT/scripts/install-lammps.sh" >/dev/null
SABLE="$ROOT/target/release/sable"
if [[ "${REBUILD:-0}" == 1 ]]; then
    ( cd "$REF" && "$ROOT/scripts/lmp" -in in.pile -log none > /dev/null && python3 mkwalls.py )
fi
export OMP_NUM_THREADS=1
runs=()
for who in lammps sable; do
    for dv in 0 1e-6 2e-6; do
        d="$WORK/$who-$dv"
        rm -rf "$d"; mkdir -p "$d"
        cp "$REF/in.lubricate_frozen" "$REF/vibpile.data" "$d/"
        if [[ $who == lammps ]]; then bin=("$ROOT/scripts/lmp"); else bin=("$SABLE"); fi
        ( cd "$d" && "${bin[@]}" -in in.lubricate_frozen -var mu 1.0 -var dv "$dv" \
            -var nper "$NPER" -log log.lammps > stdout.txt 2>&1 )
        echo "$who dv=$dv: $(grep '^Loop time' "$d/log.lammps")"
        runs+=(--run "code=$who,dv=$dv" "$d/vib.dump")
    done
done
for L in 5 6 7; do
    for mode in xyz xy z layer; do
        extra=(--dims "$mode")
        [[ $mode == layer ]] && extra=(--dims xyz --com layer)
        "$SABLE" analyze msd "${runs[@]}" --layers "$L" "${extra[@]}" --lags all \
            --origins first --no-plots --out "$WORK/msd-$L-$mode" > /dev/null
    done
done
python3 - "$WORK" "$NPER" <<'PY' | tee "$WORK/compare.md"
import csv, statistics as st, sys, os
work, nper = sys.argv[1], int(sys.argv[2])
def load(d, col):
    out = {}
    for r in csv.DictReader(open(os.path.join(work, d))):
        code = r["run"].split(",")[0].split("=")[1]
        t = int(r.get("lag_periods") or r["time_periods"])
        out.setdefault((code, t), []).append(float(r[col]))
    return out
def frames(fn):
    out = []
    for blk in open(fn).read().split("ITEM: TIMESTEP\n")[1:]:
        lines = blk.split("\n")
        i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
        out.append({int(l.split()[0]): [float(x) for x in l.split()[1:4]] for l in lines[i + 1:] if l.strip()})
    return out
print(f"# sable against LAMMPS, lubricated vibration with walls of beads (mu = 1, {nper} periods, 3 realizations each)\n")
for L in (5, 6, 7):
    cols = [("MSD xyz", f"msd-{L}-xyz/msd.csv", "msd"), ("MSD xy", f"msd-{L}-xy/msd.csv", "msd"),
            ("MSD z", f"msd-{L}-z/msd.csv", "msd"), ("MSD, layer drift removed", f"msd-{L}-layer/msd.csv", "msd"),
            ("mean z", f"msd-{L}-xyz/height.csv", "mean_z")]
    data = [(n, load(f, c)) for n, f, c in cols]
    print(f"## layer {L}\n")
    print("| period | " + " | ".join(f"{n}: LAMMPS | {n}: sable" for n, _ in data) + " |")
    print("|---" * (1 + 2 * len(data)) + "|")
    for t in sorted({k[1] for k in data[0][1]}):
        if t == 0 or (t > 5 and t % 5):
            continue
        cells = []
        for _, dd in data:
            for code in ("lammps", "sable"):
                v = dd[(code, t)]
                cells.append(f"{st.mean(v):.4g} ± {st.pstdev(v):.1g}")
        print(f"| {t} | " + " | ".join(cells) + " |")
    print()
print("## largest grain position difference\n")
print("| period | LAMMPS - sable, same realization (worst of 3) | LAMMPS realizations 0 and 2e-6 |")
print("|---|---|---|")
fl = {dv: frames(f"{work}/lammps-{dv}/vib.dump") for dv in ("0", "1e-6", "2e-6")}
fs = {dv: frames(f"{work}/sable-{dv}/vib.dump") for dv in ("0", "1e-6", "2e-6")}
def diff(a, b):
    return max(max(abs(a[i][k] - b[i][k]) for k in range(3)) for i in a)
for p in range(len(fl["0"])):
    if p and p > 5 and p % 5:
        continue
    same = max(diff(fl[dv][p], fs[dv][p]) for dv in fl)
    print(f"| {p} | {same:.2e} | {diff(fl['0'][p], fl['2e-6'][p]):.2e} |")
PY
