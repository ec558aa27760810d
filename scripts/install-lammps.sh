#!/usr/bin/env bash
# Install (once) the reference LAMMPS used by sable's cross-checks:
# LAMMPS 22 Jul 2025 from PyPI (package "lammps[mpi]") in a venv V/ at the repo top.
# Idempotent: does nothing but the version check when V/bin/lmp already exists.
# Prints the path of the lmp executable on success.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/V"
LMP="$VENV/bin/lmp"
WANT="22 Jul 2025"

if [[ ! -x "$LMP" ]]; then
    echo "install-lammps: creating $VENV" >&2
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install 'lammps[mpi]' >&2
fi

if [[ ! -x "$LMP" ]]; then
    echo "install-lammps: $LMP missing after install" >&2
    exit 1
fi

# The help text starts with the version banner.
banner="$(LD_LIBRARY_PATH="$VENV/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$LMP" -h 2>&1 | head -n 5 || true)"
if ! grep -q "$WANT" <<<"$banner"; then
    echo "install-lammps: $LMP is not LAMMPS $WANT; banner was:" >&2
    echo "$banner" >&2
    exit 1
fi

echo "$LMP"
