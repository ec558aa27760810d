#!/usr/bin/env bash
# Speed of `sable analyze voronoi` on one 10,000-bead frame (target: under a second).
# The frame is FRAME if given, else the first snapshot of the report's vibrated pile made by
# scripts/bench-vibrate.sh (out/bench-vibrate/sable/vib/dump/dump_vib_0.gz, in this tree or in
# the main checkout), else a synthetic frame: 10,000 random points in the report's 20 x 20 box,
# 25 D high (harder for voro++ than a packing: more faces per cell), or when FRAME is the word
# synthetic.
# Runs the command 5 times in each mode (default: floor and surface layers left out; --all
# --walls box: every bead, container = the dump's box, as LAMMPS) and prints the times: the
# whole command (gunzip, parse, voro++, fits, tables) and voro++ alone.
# Not a test (CI does not run it).
#   scripts/bench-voronoi.sh [FRAME|synthetic]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
nice -n 19 cargo build --release -j1 --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
SABLE="$ROOT/target/release/sable"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

FRAME="${1:-}"
if [[ "$FRAME" == synthetic ]]; then
    FRAME=""
elif [[ -n "$FRAME" && ! -f "$FRAME" ]]; then
    echo "bench-voronoi: no file $FRAME" >&2
    exit 1
elif [[ -z "$FRAME" ]]; then
    for f in "$ROOT/out/bench-vibrate/sable/vib/dump/dump_vib_0.gz" \
        "$ROOT/../main/out/bench-vibrate/sable/vib/dump/dump_vib_0.gz"; do
        if [[ -f "$f" ]]; then FRAME="$f"; break; fi
    done
fi
if [[ -z "$FRAME" ]]; then
    FRAME="$WORK/random10000.dump"
    awk 'BEGIN { srand(4711); n = 10000;
        print "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" n;
        print "ITEM: BOX BOUNDS pp pp ff\n-10 10\n-10 10\n0 25\nITEM: ATOMS id type x y z";
        for (i = 1; i <= n; i++) printf "%d 1 %.9f %.9f %.9f\n", i, -10 + 20*rand(), -10 + 20*rand(), 25*rand() }' \
        > "$FRAME"
    echo "frame: synthetic, 10,000 random points in 20 x 20 x 25"
else
    echo "frame: $FRAME"
fi

for mode in "" "--all --walls box"; do
    echo "mode: ${mode:-default (floor and surface layers left out)}"
    for i in 1 2 3 4 5; do
        # shellcheck disable=SC2086
        /usr/bin/env time -f "%e" -o "$WORK/t" "$SABLE" analyze voronoi $mode --no-plot --no-cells \
            -o "$WORK/out" "$FRAME" >/dev/null 2>"$WORK/err"
        tess=$(sed -n 's/.*(voro++ \([0-9.]*\) s.*/\1/p' "$WORK/err")
        echo "  run $i: whole command $(tail -n 1 "$WORK/t") s, voro++ $tess s"
    done
done
