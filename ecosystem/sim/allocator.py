"""The C allocator of a process that runs episodes keeps the memory PyBullet frees, for reuse.

A PyBullet DIRECT client allocates megabytes in chunks above glibc's default mmap threshold
(128 KiB) and frees them when it disconnects. By default glibc hands such memory back to the
kernel (``munmap``, heap trimming), so the next episode's world faults every page in again:
about 9,400 page faults per short gecko episode, and a tenth of the time of a default
``tol evolve`` life spent in the kernel. :func:`keep_freed_memory` sets a fixed mmap threshold
and a trim threshold (``mallopt``), so freed chunks stay in the heap and the next world reuses
them; the process keeps up to :data:`TRIM_THRESHOLD_BYTES` of free heap until it ends.

It is a setting of the whole process that lasts, so the project sets it only in processes of
its own: ``tol``'s (:mod:`ecosystem.cli.main`), the local pool's workers
(:mod:`ecosystem.runs.worker_start`) and Dask workers running its tasks
(:mod:`ecosystem.runs.dask_worker_setup`). A script or notebook that simulates in its own
process can call it. It changes where memory comes from, never what is computed. On a C library
other than glibc it does nothing.
"""

from __future__ import annotations

import ctypes
import os

M_TRIM_THRESHOLD = -1
"""glibc ``mallopt`` parameter: free memory at the top of the heap kept before trimming (bytes)."""
M_MMAP_THRESHOLD = -3
"""glibc ``mallopt`` parameter: allocations from this size (bytes) get their own mapping."""
MMAP_THRESHOLD_BYTES = 4 * 1024 * 1024 * ctypes.sizeof(ctypes.c_long)
"""Chunks below this come from the heap and are reused: glibc's largest allowed value (32 MiB
on 64-bit systems)."""
TRIM_THRESHOLD_BYTES = 256 * 1024 * 1024
"""Free heap kept for reuse before glibc returns it to the kernel."""


def keep_freed_memory() -> bool:
    """Set this process's allocator to keep freed chunks for reuse; whether it could (glibc)."""
    if not runs_on_glibc():
        return False
    libc = ctypes.CDLL(None)  # the process's own symbols, glibc's among them
    trim = libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES)
    mmap = libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)
    return bool(trim and mmap)


def runs_on_glibc() -> bool:
    """Whether this process runs on the GNU C library (whose allocator the setting tunes)."""
    try:
        return os.confstr("CS_GNU_LIBC_VERSION") is not None
    except (ValueError, OSError, AttributeError):  # not a glibc system
        return False


__all__ = ["MMAP_THRESHOLD_BYTES", "TRIM_THRESHOLD_BYTES", "keep_freed_memory", "runs_on_glibc"]
