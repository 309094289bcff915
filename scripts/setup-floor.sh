#!/usr/bin/env bash
# A second virtual environment, .venv-floor, with every dependency at the floor that
# pyproject.toml declares (scripts/floors.py writes the pins from it), for the floor run of
# scripts/test.sh. Python 3.11 (the lowest requires-python) when present, else the
# interpreter of .venv. Re-created only when the pins or the interpreter change; refreshed
# (pip, quick) when pyproject.toml or setup.py change. System libraries: scripts/setup.sh.
#
#   scripts/setup-floor.sh          # prints the venv's python on stdout
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

say() { printf 'setup-floor: %s\n' "$*" >&2; }
quiet() { grep -v "is ignored: it is neither a file nor a directory" || true; }

if command -v python3.11 >/dev/null 2>&1 && python3.11 -c 'import sys' 2>/dev/null; then
    python_bin="$(command -v python3.11)"
else
    python_bin="$root/.venv/bin/python"
fi
venv="$root/.venv-floor"
pins="$(mktemp)"
trap 'rm -f "$pins"' EXIT
"$python_bin" scripts/floors.py -o "$pins"

# the venv is made again from scratch when the pins or the interpreter change
wanted="$( (cat "$pins"; "$python_bin" -VV) | sha256sum | cut -d' ' -f1)"
stamp="$venv/.floors"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
    say "creating .venv-floor at the declared floors ($("$python_bin" -V)); takes a few minutes"
    rm -rf "$venv"
    "$python_bin" -m venv "$venv"
    "$venv/bin/python" -m pip install -q --upgrade pip 2>&1 >/dev/null | quiet
    cp "$pins" "$venv/constraints.txt"
    rm -f "$venv/.project"
fi
# the project itself (its metadata: the ranges app.dependencies checks) follows pyproject.toml
project="$(cat pyproject.toml setup.py | sha256sum | cut -d' ' -f1)"
if [ ! -f "$venv/.project" ] || [ "$(cat "$venv/.project")" != "$project" ]; then
    say "installing mesh-duality and its test extras into .venv-floor with the floor pins"
    PYTHONWARNINGS="ignore::UserWarning" "$venv/bin/python" -m pip install -q -e ".[test]" \
        -c "$venv/constraints.txt" 2>&1 | quiet
    "$venv/bin/python" -m pip check >&2 || { say "error: pip check failed at the floors"; exit 1; }
    say "compiling the smoothing kernels at the floors (once; their own cache, .venv-floor/numba-cache)"
    NUMBA_CACHE_DIR="$venv/numba-cache" "$venv/bin/python" -m mesh_duality.app.warmup
    echo "$project" >"$venv/.project"
    echo "$wanted" >"$stamp"
fi
echo "$venv/bin/python"
