"""``tol simulate``: one body, one brain, one episode.

    tol simulate BODY --brain cpg|hopf|sine|spline|cppn-cpg|cppn-spline|hyperneat|ca|walking-engine
                 --seconds T --seed S [--params FILE] [--fitness speed|walk] [--rrd OUT.rrd]
                 [--mp4 OUT.mp4 [--fps F] [--size WxH]] [--json]

BODY is a reference body name (``tol bodies``), a body genome JSON file, or ``-`` (stdin).
Without ``--params`` the brain is born with a random genome (:meth:`brains.base.Brain.random_genome`
with ``rng = numpy.random.default_rng(S)``: a direct brain's ``initial_parameters(rng)``, a CPPN
brain's random CPPN).
For ``--brain ca`` (the hexapod's lookup tables) ``--params`` is a list of table entries (a
binary table by default) or a table genome ``{"kind": "table", "layout": "4-zone", ...}``
(:mod:`genome.table`), whose layout picks the discretization; without it, a random table.
``--params FILE`` is a JSON list of floats (or an object with ``parameters`` or
``best_parameters``, as ``tol learn --json`` prints; or an object with one value per parameter
name, such as a walking pattern ``{"n_step_ph": 58, "h_COM": 0.285, "h_foot": 0.032,
"w_feet": 0.038}``), or a CPPN genome JSON for a CPPN brain; the
brain checks it (:meth:`brains.base.Brain.controller_for`): a list of the wrong length, or with a
value outside the brain's bounds (which the brain would clip silently), exits with code 2 and one
line. ``--seconds`` is in (0, 3600]; ``--rrd`` is checked writable before the episode runs.

The output (``--json``: one object on stdout) has body, brain, seed, seconds, displacement_m,
speed_cm_s, fitness, reason, terms and wall_s (the episode's wall-clock time, s). The same
command gives the same numbers every time, wall_s aside. ``--rrd OUT`` also writes a Rerun
recording of the episode (sampled at 30 Hz) with the genome as text, opening in the episode
layout. ``--mp4 OUT`` renders the episode off-screen (PyBullet's TinyRenderer, no display) to an
MP4 video, ``--fps`` frames per second of ``--size`` pixels, the camera following the body.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ecosystem.cli.arguments import (
    add_fitness_argument,
    episode_seconds,
    frame_rate,
    frame_size,
    seed,
)
from ecosystem.cli.errors import UserError
from ecosystem.cli.outputs import writable_output
from ecosystem.cli.parameters import check_within_bounds, read_json, read_parameter_vector

if TYPE_CHECKING:
    from brains.base import Brain, Candidate, Controller
    from ecosystem.life.infancy_json import JsonValue

BRAIN_CHOICES = (
    "cpg, hopf, sine, spline, cppn-cpg, cppn-spline, hyperneat, ca (hexapod), "
    "walking-engine (biped)"
)


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "body", metavar="BODY", help="reference body name, body genome JSON file, or - (stdin)"
    )
    parser.add_argument("--brain", default="cpg", help=f"brain: {BRAIN_CHOICES} (default cpg)")
    parser.add_argument(
        "--seconds", type=episode_seconds, default=30.0,
        help="episode length in s, (0, 3600] (30)"
    )
    parser.add_argument("--seed", type=seed, default=0, help="random seed of the brain (0)")
    parser.add_argument(
        "--params", type=Path, default=None,
        help="JSON list of brain parameters, or a CPPN genome JSON for cppn brains",
    )
    add_fitness_argument(parser)
    parser.add_argument("--rrd", type=Path, default=None, help="write a Rerun recording here")
    parser.add_argument("--mp4", type=Path, default=None, metavar="OUT",
                        help="render the episode off-screen to this MP4 video")
    parser.add_argument("--fps", type=frame_rate, default=30,
                        help="video frames per second (--mp4; 30)")
    parser.add_argument("--size", type=frame_size, default=(640, 480), metavar="WxH",
                        help="video frame size in pixels (--mp4; 640x480)")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    from brains import make_brain
    from ecosystem.cli.bodies import resolve_body
    from ecosystem.sim.errors import SimError

    if args.rrd is not None:
        writable_output(args.rrd, "--rrd")
    if args.mp4 is not None:
        writable_output(args.mp4, "--mp4")
    plan = resolve_body(args.body)
    brain = make_brain(args.brain, plan, **table_brain_options(args.brain, args.params))
    controller, brain_genome = make_controller(brain, args.params, np.random.default_rng(args.seed))
    try:
        outcome = _simulate(args, plan, controller, brain_genome)
        frames = None
        if args.mp4 is not None:  # the same episode again, with a fresh controller
            fresh, _ = make_controller(brain, args.params, np.random.default_rng(args.seed))
            frames = _film(args, plan, fresh)
    except SimError as error:
        raise UserError(f"{args.body}: {error}") from None
    report = simulation_report(args, outcome)
    if frames is not None:
        report.update({"mp4": str(args.mp4), "frames": frames})
    if args.json:
        print(json.dumps(report))
    else:
        print_report(report)
    return 0


def _simulate(args: argparse.Namespace, plan: Any, controller: Any, brain_genome: Any) -> Any:
    """Run the episode (recording it when ``--rrd`` is given); the Outcome."""
    from ecosystem.sim.episode import EpisodeSettings, recording_settings, run_episode

    settings = EpisodeSettings(seconds=args.seconds, fitness=args.fitness)
    if args.rrd is None:
        return run_episode(plan, controller, settings)
    from ecosystem.runs.recorder import RerunRecorder

    genome = {
        "body": body_genome_data(args.body), "brain": args.brain, "brain_genome": brain_genome,
    }
    try:
        recorder = RerunRecorder(args.rrd, genome_text=json.dumps(genome, indent=2))
    except (OSError, RuntimeError) as error:  # RuntimeError: rerun could not create the file
        raise UserError(f"--rrd {args.rrd}: cannot write it: {error}") from None
    with recorder:
        return run_episode(plan, controller, recording_settings(settings), recorder=recorder)


def _film(args: argparse.Namespace, plan: Any, controller: Any) -> int:
    """Render the episode to ``--mp4``; the number of frames."""
    from ecosystem.runs.video import FilmRecorder, film_settings
    from ecosystem.sim.episode import EpisodeSettings, run_episode

    film = FilmRecorder(fps=args.fps, size=args.size)
    run_episode(plan, controller, film_settings(EpisodeSettings(seconds=args.seconds)),
                recorder=film)
    return film.write(args.mp4)


def make_controller(
    brain: Brain, params: Path | None, rng: np.random.Generator
) -> tuple[Controller, JsonValue]:
    """(controller, JSON-able brain candidate) from ``--params`` or from the seed's ``rng``."""
    from brains.base import BrainError
    from ecosystem.life.infancy_json import candidate_to_json

    if params is None:
        candidate = brain.born_candidate(brain.random_genome(rng))
    else:
        candidate = read_candidate(params, tuple(brain.parameter_names()))
        if isinstance(candidate, np.ndarray):
            check_within_bounds(brain, candidate, f"--params {params}")
    try:
        controller = brain.controller_for(candidate)
    except BrainError as error:
        raise UserError(f"--params {params}: {error}") from None
    return controller, candidate_to_json(candidate)


