"""Reference bodies, written as genomes: RoboGen-like gecko, spider, snake; YaMoR I, T, H shapes.

``REFERENCE_BODIES[name]`` is a :class:`ReferenceBody`; :func:`reference_genome` and
:func:`reference_plan` make the genome and its developed plan. YaMoR shapes (paper 001 sec. 2.3)
come at any size through the name ``yamor-<i|t|h>-<modules>`` (e.g. ``yamor-t-10``); the plain
names use the default sizes (I-7, T-7, H-10).

RoboGen-like bodies (slots as in ``genome.families.robogen``; hinge rotation 0 bends the limb up
and down, rotation 1 turns the hinge axis vertical so the limb swings sideways):

* **gecko** (Revolve2's gecko layout): a front pair of legs (hinge + brick foot) on the core's
  sides, a two-hinge spine backwards (horizontal bending) and a hind pair of legs on the second
  spine brick: 13 modules, 6 active hinges.
* **spider**: four legs, one per core side, each hinge (swing) - brick - hinge (lift) - brick:
  17 modules, 8 active hinges.
* **snake**: the core and 8 (hinge, brick) segments in a line, all hinges bending up and down
  (a vertical travelling wave crawls): 17 modules, 8 active hinges.

YaMoR shapes (every module has a joint; chains grow from the joint end, limbs from the side
connectors; all joints bend in the vertical plane, the organism lying flat):

* **I-n**: a chain of n modules (2 extremities);
* **T-n**: a centre module with a left, a right and a front arm (3 extremities);
* **H-n**: a two-module cross-bar with a left and a right leg at each end (4 extremities).

Bodies that are not trees of modules are built as plans: the LocoKit quadruped
(:func:`bodies.locokit.quadruped_plan`, four closed-loop legs), the hexapod of paper 002
(:func:`bodies.hexapod.hexapod_plan`, six 2-DOF legs) and the biped of paper 003
(:func:`bodies.biped.biped_plan`, after PKU-HR3). To add a reference body, add a
:class:`ReferenceBody` to ``_BUILT_IN`` (one entry).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, replace

from bodies.biped import biped_plan
from bodies.develop import DevelopLimits, develop
from bodies.errors import BodyError
from bodies.hexapod import hexapod_plan
from bodies.locokit import quadruped_plan
from bodies.plan import BodyPlan
from genome.body import BodyGenome, ModuleGene
from genome.families.robogen import ACTIVE_HINGE, BRICK, CORE
from genome.families.yamor import JOINT_END_SLOT, LEFT_SLOT, RIGHT_SLOT, YAMOR

FRONT, LEFT, BACK, RIGHT = 0, 1, 2, 3
"""Core slots (robogen)."""
BRICK_FRONT, BRICK_LEFT, BRICK_RIGHT = 0, 1, 2
LIMB_ROTATION = 0
SWING_ROTATION = 1
UNDO_SWING_ROTATION = 3


@dataclass(frozen=True, kw_only=True)
class ReferenceBody:
    """A named reference body: its genome factory, or a plan factory for bodies that are not
    trees of modules (e.g. closed-loop linkages)."""

    name: str
    family: str
    description: str
    make_genome: Callable[[], BodyGenome] | None = None
    make_plan: Callable[[], BodyPlan] | None = None


def _gene(module_type: str, slot: int = 0, rotation: int = 0, *children: ModuleGene) -> ModuleGene:
    ordered = tuple(sorted(children, key=lambda c: c.slot))
    return ModuleGene(module_type=module_type, slot=slot, rotation=rotation, children=ordered)


def _leg(slot: int, rotation: int = LIMB_ROTATION) -> ModuleGene:
    """A hinge with a brick foot."""
    return _gene(ACTIVE_HINGE, slot, rotation, _gene(BRICK, 0, 0))


def gecko() -> BodyGenome:
    """Front legs on the core's sides, a two-hinge spine, hind legs on the last spine brick."""
    hind = _gene(BRICK, 0, UNDO_SWING_ROTATION, _leg(BRICK_LEFT), _leg(BRICK_RIGHT))
    spine2 = _gene(ACTIVE_HINGE, BRICK_FRONT, SWING_ROTATION, hind)
    spine1 = _gene(ACTIVE_HINGE, BACK, SWING_ROTATION,
                   _gene(BRICK, 0, UNDO_SWING_ROTATION, spine2))
    root = _gene(CORE, 0, 0, _leg(LEFT), _leg(RIGHT), spine1)
    return BodyGenome(family="robogen", root=root)


