#!/usr/bin/env bash
# Run one deck through sable and through LAMMPS, each in a fresh folder, then compare a dump
# they both wrote with `sable compare` and print its table.
#
#   scripts/side-by-side.sh DECK [--lammps-deck DECK2] [--dump NAME] [--tol T] [-- COMPARE-OPTIONS]
#
#   DECK            the deck sable runs (and LAMMPS too, unless --lammps-deck: works for decks
#                   in LAMMPS 2025 syntax, which sable also reads)
#   --lammps-deck   the deck LAMMPS runs instead (e.g. a translation of a 2013 deck)
#   --dump NAME     the dump file to compare (a `*` pattern for one file per snapshot); by
#                   default the file name of the first `dump` command of each deck
#   --tol T         passed to `sable compare --tol` (default: exact comparison)
#   -- ...          further options for `sable compare` (--atol, --columns, --frames, --json)
#
# The runs go to out/side-by-side/<deck name>/{sable,lammps}/ (emptied first), each with a copy
# of its deck and of the files the deck reads with read_data (taken next to the deck). sable is
# target/release/sable, built when missing or older than the sources; LAMMPS is scripts/lmp,
# which installs it when missing. Exit status: that of `sable compare` (0 within tolerance,
# 1 not, 2 bad input), or 2 when a run fails.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SABLE="$ROOT/target/release/sable"

usage() {
    sed -n '4,5p' "${BASH_SOURCE[0]}" | sed 's/^#   //' >&2
    exit 2
}
die() { echo "side-by-side: $*" >&2; exit 2; }

DECK="" LDECK="" DUMP="" TOL=""
EXTRA=()
while [[ $# -gt 0 ]]; do
    case "$1" in
    --lammps-deck) [[ $# -ge 2 ]] || die "--lammps-deck needs a deck"; LDECK="$2"; shift 2 ;;
    --dump) [[ $# -ge 2 ]] || die "--dump needs a file name"; DUMP="$2"; shift 2 ;;
    --tol) [[ $# -ge 2 ]] || die "--tol needs a number"; TOL="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; EXTRA=("$@"); break ;;
    -*) echo "side-by-side: unknown option '$1'" >&2; usage ;;
    *) [[ -z "$DECK" ]] || die "one deck only ('$DECK' and '$1')"; DECK="$1"; shift ;;
    esac
done
[[ -n "$DECK" ]] || usage
[[ -f "$DECK" ]] || die "no deck $DECK"
LDECK="${LDECK:-$DECK}"
[[ -f "$LDECK" ]] || die "no deck $LDECK"

name="$(basename "$DECK")"
name="${name#in.}"
name="${name%.in}"
name="${name%.lmp}"
[[ -n "$name" ]] || name=deck
OUT="$ROOT/out/side-by-side/$name"

# The words of a command in a deck (comments cut): deck_word DECK COMMAND FIELD
deck_word() {
    sed -e 's/#.*//' "$1" | awk -v c="$2" -v k="$3" '$1 == c && NF >= k { print $k }'
}

# Copy DECK into the empty folder DIR, with the files it names in read_data.
prepare() {
    local deck="$1" dir="$2" src base f
    src="$(cd "$(dirname "$deck")" && pwd)"
    base="$(basename "$deck")"
    mkdir -p "$dir"
    cp "$deck" "$dir/$base"
    while IFS= read -r f; do
        [[ -n "$f" ]] || continue
        if [[ "$f" == *'$'* ]]; then
            echo "side-by-side: $deck reads '$f' (a variable): copy it into $dir yourself" >&2
            continue
        fi
        [[ "$f" != /* ]] || continue
        [[ -f "$src/$f" ]] || die "$deck reads $f, which is not at $src/$f"
        if [[ "/$f/" == */../* ]]; then
            # outside the deck's folder: copied next to the deck, and the copy of the deck
            # reads it there
            cp "$src/$f" "$dir/$(basename "$f")"
            awk -v f="$f" -v b="$(basename "$f")" \
                '$1 == "read_data" && $2 == f { $2 = b } { print }' "$dir/$base" >"$dir/$base.tmp"
            mv "$dir/$base.tmp" "$dir/$base"
            echo "side-by-side: $f copied as $(basename "$f") (the deck copy in $dir reads it there)"
        else
            mkdir -p "$dir/$(dirname "$f")"
            cp "$src/$f" "$dir/$f"
        fi
    done < <(deck_word "$deck" read_data 2)
}

# The dump compared in one deck's folder.
dump_of() {
    local d="${DUMP:-$(deck_word "$1" dump 6 | head -n 1)}"
    [[ -n "$d" ]] || die "$1 has no dump command: give --dump NAME"
    [[ "$d" != *'$'* ]] || die "the dump of $1 is named with a variable ($d): give --dump NAME"
    echo "$d"
}

DA="$(dump_of "$DECK")"
DB="$(dump_of "$LDECK")"

# sable, built when missing or older than its sources
if [[ ! -x "$SABLE" ]] || [[ -n "$(find "$ROOT/src" "$ROOT/Cargo.toml" "$ROOT/Cargo.lock" -newer "$SABLE" -print -quit 2>/dev/null)" ]]; then
    echo "side-by-side: building sable (cargo build --release)"
    (cd "$ROOT" && cargo build --release --quiet) || die "cargo build --release failed"
fi

rm -rf "$OUT/sable" "$OUT/lammps"
prepare "$DECK" "$OUT/sable"
prepare "$LDECK" "$OUT/lammps"
mkdir -p "$OUT/sable/$(dirname "$DA")" "$OUT/lammps/$(dirname "$DB")"

echo "side-by-side: $DECK in $OUT/sable, $LDECK in $OUT/lammps"
start=$SECONDS
(cd "$OUT/sable" && "$SABLE" -in "$(basename "$DECK")" -log log.lammps >screen.txt 2>&1) &
ps=$!
(cd "$OUT/lammps" && OMP_NUM_THREADS=1 "$ROOT/scripts/lmp" -in "$(basename "$LDECK")" \
    -log log.lammps >screen.txt 2>&1) &
pl=$!
rs=0 rl=0
wait "$ps" || rs=$?
wait "$pl" || rl=$?
for run in "sable $rs" "lammps $rl"; do
    set -- $run
    if [[ "$2" != 0 ]]; then
        echo "side-by-side: $1 failed (exit $2); the end of $OUT/$1/screen.txt:" >&2
        tail -n 20 "$OUT/$1/screen.txt" >&2
        exit 2
    fi
done
echo "side-by-side: both runs done in $((SECONDS - start)) s; sable compare sable/$DA lammps/$DB (in $OUT)"

args=("sable/$DA" "lammps/$DB")
[[ -z "$TOL" ]] || args+=(--tol "$TOL")
args+=("${EXTRA[@]+"${EXTRA[@]}"}")
set +e
(cd "$OUT" && "$SABLE" compare "${args[@]}")
exit $?
