#!/usr/bin/env bash
# Issue 7, point 5: the report's viscosity sweep (mu = 0, 1, 3) at reduced size (1,000 beads),
# with sable: the MSD of the middle layers (5 to 7 of the 12-diameter bed, one diameter
# each, taken at the first frame), split into x+y and z, with the layer's own drift removed,
# and the layer's mean height, per period.
#   scripts/lubricate-sweep.sh [WORKDIR] [PERIODS] [DECK]
# DECK: frozen (default; reference/lammps/lubricate_frozen/in.lubricate_frozen, walls of frozen beads,
# which LAMMPS also runs) or wallgran (reference/decks/report/in.lubricate, the report's
# granular walls). The three viscosities run at once (one thread each). 100 periods: about an
# hour on two cores; 500 periods: about 3 hours on two cores (2 GHz Xeon). NICE=19 runs them
# at the lowest priority.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/lubricate-sweep}"
NPER="${2:-100}"
DECK="${3:-frozen}"
mkdir -p "$WORK"
# SABLE: a sable binary to use (a copy, so that a rebuild during the hours of the run does not
# change it); by default the release build, built here
if [[ -z "${SABLE:-}" ]]; then
    cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
    SABLE="$ROOT/target/release/sable"
fi
REF="$ROOT/reference/lammps/lubricate_frozen"
export OMP_NUM_THREADS=1
if [[ "${ANALYZE_ONLY:-0}" != 1 ]]; then
    for mu in 0 1 3; do
        d="$WORK/mu$mu"
        rm -rf "$d"; mkdir -p "$d"
        if [[ $DECK == frozen ]]; then
            cp "$REF/in.lubricate_frozen" "$REF/vibpile.data" "$d/"
            ( cd "$d" && nice -n "${NICE:-0}" "$SABLE" -in in.lubricate_frozen -var mu "$mu" -var nper "$NPER" \
                -log log.lammps > stdout.txt 2>&1 ) &
        else
            cp "$ROOT/reference/decks/report/in.lubricate" "$REF/pile.data" "$d/"
            ( cd "$d" && nice -n "${NICE:-0}" "$SABLE" -in in.lubricate -var mu "$mu" -var nper "$NPER" \
                -var pile pile.data -log log.lammps > stdout.txt 2>&1 ) &
        fi
    done
    wait
fi
runs=()
for mu in 0 1 3; do runs+=(--run "mu=$mu" "$WORK/mu$mu/vib.dump"); done
for mode in xy z layer; do
    extra=(--dims "$mode")
    [[ $mode == layer ]] && extra=(--dims xyz --com layer)
    "$SABLE" analyze msd "${runs[@]}" --layers 5:7 "${extra[@]}" --lags report \
        --origins first --out "$WORK/msd-$mode" > "$WORK/msd-$mode.txt"
done
python3 - "$WORK" <<'PY' | tee "$WORK/sweep.md"
import csv, sys, os
work = sys.argv[1]
def load(d, col, key):
    out = {}
    for r in csv.DictReader(open(os.path.join(work, d))):
        out[(r["run"], int(r["layer"]), int(r[key]))] = float(r[col])
    return out
xy = load("msd-xy/msd.csv", "msd", "lag_periods")
z = load("msd-z/msd.csv", "msd", "lag_periods")
lay = load("msd-layer/msd.csv", "msd", "lag_periods")
h = load("msd-xy/height.csv", "mean_z", "time_periods")
lags = sorted({k[2] for k in xy})
print("# Viscosity sweep, middle layers 5-7 (one diameter each, from the floor), sable\n")
for layer in (5, 6, 7):
    print(f"## layer {layer}\n")
    print("| lag (periods) | " + " | ".join(f"mu={m}: x+y / z / drift removed / mean z" for m in (0, 1, 3)) + " |")
    print("|---|---|---|---|")
    for t in lags:
        cells = []
        for m in (0, 1, 3):
            run = f"mu={m}"
            if (run, layer, t) not in xy:
                cells.append("")
                continue
            cells.append(f"{xy[(run, layer, t)]:.3g} / {z[(run, layer, t)]:.3g} / {lay[(run, layer, t)]:.3g} / {h.get((run, layer, t), float('nan')):.3f}")
        print(f"| {t} | " + " | ".join(cells) + " |")
    print()
PY
