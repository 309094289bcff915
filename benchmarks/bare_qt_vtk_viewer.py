"""The smallest Python program of this application's stack that shows a mesh file: a
PySide6 window holding one VTK view (VTK's own ``QVTKRenderWindowInteractor``), the mesh
light grey with VTK's default light. No PyVista, no dual, no menus, no checks.

    python benchmarks/bare_qt_vtk_viewer.py assets/cow.off

``bench_gui_startup.py`` times it beside mesh-duality and MeshLab: what Python, Qt and VTK
alone cost from process start to a drawn mesh on this machine. It reads only ASCII OFF
files with triangles (the default cow), with numpy.
"""

from __future__ import annotations

import sys

import numpy as np
from PySide6.QtWidgets import QApplication, QMainWindow
from vtkmodules import vtkInteractionStyle, vtkRenderingOpenGL2  # noqa: F401 (VTK factories)
from vtkmodules.qt.QVTKRenderWindowInteractor import QVTKRenderWindowInteractor
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer


def read_off(path: str) -> tuple[np.ndarray, np.ndarray]:
    """Points and triangles of an ASCII OFF file (comments and blank lines skipped)."""
    with open(path) as file:
        lines = [ln.split("#")[0].strip() for ln in file]
    lines = [ln for ln in lines if ln]
    head = lines[0].split()
    counts = head[1:] if len(head) > 1 else lines.pop(1).split()
    n_points, n_faces = int(counts[0]), int(counts[1])
    points = np.array([ln.split()[:3] for ln in lines[1 : 1 + n_points]], dtype=float)
    faces = np.array([ln.split()[1:4] for ln in lines[1 + n_points : 1 + n_points + n_faces]])
    return points, faces.astype(np.int64)


def polydata(points: np.ndarray, faces: np.ndarray) -> vtkPolyData:
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_to_vtk(points, deep=True))
    cells = vtkCellArray()
    offsets = np.arange(0, 3 * len(faces) + 1, 3, dtype=np.int64)
    cells.SetData(
        numpy_to_vtkIdTypeArray(offsets, deep=True),
        numpy_to_vtkIdTypeArray(faces.ravel(), deep=True),
    )
    mesh = vtkPolyData()
    mesh.SetPoints(vtk_points)
    mesh.SetPolys(cells)
    return mesh


def main(argv: list[str]) -> int:
    app = QApplication(argv[:1])
    window = QMainWindow()
    window.setWindowTitle("bare Qt + VTK viewer")
    view = QVTKRenderWindowInteractor(window)
    window.setCentralWidget(view)
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(polydata(*read_off(argv[1])))
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.8, 0.8, 0.8)
    renderer = vtkRenderer()
    renderer.SetBackground(0.1, 0.15, 0.35)
    renderer.AddActor(actor)
    renderer.ResetCamera()
    view.GetRenderWindow().AddRenderer(renderer)
    window.resize(1600, 900)  # the screen (Xvfb has no window manager to maximize)
    window.show()
    view.Initialize()
    view.Start()
    return app.exec()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
