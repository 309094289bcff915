"""No numpy huge-page advice where the kernel would stall on it.

On Linux numpy marks every allocation of 4 MiB or more ``madvise(MADV_HUGEPAGE)``. When the
kernel's transparent-huge-page ``defrag`` mode is ``madvise``, ``defer+madvise`` or
``always`` (the first is the kernel's default, and Debian's and Ubuntu's), a page fault in
such a region that finds no free 2 MiB page waits for a synchronous reclaim and compaction
of memory instead of taking a small page (numpy/numpy#31590). On a machine whose memory is
fragmented, e.g. by a full page cache, every first touch of a large array pays for it.

Measured on a 2-core Xeon (``defrag`` = ``madvise``, 18 GB free, 5 GB of page cache;
``benchmarks/bench_huge_pages.py``): copying a 36 MB array into fresh memory took 350–440 ms
with the advice and 18–24 ms without; ``mesh-duality smooth`` on a 1,485,824-face mesh
1.98 s against 1.30 s and ``reconstruct`` 6.47 s against 3.73 s, whole processes (``info``
0.86 s against 0.87 s); in the GUI its dual was built in 0.93 s against 0.24 s. No job was
slower without the advice.

So the entry points (:func:`app.cli.main`, the GUI's :func:`~app.gui.application.run_application`)
turn it off for the process when the kernel's mode would stall. A ``NUMPY_MADVISE_HUGEPAGE``
the user set is left as it is (numpy reads it at import). ``core`` never changes numpy's
global state: a program using the library decides for itself.
"""

from __future__ import annotations

import os
from pathlib import Path

THP = Path("/sys/kernel/mm/transparent_hugepage")
STALLING_DEFRAG = frozenset({"always", "madvise", "defer+madvise"})
"""``defrag`` modes in which a fault in an ``MADV_HUGEPAGE`` region may reclaim and compact
synchronously (``defer`` and ``never`` fall back to a small page at once)."""
ENVIRONMENT = "NUMPY_MADVISE_HUGEPAGE"


def selected(text: str) -> str | None:
    """The bracketed choice of a sysfs setting, e.g. ``"madvise"`` for
    ``"always defer defer+madvise [madvise] never"``; None when none is bracketed.

    >>> selected("always [madvise] never")
    'madvise'
    >>> selected("") is None
    True
    """
    for word in text.split():
        if word.startswith("[") and word.endswith("]"):
            return word[1:-1]
    return None


def advice_stalls(enabled: str | None, defrag: str | None) -> bool:
    """Whether ``MADV_HUGEPAGE`` can make page faults wait for compaction, given the
    kernel's ``enabled`` and ``defrag`` settings (their text; None when unreadable).

    >>> advice_stalls("always [madvise] never", "always defer defer+madvise [madvise] never")
    True
    >>> advice_stalls("always [madvise] never", "always [defer] defer+madvise madvise never")
    False
    >>> advice_stalls("always madvise [never]", "[always] defer defer+madvise madvise never")
    False
    """
    if enabled is None or defrag is None or selected(enabled) in (None, "never"):
        return False
    return selected(defrag) in STALLING_DEFRAG


def kernel_setting(name: str) -> str | None:
    """The text of the transparent-huge-page setting ``name`` (``enabled``, ``defrag``);
    None when the system has none (not Linux, or no transparent huge pages)."""
    try:
        return (THP / name).read_text()
    except OSError:  # not Linux, or no transparent huge pages
        return None


def avoid_compaction_stalls() -> bool:
    """Turn numpy's huge-page advice off for this process when the kernel would stall on
    it and the user did not choose (``NUMPY_MADVISE_HUGEPAGE``). Returns whether it did."""
    enabled, defrag = kernel_setting("enabled"), kernel_setting("defrag")
    if ENVIRONMENT in os.environ or not advice_stalls(enabled, defrag):
        return False
    try:
        from numpy._core.multiarray import _set_madvise_hugepage  # numpy ≥ 2
    except ImportError:
        try:
            from numpy.core.multiarray import _set_madvise_hugepage  # numpy 1.26
        except ImportError:  # a numpy without the switch: nothing to do
            return False
    _set_madvise_hugepage(False)
    return True
