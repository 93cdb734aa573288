"""The C allocator of a process that runs episodes keeps the memory PyBullet frees, for reuse.

A PyBullet DIRECT client allocates tens of megabytes in chunks above glibc's default mmap
threshold (128 KiB) and frees them when it disconnects. By default glibc hands such memory back
to the kernel (``munmap``, heap trimming), so the next episode's world faults every page in
again: in a run of short episodes, about a million page faults per dozen lives and a tenth of
the episode's time spent in the kernel. :func:`keep_freed_memory` sets a fixed mmap threshold and
a high trim threshold (``mallopt``), so freed chunks stay in the heap and the next world reuses
them. The process then keeps its peak heap (a few hundred megabytes at most) until it ends.

It is a setting of the whole process and lasts; :class:`~ecosystem.sim.world.World` applies it
when a world is made, so every process that simulates has it, in a pool, on a Dask worker or
in the caller's own process. It changes where memory comes from, never what is computed. On a
C library other than glibc it does nothing.
"""

from __future__ import annotations

import ctypes
import os

M_TRIM_THRESHOLD = -1
"""glibc ``mallopt`` parameter: free memory at the top of the heap kept before trimming (bytes)."""
M_MMAP_THRESHOLD = -3
"""glibc ``mallopt`` parameter: allocations from this size (bytes) get their own mapping."""
MMAP_THRESHOLD_BYTES = 32 * 1024 * 1024
"""Chunks below this come from the heap and are reused (glibc's largest allowed value)."""
TRIM_THRESHOLD_BYTES = 512 * 1024 * 1024
"""Free heap kept for reuse before glibc returns it to the kernel."""


def keep_freed_memory() -> bool:
    """Set this process's allocator to keep freed chunks for reuse; whether it could (glibc)."""
    if not _glibc():
        return False
    libc = ctypes.CDLL(None)  # the process's own symbols, glibc's among them
    return bool(
        libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)
        and libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES)
    )


def _glibc() -> bool:
    try:
        return os.confstr("CS_GNU_LIBC_VERSION") is not None
    except (ValueError, OSError, AttributeError):  # not a glibc system
        return False


__all__ = ["MMAP_THRESHOLD_BYTES", "TRIM_THRESHOLD_BYTES", "keep_freed_memory"]
