"""Plots of the hexapod study: GA convergence (paper Fig. 4), the coop-Q odometer and its slope
(Fig. 6), gait diagrams (Figs. 5, 7). PNG files through matplotlib's Agg backend."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from brains.automaton import LEG_NAMES


def _pyplot():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_convergence(path: Path, runs: Sequence[tuple[int, Sequence[float], Sequence[float]]],
                     ylabel: str, title: str) -> None:
    """Best (solid) and mean (dashed) per generation of each (seed, best, mean) run."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7, 4))
    for seed, best, mean in runs:
        line = axes.plot(best, label=f"seed {seed} best")[0]
        axes.plot(mean, linestyle="--", color=line.get_color(), alpha=0.7)
    axes.set_xlabel("generation")
    axes.set_ylabel(ylabel)
    axes.set_title(title + " (solid: best, dashed: mean)")
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_odometer(path: Path, runs: Sequence[tuple[int, np.ndarray, np.ndarray, Sequence[float]]],
                  tripod_per_step_m: float) -> None:
    """Odometer, its cubic-fit slope and the exploration per step, each (seed, odometer, slope,
    explore) run; the hand tripod's speed as a reference line."""
    plt = _pyplot()
    figure, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for seed, odometer, slope, explore in runs:
        axes[0].plot(odometer, label=f"seed {seed}")
        axes[1].plot(np.asarray(slope) * 100.0)
        axes[2].plot(explore)
    axes[1].axhline(tripod_per_step_m * 100.0, color="k", linestyle=":", label="hand tripod")
    axes[0].set_ylabel("odometer (m)")
    axes[1].set_ylabel("slope (cm / step)")
    axes[2].set_ylabel("p_explore")
    axes[2].set_xlabel("automaton step")
    axes[0].legend(fontsize=7)
    axes[1].legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_gait_diagrams(path: Path, configurations: np.ndarray, starts: Sequence[int],
                       length: int, zone_names: Sequence[str]) -> None:
    """Gait diagrams (legs x steps, one shade per zone) of ``length`` steps from each start."""
    plt = _pyplot()
    figure, axes = plt.subplots(len(starts), 1, figsize=(8, 1.4 * len(starts) + 0.6))
    for ax, start in zip(np.atleast_1d(axes), starts, strict=True):
        block = np.asarray(configurations[start:start + length]).T
        ax.imshow(block, aspect="auto", cmap="Greys", vmin=0, vmax=len(zone_names) - 1,
                  interpolation="nearest", extent=(start, start + block.shape[1], 5.5, -0.5))
        ax.set_yticks(range(len(LEG_NAMES)), LEG_NAMES, fontsize=7)
        ax.set_ylabel(f"{start}-{start + length}", fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel(
        "automaton step (shades: " + ", ".join(f"{z}" for z in zone_names) + " light to dark)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


__all__ = ["plot_convergence", "plot_gait_diagrams", "plot_odometer"]
