#!/usr/bin/env bash
# The test command of the README and of CI: installs the reference LAMMPS (venv V/, git-ignored)
# when it is missing, then runs the whole test suite, optimized (profile ci in Cargo.toml).
#   scripts/test.sh [cargo test arguments...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
if ! "$ROOT/scripts/install-lammps.sh" >/dev/null; then
    if [[ "${CI:-}" == "true" ]]; then
        echo "test.sh: LAMMPS could not be installed and CI=true: the tests that need it must run" >&2
        exit 1
    fi
    echo "test.sh: LAMMPS could not be installed; tests that need it will skip (they fail under CI=true)" >&2
fi
# the ci profile: release optimization without LTO, so that the test binaries build fast
exec cargo test --profile ci "$@"
