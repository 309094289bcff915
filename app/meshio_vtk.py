"""VTK formats for core.io: ``.vtk`` (legacy) and ``.vtp`` (XML PolyData), through pyvista.

Importing this module registers both suffixes with :func:`core.io.register_format`, so
:func:`core.io.read_mesh`, :func:`~core.io.read_polygons`, :func:`~core.io.write_mesh` and
:func:`~core.io.write_polygons` handle them like the built-in formats (atomic writes, error
messages that start with the file name). ``core`` itself never imports VTK.

Reading takes polygonal data (PolyData: polygons and polylines; vertex cells are ignored,
triangle strips are refused) or an unstructured grid made only of triangles, quads and
polygons. VTK reports read errors through its output window instead of raising, and then
returns whatever it had read so far (a truncated legacy file gave a partial mesh), so every
VTK error or warning during a read or write is turned into a :class:`MeshFileError`.

Writing produces binary files with float64 points, polygons and polylines as cell arrays,
``point_data`` as point arrays and ``face_data`` as cell arrays (ParaView shows both).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pyvista as pv

from ..core.errors import MeshFileError
from ..core.io import PolygonMesh, register_format
from ..core.topology import CSR

SUFFIXES = (".vtk", ".vtp")

_POLYGON_CELLS = (pv.CellType.TRIANGLE, pv.CellType.QUAD, pv.CellType.POLYGON)


@contextmanager
def _vtk_errors(action: str) -> Iterator[None]:
    """Turn VTK's logged errors and warnings (and pyvista's warnings) into MeshFileError."""
    # (the catcher itself, not what ``with`` gives: pyvista 0.45's __enter__ returns None)
    catcher = pv.VtkErrorCatcher(raise_errors=False, send_to_logging=False)
    with (
        pv.vtk_verbosity("off"),
        catcher,
        warnings.catch_warnings(record=True) as caught,
    ):
        warnings.simplefilter("always")
        yield
    messages = [str(e.alert).strip() for e in _vtk_events(catcher)]
    messages += [str(w.message).strip() for w in caught]
    if messages:
        first = messages[0].splitlines()[0] if messages[0] else "unknown error"
        more = f" (and {len(messages) - 1} more messages)" if len(messages) > 1 else ""
        raise MeshFileError(f"VTK could not {action} the file: {first}{more}")


def _vtk_events(catcher: pv.VtkErrorCatcher) -> list:
    """The errors, then the warnings, that ``catcher`` saw: pyvista ≥ 0.46 keeps them apart
    (``error_events``, ``warning_events``); 0.45 observes errors only, in ``events``."""
    if hasattr(catcher, "error_events"):
        return [*catcher.error_events, *catcher.warning_events]
    return list(getattr(catcher, "events", []))


def _cells(cells: Any) -> tuple[np.ndarray, np.ndarray]:
    offsets = pv.convert_array(cells.GetOffsetsArray())
    connectivity = pv.convert_array(cells.GetConnectivityArray())
    if offsets is None or len(offsets) == 0:
        return np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64)
    return np.asarray(offsets, dtype=np.int64), np.asarray(connectivity, dtype=np.int64)


def _arrays(data: Any, start: int = 0, stop: int | None = None) -> dict[str, np.ndarray]:
    out = {}
    for name in data.keys():
        values = np.asarray(data[name])
        if values.dtype.kind in "biuf" and name and name.isidentifier():
            out[name] = np.array(values[start:stop])
    return out


def read_vtk(path: Path) -> tuple[PolygonMesh, dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Read a ``.vtk``/``.vtp`` file as ``(PolygonMesh, point_data, face_data)``."""
    with _vtk_errors("read"):
        data = pv.read(str(path))
    if isinstance(data, pv.MultiBlock):
        raise MeshFileError(f"holds {data.n_blocks} blocks (a multiblock dataset), not one mesh")
    points = np.asarray(data.points, dtype=np.float64).reshape(-1, 3)
    if isinstance(data, pv.PolyData):
        if data.GetNumberOfStrips():
            raise MeshFileError(
                f"has {data.GetNumberOfStrips()} triangle strips; only polygons are read"
            )
        offsets, indices = _cells(data.GetPolys())
        lines = CSR(*_cells(data.GetLines()))
        first = data.GetNumberOfVerts() + data.GetNumberOfLines()
        face_data = _arrays(data.cell_data, first, first + data.GetNumberOfPolys())
    elif isinstance(data, pv.UnstructuredGrid):
        types = np.asarray(data.celltypes)
        other = np.setdiff1d(np.unique(types), np.array(_POLYGON_CELLS, dtype=types.dtype))
        if other.size:
            names = ", ".join(pv.CellType(int(t)).name for t in other[:4])
            raise MeshFileError(f"has cells that are not polygons ({names})")
        offsets, indices = _cells(data.GetCells())
        lines = None
        face_data = _arrays(data.cell_data)
    else:
        raise MeshFileError(f"holds a {type(data).__name__}, not a surface mesh")
    poly = PolygonMesh(points, offsets, indices, lines)  # type: ignore[arg-type]
    return poly, _arrays(data.point_data), face_data


def write_vtk(
    path: Path,
    polygons: PolygonMesh,
    point_data: dict[str, np.ndarray],
    face_data: dict[str, np.ndarray],
) -> None:
    """Write ``polygons`` (and fields) as a binary ``.vtk``/``.vtp`` file."""
    if face_data and polygons.n_lines:
        raise MeshFileError("VTK cell arrays would mix faces and polylines; drop face_data")
    kwargs: dict[str, Any] = {}
    if polygons.n_faces:
        kwargs["faces"] = pv.CellArray.from_arrays(polygons.face_offsets, polygons.face_indices)
    if polygons.n_lines:
        kwargs["lines"] = pv.CellArray.from_arrays(polygons.lines.offsets, polygons.lines.indices)
    with _vtk_errors("write"):
        mesh = pv.PolyData(np.array(polygons.points, dtype=np.float64), **kwargs)
        for name, values in point_data.items():
            mesh.point_data[name] = values
        for name, values in face_data.items():
            mesh.cell_data[name] = values
        mesh.save(str(path), binary=True)


def register() -> None:
    """Register ``.vtk`` and ``.vtp`` with core.io (done on import; safe to repeat)."""
    register_format(".vtk", read_vtk, write_vtk, name="VTK legacy")
    register_format(".vtp", read_vtk, write_vtk, name="VTK XML PolyData")


register()
