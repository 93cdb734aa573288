"""The README's picture: the best robot of the default experiment, walking.

    python docs/make_front_picture.py [--out docs/images/evolved_robot.png] [--at 2.0]

Run from the repository's root (the default experiment is ``experiments/default.toml``). It runs
``tol evolve`` (seed 1, no recording) in a temporary directory, asks ``tol report --json`` for the
best individual of the last generation, films its episode with ``tol replay --mp4`` (PyBullet's
TinyRenderer, off-screen, the camera following the body) and saves the video frame shown at
``--at`` seconds of the episode as a PNG. The video is filmed at twice the picture's size and
the picture is its central half, so the robot fills more of it than the video's own camera
distance gives. Only ``tol`` commands are used, so the script does not
depend on the package's module layout. The simulation is deterministic: the same build gives the
same picture.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import imageio.v2 as imageio
import numpy as np

FPS = 30
WIDTH, HEIGHT = 960, 720
"""The picture's size (pixels); the video is filmed at twice this size."""


def tol(*arguments: str) -> str:
    """Run one ``tol`` command; its standard output."""
    return subprocess.run(["tol", *arguments], check=True, capture_output=True,
                          text=True).stdout


def best_individual(run: Path) -> int:
    """The id of the best individual of the run's last generation."""
    summary = json.loads(tol("report", str(run), "--json"))
    return int(summary["generations"][-1]["best_id"])


def film_frame(run: Path, individual: int, at_s: float, video: Path) -> np.ndarray:
    """The central half of the individual's replayed episode at ``at_s`` seconds
    (HEIGHT, WIDTH, 3 uint8)."""
    tol("replay", str(run), "--individual", str(individual),
        "--rrd", str(video.with_suffix(".rrd")), "--mp4", str(video),
        "--fps", str(FPS), "--size", f"{2 * WIDTH}x{2 * HEIGHT}")
    reader = imageio.get_reader(video, format="FFMPEG")
    try:
        frame = np.asarray(reader.get_data(round(at_s * FPS)))
    finally:
        reader.close()
    top, left = HEIGHT // 2, WIDTH // 2
    return frame[top:top + HEIGHT, left:left + WIDTH]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/images/evolved_robot.png"))
    parser.add_argument("--at", type=float, default=2.0, help="time in the episode (s)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        run = Path(scratch) / "run"
        tol("evolve", "--run", str(run), "--set", "recording.rrd=false")
        individual = best_individual(run)
        frame = film_frame(run, individual, args.at, Path(scratch) / "best.mp4")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    imageio.imwrite(args.out, frame)
    print(f"{args.out}: individual {individual} of the default run, at {args.at} s")


if __name__ == "__main__":
    main()
