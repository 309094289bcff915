#!/usr/bin/env bash
# Set up mesh-duality on a fresh Debian 12 / Ubuntu machine: system libraries, a virtual
# environment in .venv, and the project with its test extras. Safe to run again: every
# step is skipped when what it installs is already present.
#
#   scripts/setup.sh            # what scripts/run.sh and scripts/test.sh call first
#   PYTHON=python3.12 scripts/setup.sh
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

say() { printf 'setup: %s\n' "$*" >&2; }

# --- 1. Python >= 3.11 -------------------------------------------------------------
find_python() {
    local candidates=("${PYTHON:-}" python3 python3.13 python3.12 python3.11)
    for py in "${candidates[@]}"; do
        [ -n "$py" ] || continue
        if command -v "$py" >/dev/null 2>&1 &&
            "$py" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)' 2>/dev/null; then
            command -v "$py"
            return 0
        fi
    done
    return 1
}
if ! python_bin="$(find_python)"; then
    say "error: Python >= 3.11 is needed; install it (e.g. 'sudo apt-get install python3') and retry"
    exit 1
fi

# --- 2. System libraries (VTK's EGL off-screen path, Qt's xcb plugin, Xvfb for tests,
#        OpenMP for numba's parallel loops) ---
system_packages=(
    libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libglx-mesa0 libosmesa6 libfontconfig1
    libglib2.0-0 libdbus-1-3 libxkbcommon0 libxkbcommon-x11-0 libxcb-cursor0 libxcb-icccm4
    libxcb-keysyms1 libxcb-shape0 libxcb-image0 libxcb-render-util0 libxcb-xkb1
    libxcb-randr0 xvfb xauth
    libgomp1
)
if command -v dpkg-query >/dev/null 2>&1; then
    missing=()
    for pkg in "${system_packages[@]}"; do
        status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
        [ "$status" = "install ok installed" ] || missing+=("$pkg")
    done
    if [ "${#missing[@]}" -gt 0 ]; then
        # python3-venv is needed where the interpreter is Debian's own
        if ! "$python_bin" -c 'import ensurepip' >/dev/null 2>&1; then missing+=(python3-venv); fi
        command="apt-get install -y --no-install-recommends ${missing[*]}"
        if [ "$(id -u)" -eq 0 ]; then
            say "installing system packages: ${missing[*]}"
            export DEBIAN_FRONTEND=noninteractive
            apt-get update -qq >/dev/null
            apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
        elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
            say "installing system packages with sudo: ${missing[*]}"
            sudo -n env DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null
            sudo -n env DEBIAN_FRONTEND=noninteractive $command -qq >/dev/null
        else
            say "error: missing system packages: ${missing[*]}"
            say "run this once, then retry:  sudo apt-get update && sudo $command"
            exit 1
        fi
    fi
else
    say "not a Debian/Ubuntu system: make sure EGL/OpenGL, the Qt xcb libraries and Xvfb are installed"
fi

# --- 2b. A headless Chromium for the test of `mesh-duality export-html`'s page
#         (tests/test_export_html.py opens it offline). Optional: where the package cannot
#         be installed (not Debian, no root), that test skips and says why.
if ! command -v chromium-headless-shell >/dev/null 2>&1 && ! command -v chromium >/dev/null 2>&1 &&
    command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" -eq 0 ]; then
    say "installing chromium-headless-shell (for the web page's test; optional)"
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        chromium-headless-shell >/dev/null 2>&1; then
        say "warning: chromium-headless-shell could not be installed; the web page's test will skip"
    fi
fi

# --- 3. Virtual environment and the project -------------------------------------------
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
    say "creating the virtual environment in .venv"
    "$python_bin" -m venv "$venv"
fi
stamp="$venv/.mesh-duality-installed"
wanted="$(cat pyproject.toml | sha256sum | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
    say "installing mesh-duality and its test extras into .venv (first run takes a few minutes)"
    # (some machines' pip configuration names local indexes that may be absent: drop that noise)
    quiet() { grep -v "is ignored: it is neither a file nor a directory" || true; }
    "$venv/bin/python" -m pip install -q --upgrade pip 2>&1 >/dev/null | quiet
    # (setuptools warns about editable installs in a multi-line box: not the user's business)
    PYTHONWARNINGS="ignore::UserWarning" "$venv/bin/python" -m pip install -q -e ".[test]" 2>&1 | quiet
    say "compiling the smoothing kernels and building the font cache (once)"
    "$venv/bin/python" -m mesh_duality.app.warmup
    echo "$wanted" >"$stamp"
fi

# --- 4. Byte-compile the project (machines that set PYTHONDONTWRITEBYTECODE would
# otherwise recompile every module of app/ and core/ at each start of the window) ----------
"$venv/bin/python" -m compileall -q -j 0 app core >/dev/null

# --- 5. Real meshes for the corpus test (tests/test_cgal_corpus.py): the .off files of
# Debian's libcgal-demo package, fetched once into .cache/cgal-data/ (root and apt only) ----
cgal=".cache/cgal-data"
if [ ! -d "$cgal" ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        say "fetching the libcgal-demo meshes into $cgal (for the corpus test)"
        work="$(mktemp -d)"
        if (cd "$work" && apt-get download -q libcgal-demo >/dev/null 2>&1 && ar x ./*.deb \
            && tar xf data.tar.* ./usr/share/doc/libcgal-dev/data.tar.gz); then
            mkdir -p "$cgal"
            tar xzf "$work/usr/share/doc/libcgal-dev/data.tar.gz" -C "$cgal" --wildcards '*.off'
        else
            say "could not download libcgal-demo: the CGAL corpus test will be skipped"
        fi
        rm -rf "$work"
    else
        say "not root (or no apt-get): skipping the libcgal-demo meshes; the CGAL corpus test will be skipped"
    fi
fi
