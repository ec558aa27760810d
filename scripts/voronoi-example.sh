#!/usr/bin/env bash
# The example figures of docs/analysis.md (Voronoi section), from a reduced run of the report's vibration:
# the 10,000-bead pile of the report's pour (made by scripts/bench-vibrate.sh, or PILE) vibrated
# 5 periods at T = 10 with amplitudes A = 1, 2, 3 (the report's deck in.vibrate with its wiggle,
# dump period and run length changed), one snapshot per period; then
#   docs/analysis/voronoi-pile.png   (as figure 5.8): A = 1, the 5 snapshots after the start pooled
#   docs/analysis/voronoi-amplitudes.png (as figure 5.9): A = 1, 2, 3 as three series
# About 4 minutes of one core per amplitude. Not a test (CI does not run it).
#   scripts/voronoi-example.sh [WORKDIR [PILE]]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/voronoi-example}"
PILE="${2:-$ROOT/out/bench-vibrate/sable/vib/depart_10mil}"
DECK="$ROOT/reference/decks/report/in.vibrate"
if [[ ! -f "$PILE" ]]; then
    echo "voronoi-example: no pile $PILE (run scripts/bench-vibrate.sh first, or give PILE)" >&2
    exit 1
fi
nice -n 19 cargo build --release -j1 --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
SABLE="$ROOT/target/release/sable"
export OMP_NUM_THREADS=1
for A in 1 2 3; do
    d="$WORK/A$A"
    mkdir -p "$d/dump"
    cp "$PILE" "$d/depart_10mil"
    sed -e "s/wiggle z 1 6.3/wiggle z $A 10/" \
        -e "s|dump id all custom 6300 ./dump/dump_vib_\*.gz|dump id all custom 10000 ./dump/dump_vib_*.gz|" \
        -e "s|^dump 1 all xyz.*||" -e "s/^run 18900000/run 50000/" -e "s/^thermo 6300/thermo 10000/" \
        "$DECK" > "$d/in.vibrate"
    if [[ ! -f "$d/dump/dump_vib_50000.gz" ]]; then
        (cd "$d" && nice -n 19 "$SABLE" -in in.vibrate -log log.lammps > stdout.txt)
    fi
done
mkdir -p "$ROOT/docs/analysis"
# the snapshots from one period after the start (--from is in periods, as for every analysis)
"$SABLE" analyze voronoi --from 1 -o "$WORK/pile" "$WORK/A1/dump"
cp "$WORK/pile/voronoi.png" "$ROOT/docs/analysis/voronoi-pile.png"
"$SABLE" analyze voronoi --from 1 -o "$WORK/amplitudes" \
    --run "A = 1" "$WORK/A1/dump" --run "A = 2" "$WORK/A2/dump" --run "A = 3" "$WORK/A3/dump"
cp "$WORK/amplitudes/voronoi.png" "$ROOT/docs/analysis/voronoi-amplitudes.png"
