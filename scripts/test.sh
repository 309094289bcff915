#!/usr/bin/env bash
# Set up (if needed) and run the whole test suite: ruff lint, ruff format check, mypy on core,
# the import contracts (lint-imports), pytest (the docstring examples of core included) on
# parallel workers (pytest-xdist, one per CPU; set PYTEST_WORKERS=0 to run serially). GUI
# tests run in a virtual X server started by pytest-xvfb, one per worker; no display needed.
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
echo "== pytest"
"$venv/python" -m pytest -n "${PYTEST_WORKERS:-auto}" "$@"
