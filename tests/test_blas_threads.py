"""One OpenBLAS thread for the solver-heavy commands only (app.blas_threads)."""

from __future__ import annotations

import os

from mesh_duality.app import blas_threads


def test_only_the_solver_commands_ask_for_one_thread_and_a_users_value_wins(monkeypatch):
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    blas_threads.one_thread(["mesh-duality", "reconstruct", "m.ply"])
    assert "OPENBLAS_NUM_THREADS" not in os.environ
    blas_threads.one_thread(["mesh-duality", "claims", "m.ply"])
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "4")
    blas_threads.one_thread(["mesh-duality", "figures", "m.ply"])
    assert os.environ["OPENBLAS_NUM_THREADS"] == "4"
