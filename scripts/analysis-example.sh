#!/usr/bin/env bash
# The example figures of docs/analysis.md, from a reduced real run of the report's decks
# (Appendix C): in.pour with a quarter of the beads in a box of half the side (2,500 beads,
# 10 x 10, so the pile is as high as the report's, about 20 diameters), then in.vibrate as
# printed (T = 6.3, dumps every period, no image flags) for PERIODS periods at two amplitudes,
# A = 1 (the deck's) and A = 0.5, one thread each, niced. Then every analysis on the dumps.
#
#   scripts/analysis-example.sh [WORKDIR] [PERIODS]   (defaults /tmp/sable-analysis-example, 40)
#
# The figures are copied to docs/analysis/ (PNG only: the SVG are left in WORKDIR). A few
# minutes on 2 cores.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-/tmp/sable-analysis-example}"
PERIODS="${2:-40}"
DECKS="$ROOT/reference/decks/report"
RST=initialisation/nom_du_fichier_depart.110000
nice -n 19 cargo build --release --manifest-path "$ROOT/Cargo.toml" -j1 >/dev/null 2>&1
SABLE="$ROOT/target/release/sable"
export OMP_NUM_THREADS=1
mkdir -p "$WORK/pour"
if [[ ! -f "$WORK/pour/$RST" ]]; then
    sed -e 's/block -10 10 -10 10 -0.5 200/block -5 5 -5 5 -0.5 200/' \
        -e 's/block -9 9 -9 9 150 199/block -4.5 4.5 -4.5 4.5 150 199/' \
        -e 's/pour 10000 1/pour 2500 1/' "$DECKS/in.pour" > "$WORK/pour/in.pour"
    (cd "$WORK/pour" && nice -n 19 "$SABLE" -in in.pour -log log.lammps > stdout.txt)
fi
for A in 1 0.5; do
    V="$WORK/vib_A$A"
    if [[ ! -f "$V/done" ]]; then
        rm -rf "$V"; mkdir -p "$V/dump"
        cp "$WORK/pour/$RST" "$V/depart_10mil"
        sed -e "s/wiggle z 1 6.3/wiggle z $A 6.3/" -e "s/run 18900000/run $((PERIODS * 6300))/" \
            "$DECKS/in.vibrate" > "$V/in.vibrate"
        (cd "$V" && nice -n 19 "$SABLE" -in in.vibrate -log log.lammps > stdout.txt) &
    fi
done
wait
touch "$WORK/vib_A1/done" "$WORK/vib_A0.5/done"
OUT="$WORK/analysis"
rm -rf "$OUT"; mkdir -p "$OUT"
D1="$WORK/vib_A1/dump/dump_vib_*.gz"
D05="$WORK/vib_A0.5/dump/dump_vib_*.gz"
run() { echo "+ sable analyze $*" | sed "s|$WORK|WORK|g"; nice -n 19 "$SABLE" analyze "$@" | sed "s|$WORK|WORK|g"; }
run phi --run A=1 "$D1" --run A=0.5 "$D05" --out "$OUT/phi"
run msd "$D1" --layers 3:15 --fit 1:20 --com --out "$OUT/msd"
run msd --run A=1,T=6.3 "$D1" --run A=0.5,T=6.3 "$D05" --layers 10 --at 20 --com --out "$OUT/msd-runs"
run displacement "$D1" --interval 10 --pool --layers 5,10,15 --out "$OUT/displacement"
run trajectory --pick-layers 5,10,18 "$D1" --out "$OUT/trajectory"
mkdir -p "$ROOT/docs/analysis"
cp "$OUT/phi/profile.png" "$ROOT/docs/analysis/phi_profile.png"
cp "$OUT/phi/phi_time.png" "$ROOT/docs/analysis/phi_time.png"
cp "$OUT/msd/msd.png" "$ROOT/docs/analysis/msd_layers.png"
cp "$OUT/msd/depth.png" "$ROOT/docs/analysis/msd_depth.png"
cp "$OUT/msd/depth_scaled.png" "$ROOT/docs/analysis/msd_depth_scaled.png"
cp "$OUT/displacement/dx.png" "$ROOT/docs/analysis/dx.png"
cp "$OUT/displacement/dx_fit.png" "$ROOT/docs/analysis/dx_fit.png"
cp "$OUT/displacement/dxy.png" "$ROOT/docs/analysis/dxy.png"
cp "$OUT/trajectory/trajectory_xy.png" "$ROOT/docs/analysis/trajectory_xy.png"
ls -la "$ROOT/docs/analysis"