def spider() -> BodyGenome:
    """Four legs: hinge (swing) - brick - hinge (lift) - brick foot."""

    def leg(slot: int) -> ModuleGene:
        return _gene(ACTIVE_HINGE, slot, SWING_ROTATION,
                     _gene(BRICK, 0, UNDO_SWING_ROTATION, _leg(BRICK_FRONT)))

    return BodyGenome(family="robogen", root=_gene(CORE, 0, 0, *(leg(s) for s in range(4))))


def snake(segments: int = 8) -> BodyGenome:
    """The core and ``segments`` (hinge, brick) pairs in a line from the core's front."""
    tail: ModuleGene | None = None
    for _ in range(segments):
        brick = _gene(BRICK, 0, 0) if tail is None else _gene(BRICK, 0, 0, tail)
        tail = _gene(ACTIVE_HINGE, BRICK_FRONT, LIMB_ROTATION, brick)
    assert tail is not None
    return BodyGenome(family="robogen", root=_gene(CORE, 0, 0, replace(tail, slot=FRONT)))


def _yamor_chain(slot: int, length: int) -> tuple[ModuleGene, ...]:
    """``length`` YaMoR modules in a line, the first attached at ``slot``; () if length is 0."""
    chain: ModuleGene | None = None
    for i in range(length):
        at = slot if i == length - 1 else JOINT_END_SLOT
        chain = _gene(YAMOR, at, 0) if chain is None else _gene(YAMOR, at, 0, chain)
    return () if chain is None else (chain,)


def yamor_i(size: int = 7) -> BodyGenome:
    """I shape: ``size`` modules in a chain (size >= 2)."""
    _check_size("I", size, 2)
    chain = _yamor_chain(JOINT_END_SLOT, size - 1)
    return BodyGenome(family="yamor", root=_gene(YAMOR, 0, 0, *chain))


def yamor_t(size: int = 7) -> BodyGenome:
    """T shape: a centre module with a left, a right and a front arm (size >= 4)."""
    _check_size("T", size, 4)
    left, right, front = _split(size - 1, 3)
    arms = (*_yamor_chain(LEFT_SLOT, left), *_yamor_chain(RIGHT_SLOT, right),
            *_yamor_chain(JOINT_END_SLOT, front))
    return BodyGenome(family="yamor", root=_gene(YAMOR, 0, 0, *arms))


def yamor_h(size: int = 10) -> BodyGenome:
    """H shape: a two-module cross-bar with two legs at each end (size >= 6)."""
    _check_size("H", size, 6)
    legs = _split(size - 2, 4)
    far = _gene(YAMOR, JOINT_END_SLOT, 0, *_yamor_chain(LEFT_SLOT, legs[2]),
                *_yamor_chain(RIGHT_SLOT, legs[3]))
    root = _gene(YAMOR, 0, 0, far, *_yamor_chain(LEFT_SLOT, legs[0]),
                 *_yamor_chain(RIGHT_SLOT, legs[1]))
    return BodyGenome(family="yamor", root=root)


def _split(total: int, parts: int) -> list[int]:
    """``total`` modules over ``parts`` limbs, as evenly as possible (earlier limbs longer)."""
    base, extra = divmod(total, parts)
    return [base + (1 if i < extra else 0) for i in range(parts)]


MAX_YAMOR_SHAPE_MODULES = 200
"""Largest sized YaMoR shape (``yamor-t-200``); development's module limit applies on top."""


def _check_size(shape: str, size: int, minimum: int) -> None:
    if size < minimum:
        raise BodyError(f"a YaMoR {shape} shape needs at least {minimum} modules, got {size}")
    if size > MAX_YAMOR_SHAPE_MODULES:
        raise BodyError(
            f"a YaMoR {shape} shape may have at most {MAX_YAMOR_SHAPE_MODULES} modules, got {size}"
        )


