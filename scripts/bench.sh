#!/usr/bin/env bash
# The performance benchmark of issue 5 (documented in docs/performance.md). In one invocation, one
# run after the other on this machine (never two at once):
#   in.pour, whole (10,000 beads, 110,000 steps): sable 1 thread, sable 2 threads, LAMMPS 1 thread
#     (and LAMMPS 2 OpenMP threads, -sf omp -pk omp 2, with --omp-pour);
#   in.vibrate, one period (6,300 steps) on the 10,000-bead pile each program's own 1-thread pour
#     made: sable 1T and 2T (deck as written), sable 1T with `neighbor 0.2 bin` added; LAMMPS 1T
#     and 2T OpenMP, each as written and with `neighbor 0.2 bin` added; two sable 1T runs at once
#     (what two cores give: the ceiling of any 2-thread speed-up on this machine);
#   what the plan saves: sable 1T, one period, on deck variants (as written, frictionless, fix
#     nve), each as planned and with one left-out item computed anyway (SABLE_PLAN=ITEM).
# sable runs the decks as printed in the report (2013 syntax, reference/decks/report/); LAMMPS
# 22 Jul 2025 runs their 2025 translations (reference/lammps/pour_full/in.pour_full,
# reference/decks/report/in.vibrate.2025). Each run is timed with /usr/bin/time -v (peak RSS).
# Prints a table and writes it to WORKDIR/bench.md and WORKDIR/bench.csv. Not a test (CI does not
# run it).
#
#   scripts/bench.sh [--reuse-pour] [--omp-pour] [WORKDIR]      (WORKDIR defaults to out/bench)
#     --reuse-pour   do not run the pours again: reuse the pour runs already in WORKDIR/pour
#                    (their timings go into the table, marked "reused"); for quick iterations
#     --omp-pour     also run the pour in LAMMPS with 2 OpenMP threads: not by default, it takes
#                    longer than the 1-thread pour, and far longer when anything else runs
#   BENCH_STEPS=N    vibration steps (default 6300, one period); for debugging the script
#   SABLE=PATH       time this sable binary instead of building target/release/sable (e.g. an
#                    older build, to compare); the report then names the binary, not the git state
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
T0=$(date +%s)
LOAD0=$(cut -d' ' -f1-3 /proc/loadavg)

REUSE_POUR=0
OMP_POUR=0
WORK=""
for arg in "$@"; do
    case "$arg" in
        --reuse-pour) REUSE_POUR=1 ;;
        --omp-pour) OMP_POUR=1 ;;
        -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
        -*) echo "bench: unknown option $arg (see scripts/bench.sh --help)" >&2; exit 2 ;;
        *) [[ -z "$WORK" ]] || { echo "bench: only one WORKDIR, got '$WORK' and '$arg'" >&2; exit 2; }
           WORK="$arg" ;;
    esac
done
WORK="${WORK:-$ROOT/out/bench}"
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
STEPS="${BENCH_STEPS:-6300}"
[[ "$STEPS" =~ ^[1-9][0-9]*$ ]] || { echo "bench: BENCH_STEPS must be a positive integer, got '$STEPS'" >&2; exit 2; }

DECKS="$ROOT/reference/decks/report"
LMP_POUR="$ROOT/reference/lammps/pour_full/in.pour_full"
RST=initialisation/nom_du_fichier_depart.110000
SABLE_EXTERNAL="${SABLE:-}"
SABLE="${SABLE:-$ROOT/target/release/sable}"
LMP="$ROOT/scripts/lmp"

die() { echo "bench: $*" >&2; exit 1; }
GIT_STATE=$(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo unknown)
if awk -v n="$(nproc)" '{exit !($1 > 0.25 * n)}' /proc/loadavg; then
    echo "bench: WARNING: the machine is busy (load average $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores): the timings will be noisy" >&2
fi

# --- tools -------------------------------------------------------------------------------------
if [[ ! -x /usr/bin/time ]]; then
    echo "bench: /usr/bin/time missing, installing the Debian package 'time'" >&2
    if [[ $(id -u) -eq 0 ]]; then apt-get install -y time >/dev/null; else sudo apt-get install -y time >/dev/null; fi
    [[ -x /usr/bin/time ]] || die "could not install /usr/bin/time (apt-get install time)"
