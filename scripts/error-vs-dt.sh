#!/usr/bin/env bash
# Error against timestep and run time, sable and LAMMPS 22 Jul 2025 measured in the same
# invocation (docs/accuracy.md). Three cases with the report's contact parameters (kn 5200,
# gamma_n 5.2, xmu 0.5, beads d = 1, density 1, g = 1):
#   bead     64 beads dropped on the 2013-law floor: first-bounce restitution and contact time
#            against the exact damped oscillator (gravity included); bead0 the same undamped
#   collide  64 copies of an oblique two-bead collision with friction and spin: normal
#            restitution, contact time, final angular and tangential velocities against a run
#            at dt = 1e-3/4096
#   pile     eight 100-bead piles falling onto the floor and each other, 0.8 s: positions and
#            energy dissipated against a run at dt = 1e-3/1024
# at dt = 4e-3 ... 3.9e-6 (halving; the pile to 1.56e-5) and the reference dt, plus the cost per step of a settled
# 10,000-bead pile and a chaos check of the pile window. Every deck is made from the templates
# in scripts/error-vs-dt/ and run unchanged by both programs, one after the other, one thread
# each. Writes docs/accuracy/error-vs-dt.csv, docs/accuracy/slopes.csv,
# docs/accuracy/summary.txt and the plot docs/accuracy/error-vs-dt.png (examples/error_vs_dt.rs).
# About 5 minutes on one core.
#   scripts/error-vs-dt.sh [WORKDIR]          (default out/error-vs-dt; runs are kept there)
# Needs: cargo, python3 (standard library), the Debian package fonts-dejavu-core (the plot's
# font; installed here when missing and running as root), LAMMPS in V/ (installed when missing).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/error-vs-dt}"
OUT="$ROOT/docs/accuracy"
FONT=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
export OMP_NUM_THREADS=1

if [[ ! -f "$FONT" ]]; then
    if [[ $(id -u) -eq 0 ]]; then
        apt-get install -y fonts-dejavu-core >/dev/null
    else
        echo "error-vs-dt: $FONT missing: apt-get install fonts-dejavu-core" >&2
        exit 1
    fi
fi
cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1 ||
    cargo build --release --manifest-path "$ROOT/Cargo.toml"
[[ -x "$ROOT/V/bin/lmp" ]] || "$ROOT/scripts/install-lammps.sh" >/dev/null
SABLE="$ROOT/target/release/sable"
LMP="$ROOT/scripts/lmp"

if [[ -e "$WORK" && ! -f "$WORK/runs.txt" && -n "$(ls -A "$WORK")" ]]; then
    echo "error-vs-dt: $WORK exists and is not an earlier error-vs-dt folder" >&2
    exit 1
fi
rm -rf "$WORK"
mkdir -p "$WORK" "$OUT"
python3 "$ROOT/scripts/error-vs-dt/evd.py" gen "$WORK"

start=$SECONDS
# runs.txt: folder (under WORK), deck, repetitions. Each run goes in folder/sable and
# folder/lammps; a repeated run writes log.1, log.2, ... and must give the same dump each time.
while read -r rel deck reps; do
    dir="$WORK/$rel"
    for prog in sable lammps; do
        mkdir -p "$dir/$prog"
        cp "$dir/$deck" "$dir"/data.* "$dir/$prog/"
        for ((r = 1; r <= reps; r++)); do
            (
                cd "$dir/$prog"
                if [[ $prog == sable ]]; then
                    "$SABLE" -in "$deck" -log "log.$r" < /dev/null > "stdout.$r" 2>&1
                else
                    "$LMP" -in "$deck" -log "log.$r" < /dev/null > "stdout.$r" 2>&1
                fi
            ) || { echo "error-vs-dt: $prog failed on $dir/$deck (see $dir/$prog/stdout.$r)" >&2; exit 1; }
            if ((r == 1)); then
                cp "$dir/$prog/dump.end" "$dir/$prog/dump.first"
            elif ! cmp -s "$dir/$prog/dump.end" "$dir/$prog/dump.first"; then
                echo "error-vs-dt: $prog gave a different dump on repetition $r of $dir/$deck" >&2
                exit 1
            fi
        done
        rm -f "$dir/$prog/dump.first"
        loops=$(awk '/^Loop time/ {printf "%s ", $4}' "$dir/$prog"/log.*)
        printf '%-32s %-6s loop (s): %s\n' "$rel" "$prog" "$loops"
    done
done < "$WORK/runs.txt"
echo "runs: $((SECONDS - start)) s"

python3 "$ROOT/scripts/error-vs-dt/evd.py" analyse "$WORK" "$OUT/error-vs-dt.csv" "$OUT/summary.txt"
cat "$OUT/summary.txt"
cargo run --release --quiet --manifest-path "$ROOT/Cargo.toml" --example error_vs_dt -- \
    "$OUT/error-vs-dt.csv" "$OUT/slopes.csv" "$OUT/error-vs-dt.png" "$FONT"
echo "wrote $OUT/error-vs-dt.csv, $OUT/slopes.csv, $OUT/summary.txt, $OUT/error-vs-dt.png"
