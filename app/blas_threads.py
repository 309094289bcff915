"""One OpenBLAS thread for the application's own processes.

numpy and scipy each load an OpenBLAS that starts one thread per core and splits even a
dot product of 5·10⁴ numbers between them. The core's BLAS calls are of that kind (the
vector steps of Lanczos, ARPACK, CG and SuperLU's supernodes): memory-bound, too short to
gain from a second thread, and when the other core is busy (a second job, the GUI's
renderer, another user) each call waits for a thread that is not running. Measured on the
2-core AMD EPYC of the benchmarks with other jobs on the machine (load average ~10), on the
cow subdivided twice (92,864 faces): ``svds`` of N_FV 35 s with the default threads and
1.7 s with one; a Lanczos step's ``q @ w`` 16 ms against 0.1 ms; ``claims`` 107 s against
10 s in-process.

So the command line (:mod:`app.cli`, before numpy is imported) sets
``OPENBLAS_NUM_THREADS=1`` for the commands of :data:`ONE_THREAD_COMMANDS` unless the user
set it (then theirs is kept). Not for the others: ``reconstruct`` at 1,485,824 faces took
13.2 s with one thread against 12.0 s with two (medians of 3, interleaved; ``info`` 4.3 s
against 4.8 s). ``core`` never does it: a program using the library decides for itself.
"""

from __future__ import annotations

import os

ENVIRONMENT = "OPENBLAS_NUM_THREADS"
ONE_THREAD_COMMANDS = frozenset({"claims", "figures", "noise", "study"})
"""The commands whose BLAS calls are Lanczos, ARPACK, CG and SuperLU steps."""


def one_thread(argv: list[str]) -> None:
    """For a command of :data:`ONE_THREAD_COMMANDS` (``argv[1]``), ask the OpenBLAS
    libraries loaded after this call for one thread (a value the user set is kept). Must
    run before numpy is imported to reach numpy's copy."""
    if len(argv) > 1 and argv[1] in ONE_THREAD_COMMANDS:
        os.environ.setdefault(ENVIRONMENT, "1")