fi
command -v python3 >/dev/null || die "python3 is needed for the report"

if [[ -z "$SABLE_EXTERNAL" ]]; then
    echo "bench: building sable (cargo build --release)" >&2
    if ! cargo build --release --manifest-path "$ROOT/Cargo.toml" > "$WORK/build.log" 2>&1; then
        tail -n 30 "$WORK/build.log" >&2
        die "cargo build --release failed (full output in $WORK/build.log)"
    fi
fi
if ! "$ROOT/scripts/install-lammps.sh" > "$WORK/install-lammps.log" 2>&1; then
    tail -n 30 "$WORK/install-lammps.log" >&2
    die "scripts/install-lammps.sh failed (full output in $WORK/install-lammps.log)"
fi
[[ -x "$SABLE" ]] || die "no sable binary at $SABLE"
# run a copy, so that a rebuild of target/ during the benchmark does not change the binary
cp "$SABLE" "$WORK/sable.bin"
SABLE="$WORK/sable.bin"

# --- one timed run -----------------------------------------------------------------------------
# run DIR PHASE PROGRAM THREADS VARIANT STEPS -- COMMAND...   (COMMAND runs in DIR)
# Writes DIR/run.env (what the run is) and DIR/done once it succeeded; the report reads those.
run() {
    local dir=$1 phase=$2 program=$3 threads=$4 variant=$5 steps=$6; shift 7
    {
        echo "phase=$phase"; echo "program=$program"; echo "threads=$threads"
        echo "variant=$variant"; echo "steps=$steps"
        echo "command=OMP_NUM_THREADS=$threads $*"
        echo "started=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
        echo "loadavg_before=$(cut -d' ' -f1 /proc/loadavg)"
    } > "$dir/run.env"
    printf 'bench: %-8s %-7s %sT %-22s ... ' "$phase" "$program" "$threads" "$variant" >&2
    local t=$SECONDS rc=0
    ( cd "$dir" && OMP_NUM_THREADS=$threads /usr/bin/time -v -o time.txt "$@" > stdout.txt 2> stderr.txt ) || rc=$?
    if [[ $rc -ne 0 ]]; then
        echo "FAILED (exit $rc)" >&2
        echo "--- command (in $dir): OMP_NUM_THREADS=$threads $*" >&2
        echo "--- tail of stdout.txt:" >&2; tail -n 25 "$dir/stdout.txt" >&2 || true
        echo "--- tail of stderr.txt:" >&2; tail -n 15 "$dir/stderr.txt" >&2 || true
        [[ -f "$dir/log.lammps" ]] && { echo "--- tail of log.lammps:" >&2; tail -n 10 "$dir/log.lammps" >&2; }
        die "run $phase/$program ${threads}T $variant failed; its files are in $dir"
    fi
    grep -q "Loop time of" "$dir/log.lammps" 2>/dev/null \
        || die "run in $dir finished but its log.lammps has no 'Loop time of' line"
    echo "loadavg_after=$(cut -d' ' -f1 /proc/loadavg)" >> "$dir/run.env"
    echo "$((SECONDS - t)) s" >&2
    touch "$dir/done"
}

# LAMMPS with OpenMP: the log must say 2 OpenMP threads
check_omp() { # DIR
    grep -q "x 2 OpenMP threads" "$1/log.lammps" \
        || die "LAMMPS OpenMP run in $1: its log does not say '2 OpenMP threads'"
}

# --- pours -------------------------------------------------------------------------------------
POUR="$WORK/pour"
pour_sable() { # NAME THREADS
    local d="$POUR/$1"; rm -rf "$d"; mkdir -p "$d/initialisation"
    cp "$DECKS/in.pour" "$d/"
    run "$d" pour sable "$2" "as written" 110000 -- "$SABLE" -in in.pour -log log.lammps
}
pour_lammps() { # NAME THREADS [omp]
    local d="$POUR/$1"; rm -rf "$d"; mkdir -p "$d/initialisation"
    cp "$LMP_POUR" "$d/"
    if [[ "${3:-}" == omp ]]; then
        run "$d" pour lammps "$2" "as written, -sf omp" 110000 -- \
            "$LMP" -sf omp -pk omp "$2" -in in.pour_full -log log.lammps
        check_omp "$d"
    else
        run "$d" pour lammps "$2" "as written" 110000 -- "$LMP" -in in.pour_full -log log.lammps
    fi
}

