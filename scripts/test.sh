#!/usr/bin/env bash
# Set up (if needed) and run the whole test suite: ruff lint, ruff format check, mypy on core,
# the import contracts (lint-imports), pytest (the docstring examples of core included) on
# parallel workers (pytest-xdist, one per CPU; set PYTEST_WORKERS=0 to run serially). GUI
# tests run in a virtual X server started by pytest-xvfb, one per worker; no display needed.
# Then the same pytest run again in .venv-floor, every dependency at its declared floor
# (scripts/setup-floor.sh; FLOOR=0 skips it, FLOOR=only runs it alone).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root"
venv="$root/.venv/bin"
echo "== ruff check"
"$venv/ruff" check .
echo "== ruff format --check"
"$venv/ruff" format --check .
echo "== mypy core"
"$venv/python" -m mypy
echo "== lint-imports"
"$venv/lint-imports"
floor="${FLOOR:-1}"
status=0
if [ "$floor" != "only" ]; then
    echo "== pytest"
    "$venv/python" -m pytest -n "${PYTEST_WORKERS:-auto}" "$@" || status=$?
fi
if [ "$floor" != "0" ]; then  # (after a failure too: both results are worth reading)
    floor_python="$("$root/scripts/setup-floor.sh")"
    echo "== pytest at the declared floors ($("$floor_python" -V), pins: .venv-floor/constraints.txt)"
    # (numba's cache of its own: the two numba versions would overwrite each other's index)
    NUMBA_CACHE_DIR="$root/.venv-floor/numba-cache" \
        "$floor_python" -m pytest -n "${PYTEST_WORKERS:-auto}" "$@" || status=$?
fi
exit "$status"
