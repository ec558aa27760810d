#!/usr/bin/env bash
# Before/after speed of a change, against LAMMPS in the same session: the vibration of the
# settled 2,000-bead pile (reference/lammps/vib_small/in.vib_small, the report's vibration deck
# in 2025 syntax on reference/lammps/make_pile/pile.data), its first STEPS steps, run by an older
# sable binary (BEFORE), the current one (target/release/sable, built here) and LAMMPS 22 Jul
# 2025, the same deck for all three, one thread each, one after the other, ROUNDS times in turn
# (B A L B A L ...): the least time of each is compared, the least disturbed by whatever else
# the machine runs. Prints the CPU, the times and the ratios. Not a test (CI does not run it).
#   scripts/bench-before-after.sh BEFORE_BINARY [STEPS (default 20000)] [ROUNDS (default 3)]
# e.g. git worktree add /tmp/before 9ba5910 && (cd /tmp/before && cargo build --release) &&
#      scripts/bench-before-after.sh /tmp/before/target/release/sable
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BEFORE="${1:?usage: scripts/bench-before-after.sh BEFORE_BINARY [STEPS] [ROUNDS]}"
STEPS="${2:-20000}"
ROUNDS="${3:-3}"
[[ -x "$BEFORE" ]] || { echo "bench: $BEFORE is not an executable" >&2; exit 2; }
[[ "$STEPS" =~ ^[1-9][0-9]*$ ]] || { echo "bench: STEPS must be a positive integer, got '$STEPS'" >&2; exit 2; }
[[ "$ROUNDS" =~ ^[1-9][0-9]*$ ]] || { echo "bench: ROUNDS must be a positive integer, got '$ROUNDS'" >&2; exit 2; }
cargo build --release --manifest-path "$ROOT/Cargo.toml" >/dev/null 2>&1
"$ROOT/scripts/install-lammps.sh" >/dev/null
AFTER="$ROOT/target/release/sable"
NCORES=$(grep -c ^processor /proc/cpuinfo)
export OMP_NUM_THREADS=1
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
CASE="$ROOT/reference/lammps/vib_small"
NLINE=$(grep -c '^run' "$CASE/in.vib_small")
[[ "$NLINE" == 1 ]] || { echo "bench: expected one run command in $CASE/in.vib_small" >&2; exit 1; }
# the same deck for sable and LAMMPS, its run cut to STEPS, its pile read from here
sed -e "s#^run .*#run             $STEPS#" -e 's#\.\./make_pile/pile\.data#pile.data#' \
    "$CASE/in.vib_small" > "$WORK/in.vib"
cp "$ROOT/reference/lammps/make_pile/pile.data" "$WORK/"
secs() {
    local t0 t1
    t0=$(date +%s.%N)
    "$@" > out.txt 2>&1 || { echo "bench: '$*' failed:" >&2; tail -5 out.txt >&2; exit 1; }
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc
}
best() { sort -g | head -1; }
: > "$WORK/a"; : > "$WORK/b"; : > "$WORK/l"
cd "$WORK"
for r in $(seq "$ROUNDS"); do
    secs "$BEFORE" -in in.vib -log none >> a
    secs "$AFTER" -in in.vib -log none >> b
    secs "$ROOT/scripts/lmp" -in in.vib -log none >> l
    echo "round $r: before $(tail -1 a) s, after $(tail -1 b) s, LAMMPS $(tail -1 l) s" >&2
done
A=$(best < a); B=$(best < b); L=$(best < l)
CPU=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
echo "CPU: $CPU ($NCORES cores), load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "vib_small (2,000 beads, vibrated floor), $STEPS steps, 1 thread, best of $ROUNDS:"
printf "  before (%s): %.2f s   LAMMPS/before %.2f\n" "$BEFORE" "$A" "$(echo "$L / $A" | bc -l)"
printf "  after  (%s): %.2f s   LAMMPS/after  %.2f\n" "$(git -C "$ROOT" describe --always --dirty)" "$B" "$(echo "$L / $B" | bc -l)"
printf "  LAMMPS 22 Jul 2025: %.2f s\n" "$L"
printf "  after/before time: %.3f\n" "$(echo "$B / $A" | bc -l)"