rm -rf "$WORK/vibrate"
if [[ $REUSE_POUR -eq 1 ]]; then
    for p in sable-1t lammps-1t; do
        [[ -f "$POUR/$p/done" && -f "$POUR/$p/$RST" ]] \
            || die "--reuse-pour: no finished pour in $POUR/$p (with $RST); run without --reuse-pour first"
    done
    echo "bench: reusing the pours in $POUR" >&2
else
    rm -rf "$POUR"
    pour_sable sable-1t 1
    pour_sable sable-2t 2
    pour_lammps lammps-1t 1
    if [[ $OMP_POUR -eq 1 ]]; then pour_lammps lammps-omp2 2 omp; fi
fi
for p in sable-1t lammps-1t; do
    [[ -f "$POUR/$p/$RST" ]] || die "the pour in $POUR/$p did not write its restart $RST"
done

# --- vibration ---------------------------------------------------------------------------------
VIB="$WORK/vibrate"
# vib_dir NAME PROGRAM DECK-SOURCE DECK-NAME NEIGH(0|1): prepares the run directory, prints it
vib_dir() {
    local d="$VIB/$1" pile="$POUR/$2-1t/$RST"
    mkdir -p "$d/dump"
    cp "$pile" "$d/depart_10mil"
    if [[ $5 -eq 1 ]]; then
        # restart files do not carry neighbor settings: the variant sets the skin after read_restart
        sed '/^read_restart/a neighbor 0.2 bin' "$3" > "$d/$4"
        grep -q '^neighbor 0.2 bin$' "$d/$4" || die "could not insert 'neighbor 0.2 bin' into $d/$4"
    else
        cp "$3" "$d/$4"
    fi
    echo "$d"
}
vib_sable() { # NAME THREADS NEIGH [NOTE]
    local v="as written"; [[ $3 -eq 1 ]] && v="neighbor 0.2 bin"; [[ -n "${4:-}" ]] && v="$v, $4"
    local d; d=$(vib_dir "$1" sable "$DECKS/in.vibrate" in.vibrate "$3")
    run "$d" vibrate sable "$2" "$v" "$STEPS" -- "$SABLE" -in in.vibrate -stop-after "$STEPS" -log log.lammps
}
vib_lammps() { # NAME THREADS NEIGH [omp]
    local v="as written"; [[ $3 -eq 1 ]] && v="neighbor 0.2 bin"
    local d; d=$(vib_dir "$1" lammps "$DECKS/in.vibrate.2025" in.vibrate.2025 "$3")
    if [[ "${4:-}" == omp ]]; then
        run "$d" vibrate lammps "$2" "$v, -sf omp" "$STEPS" -- \
            "$LMP" -sf omp -pk omp "$2" -in in.vibrate.2025 -var nsteps "$STEPS" -log log.lammps
        check_omp "$d"
    else
        run "$d" vibrate lammps "$2" "$v" "$STEPS" -- \
            "$LMP" -in in.vibrate.2025 -var nsteps "$STEPS" -log log.lammps
    fi
}
vib_sable sable-1t 1 0
vib_sable sable-2t 2 0
vib_sable sable-1t-neigh0.2 1 1
# what two cores of this machine give to this workload: two independent 1-thread runs at once
# (no sharing of work, no synchronisation); 2 x t(alone) / t(together) is the most any 2-thread
# run can gain over 1 thread here (cores sharing a memory bus, a cache or a physical core)
vib_sable sable-1t-pair-a 1 0 "two runs at once" &
PA=$!
vib_sable sable-1t-pair-b 1 0 "two runs at once"
wait $PA || die "the first of the two simultaneous 1-thread runs failed"
vib_lammps lammps-1t 1 0
vib_lammps lammps-omp2 2 0 omp
vib_lammps lammps-1t-neigh0.2 1 1
vib_lammps lammps-omp2-neigh0.2 2 1 omp

