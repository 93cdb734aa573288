"""The figure of a replicate report (:mod:`ecosystem.runs.replicate_report`): per group the
median across runs as a line and the interquartile range shaded, labelled axes with units, a
legend with each group's number of runs, the report's points (``--at``) as dotted lines. PNG at
200 dpi, and the same figure as vector PDF on request.

A group's line is drawn where at least half of its runs have a value (so the tail of one long run
does not pass for the group), its shading where at least two do.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def plot_replicates(report: dict[str, Any], png_path: Path, *, pdf: bool = False) -> list[Path]:
    """Write the figure to ``png_path`` (and, with ``pdf``, beside it as ``.pdf``); the files."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    figure, axes = plt.subplots(figsize=(6.4, 4.0))
    for index, group in enumerate(report["groups"]):
        _draw_group(axes, group, f"C{index % 10}")
    for point in report["points"]:
        if point["x"] != "end":
            axes.axvline(float(point["x"]), color="0.6", linestyle=":", linewidth=0.8)
    axes.xaxis.set_major_locator(MaxNLocator(integer=True))  # counts: evaluations, generations
    axes.set_xlabel(report["x_label"])
    axes.set_ylabel(report["y_label"])
    axes.set_ylim(bottom=min(0.0, axes.get_ylim()[0]))
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize="small", title="median and IQR across runs",
                title_fontsize="small")
    figure.tight_layout()
    png_path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(png_path, dpi=200)
    written = [png_path]
    if pdf:
        written.append(png_path.with_suffix(".pdf"))
        figure.savefig(written[-1])
    plt.close(figure)
    return written


def _draw_group(axes: Any, group: dict[str, Any], color: str) -> None:
    band = group["band"]
    runs = len(group["runs"])
    x, n = np.asarray(band["x"], dtype=float), np.asarray(band["n"], dtype=int)
    median = np.asarray(band["median"], dtype=float)
    line = n * 2 >= runs
    axes.plot(x[line], median[line], color=color, linewidth=1.6,
              label=f"{group['name']} (n={runs})")
    shade = line & (n >= 2)
    axes.fill_between(x[shade], np.asarray(band["q1"], dtype=float)[shade],
                      np.asarray(band["q3"], dtype=float)[shade], color=color, alpha=0.2,
                      linewidth=0)


__all__ = ["plot_replicates"]
