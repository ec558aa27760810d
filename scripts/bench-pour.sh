#!/usr/bin/env bash
# The report's pour deck, whole (10,000 beads, 110,000 steps), through sable (the deck as
# printed, 2013 syntax) and through LAMMPS 22 Jul 2025 (the same deck in 2025 syntax,
# reference/lammps/pour_full/in.pour_full), one after the other on the same machine, one thread
# each. Prints wall time, peak memory, final atom count and kinetic energy of each, and the ratio.
# Not a test (CI does not run it). Takes about 10 minutes.
#   scripts/bench-pour.sh [WORKDIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/bench-pour}"
mkdir -p "$WORK/sable" "$WORK/lammps"
cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
"$ROOT/scripts/install-lammps.sh" >/dev/null
export OMP_NUM_THREADS=1

run() { # name dir command...
    local name=$1 dir=$2; shift 2
    ( cd "$dir" && /usr/bin/time -v "$@" > stdout.txt 2> time.txt )
    local wall rss
    wall=$(grep "Elapsed (wall clock)" "$dir/time.txt" | awk '{print $NF}')
    rss=$(grep "Maximum resident set size" "$dir/time.txt" | awk '{print $NF}')
    echo "$name|$wall|$rss"
}

cp "$ROOT/reference/decks/report/in.pour" "$WORK/sable/"
cp "$ROOT/reference/lammps/pour_full/in.pour_full" "$WORK/lammps/"
mkdir -p "$WORK/lammps/initialisation"
S=$(run sable "$WORK/sable" "$ROOT/target/release/sable" -in in.pour -log log.lammps)
L=$(run lammps "$WORK/lammps" "$ROOT/scripts/lmp" -in in.pour_full -log log.lammps)

python3 - "$WORK" "$S" "$L" <<'PY'
import sys
work, s, l = sys.argv[1], sys.argv[2], sys.argv[3]
def secs(t):
    p = [float(x) for x in t.split(':')]
    return p[-1] + 60 * p[-2] + (3600 * p[-3] if len(p) > 2 else 0)
def last_thermo(log):
    rows = []
    for line in open(log):
        w = line.split()
        if len(w) == 4 and w[0].isdigit():
            try: rows.append([float(x) for x in w])
            except ValueError: pass
    return rows[-1]
print(f"{'':8} {'wall (s)':>10} {'peak RSS (MB)':>14} {'atoms':>7} {'ke':>24} {'erotate':>24}")
res = {}
for spec in (s, l):
    name, wall, rss = spec.split('|')
    step, atoms, ke, c1 = last_thermo(f"{work}/{name}/log.lammps")
    res[name] = secs(wall)
    print(f"{name:8} {secs(wall):10.1f} {int(rss)/1024:14.1f} {int(atoms):7d} {ke:24.17g} {c1:24.17g}")
print(f"LAMMPS / sable wall-time ratio: {res['lammps']/res['sable']:.2f}")
PY