# --- what the plan saves (issue 5, point 4) -----------------------------------------------------
# sable 1T on sable's pile, one period: each deck variant as the plan runs it, then with one
# left-out item computed anyway (SABLE_PLAN=ITEM, src/run/plan.rs): the ratio is what leaving it out
# saves. Variants: the deck as written (its `compute stress/atom` is read by nobody), frictionless
# (xmu = 0 for the pair and the wall: no tangential force, shear history or torques; no wall
# history), `fix nve` instead of `nve/sphere` (no torques; the pile's spins stay as they are).
PLAN="$WORK/plan"
rm -rf "$PLAN"
plan_run() { # DECK ITEM SED-EXPR   (ITEM "none": the plan as it is)
    local d="$PLAN/$1--$2"; mkdir -p "$d/dump"
    cp "$POUR/sable-1t/$RST" "$d/depart_10mil"
    sed "$3" "$DECKS/in.vibrate" > "$d/in.vibrate"
    local envs=(); [[ $2 != none ]] && envs=("SABLE_PLAN=$2")
    run "$d" plan sable 1 "$1, computing: $2" "$STEPS" -- \
        env "${envs[@]}" "$SABLE" -in in.vibrate -stop-after "$STEPS" -log log.lammps
}
FRICTIONLESS='s/5200 NULL 5.2 NULL 0.5 0/5200 NULL 5.2 NULL 0.0 0/'
grep -c '5200 NULL 5.2 NULL 0.5 0' "$DECKS/in.vibrate" | grep -qx 2 \
    || die "in.vibrate: expected the pair and the wall with '5200 NULL 5.2 NULL 0.5 0'"
plan_run aswritten none ''
plan_run aswritten stress ''
plan_run frictionless none "$FRICTIONLESS"
plan_run frictionless tangential "$FRICTIONLESS"
plan_run frictionless wall "$FRICTIONLESS"
plan_run nve none 's|all nve/sphere|all nve|'
plan_run nve rotation 's|all nve/sphere|all nve|'

# --- report ------------------------------------------------------------------------------------
# which styles of the LAMMPS decks have an /omp version in this LAMMPS (the others stay plain)
"$LMP" -h > "$WORK/lmp-help.txt" 2>/dev/null || true
{
    echo "sable_version=$(grep -m1 -h '^sable [0-9]' "$VIB/sable-1t/stdout.txt" | awk '{print $2}' || true)"
    if [[ -z "$SABLE_EXTERNAL" ]]; then
        echo "sable_git=git $GIT_STATE"
    else
        echo "sable_git=binary $SABLE_EXTERNAL, SABLE= set: not built from this tree"
    fi
    echo "cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
    echo "cores=$(nproc)"
    echo "sockets=$(lscpu | sed -n 's/^Socket(s): *//p' | head -1)"
    echo "cores_per_socket=$(lscpu | sed -n 's/^Core(s) per socket: *//p' | head -1)"
    echo "threads_per_core=$(lscpu | sed -n 's/^Thread(s) per core: *//p' | head -1)"
    echo "avx512=$(grep -qw avx512f /proc/cpuinfo && echo yes || echo no)"
    echo "avx2=$(grep -qw avx2 /proc/cpuinfo && echo yes || echo no)"
    echo "mem_gb=$(awk '/MemTotal/ {printf "%.1f", $2/1048576}' /proc/meminfo)"
    echo "kernel=$(uname -sr)"
    echo "date=$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    echo "steps=$STEPS"
    echo "reuse_pour=$REUSE_POUR"
    echo "loadavg_start=$LOAD0"
    echo "loadavg_end=$(cut -d' ' -f1-3 /proc/loadavg)"
    echo "wall_total=$(( $(date +%s) - T0 ))"
} > "$WORK/machine.env"
python3 "$ROOT/scripts/bench/report.py" "$WORK"
