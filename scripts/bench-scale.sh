#!/usr/bin/env bash
# Scale benchmark of issue 5, item 5: the report's vibration settings on piles of about 10^3,
# 10^4, 10^5 and 10^6 beads; time per bead-step (target: within 1.5x from the smallest pile to
# the largest), memory per bead, and whether the 10^6 pile fits this machine's memory with room
# to spare. Not a test (CI does not run it).
#
# The piles are tiles of the settled 2,000-bead pile reference/lammps/make_pile/pile.data (box
# 10 x 10, periodic in x and y, floor at z = 0), made by scripts/bench-scale/make_pile.py into
# WORKDIR/piles/ (kept: made again only when missing or older than their sources):
#   1e3  the half x < 0 of the pile, box 5 x 10, cut and made periodic there; beads that would
#        overlap across the new seam are removed (900 beads remain): the only pile of about 10^3
#        beads with the pile's own contact structure, but with a seam (holes along it)
#   2e3  the pile itself, renumbered (1 x 1 tile, 2,000 beads): the smallest seamless pile
#   1e4  5 x 1 tiles (box 50 x 10, 10,000 beads)
#   1e5  10 x 5 tiles (box 100 x 50, 100,000 beads)
#   1e6  25 x 20 tiles (box 250 x 200, 1,000,000 beads)
# The tiles are exact periodic copies: every tiled pile follows the same trajectory as the
# single tile (same thermo per bead), so each bead does the same work at every size.
#
# Each run is scripts/bench-scale/in.scale (reference/decks/report/in.vibrate with read_data
# instead of read_restart, thermo every 100 steps, no dumps, no neighbor command), for the same
# SCALE_STEPS steps at every size (same phase of the wiggle, so the same physics); small piles
# are run REPEATS times (separate processes, the same run each time) so that each size does at
# least SCALE_MIN_BEADSTEPS bead-steps, and their loop times are summed. Timed with
# /usr/bin/time -v (peak RSS), OMP_NUM_THREADS = each of SCALE_THREADS, one run after the other.
# Prints a markdown table and writes WORKDIR/scale.md and WORKDIR/scale.csv.
#
#   scripts/bench-scale.sh [WORKDIR]          (WORKDIR defaults to out/bench-scale)
#   SCALE_SIZES="1e3 2e3 1e4 1e5 1e6"          sizes to run (default: all)
#   SCALE_STEPS=300                            steps per run (default 300)
#   SCALE_MIN_BEADSTEPS=10000000               bead-steps per size and thread count (default 1e7)
#   SCALE_THREADS="1 2"                        thread counts (default "1 2")
#   SABLE=PATH                                 time this sable binary (no build)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
HERE="$ROOT/scripts/bench-scale"
T0=$(date +%s)
LOAD0=$(cut -d' ' -f1-3 /proc/loadavg)

die() { echo "bench-scale: $*" >&2; exit 1; }
case "${1:-}" in
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option $1 (see scripts/bench-scale.sh --help)" ;;
esac
[[ $# -le 1 ]] || die "only one WORKDIR"
WORK="${1:-$ROOT/out/bench-scale}"
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"

SIZES="${SCALE_SIZES:-1e3 2e3 1e4 1e5 1e6}"
STEPS="${SCALE_STEPS:-300}"
MINBS="${SCALE_MIN_BEADSTEPS:-10000000}"
THREADS="${SCALE_THREADS:-1 2}"
[[ "$STEPS" =~ ^[1-9][0-9]*$ ]] || die "SCALE_STEPS must be a positive integer, got '$STEPS'"
[[ "$MINBS" =~ ^[0-9]+$ ]] || die "SCALE_MIN_BEADSTEPS must be an integer, got '$MINBS'"
for t in $THREADS; do [[ "$t" =~ ^[1-9][0-9]*$ ]] || die "SCALE_THREADS: '$t' is not a thread count"; done

SRC="$ROOT/reference/lammps/make_pile/pile.data"
DECK="$HERE/in.scale"
GEN="$HERE/make_pile.py"
[[ -f "$SRC" ]] || die "missing $SRC"
command -v python3 >/dev/null || die "python3 is needed"

# how each size is made: make_pile.py arguments
pile_args() {
    case "$1" in
        1e3) echo "half" ;;
        2e3) echo "tile 1 1" ;;
        1e4) echo "tile 5 1" ;;
        1e5) echo "tile 10 5" ;;
        1e6) echo "tile 25 20" ;;
        *) die "unknown size '$1' (sizes: 1e3 2e3 1e4 1e5 1e6)" ;;
    esac
}
for s in $SIZES; do pile_args "$s" >/dev/null; done

if awk -v n="$(nproc)" '{exit !($1 > 0.25 * n)}' /proc/loadavg; then
    echo "bench-scale: WARNING: the machine is busy (load average $LOAD0 on $(nproc) cores): the timings will be noisy" >&2
fi

# --- tools -------------------------------------------------------------------------------------
if [[ ! -x /usr/bin/time ]]; then
    echo "bench-scale: /usr/bin/time missing, installing the Debian package 'time'" >&2
    if [[ $(id -u) -eq 0 ]]; then apt-get install -y time >/dev/null; else sudo apt-get install -y time >/dev/null; fi
    [[ -x /usr/bin/time ]] || die "could not install /usr/bin/time (apt-get install time)"
fi

