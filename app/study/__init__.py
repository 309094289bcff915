"""Studies over a corpus: one row per mesh of what the single commands compute, on Dask.

>>> from mesh_duality.app.study import study_row, run_study      # doctest: +SKIP
>>> rows = run_study([(points, faces), "assets/cow.off"], n_workers=2)  # doctest: +SKIP

:func:`study_row` is the per-mesh function (no Dask, no Qt, no VTK unless the file is a VTK
format); :func:`run_study` runs it on a Dask cluster with a journal, limits and resume;
:func:`write_report` makes the Markdown report from a study's table.
"""

from .report import write_report
from .row import StudyParameters, study_row
from .runner import Progress, expand_paths, run_study
from .table import read_table, to_arrow, write_table

__all__ = [
    "Progress",
    "StudyParameters",
    "expand_paths",
    "read_table",
    "run_study",
    "study_row",
    "to_arrow",
    "write_report",
    "write_table",
]
