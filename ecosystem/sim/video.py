"""Off-screen frames of a recorded episode, rendered by PyBullet's TinyRenderer (CPU only: no
display, no GPU).

The frames are drawn from what an :class:`ecosystem.sim.recording.EpisodeRecorder` is handed:
the plan and every link's rigid motion per sample. A separate DIRECT client holds one visual-only
body per link (its shapes at the development pose, the body's origin at the world origin), so
moving that body by the link's motion ``(t, q)`` draws the link where it was, passive joints and
loops included; no physics runs. The ground is a checkerboard of :data:`TILE_M` tiles around the
origin (motion shows against it; tiles drawn side by side cost the renderer less than one
textured plane, and shadows and the segmentation mask are not computed). The camera follows the
base: it looks at the base link's centre from ``distance_m`` away, at ``yaw_deg`` and
``pitch_deg``.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace
from types import ModuleType
from typing import Any

import numpy as np

from bodies.plan import BodyPlan, Shape
from ecosystem.sim.pybullet_quiet import import_pybullet

TILE_M = 0.25
"""Side of a ground tile (m)."""
TILES = 32
"""Tiles along each side of the ground (8 m with :data:`TILE_M`)."""
TILE_RGBA = ((0.82, 0.84, 0.86, 1.0), (0.62, 0.66, 0.72, 1.0))


@dataclass(frozen=True, kw_only=True)
class Camera:
    """A camera that follows the body: frame size (pixels), distance (m; None: 2.5 times the
    body's size at the development pose, at least 0.4 m), angles (degrees), vertical field of
    view (degrees)."""

    width: int = 640
    height: int = 480
    distance_m: float | None = None
    yaw_deg: float = 45.0
    pitch_deg: float = -30.0
    fov_deg: float = 60.0


def frame_indices(times_s: np.ndarray, fps: float) -> np.ndarray:
    """The sample shown in each video frame: the latest sample at or before ``k / fps``, for
    frames ``k = 0 .. floor(duration * fps)``."""
    times = np.asarray(times_s, dtype=float)
    if len(times) == 0:
        return np.zeros(0, dtype=np.int64)
    duration = float(times[-1] - times[0])
    frames = np.arange(int(np.floor(duration * fps + 1e-9)) + 1) / fps + times[0]
    return np.clip(np.searchsorted(times, frames + 1e-9, side="right") - 1, 0, len(times) - 1)


def render_frames(
    plan: BodyPlan, times_s: np.ndarray, link_motions: np.ndarray, *, fps: float,
    camera: Camera | None = None,
) -> Iterator[np.ndarray]:
    """(height, width, 3) uint8 RGB frames of the episode at ``fps`` (see the module doc);
    ``link_motions`` (n, L, 7) as the recorder receives them."""
    camera = camera if camera is not None else Camera()
    pb = import_pybullet()
    client = pb.connect(pb.DIRECT)
    try:
        bodies = _scene(pb, client, plan)
        base_com = np.asarray(plan.links[0].com_m, dtype=float)
        if camera.distance_m is None:
            camera = replace(camera, distance_m=max(0.4, 2.5 * body_size_m(plan)))
        projection = pb.computeProjectionMatrixFOV(
            camera.fov_deg, camera.width / camera.height, 0.01, 100.0, physicsClientId=client)
        for index in frame_indices(times_s, fps):
            motion = link_motions[index]
            for body, (t, q) in zip(bodies, ((m[:3], m[3:]) for m in motion), strict=True):
                pb.resetBasePositionAndOrientation(body, t.tolist(), q.tolist(),
                                                   physicsClientId=client)
            yield _frame(pb, client, camera, projection, _rotate(motion[0], base_com))
    finally:
        pb.disconnect(physicsClientId=client)


def body_size_m(plan: BodyPlan) -> float:
    """The largest extent of the plan's shape centres (m), plus the largest shape."""
    centres = np.array([s.position_m for link in plan.links for s in link.shapes], dtype=float)
    if len(centres) == 0:
        return 0.0
    largest = max(max(s.size_m) for link in plan.links for s in link.shapes)
    return float((centres.max(axis=0) - centres.min(axis=0)).max() + largest)


def _rotate(motion: np.ndarray, point: np.ndarray) -> list[float]:
    """Where the rigid motion (t, q) carries ``point``."""
    from scipy.spatial.transform import Rotation

    return (Rotation.from_quat(motion[3:]).apply(point) + motion[:3]).tolist()


def _frame(pb: ModuleType, client: int, camera: Camera, projection: Any,
           target: list[float]) -> np.ndarray:
    view = pb.computeViewMatrixFromYawPitchRoll(
        cameraTargetPosition=target, distance=float(camera.distance_m or 1.0), yaw=camera.yaw_deg,
        pitch=camera.pitch_deg, roll=0.0, upAxisIndex=2, physicsClientId=client)
    _, _, rgba, _, _ = pb.getCameraImage(
        camera.width, camera.height, viewMatrix=view, projectionMatrix=projection,
        renderer=pb.ER_TINY_RENDERER, flags=pb.ER_NO_SEGMENTATION_MASK, shadow=0,
        physicsClientId=client)
    pixels = np.asarray(rgba, dtype=np.uint8).reshape(camera.height, camera.width, 4)
    return np.ascontiguousarray(pixels[:, :, :3])


def _scene(pb: ModuleType, client: int, plan: BodyPlan) -> list[int]:
    """The ground and one visual-only body per link (the link's shapes at the development
    pose); the bodies' ids in link order."""
    _checkerboard(pb, client)
    bodies = []
    for link in plan.links:
        visual = _visual_shapes(pb, client, link.shapes)
        bodies.append(pb.createMultiBody(baseMass=0.0, baseVisualShapeIndex=visual,
                                         physicsClientId=client))
    return bodies


def _checkerboard(pb: ModuleType, client: int) -> None:
    """:data:`TILES` x :data:`TILES` ground tiles of two colours, centred on the origin, their
    top at z = 0."""
    half = [TILE_M / 2.0, TILE_M / 2.0, 0.001]
    shapes = [pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba),
                                   physicsClientId=client) for rgba in TILE_RGBA]
    offset = (TILES - 1) / 2.0
    for i in range(TILES):
        for j in range(TILES):
            pb.createMultiBody(0.0, baseVisualShapeIndex=shapes[(i + j) % 2],
                               basePosition=[(i - offset) * TILE_M, (j - offset) * TILE_M, -0.001],
                               physicsClientId=client)


def _visual_shapes(pb: ModuleType, client: int, shapes: tuple[Shape, ...]) -> int:
    """One visual shape array for ``shapes`` (-1 for a link without shapes)."""
    if not shapes:
        return -1
    kinds = {"box": pb.GEOM_BOX, "cylinder": pb.GEOM_CYLINDER, "sphere": pb.GEOM_SPHERE}
    half = [[v / 2.0 for v in s.size_m] if s.kind == "box" else [0.0, 0.0, 0.0] for s in shapes]
    return int(pb.createVisualShapeArray(
        shapeTypes=[kinds[s.kind] for s in shapes],
        halfExtents=half,
        radii=[float(s.size_m[0]) for s in shapes],
        lengths=[float(s.size_m[1]) if s.kind == "cylinder" else 0.0 for s in shapes],
        rgbaColors=[list(s.rgba) for s in shapes],
        visualFramePositions=[list(s.position_m) for s in shapes],
        visualFrameOrientations=[list(s.orientation_xyzw) for s in shapes],
        physicsClientId=client,
    ))


__all__ = ["Camera", "body_size_m", "frame_indices", "render_frames"]