SABLE_EXTERNAL="${SABLE:-}"
if [[ -z "$SABLE_EXTERNAL" ]]; then
    echo "bench-scale: building sable (cargo build --release)" >&2
    cargo build --release --manifest-path "$ROOT/Cargo.toml" > "$WORK/build.log" 2>&1 || {
        tail -n 30 "$WORK/build.log" >&2
        die "cargo build --release failed (full output in $WORK/build.log)"
    }
    SABLE="$ROOT/target/release/sable"
    GIT_STATE="git $(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo unknown)"
else
    SABLE="$SABLE_EXTERNAL"
    GIT_STATE="binary $SABLE_EXTERNAL (SABLE=, not built from this tree)"
fi
[[ -x "$SABLE" ]] || die "no sable binary at $SABLE"
# run a copy, so that a rebuild of target/ during the benchmark does not change the binary
cp "$SABLE" "$WORK/sable.bin"
SABLE="$WORK/sable.bin"

# --- piles -------------------------------------------------------------------------------------
mkdir -p "$WORK/piles"
for s in $SIZES; do
    f="$WORK/piles/pile-$s.data"
    if [[ ! -s "$f" || "$f" -ot "$GEN" || "$f" -ot "$SRC" || ! -s "$f.info" ]]; then
        printf 'bench-scale: making pile %-4s (make_pile.py %s) ... ' "$s" "$(pile_args "$s")" >&2
        # shellcheck disable=SC2046
        python3 "$GEN" "$SRC" "$f.tmp" $(pile_args "$s") > "$f.info.tmp"
        mv "$f.tmp" "$f"; mv "$f.info.tmp" "$f.info"
        cat "$f.info" >&2
    fi
done

# --- runs --------------------------------------------------------------------------------------
# run DIR SIZE THREADS REP REPEATS ATOMS: one timed sable run in DIR
run() {
    local dir=$1 size=$2 threads=$3 rep=$4 reps=$5 atoms=$6 rc=0
    mkdir -p "$dir"
    rm -f "$dir/done"
    local cmd=("$SABLE" -in "$DECK" -var pile "$WORK/piles/pile-$size.data" -var nsteps "$STEPS")
    {
        echo "size=$size"; echo "threads=$threads"; echo "rep=$rep"; echo "repeats=$reps"
        echo "steps=$STEPS"; echo "atoms=$atoms"
        echo "pile_info=$(cat "$WORK/piles/pile-$size.data.info")"
        echo "command=OMP_NUM_THREADS=$threads ${cmd[*]}"
        echo "started=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
        echo "loadavg_before=$(cut -d' ' -f1 /proc/loadavg)"
    } > "$dir/run.env"
    ( cd "$dir" && OMP_NUM_THREADS=$threads /usr/bin/time -v -o time.txt "${cmd[@]}" > stdout.txt 2> stderr.txt ) || rc=$?
    if [[ $rc -ne 0 ]]; then
        echo "FAILED (exit $rc)" >&2
        echo "--- command (in $dir): OMP_NUM_THREADS=$threads ${cmd[*]}" >&2
        echo "--- tail of stdout.txt:" >&2; tail -n 25 "$dir/stdout.txt" >&2 || true
        echo "--- tail of stderr.txt:" >&2; tail -n 15 "$dir/stderr.txt" >&2 || true
        die "run $size ${threads}T (repeat $rep) failed; its files are in $dir"
    fi
    grep -q "Loop time of" "$dir/log.lammps" 2>/dev/null \
        || die "run in $dir finished but its log.lammps has no 'Loop time of' line"
    grep -q "x $threads OpenMP threads" "$dir/log.lammps" \
        || echo "bench-scale: WARNING: $dir/log.lammps does not say '$threads OpenMP threads'" >&2
    echo "loadavg_after=$(cut -d' ' -f1 /proc/loadavg)" >> "$dir/run.env"
    touch "$dir/done"
}

rm -rf "$WORK/runs"
for s in $SIZES; do
    atoms=$(sed -n 's/^atoms=\([0-9]*\).*/\1/p' "$WORK/piles/pile-$s.data.info")
    [[ -n "$atoms" ]] || die "cannot read the atom count of pile $s from $WORK/piles/pile-$s.data.info"
    reps=$(( (MINBS + atoms * STEPS - 1) / (atoms * STEPS) ))
    (( reps >= 1 )) || reps=1
    for t in $THREADS; do
        printf 'bench-scale: %-4s %8s beads %sT %4s steps x %-3s ... ' "$s" "$atoms" "$t" "$STEPS" "$reps" >&2
        t1=$SECONDS
        for ((r = 1; r <= reps; r++)); do
            run "$WORK/runs/$s-${t}t/rep$r" "$s" "$t" "$r" "$reps" "$atoms"
        done
        echo "$((SECONDS - t1)) s" >&2
    done
done

# --- report ------------------------------------------------------------------------------------
{
    echo "sable_version=$(grep -m1 -h '^sable [0-9]' "$WORK"/runs/*/rep1/stdout.txt 2>/dev/null | head -1 | awk '{print $2}' || true)"
    echo "sable_git=$GIT_STATE"
    echo "cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
    echo "cores=$(nproc)"
    echo "mem_kb=$(awk '/MemTotal/ {print $2}' /proc/meminfo)"
    echo "kernel=$(uname -sr)"
    echo "date=$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    echo "steps=$STEPS"
    echo "min_beadsteps=$MINBS"
    echo "sizes=$SIZES"
    echo "threads=$THREADS"
    echo "loadavg_start=$LOAD0"
    echo "loadavg_end=$(cut -d' ' -f1-3 /proc/loadavg)"
    echo "wall_total=$(( $(date +%s) - T0 ))"
} > "$WORK/machine.env"
python3 "$HERE/report.py" "$WORK"
