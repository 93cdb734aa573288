"""Work estimates said up front: a legal but very large request gets one note on stderr (what it
asks for, in episodes and hours of simulated time) before any work starts."""

from __future__ import annotations

import sys

LARGE_SIMULATED_S = 24 * 3600.0
"""Requests above one day of simulated time (s) get the note."""


def simulated_seconds(episodes: int, episode_s: float, settle_s: float = 1.0) -> float:
    """The simulated time of ``episodes`` episodes of ``episode_s`` s after ``settle_s`` s."""
    return episodes * (episode_s + settle_s)


def announce_work(command: str, *, episodes: int, episode_s: float, settle_s: float = 1.0) -> bool:
    """Print the note if the request is large; whether it was."""
    total = simulated_seconds(episodes, episode_s, settle_s)
    if total <= LARGE_SIMULATED_S:
        return False
    print(
        f"tol {command}: note: a large request, {episodes:,} episodes, "
        f"{total / 3600:,.0f} h of simulated time; interrupt with Ctrl-C (a run resumes)",
        file=sys.stderr,
    )
    return True


__all__ = ["LARGE_SIMULATED_S", "announce_work", "simulated_seconds"]
