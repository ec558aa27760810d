#!/usr/bin/env bash
# The report's experiment (Appendix C): pour the pile with in.pour, then shake it with in.vibrate,
# both decks exactly as printed.
#
#   scripts/run-report.sh [--periods K] [--dir DIR]
#
#   --periods K   stop the vibration after K periods of 6.3 (K x 6,300 steps) for a quick look;
#                 without it the deck runs its 3,000 periods (18.9 million steps)
#   --dir DIR     where to work (default: out/report); the pour is skipped when DIR/pour already
#                 holds its restart file
#
# Outputs: DIR/pour/ (log.lammps, nom_du_fichier, initialisation/nom_du_fichier_depart.110000) and
# DIR/vibrate/ (log.lammps, dump/dump_vib_<step>.gz every period, dump/xyz_vib.gz every 10
# periods). Ctrl-C stops the vibration at the end of a step with a restart file; see
# docs/running-the-report.md to resume.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="$ROOT/out/report"
PERIODS=""
while [[ $# -gt 0 ]]; do
    case "$1" in
    --periods) PERIODS="$2"; shift 2 ;;
    --dir) DIR="$2"; shift 2 ;;
    -h|--help) sed -n 2,17p "$0"; exit 0 ;;
    *) echo "run-report: unknown option $1 (see --help)" >&2; exit 2 ;;
    esac
done
cargo build --release --manifest-path "$ROOT/Cargo.toml" >&2
SABLE="$ROOT/target/release/sable"
RESTART=initialisation/nom_du_fichier_depart.110000

mkdir -p "$DIR/pour" "$DIR/vibrate"
if [[ -f "$DIR/pour/$RESTART" ]]; then
    echo "run-report: $DIR/pour/$RESTART exists, the pour is not run again" >&2
else
    cp "$ROOT/reference/decks/report/in.pour" "$DIR/pour/"
    (cd "$DIR/pour" && "$SABLE" -in in.pour -log log.lammps)
fi
# in.vibrate reads the pile as 'depart_10mil'
cp "$DIR/pour/$RESTART" "$DIR/vibrate/depart_10mil"
cp "$ROOT/reference/decks/report/in.vibrate" "$DIR/vibrate/"
args=(-in in.vibrate -log log.lammps)
if [[ -n "$PERIODS" ]]; then
    args+=(-stop-after $((PERIODS * 6300)))
fi
cd "$DIR/vibrate"
exec "$SABLE" "${args[@]}"
