#!/usr/bin/env bash
# Speed of `sable analyze msd` on a full run's worth of dumps (issue 6, point 7): 1,000 frames
# of 10,000 beads, gzip, one file per frame as the report's deck writes them
# (dump_vib_*.gz), columns id type x y z ix iy iz printed with 6 significant digits as LAMMPS's
# default. The beads are random walks (synthetic: the time is in reading and in the sums, not in
# the physics), in a periodic 20 x 20 box 20 diameters high.
#
# Usage: scripts/bench-analyze.sh [FOLDER]   (default /tmp/sable-bench-analyze; the dumps are
# made once and kept there). Needs python3 (standard library). Target: under a minute on 2
# cores. Not a test; run it niced on a quiet machine.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="${1:-/tmp/sable-bench-analyze}"
NF=1000
NA=10000
mkdir -p "$DIR/dump"
if [[ ! -f "$DIR/dump/done" ]]; then
    echo "bench-analyze: writing $NF frames of $NA beads in $DIR/dump" >&2
    python3 - "$DIR/dump" "$NF" "$NA" <<'PY'
import gzip, math, random, sys
out, nf, na = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
random.seed(1)
L = 20.0
x = [[random.uniform(0, L), random.uniform(0, L), random.uniform(0.5, 20.0)] for _ in range(na)]
s = 0.03  # per component and per frame
for f in range(nf):
    step = f * 6300
    rows = []
    for i, p in enumerate(x):
        ix, iy = math.floor(p[0] / L), math.floor(p[1] / L)
        rows.append(f"{i+1} 1 {p[0]-ix*L:.6g} {p[1]-iy*L:.6g} {p[2]:.6g} {ix} {iy} 0")
        p[0] += random.gauss(0, s)
        p[1] += random.gauss(0, s)
        p[2] = min(max(p[2] + random.gauss(0, s), 0.5), 20.0)
    head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{na}\nITEM: BOX BOUNDS pp pp fm\n"
            f"0 {L}\n0 {L}\n-0.5 200\nITEM: ATOMS id type x y z ix iy iz\n")
    with gzip.open(f"{out}/dump_walk_{step}.gz", "wt", compresslevel=1) as g:
        g.write(head + "\n".join(rows) + "\n")
PY
    touch "$DIR/dump/done"
fi
cd "$ROOT"
nice -n 19 cargo build --release -j1 >/dev/null 2>&1 || nice -n 19 cargo build --release -j1
echo "bench-analyze: $(ls "$DIR"/dump/*.gz | wc -l) files, $(du -sh "$DIR/dump" | cut -f1)" >&2
for args in "--layers all" "--layers each" "--layers each --dims xyz --origins frame"; do
    start=$(date +%s.%N)
    OMP_NUM_THREADS=2 "$ROOT/target/release/sable" analyze msd "$DIR/dump/dump_walk_*.gz" $args \
        --out "$DIR/out" --no-plots >"$DIR/out.txt"
    end=$(date +%s.%N)
    python3 -c "import sys; print('sable analyze msd %s: %.1f s' % (sys.argv[1], float(sys.argv[3]) - float(sys.argv[2])))" "$args" "$start" "$end"
    grep -E "read .* s, computed" "$DIR/out.txt" | head -1
done
