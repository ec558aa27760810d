#!/usr/bin/env bash
# One period (6,300 steps) of the report's vibration deck on the 10,000-bead pile, through sable
# (reference/decks/report/in.vibrate as printed, -stop-after 6300) and through LAMMPS 22 Jul 2025
# (the same deck in 2025 syntax, in.vibrate.2025, -var nsteps 6300), one thread each, one after
# the other on this machine. Each reads the pile its own pour made (made here first if missing:
# about 5 minutes each). Prints time per step, the ratio, and sable's output cost per frame.
# Not a test (CI does not run it).
#   scripts/bench-vibrate.sh [WORKDIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/bench-vibrate}"
DECKS="$ROOT/reference/decks/report"
RST=initialisation/nom_du_fichier_depart.110000
cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
"$ROOT/scripts/install-lammps.sh" >/dev/null
export OMP_NUM_THREADS=1
SABLE="$ROOT/target/release/sable"

mkdir -p "$WORK/sable/pour" "$WORK/lammps/pour" "$WORK/sable/vib" "$WORK/lammps/vib"
if [[ ! -f "$WORK/sable/pour/$RST" ]]; then
    cp "$DECKS/in.pour" "$WORK/sable/pour/"
    (cd "$WORK/sable/pour" && "$SABLE" -in in.pour -log log.lammps > stdout.txt)
fi
if [[ ! -f "$WORK/lammps/pour/$RST" ]]; then
    cp "$ROOT/reference/lammps/pour_full/in.pour_full" "$WORK/lammps/pour/"
    mkdir -p "$WORK/lammps/pour/initialisation"
    (cd "$WORK/lammps/pour" && "$ROOT/scripts/lmp" -in in.pour_full -log log.lammps > stdout.txt)
fi
cp "$WORK/sable/pour/$RST" "$WORK/sable/vib/depart_10mil"
cp "$WORK/lammps/pour/$RST" "$WORK/lammps/vib/depart_10mil"
cp "$DECKS/in.vibrate" "$WORK/sable/vib/"
cp "$DECKS/in.vibrate.2025" "$WORK/lammps/vib/"
rm -rf "$WORK/sable/vib/dump" "$WORK/lammps/vib/dump"
mkdir -p "$WORK/lammps/vib/dump"
(cd "$WORK/sable/vib" && "$SABLE" -in in.vibrate -stop-after 6300 -log log.lammps > stdout.txt)
(cd "$WORK/lammps/vib" && "$ROOT/scripts/lmp" -in in.vibrate.2025 -var nsteps 6300 -log log.lammps > stdout.txt)

# the cost of one gzip frame of the 10,000 beads (id type x y z vx vy vz, as the deck's dump):
# a 20-step run dumping every step
mkdir -p "$WORK/sable/frames"
cp "$WORK/sable/pour/$RST" "$WORK/sable/frames/depart_10mil"
cat > "$WORK/sable/frames/in.frames" <<'DECK'
read_restart depart_10mil
pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0
pair_coeff * *
neighbor 0.2 bin
fix 1 all nve/sphere
fix 2 all gravity 1 vector 0 0 -1
fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0
dump id all custom 1 frame_*.gz id type x y z vx vy vz
run 20
DECK
(cd "$WORK/sable/frames" && "$SABLE" -in in.frames -log log.lammps > stdout.txt)

python3 - "$WORK" <<'PY'
import sys, re
work = sys.argv[1]
def loop(log):
    t = [float(m.group(1)) for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on", open(log).read())]
    return t[-1]
def section(log, name):
    for line in open(log):
        if line.startswith(name):
            return float(line.split('|')[2])
s, l = loop(f"{work}/sable/vib/log.lammps"), loop(f"{work}/lammps/vib/log.lammps")
print(f"in.vibrate, 6300 steps, 10,000 beads, 1 thread")
print(f"  sable : {1000*s/6300:.3f} ms/step ({s:.1f} s)")
print(f"  LAMMPS: {1000*l/6300:.3f} ms/step ({l:.1f} s)")
print(f"  LAMMPS / sable: {l/s:.2f}")
out = section(f"{work}/sable/vib/log.lammps", "Output")
# frames written in the run: dump id at 6300 (step 0 is written at setup, outside the loop)
print(f"  sable output in the run: {out*1000:.1f} ms ({100*out/s:.2f}% of the run; one gzip frame every 6300 steps)")
f = section(f"{work}/sable/frames/log.lammps", "Output")
print(f"  one gzip frame of 10,000 beads (20 frames in a loop): {1000*f/20:.1f} ms")
PY
