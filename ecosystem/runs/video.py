"""MP4 videos of episodes: frames from :func:`ecosystem.sim.video.render_frames` (PyBullet's
TinyRenderer, off-screen), encoded as H.264 by imageio-ffmpeg (which bundles ffmpeg).

:class:`FilmRecorder` is an episode recorder: pass it to the episode (sampled at the control rate,
:func:`film_settings`) and call :meth:`FilmRecorder.write` with the video's path. Frames show the
latest sample at or before each frame's time, so any frame rate up to the control rate is exact
to the sample.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

import numpy as np

from bodies.plan import BodyPlan
from ecosystem.sim.episode import EpisodeSettings
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.video import Camera, render_frames
from genome.errors import TolError

DEFAULT_FPS = 30
DEFAULT_SIZE = (640, 480)


class VideoError(TolError):
    """The episode could not be filmed (nothing was recorded, or the encoder failed)."""


def film_settings(settings: EpisodeSettings) -> EpisodeSettings:
    """``settings`` sampled at every control step (the finest a video can show)."""
    return replace(settings, sample_hz=settings.control_hz)


class FilmRecorder:
    """Keeps the episode it is handed (an EpisodeRecorder) and writes it as an MP4."""

    def __init__(self, *, fps: int = DEFAULT_FPS, size: tuple[int, int] = DEFAULT_SIZE) -> None:
        self.fps, self.size = fps, size
        self._episode: tuple[BodyPlan, np.ndarray, np.ndarray] | None = None

    def record_episode(
        self, plan: BodyPlan, outcome: Outcome, *, link_motions: np.ndarray | None = None
    ) -> None:
        if link_motions is None:
            raise VideoError("a video needs the link motions of the episode")
        self._episode = (plan, np.asarray(outcome.times_s, dtype=float), link_motions)

    def write(self, path: str | Path) -> int:
        """Render and encode the episode to ``path``; the number of frames written."""
        if self._episode is None:
            raise VideoError(f"{path}: no episode was recorded to film")
        plan, times, motions = self._episode
        width, height = self.size
        frames = render_frames(plan, times, motions, fps=self.fps,
                               camera=Camera(width=width, height=height))
        return write_mp4(path, frames, fps=self.fps)


def write_mp4(path: str | Path, frames: Iterable[np.ndarray], *, fps: int) -> int:
    """Encode ``frames`` (an iterable of (H, W, 3) uint8 arrays) as H.264 at ``fps``; the number
    of frames. A failed encoding removes the partial file."""
    import imageio.v2 as imageio

    path = Path(path)
    count = 0
    try:
        with imageio.get_writer(path, format="FFMPEG", mode="I", fps=fps, codec="libx264",
                                pixelformat="yuv420p", macro_block_size=1,
                                ffmpeg_log_level="error") as writer:
            for frame in frames:
                writer.append_data(frame)  # type: ignore[attr-defined]
                count += 1
    except BaseException:
        path.unlink(missing_ok=True)
        raise
    return count


__all__ = ["DEFAULT_FPS", "DEFAULT_SIZE", "FilmRecorder", "VideoError", "film_settings",
           "write_mp4"]
