"""Freed large arrays go back to the system at once (glibc's fixed mmap threshold).

glibc serves an allocation of 128 KiB or more with its own ``mmap`` and unmaps it when
freed, but each such free raises that threshold to the freed block's size (up to 32 MiB):
from then on, arrays up to that size come from the heap, whose freed memory stays in the
process. A command allocates arrays of 10–40 MB stage after stage, so the freed arrays of
one stage (the topology pass's scratch, the reader's copies) stayed resident under the
next one's. Setting the threshold (``mallopt(M_MMAP_THRESHOLD, 128 KiB)``, its default
value) turns the adjustment off: at 1,485,824 faces ``smooth --method dual`` peaked at
521 MB instead of 562 MB (``benchmarks/bench_memory.py``).

It is not free: every large array is then a fresh mapping, paid in page faults each time,
where the raised threshold reused heap memory. Measured at 1,485,824 faces (AMD EPYC, two
runs each, whole processes): ``smooth --method dual`` 469 against 530 MiB at the same
time (1.7–2.1 s); ``dual -o`` 653 against 708 MiB but 3.1–3.2 s against 2.7–2.9 s;
``reconstruct`` 1000 against 1043 MiB but 7.1–7.6 s against 5.6–5.8 s (on the 800,000-face
hull 5.2–6.1 s against 3.9–4.5 s); ``info`` 399 against 413 MiB. So only the commands of
:data:`COMMANDS` fix it: the CLI's entry point (:func:`app.cli.main`) does, once the command
is known and before the first large array.
A ``MALLOC_MMAP_THRESHOLD_`` the user set is left as it is (glibc read it at start-up), and
on a C library other than glibc nothing is done. ``core`` never changes the allocator: a
program using the library decides for itself.
"""

from __future__ import annotations

import ctypes
import os
import platform

M_MMAP_THRESHOLD = -3
"""glibc's ``mallopt`` parameter number of the mmap threshold (``<malloc.h>``)."""
THRESHOLD = 128 * 1024
"""glibc's default threshold, kept fixed."""
ENVIRONMENT = "MALLOC_MMAP_THRESHOLD_"
COMMANDS = frozenset({"smooth"})
"""The commands that fix the threshold: where it lowers the peak at no cost in time."""


def return_freed_memory() -> bool:
    """Fix glibc's mmap threshold for this process; True when it was set."""
    if ENVIRONMENT in os.environ or platform.libc_ver()[0] != "glibc":
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # pragma: no cover - a glibc without mallopt
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    mallopt.restype = ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, THRESHOLD))
