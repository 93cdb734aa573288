"""``tol biped``: the biped experiments of paper 003.

    tol biped pattern [--pattern hand-tuned|paper-learned|FILE] [--json]
    tol biped learn   [--seeds 5] [--budget 200] [--first-seed 0] [--json]

``pattern``: one walking pattern (default the hand-tuned one of Table II, or a JSON file of the
four factors ``{"n_step_ph": .., "h_COM": .., "h_foot": .., "w_feet": ..}``) walked for one
10-s evaluation: forward speed (cm/s), tilt variances (rad^2), stability and fitness.
``learn``: the surrogate framework (L25 design, quadratic surface, argmax, gradient ascent; 50
evaluations, deterministic) against hill climbing from a random and from the hand-tuned pattern
for each seed (up to ``--budget`` evaluations), and Table II for the hand-tuned, the learned and
the paper's learned pattern. See ``docs/biped.md``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ecosystem.cli.arguments import positive_int, seed
from ecosystem.cli.errors import UserError
from ecosystem.cli.progress import StderrProgress
from ecosystem.cli.workload import announce_work


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    from ecosystem.studies.biped.experiments import LearningBudget

    budget = LearningBudget()
    sub = parser.add_subparsers(dest="experiment", required=True, metavar="EXPERIMENT")
    pattern = sub.add_parser("pattern", help="walk one pattern for one evaluation")
    pattern.add_argument("--pattern", default="hand-tuned",
                         help="hand-tuned (Table II), paper-learned, or a JSON file of the factors")
    learn = sub.add_parser("learn", help="surrogate framework vs hill climbing (Figs. 4, 6)")
    learn.add_argument("--seeds", type=positive_int, default=budget.seeds,
                       help=f"hill-climbing seeds ({budget.seeds})")
    learn.add_argument("--budget", type=positive_int, default=budget.hillclimb_evaluations,
                       help=f"hill-climbing evaluations per run ({budget.hillclimb_evaluations})")
    learn.add_argument("--first-seed", type=seed, default=budget.first_seed,
                       help=f"first seed ({budget.first_seed})")
    for p in (pattern, learn):
        p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    result = _pattern(args) if args.experiment == "pattern" else _learn(args)
    print(json.dumps(result, indent=1) if args.json else format_result(result))
    return 0


def _pattern(args: argparse.Namespace) -> dict[str, Any]:
    import numpy as np

    from brains.walking_engine import HAND_TUNED, PAPER_LEARNED
    from ecosystem.studies.biped.experiments import Evaluator, pattern_report

    named = {"hand-tuned": HAND_TUNED, "paper-learned": PAPER_LEARNED}
    with Evaluator() as evaluator:
        if args.pattern in named:
            vector = np.asarray(named[args.pattern], dtype=float)
        else:
            vector = read_pattern(Path(args.pattern), evaluator.brain)
        return {"experiment": "pattern", **pattern_report(evaluator, vector)}


def read_pattern(path: Path, brain: Any) -> Any:
    """A pattern file's vector, checked against the factors' ranges (UserError naming it)."""
    from ecosystem.cli.parameters import check_within_bounds, read_parameter_vector

    if not path.is_file():
        raise UserError(f"--pattern {path}: not hand-tuned, paper-learned or a readable file")
    vector = read_parameter_vector(path, "--pattern", tuple(brain.parameter_names()))
    if vector.size != brain.n_parameters:
        raise UserError(f"--pattern {path}: expected {brain.n_parameters} values, "
                        f"got {vector.size}")
    check_within_bounds(brain, vector, f"--pattern {path}")
    return vector


def _learn(args: argparse.Namespace) -> dict[str, Any]:
    from ecosystem.studies.biped.experiments import EPISODE, LearningBudget, compare_learners

    budget = LearningBudget(seeds=args.seeds, hillclimb_evaluations=args.budget,
                            first_seed=args.first_seed)
    episodes = budget.surrogate_evaluations + 2 * budget.seeds * budget.hillclimb_evaluations
    announce_work("biped", episodes=episodes, episode_s=EPISODE.seconds)
    # an estimate (hill climbs stop early, a learner's last batch may overrun its budget, Table
    # II adds three): the bar never passes it before the end, and is completed there
    total = episodes + 3
    best = float("-inf")
    with StderrProgress(total, head="biped learn", count_label="episodes") as bar:

        def show(count: int, fitness: float) -> None:
            nonlocal best
            best = max(best, fitness)
            bar.show(min(count, total - 1), best=f"{best:.4f}")

        result = compare_learners(budget, on_evaluation=show)
        bar.show(total)
    return {"experiment": "learn", **result}


def format_result(result: dict[str, Any]) -> str:
    if result["experiment"] == "pattern":
        return _pattern_line("pattern", result)
    surrogate = result["surrogate"]
    lines = [
        f"surrogate (deterministic): fitness {surrogate['fitness_at_reference']:.4f} after 30 "
        f"evaluations, {surrogate['best_fitness']:.4f} after {len(surrogate['curve'])}",
    ]
    for start, climb in result["hillclimb"].items():
        summary = climb["summary"]
        at50, to_target = summary["fitness_at_50"], summary["evaluations_to_target"]
        lines.append(
            f"hill climbing from {start}: fitness at 50 {at50['median']:.4f} "
            f"[{at50['q1']:.4f}, {at50['q3']:.4f}], evaluations to reach the surrogate's "
            f"{result['target_fitness']:.4f}: median {to_target['median']:.0f} "
            f"[{to_target['q1']:.0f}, {to_target['q3']:.0f}] ({summary['reached_target']} of "
            f"{summary['runs']} reached it)"
        )
    lines.append("Table II in simulation:")
    lines.extend(_pattern_line(name, row) for name, row in result["table_ii"].items())
    return "\n".join(lines)


def _pattern_line(name: str, row: dict[str, Any]) -> str:
    p = row["pattern"]
    fell = " FELL" if row["fallen"] else ""
    return (f"{name:14s} n_step_ph {p['n_step_ph']:5.1f} h_COM {p['h_COM']:.3f} h_foot "
            f"{p['h_foot']:.3f} w_feet {p['w_feet']:.3f} | speed {row['speed_cm_s']:6.2f} cm/s "
            f"sigma_fb {row['sigma_fb_rad2']:.2e} sigma_lr {row['sigma_lr_rad2']:.2e} "
            f"stability {row['stability']:+.4f} fitness {row['fitness']:.4f}{fell}")


__all__ = ["add_arguments", "format_result", "read_pattern", "run"]
