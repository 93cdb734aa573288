"""Checked number arguments for every ``tol`` command, as argparse ``type=`` functions.

A value out of range raises :class:`argparse.ArgumentTypeError`, which argparse turns into one
usage line and ``error: argument --seed: ...`` on stderr with exit code 2, before any work starts.

Valid ranges (docs/reliability.md, "Valid ranges", lists them per option):

* seeds: integers in [0, 2**63);
* counts (evaluations, iterations, trials, ids, modules): integers in [1, :data:`MAX_COUNT`];
* workers: integers in [1, :data:`MAX_WORKERS`];
* episode lengths (``--seconds``): finite numbers in (0, :data:`MAX_EPISODE_S`] s, so an
  episode's trajectory always fits in memory (at 10 Hz, 36,000 samples at most).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

SEED_LIMIT = 2**63
"""Seeds are below 2**63: they are written to TOML and SQLite, whose integers are 64-bit signed."""


MAX_COUNT = 10**6
"""The largest count an option takes: a million evaluations of one second is already days."""
MAX_WORKERS = 1024
"""The largest number of worker processes a local pool or LocalCluster is asked for."""
MAX_EPISODE_S = 3600.0
"""The longest episode (s of simulated time) a command runs."""


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


def _in_range(low: int, high: int) -> Callable[[str], int]:
    """A parser of integers in [low, high]."""

    def parse(text: str) -> int:
        value = _integer(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"must be an integer in [{low}, {high:,}], got {value}"
            )
        return value

    return parse


positive_int = _in_range(1, MAX_COUNT)
"""An integer in [1, MAX_COUNT] (counts: evaluations, iterations, modules, ids)."""

non_negative_int = _in_range(0, MAX_COUNT)
"""An integer in [0, MAX_COUNT] (limits where 0 means "none", such as a tree depth)."""

record_id = _in_range(1, 2**63 - 1)
"""A stored row's id: an integer in [1, 2**63) (SQLite's integers)."""

worker_count = _in_range(1, MAX_WORKERS)
"""An integer in [1, MAX_WORKERS] (worker processes)."""

port = _in_range(1, 65535)
"""A TCP port."""

frame_rate = _in_range(1, 240)
"""Video frames per second, in [1, 240]."""

MAX_FRAME_SIDE = 4096
"""The widest and tallest video frame (pixels)."""


def frame_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, each even and in [16, MAX_FRAME_SIDE] (H.264 wants even)."""
    parts = text.lower().split("x")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT like 640x480, got {text!r}")
    width, height = (_integer(part) for part in parts)
    for value in (width, height):
        if not 16 <= value <= MAX_FRAME_SIDE or value % 2:
            raise argparse.ArgumentTypeError(
                f"width and height must be even integers in [16, {MAX_FRAME_SIDE}], got {text}"
            )
    return width, height


def seed(text: str) -> int:
    """A root random seed: an integer with 0 <= seed < 2**63."""
    value = _integer(text)
    if not 0 <= value < SEED_LIMIT:
        raise argparse.ArgumentTypeError(f"must be an integer in [0, 2**63), got {value}")
    return value


def positive_float(text: str) -> float:
    """A finite float > 0 (durations in s)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return value


def episode_seconds(text: str) -> float:
    """An episode length in s: a finite number in (0, MAX_EPISODE_S]."""
    value = positive_float(text)
    if value > MAX_EPISODE_S:
        raise argparse.ArgumentTypeError(
            f"must be at most {MAX_EPISODE_S:g} s (one hour of simulated time), got {text}"
        )
    return value


def add_fitness_argument(parser: argparse.ArgumentParser) -> None:
    """``--fitness NAME``: the episode's fitness function (``speed``, default, or ``walk``)."""
    from ecosystem.sim.fitness import FITNESS_FUNCTIONS

    parser.add_argument(
        "--fitness", default="speed", choices=sorted(FITNESS_FUNCTIONS),
        help="fitness: speed (cm/s, paper 001) or walk (speed and stability, paper 003); speed",
    )


__all__ = [
    "MAX_COUNT",
    "MAX_EPISODE_S",
    "MAX_WORKERS",
    "SEED_LIMIT",
    "add_fitness_argument",
    "episode_seconds",
    "frame_rate",
    "frame_size",
    "non_negative_int",
    "port",
    "positive_float",
    "positive_int",
    "record_id",
    "seed",
    "worker_count",
]