YAMOR_SHAPES: dict[str, Callable[[int], BodyGenome]] = {"i": yamor_i, "t": yamor_t, "h": yamor_h}
_SIZED_YAMOR = re.compile(r"^yamor-([ith])-(\d+)$")

_BUILT_IN: tuple[ReferenceBody, ...] = (
    ReferenceBody(name="gecko", family="robogen", make_genome=gecko,
                  description="RoboGen gecko: 4 legs, 2-hinge spine, 6 active hinges"),
    ReferenceBody(name="spider", family="robogen", make_genome=spider,
                  description="RoboGen spider: 4 two-hinge legs, 8 active hinges"),
    ReferenceBody(name="snake", family="robogen", make_genome=snake,
                  description="RoboGen snake: 8 hinge-brick segments, 8 active hinges"),
    ReferenceBody(name="yamor-i", family="yamor", make_genome=yamor_i,
                  description="YaMoR I shape, 7 modules (2 extremities)"),
    ReferenceBody(name="yamor-t", family="yamor", make_genome=yamor_t,
                  description="YaMoR T shape, 7 modules (3 extremities)"),
    ReferenceBody(name="yamor-h", family="yamor", make_genome=yamor_h,
                  description="YaMoR H shape, 10 modules (4 extremities)"),
    ReferenceBody(name="locokit-quadruped", family="locokit", make_plan=quadruped_plan,
                  description=("LocoKit quadruped (paper 000 Fig. 2): 4 four-bar legs, 8 "
                               "continuously rotating actuators in the body, 4 loop constraints")),
    ReferenceBody(name="hexapod", family="hexapod", make_plan=hexapod_plan,
                  description=("hexapod (paper 002, Kafka): core and 6 legs of 2 servos "
                               "(swing, lift), 12 active joints")),
    ReferenceBody(name="biped", family="biped", make_plan=biped_plan,
                  description=("biped after PKU-HR3 (paper 003): 56 cm, 3.51 kg, per leg 3 hip, "
                               "1 knee and 2 ankle joints, a torso joint; 13 servos")),
)

REFERENCE_BODIES: dict[str, ReferenceBody] = {body.name: body for body in _BUILT_IN}
"""Every reference body by name, in listing order (read-only by convention)."""


def reference_body(name: str) -> ReferenceBody:
    """The reference body called ``name`` (or a sized YaMoR shape); BodyError if unknown."""
    if name in REFERENCE_BODIES:
        return REFERENCE_BODIES[name]
    match = _SIZED_YAMOR.match(name)
    if match:
        shape, size = match.group(1), int(match.group(2))
        genome = YAMOR_SHAPES[shape](size)
        return ReferenceBody(name=name, family="yamor", make_genome=lambda: genome,
                             description=f"YaMoR {shape.upper()} shape, {size} modules")
    raise BodyError(
        f"unknown reference body {name!r} (known: {', '.join(REFERENCE_BODIES)}, "
        "or yamor-<i|t|h>-<modules>)"
    )


def reference_genome(name: str) -> BodyGenome:
    """The genome of reference body ``name``; BodyError if it has none (a plan-only body)."""
    body = reference_body(name)
    if body.make_genome is None:
        raise BodyError(f"reference body {name!r} is built as a plan and has no body genome")
    return body.make_genome()


def reference_plan(name: str, limits: DevelopLimits | None = None) -> BodyPlan:
    """The developed plan of reference body ``name``, with ``BodyPlan.name`` set to it."""
    body = reference_body(name)
    if body.make_plan is not None:
        plan = body.make_plan()
    else:
        plan = develop(reference_genome(name), limits or DevelopLimits())
    return replace(plan, name=name)


__all__ = [
    "MAX_YAMOR_SHAPE_MODULES",
    "REFERENCE_BODIES",
    "YAMOR_SHAPES",
    "ReferenceBody",
    "gecko",
    "reference_body",
    "reference_genome",
    "reference_plan",
    "snake",
    "spider",
    "yamor_h",
    "yamor_i",
    "yamor_t",
]
