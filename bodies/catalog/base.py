"""What a catalog knows about a module type: its solids, slots and joint, in the module frame.

Module frame convention: the origin is the point where the module attaches to its parent, ``+x``
points away from the parent (the attachment face's inward normal), ``+z`` is "up" at
``rotation`` 0. A child's rotation gene turns it about its ``+x`` axis. The root's module frame
is the world frame at the development pose.

A module has at most one joint. Its solids and slots belong to *part 0* (rigid with the parent's
side) or *part 1* (moved by the joint). Development fuses part 0 into the link of the parent
slot and starts a new link for part 1.

Adding a catalog: write ``bodies/catalog/<family>.py`` exposing ``CATALOG: Catalog`` and add its
module name to ``CATALOG_MODULES`` in ``bodies/catalog/__init__.py`` (one line). Bodies that are
not trees of modules (closed loops, e.g. the LocoKit quadruped of :mod:`bodies.locokit`) are
built as plans directly, without development.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from bodies.errors import BodyError
from bodies.plan import IDENTITY_QUAT, JointKind, Quat, ShapeKind, Vec3


@dataclass(frozen=True, kw_only=True)
class PartShape:
    """One primitive solid of a module (sizes as in :class:`bodies.plan.Shape`), module frame."""

    kind: ShapeKind
    size_m: Vec3
    center_m: Vec3
    mass_kg: float
    orientation_xyzw: Quat = IDENTITY_QUAT
    part: int = 0
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)


@dataclass(frozen=True, kw_only=True)
class SlotFrame:
    """Where a child attaches: its origin, its ``+x`` (outward ``normal``) and its ``+z`` at
    rotation 0 (``tangent``, perpendicular to the normal), in the module frame."""

    position_m: Vec3
    normal: Vec3
    tangent: Vec3
    part: int = 0


@dataclass(frozen=True, kw_only=True)
class JointGeometry:
    """The module's joint: anchor and axis (module frame), range and servo limits."""

    position_m: Vec3
    axis: Vec3
    lower_rad: float
    upper_rad: float
    max_torque_nm: float
    max_speed_rad_s: float
    kind: JointKind = "revolute"
    active: bool = True


@dataclass(frozen=True, kw_only=True)
class ModuleGeometry:
    """Everything development needs to place one module and its children."""

    module_type: str
    shapes: tuple[PartShape, ...]
    slots: Mapping[int, SlotFrame] = field(default_factory=dict)
    joint: JointGeometry | None = None

    @property
    def mass_kg(self) -> float:
        return float(sum(s.mass_kg for s in self.shapes))


GeometryFunction = Callable[[tuple[float, ...]], ModuleGeometry]
"""Module parameters (the gene's ``params``) -> geometry."""


@dataclass(frozen=True, kw_only=True)
class Catalog:
    """The parts of one family: ``modules[type](params) -> ModuleGeometry``."""

    family: str
    modules: Mapping[str, GeometryFunction]
    description: str = ""

    def geometry(self, module_type: str, params: tuple[float, ...] = ()) -> ModuleGeometry:
        try:
            make = self.modules[module_type]
        except KeyError:
            raise BodyError(
                f"catalog {self.family!r} has no module type {module_type!r} "
                f"(has: {', '.join(self.modules)})"
            ) from None
        return make(params)


def constant(geometry: ModuleGeometry) -> GeometryFunction:
    """A geometry function for a module type without parameters."""

    def make(params: tuple[float, ...]) -> ModuleGeometry:
        return geometry

    return make


def grams(value: float) -> float:
    """Grams to kilograms."""
    return value / 1000.0


def mm(value: float) -> float:
    """Millimetres to metres."""
    return value / 1000.0


def rpm_to_rad_s(value: float) -> float:
    return value * 2.0 * math.pi / 60.0


def kgf_cm_to_nm(value: float) -> float:
    """Hobby-servo torque in kgf cm to N m (g = 9.81 m/s^2)."""
    return value * 9.81 / 100.0


__all__ = [
    "Catalog",
    "GeometryFunction",
    "JointGeometry",
    "ModuleGeometry",
    "PartShape",
    "SlotFrame",
    "constant",
    "grams",
    "kgf_cm_to_nm",
    "mm",
    "rpm_to_rad_s",
]
