"""``tol bodies``, ``tol body`` and ``tol random-body``: list, describe and generate bodies.

    tol bodies [--json]
    tol body NAME|GENOME.json|- [--json] [--urdf OUT]
    tol random-body --family robogen|yamor --seed S [--encoding tree|cppn] [--max-modules N]
                    [--max-depth D] [--allow-immobile]

``tol bodies`` lists the reference bodies (name, family, modules, active_joints, mass_kg,
description). ``tol body`` develops one body (a reference name such as ``gecko`` or
``yamor-t-10``, a body genome JSON file, or ``-`` for a genome on stdin) and reports its modules,
links, active joints, total mass (kg), bounding box (m, development pose) and pruned genes; with
``--urdf OUT`` it also writes the plan as URDF. ``tol random-body`` writes a random genome's JSON
to stdout: a module tree (``--encoding tree``, the default) or a CPPN body (``--encoding cppn``,
redrawn until its body has an active joint unless ``--allow-immobile``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from bodies.errors import BodyError
from ecosystem.cli.arguments import non_negative_int, positive_int, seed
from ecosystem.cli.outputs import writable_output


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    if command == "bodies":
        parser.add_argument("--json", action="store_true", help="print a JSON list")
    elif command == "body":
        parser.add_argument(
            "body", metavar="NAME|GENOME.json|-", help="reference body, genome file, or - (stdin)"
        )
        parser.add_argument("--json", action="store_true", help="print one JSON object")
        parser.add_argument("--urdf", type=Path, default=None, help="also write URDF here")
    elif command == "random-body":
        parser.add_argument("--family", required=True, help="body family (robogen, yamor, ...)")
        parser.add_argument("--seed", type=seed, required=True, help="random seed")
        parser.add_argument("--max-modules", type=positive_int, default=None,
                            help="module limit (20)")
        parser.add_argument("--max-depth", type=non_negative_int, default=None,
                            help="tree depth limit (10)")
        parser.add_argument("--encoding", choices=("tree", "cppn"), default="tree",
                            help="body encoding (tree)")
        parser.add_argument("--allow-immobile", action="store_true",
                            help="cppn: keep the first draw even without an active joint")


def run(args: argparse.Namespace) -> int:
    if args.command == "bodies":
        return _list_bodies(args)
    if args.command == "body":
        return _describe_body(args)
    return _random_body(args)


def resolve_body(spec: str) -> Any:
    """The BodyPlan of a reference name (``tol bodies``, or ``yamor-<i|t|h>-<n>``), a genome JSON
    file, or ``-`` (a genome on stdin)."""
    from bodies.develop import develop
    from bodies.library import REFERENCE_BODIES, reference_plan
    from ecosystem.cli.parameters import check_json_depth
    from genome.body_encoding import any_body_from_json as body_from_json

    if spec == "-":
        text = sys.stdin.read()
        check_json_depth(text, "<stdin>")
        return develop(body_from_json(text, source="<stdin>"))
    path = Path(spec)
    if path.is_file():
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise BodyError(f"cannot read {spec}: {error}") from None
        check_json_depth(text, str(path))
        return develop(body_from_json(text, source=str(path)))
    if spec.endswith(".json"):
        raise BodyError(f"genome file {spec!r} does not exist")
    if spec not in REFERENCE_BODIES and not spec.startswith("yamor-"):
        names = ", ".join(REFERENCE_BODIES)
        raise BodyError(f"unknown body {spec!r}: not a reference body ({names}) nor a file")
    return reference_plan(spec)


GEOMETRY_DECIMALS = 9
"""Lengths (m) and masses (kg) in CLI output are rounded to 1e-9 (a nanometre, a microgram):
far below any physical tolerance, and free of float dust such as -0.17950000000005248."""


def rounded(value: float) -> float:
    """``value`` rounded to :data:`GEOMETRY_DECIMALS` (and -0.0 made 0.0), for CLI output."""
    return round(float(value), GEOMETRY_DECIMALS) + 0.0


def describe_plan(plan: Any) -> dict[str, Any]:
    """The JSON-able summary of a body plan that ``tol body --json`` prints (lengths in m and
    mass in kg rounded to 1e-9, see :func:`rounded`)."""
    low, high = plan.bbox_m()
    return {
        "name": plan.name,
        "family": plan.family,
        "modules": len(plan.modules),
        "links": len(plan.links),
        "joints": len(plan.joints),
        "active_joints": len(plan.active_joints),
        "joint_names": [joint.name for joint in plan.active_joints],
        "mass_kg": rounded(plan.mass_kg),
        "bbox_m": {
            "min": [rounded(v) for v in low],
            "max": [rounded(v) for v in high],
            "size": [rounded(h - lo) for lo, h in zip(low, high, strict=True)],
        },
        "pruned_genes": plan.pruned_genes,
    }


def _list_bodies(args: argparse.Namespace) -> int:
    from bodies.library import REFERENCE_BODIES, reference_plan

    rows = []
    for name, body in REFERENCE_BODIES.items():
        plan = reference_plan(name)
        rows.append(
            {
                "name": name,
                "family": body.family,
                "modules": len(plan.modules),
                "active_joints": len(plan.active_joints),
                "mass_kg": rounded(plan.mass_kg),
                "description": body.description,
            }
        )
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'name':<20} {'family':<9} {'modules':>7} {'active':>6} {'mass_kg':>8}  description")
    for row in rows:
        print(
            f"{row['name']:<20} {row['family']:<9} {row['modules']:>7} {row['active_joints']:>6} "
            f"{row['mass_kg']:>8.4f}  {row['description']}"
        )
    return 0


def _describe_body(args: argparse.Namespace) -> int:
    from bodies.urdf import plan_to_urdf

    if args.urdf is not None:
        writable_output(args.urdf, "--urdf")
    plan = resolve_body(args.body)
    summary = describe_plan(plan)
    if args.urdf is not None:
        try:
            text = plan_to_urdf(plan, robot_name=plan.name or "body")
            args.urdf.write_text(text, encoding="utf-8")
        except OSError as error:
            raise BodyError(f"cannot write URDF to {args.urdf}: {error}") from None
        summary["urdf"] = str(args.urdf)
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    size = summary["bbox_m"]["size"]
    label = plan.name or ("<stdin>" if args.body == "-" else args.body)
    print(f"body {label} ({plan.family})")
    print(f"  modules        {summary['modules']} ({summary['pruned_genes']} genes pruned)")
    print(f"  links/joints   {summary['links']} / {summary['joints']}")
    names = " ".join(summary["joint_names"]) or "none"
    print(f"  active joints  {summary['active_joints']}: {names}")
    print(f"  mass           {summary['mass_kg']:.4f} kg")
    print(f"  bounding box   {size[0]:.3f} x {size[1]:.3f} x {size[2]:.3f} m")
    if args.urdf is not None:
        print(f"  URDF written to {args.urdf}")
    return 0


def _random_body(args: argparse.Namespace) -> int:
    import numpy as np

    from bodies.cppn_growth import random_mobile_cppn_body
    from genome.body import DEFAULT_BODY_LIMITS, BodyLimits, random_body
    from genome.body_encoding import any_body_to_json

    limits = BodyLimits(
        max_modules=(
            DEFAULT_BODY_LIMITS.max_modules if args.max_modules is None else args.max_modules
        ),
        max_depth=DEFAULT_BODY_LIMITS.max_depth if args.max_depth is None else args.max_depth,
    )
    rng = np.random.default_rng(args.seed)
    if args.encoding == "tree":
        genome: Any = random_body(args.family, rng, limits)
    else:
        genome, _ = random_mobile_cppn_body(
            args.family, rng, limits, attempts=1 if args.allow_immobile else 100
        )
    print(any_body_to_json(genome, indent=2))
    return 0