def table_brain_options(brain: str, params: Path | None) -> dict[str, Any]:
    """The ``ca`` brain's discretization from a table genome file's ``layout`` (else none)."""
    if brain != "ca" or params is None:
        return {}
    data = read_json(params, "--params")
    if isinstance(data, dict) and data.get("kind") == "table":
        return {"discretization": data.get("layout")}
    return {}


def read_candidate(path: Path, names: tuple[str, ...] | None = None) -> Candidate:
    """A CPPN genome (bare, or wrapped as ``{"kind": "cppn", "cppn": {...}}``) or else a
    parameter vector (:func:`ecosystem.cli.parameters.read_parameter_vector`, by ``names``
    when the file is an object of named values) from ``path``."""
    from genome.cppn import CPPN_SCHEMA, CppnGenome
    from genome.table import table_from_dict

    data = read_json(path, "--params")
    if isinstance(data, dict) and data.get("kind") == "table":
        return table_from_dict(data, str(path)).array()
    if isinstance(data, dict) and data.get("kind") == "cppn":
        data = data.get("cppn")
    if isinstance(data, dict) and data.get("schema") == CPPN_SCHEMA:
        return CppnGenome.from_dict(data, source=str(path))
    return read_parameter_vector(path, "--params", names)


def body_genome_data(spec: str) -> Any:
    """The body genome as JSON-able data, when there is one (else the body's name)."""
    path = Path(spec)
    if spec != "-" and path.is_file():
        try:
            return json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return spec
    from genome.errors import TolError

    try:
        from bodies.library import reference_genome
        from genome.serialize import body_to_json

        return json.loads(body_to_json(reference_genome(spec)))
    except (ValueError, ImportError, TolError):  # TolError: a plan-only body has no genome
        return spec


def simulation_report(args: argparse.Namespace, outcome: Any) -> dict[str, Any]:
    """The JSON-able report; lengths (``*_m`` terms) rounded to 1e-9 m for output."""
    from ecosystem.cli.bodies import rounded

    terms = {
        name: rounded(value) if name.endswith("_m") else float(value)
        for name, value in outcome.terms.items()
    }
    return {
        "body": args.body,
        "brain": args.brain,
        "seed": args.seed,
        "seconds": args.seconds,
        "displacement_m": terms["displacement_m"],
        "speed_cm_s": terms["speed_cm_s"],
        "fitness": outcome.fitness,
        "reason": outcome.reason,
        "terms": terms,
        "seconds_simulated": rounded(outcome.seconds_simulated),
        "wall_s": outcome.wall_s,
        **({"rrd": str(args.rrd)} if args.rrd else {}),
    }


def print_report(report: dict[str, Any]) -> None:
    lines = [
        f"body {report['body']}, brain {report['brain']}, seed {report['seed']}, "
        f"{report['seconds']:g} s",
        f"displacement {report['displacement_m']:.4f} m, speed {report['speed_cm_s']:.4f} cm/s",
        f"fitness {report['fitness']:.6g} ({report['reason']})",
        f"wall time {report['wall_s']:.3f} s",
    ]
    if "rrd" in report:
        lines.append(f"recording {report['rrd']}")
    if "mp4" in report:
        lines.append(f"video {report['mp4']} ({report['frames']} frames)")
    sys.stdout.write("\n".join(lines) + "\n")


__all__ = ["add_arguments", "make_controller", "read_candidate", "run"]
