"""Random bodies of both encodings: sizes, joints, limbs, extent, overlaps, development time.

    python benchmarks/bench_body_encodings.py [--genomes 1000] [--family robogen]
        [--max-modules 24] [--max-depth 10] [--seed 0] [--json]

For each encoding (``tree``: :func:`genome.body.random_body`; ``cppn``:
:func:`genome.cppn_body.random_cppn_body`) it draws ``--genomes`` random genomes and develops each
one, and reports over them: modules (min / median / max, share at the module limit), active joints
(min / median / max), limbs (modules other than the core with no child; median), the larger
horizontal side of the bounding box (m, median), the share of bodies with no active joint as
drawn and how many draws the redraw-until-mobile rule takes on average (``Breeder.conceive_random``
and ``tol random-body --encoding cppn`` redraw), the share of bodies whose development pruned genes
and of developed bodies with two modules interpenetrating (separating-axis test over all solid
pairs; should be 0), and the wall time to develop one genome (ms, median and mean; for the CPPN,
growth included). ``--max-modules 24`` is the size cap of Revolve2's CPPNWIN bodies.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

import numpy as np

from bodies.develop import develop
from bodies.geometry import overlapping_module_pairs
from bodies.plan import BodyPlan
from genome.body import BodyLimits
from genome.body_encoding import ENCODINGS, random_body_genome


def limbs(plan: BodyPlan) -> int:
    """Modules other than the core (the root) that have no child."""
    parents = {m.parent for m in plan.modules if m.parent is not None}
    return sum(1 for m in plan.modules if m.parent is not None and m.index not in parents)


def horizontal_extent_m(plan: BodyPlan) -> float:
    low, high = plan.bbox_m()
    return float(max(high[0] - low[0], high[1] - low[1]))


def measure(encoding: str, args: argparse.Namespace) -> dict[str, Any]:
    """The statistics of ``args.genomes`` random genomes of ``encoding``."""
    limits = BodyLimits(max_modules=args.max_modules, max_depth=args.max_depth)
    rng = np.random.default_rng(args.seed)
    plans, times_ms = [], []
    for _ in range(args.genomes):
        genome = random_body_genome(encoding, args.family, rng, limits)
        start = time.perf_counter()
        plans.append(develop(genome))
        times_ms.append(1000.0 * (time.perf_counter() - start))
    modules = [len(p.modules) for p in plans]
    active = [len(p.active_joints) for p in plans]
    immobile = sum(1 for a in active if a == 0) / len(plans)
    return {
        "encoding": encoding,
        "genomes": len(plans),
        "modules": [min(modules), statistics.median(modules), max(modules)],
        "at_module_limit": sum(1 for m in modules if m >= args.max_modules) / len(plans),
        "distinct_sizes": len(set(modules)),
        "active_joints": [min(active), statistics.median(active), max(active)],
        "limbs_median": statistics.median(limbs(p) for p in plans),
        "extent_m_median": round(statistics.median(horizontal_extent_m(p) for p in plans), 3),
        "immobile": immobile,
        "draws_per_mobile_body": round(1.0 / (1.0 - immobile), 2) if immobile < 1 else None,
        "pruned": sum(1 for p in plans if p.pruned_genes) / len(plans),
        "overlapping": sum(1 for p in plans if overlapping_module_pairs(p)) / len(plans),
        "develop_ms": [round(statistics.median(times_ms), 2), round(statistics.mean(times_ms), 2)],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--genomes", type=int, default=1000)
    parser.add_argument("--family", default="robogen")
    parser.add_argument("--max-modules", type=int, default=24)
    parser.add_argument("--max-depth", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = [measure(encoding, args) for encoding in ENCODINGS]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"{args.genomes} random {args.family} genomes per encoding, limit {args.max_modules} "
          f"modules, depth {args.max_depth}")
    print("encoding  modules min/med/max  at limit  sizes  active min/med/max  limbs  extent_m  "
          "immobile  draws  pruned  overlapping  develop_ms med/mean")
    for r in rows:
        m, a, d = r["modules"], r["active_joints"], r["develop_ms"]
        print(f"{r['encoding']:<9} {m[0]:>3}/{m[1]:>4}/{m[2]:>3}        "
              f"{r['at_module_limit']:>6.1%}  "
              f"{r['distinct_sizes']:>5}  {a[0]:>3}/{a[1]:>4}/{a[2]:>3}          "
              f"{r['limbs_median']:>5}  {r['extent_m_median']:>8}  {r['immobile']:>7.1%}  "
              f"{r['draws_per_mobile_body']:>5}  {r['pruned']:>6.1%}  {r['overlapping']:>11.1%}  "
              f"{d[0]:>5} / {d[1]}")


if __name__ == "__main__":
    main()
