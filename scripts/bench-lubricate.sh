#!/usr/bin/env bash
# Issue 7, point 6: time per step with lubrication, sable against LAMMPS 22 Jul 2025 on the
# deck both can run (reference/lammps/lubricate_frozen/in.lubricate_frozen: 1000 grains, 1018 frozen
# wall beads, hybrid/overlay gran/hooke/history + lubricate mu = 1, the floor driven by
# fix move), one period (8000 steps) by default, one thread each, then two threads each
# (sable: OMP_NUM_THREADS=2; LAMMPS: -sf omp -pk omp 2). Each case runs REPS times,
# alternating, and the fastest loop time is kept (other work on the machine only slows a run
# down). Also the same deck dry, on one thread (LAMMPS: gran/hooke/history alone; sable:
# mu = 0, which computes no lubrication), to split each code's time into contacts and
# lubrication. Not a test. About 10 minutes.
#   scripts/bench-lubricate.sh [WORKDIR] [PERIODS] [REPS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$ROOT/out/bench-lubricate}"
NPER="${2:-1}"
REPS="${3:-2}"
mkdir -p "$WORK"
cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
"$ROOT/scripts/install-lammps.sh" >/dev/null
REF="$ROOT/reference/lammps/lubricate_frozen"
SABLE="$ROOT/target/release/sable"

loop_time() { grep "^Loop time" "$1" | tail -1 | awk '{print $4}'; }

one() { # name threads cmd...
    local name=$1 nt=$2; shift 2
    local d="$WORK/$name"
    rm -rf "$d"; mkdir -p "$d"
    cp "$REF/in.lubricate_frozen" "$REF/vibpile.data" "$d/"
    # the dry deck for LAMMPS: the contacts alone (its lubricate costs as much at mu = 0)
    sed -e 's|^pair_style .*|pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0|' \
        -e 's|^pair_coeff .*gran/hooke/history|pair_coeff * *|' -e '/^pair_coeff .*lubricate/d' \
        "$REF/in.lubricate_frozen" > "$d/in.dry"
    local deck=in.lubricate_frozen
    [[ $name == lammps-dry ]] && deck=in.dry
    ( cd "$d" && OMP_NUM_THREADS=$nt "$@" -in $deck -var nper "$NPER" \
        -log log.lammps > stdout.txt 2>&1 )
    loop_time "$d/log.lammps"
}

declare -A best
for rep in $(seq "$REPS"); do
    for case in sable-1T lammps-1T sable-2T lammps-2T sable-dry lammps-dry; do
        case $case in
            sable-1T) t=$(one "$case" 1 "$SABLE") ;;
            sable-dry) t=$(one "$case" 1 "$SABLE" -var mu 0) ;;
            lammps-dry) t=$(one "$case" 1 "$ROOT/scripts/lmp") ;;
            sable-2T) t=$(one "$case" 2 "$SABLE") ;;
            lammps-1T) t=$(one "$case" 1 "$ROOT/scripts/lmp") ;;
            lammps-2T) t=$(one "$case" 2 "$ROOT/scripts/lmp" -sf omp -pk omp 2) ;;
        esac
        echo "rep $rep $case: $t s"
        if [[ -z "${best[$case]:-}" ]] || python3 -c "import sys; sys.exit(0 if $t < ${best[$case]} else 1)"; then
            best[$case]=$t
        fi
    done
done
{
    echo "# Lubrication benchmark: $(date -u +%F) on $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
    echo
    echo "reference/lammps/lubricate_frozen/in.lubricate_frozen, $NPER period(s) = $(python3 -c "print(round($NPER * 8000))") steps, fastest of $REPS; sable $(git -C "$ROOT" rev-parse --short HEAD), LAMMPS 22 Jul 2025"
    echo
    echo "Each log's Section table (Pair, Neigh, Modify) is in WORKDIR/CASE/log.lammps."
    echo
    echo "| run | loop time (s) | ms/step |"
    echo "|---|---|---|"
    for case in sable-1T lammps-1T sable-2T lammps-2T sable-dry lammps-dry; do
        python3 -c "t=${best[$case]}; print(f'| $case | {t:.2f} | {1000*t/($NPER*8000):.3f} |')"
    done
    echo
    python3 -c "print(f'LAMMPS / sable, one thread: {${best[lammps-1T]}/${best[sable-1T]}:.2f}; two threads: {${best[lammps-2T]}/${best[sable-2T]}:.2f}; LAMMPS 1T / sable 2T: {${best[lammps-1T]}/${best[sable-2T]}:.2f}')"
    echo
    python3 -c "
ls, ss, ld, sd = ${best[lammps-1T]}, ${best[sable-1T]}, ${best[lammps-dry]}, ${best[sable-dry]}
print(f'one thread, split (dry deck = contacts, walls, integration; the rest = lubrication):')
print(f'  contacts etc.: LAMMPS {ld:.2f} s, sable {sd:.2f} s, ratio {ld/sd:.2f}')
print(f'  lubrication:   LAMMPS {ls-ld:.2f} s, sable {ss-sd:.2f} s, ratio {(ls-ld)/(ss-sd):.2f}')
print(f'  for 4x overall sable would need {ls/4:.2f} s in all: its contacts alone take {sd:.2f} s')"
} | tee "$WORK/bench.md"
