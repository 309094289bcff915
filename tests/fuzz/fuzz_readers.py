"""Coverage-guided fuzzing of the mesh and dual readers with atheris (libFuzzer). Not a test.

pytest does not collect this file (no ``test_`` prefix); run it by hand or in a nightly job::

    pip install atheris                                   # not a project dependency
    python tests/fuzz/fuzz_readers.py --seeds /tmp/fuzz-seeds      # write the seed corpus
    FUZZ_SUFFIX=.ply python tests/fuzz/fuzz_readers.py /tmp/fuzz-work /tmp/fuzz-seeds \
        -max_total_time=3600 -rss_limit_mb=4096 -timeout=10

Every input is written to a file with the suffix ``FUZZ_SUFFIX`` (.ply .obj .stl .off .npz;
default: the first byte of the input picks one) and read by ``core.io.read_polygons``,
``core.io.read_mesh`` and, for .npz .ply .obj, ``core.io.dual.load_dual``. A
``core.errors.MeshError`` is the documented outcome; any other exception, a libFuzzer
timeout (a read slower than ``-timeout``) or an out-of-memory (``-rss_limit_mb``: a header
whose counts were allocated instead of refused) is a crash, saved by libFuzzer as
``crash-*`` / ``timeout-*`` / ``oom-*`` in the working directory. Reproduce one with
``python tests/fuzz/fuzz_readers.py crash-…``. See docs/fuzzing.md.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

SUFFIXES = (".ply", ".obj", ".stl", ".off", ".npz")
DUAL_SUFFIXES = (".npz", ".ply", ".obj")


def write_seeds(directory: Path) -> int:
    """Copy the small files of tests/data/bad and tests/data/io into ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    count = 0
    for folder in (ROOT / "tests" / "data" / "bad", ROOT / "tests" / "data" / "io"):
        for path in sorted(folder.iterdir()):
            if path.suffix in SUFFIXES and path.stat().st_size < 4096:
                prefix = bytes([SUFFIXES.index(path.suffix)])  # the suffix byte, see below
                (directory / f"{folder.name}-{path.name}").write_bytes(prefix + path.read_bytes())
                count += 1
    return count


def main() -> None:
    if len(sys.argv) == 3 and sys.argv[1] == "--seeds":
        print(f"wrote {write_seeds(Path(sys.argv[2]))} seed files to {sys.argv[2]}")
        return

    import atheris

    with atheris.instrument_imports(include=["core", "plyfile", "meshio"]):
        from mesh_duality.core.errors import MeshError
        from mesh_duality.core.io import read_mesh, read_polygons
        from mesh_duality.core.io.dual import load_dual

    fixed = os.environ.get("FUZZ_SUFFIX")
    if fixed is not None and fixed not in SUFFIXES:
        raise SystemExit(f"FUZZ_SUFFIX must be one of {SUFFIXES}")
    workdir = Path(tempfile.mkdtemp(prefix="mesh-duality-fuzz-", dir="/dev/shm"))

    def test_one_input(data: bytes) -> None:
        if not data:
            return
        # the first byte picks the suffix (seed files start with it), the rest is the file
        suffix = fixed or SUFFIXES[data[0] % len(SUFFIXES)]
        path = workdir / f"input{suffix}"
        path.write_bytes(data[1:])
        readers = [read_polygons, read_mesh]
        if suffix in DUAL_SUFFIXES:
            readers.append(load_dual)
        for reader in readers:
            try:
                reader(path)
            except MeshError:
                pass

    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
