"""``tol evolve`` and ``tol replay``: population runs and what they left; the report of one run
(``tol report RUN``, parsed by :mod:`ecosystem.cli.report`).

    tol evolve [CONFIG] [--run DIR] [--resume] [--inheritance darwinian|baldwinian|lamarckian]
               [--workers K] [--executor local|dask] [--scheduler ADDR] [--seed S]
               [--set KEY=VALUE ...] [--connect [URL] | --serve [--grpc-port P] [--web-port P]]
    tol replay RUN (--individual ID [--mp4 OUT [--fps F] [--size WxH]] | --generation G | --all)
               [--rrd OUT] [--json]
    tol report RUN [--png OUT] [--json]

``tol evolve`` without CONFIG runs the built-in default experiment, which is exactly
``experiments/default.toml``. The run directory defaults to ``runs/<experiment name>-<seed>``.
A progress bar (generation, births, best fitness, ETA) goes to stderr. ``--resume`` continues a
run that was interrupted (even by kill -9) with the config stored in it; giving a CONFIG or
options that change the experiment is an error (``--workers``, ``--executor`` and
``--scheduler`` may change: they do not change results).

The run recording ``RUN/run.rrd`` grows as each generation is stored (valid after a kill at any
moment; a resumed run appends what follows, :mod:`ecosystem.runs.run_recording`). ``--connect
[URL]`` streams it to a running Rerun viewer as well, ``--serve`` serves a viewer from the run
and prints the address to open (:mod:`ecosystem.cli.live`).

``tol replay`` re-simulates stored individuals: ``--individual ID`` into
``RUN/individual-ID.rrd`` (and with ``--mp4 OUT`` a video, rendered off-screen), ``--generation
G`` or ``--all`` into one file (``RUN/generation-G.rrd``, ``RUN/all.rrd``) with one entity per
individual (``individuals/<id>``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ecosystem.cli.arguments import (
    frame_rate,
    frame_size,
    non_negative_int,
    record_id,
    seed,
    worker_count,
)
from ecosystem.cli.errors import UserError
from ecosystem.cli.live import (
    add_live_arguments,
    check_live_arguments,
    check_live_recording,
    live_viewer,
)
from ecosystem.cli.outputs import writable_output
from ecosystem.cli.progress import StderrProgress
from ecosystem.cli.workload import announce_work
from ecosystem.experiment.inheritance_modes import INHERITANCE_MODES

if TYPE_CHECKING:
    from ecosystem.experiment.config import EvolveConfig


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    if command == "evolve":
        _evolve_arguments(parser)
    else:
        _replay_arguments(parser)


def _replay_arguments(parser: argparse.ArgumentParser) -> None:
    from ecosystem.runs.video import DEFAULT_FPS, DEFAULT_SIZE

    parser.add_argument("run", metavar="RUN", type=Path, help="run directory")
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--individual", type=record_id, metavar="ID",
                       help="id of the stored individual")
    which.add_argument("--generation", type=non_negative_int, metavar="G",
                       help="every individual born in generation G, into one file")
    which.add_argument("--all", action="store_true", help="every individual, into one file")
    parser.add_argument("--rrd", type=Path, default=None,
                        help="recording to write (default RUN/individual-ID.rrd, "
                        "RUN/generation-G.rrd, RUN/all.rrd)")
    parser.add_argument("--mp4", type=Path, default=None, metavar="OUT",
                        help="with --individual: also render the episode to this MP4 video")
    parser.add_argument("--fps", type=frame_rate, default=DEFAULT_FPS,
                        help=f"video frames per second (--mp4; {DEFAULT_FPS})")
    parser.add_argument("--size", type=frame_size, default=DEFAULT_SIZE, metavar="WxH",
                        help=f"video frame size in pixels (--mp4; {DEFAULT_SIZE[0]}x"
                        f"{DEFAULT_SIZE[1]})")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _evolve_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", metavar="CONFIG", nargs="?", type=Path, default=None,
                        help="experiment TOML file (default: the built-in default experiment, "
                        "= experiments/default.toml)")
    parser.add_argument("--run", type=Path, default=None, metavar="DIR",
                        help="run directory (default runs/<experiment name>-<seed>)")
    parser.add_argument("--resume", action="store_true", help="continue the run in DIR")
    parser.add_argument("--inheritance", choices=INHERITANCE_MODES, default=None,
                        help="override experiment.inheritance")
    parser.add_argument("--seed", type=seed, default=None, help="override experiment.seed")
    parser.add_argument("--workers", type=worker_count, default=None,
                        help="override execution.workers (worker processes)")
    parser.add_argument("--executor", choices=("local", "dask"), default=None,
                        help="override execution.executor")
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="Dask scheduler address tcp://HOST:PORT (implies --executor dask)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override any config key, e.g. population.mu=8 (repeatable)")
    add_live_arguments(parser, "RUN/run.rrd")


def run(args: argparse.Namespace) -> int:
    if args.command == "evolve":
        return run_evolve(args)
    return run_replay(args)


# ----------------------------------------------------------------------------- evolve


def cli_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The config keys the command line sets."""
    from ecosystem.experiment.typed_toml import parse_assignment

    overrides: dict[str, Any] = dict(parse_assignment(text) for text in args.set)
    if args.inheritance is not None:
        overrides["experiment.inheritance"] = args.inheritance
    if args.seed is not None:
        overrides["experiment.seed"] = args.seed
    if args.workers is not None:
        overrides["execution.workers"] = args.workers
    if args.scheduler is not None:
        overrides["execution.scheduler"] = args.scheduler
        overrides.setdefault("execution.executor", "dask")
    if args.executor is not None:
        overrides["execution.executor"] = args.executor
    return overrides


def requested_config(args: argparse.Namespace, base: EvolveConfig | None = None) -> EvolveConfig:
    """The config file (or ``base``, or the built-in default) with the CLI overrides, its
    ``infancy.options`` being the options the infancies use (tuned ones included, as stored)."""
    from ecosystem.experiment.config import EvolveConfig, load_config, with_overrides
    from ecosystem.life.learner_setup import with_learner_options

    if args.config is not None:
        config = load_config(args.config)
    else:
        config = base if base is not None else EvolveConfig()
    return with_learner_options(with_overrides(config, cli_overrides(args)))


def default_run_directory(config: EvolveConfig) -> Path:
    return Path("runs") / f"{config.experiment.name}-{config.experiment.seed}"


def run_evolve(args: argparse.Namespace) -> int:
    """Check everything first (config, directory, work, executor), then create or open the run.

    A resumed run is opened for writing (locked, checked whole) before the executor starts, so
    a second writer or a damaged run is refused at once; a new run is created once its executor
    is up, so a bad executor leaves no run behind.
    """
    from ecosystem.experiment.config import check_components, config_to_toml
    from ecosystem.experiment.run_directory import check_new_run_directory
    from ecosystem.experiment.store import RunStore
    from ecosystem.runs.evolution import growing_recording
    from ecosystem.runs.executors import open_execution

    check_live_arguments(args)
    config = requested_config(args)
    directory = args.run if args.run is not None else default_run_directory(config)
    store: Any = None
    if args.resume:
        store = RunStore.open(directory, writer=True)
        try:
            config = resumed_config(store, args)
        except BaseException:
            store.close()
            raise
    else:
        check_components(config, _config_source(args))
        check_new_run_directory(directory)
    _announce(config)
    try:
        check_live_recording(args, config.recording.rrd)
        with live_viewer(args) as live, open_execution(config.execution) as executor:
            if store is None:
                store = RunStore.create(directory, config_toml=config_to_toml(config))
            else:
                store.write_config_copy()  # in case a kill came between the database and the copy
            print(f"run directory: {directory}", flush=True)
            recording = growing_recording(store, config, executor,
                                          None if live is None else live.url)
            final = _evolve_in(store, config, executor, recording)
    finally:
        if store is not None:
            store.close()
    _print_outcome(directory, final, None if recording is None else recording.path)
    return 0


def _announce(config: EvolveConfig) -> None:
    """The note on stderr for a very large run (:mod:`ecosystem.cli.workload`)."""
    from ecosystem.life.population import total_births

    births = total_births(config)
    evaluations = 1 if config.experiment.inheritance == "darwinian" else config.infancy.evaluations
    announce_work("evolve", episodes=births * evaluations, episode_s=config.episode.seconds,
                  settle_s=config.episode.settle_s)


def _config_source(args: argparse.Namespace) -> str:
    """What an error in the requested config names: the file (or the default) and the CLI."""
    source = str(args.config) if args.config is not None else "default experiment"
    return f"{source} + command line" if cli_overrides(args) else source


def resumed_config(store: Any, args: argparse.Namespace) -> EvolveConfig:
    """The stored config with the runtime overrides; ConfigError if the experiment changed."""
    from ecosystem.runs.evolution import resumed_config as with_runtime_of
    from ecosystem.runs.evolution import stored_config

    stored = stored_config(store)
    return with_runtime_of(stored, requested_config(args, base=stored), store.directory)


def _evolve_in(store: Any, config: EvolveConfig, executor: Any, recording: Any) -> list[Any]:
    from ecosystem.life.population import total_births
    from ecosystem.runs.evolution import evolve_stored_run

    with RunProgressBar(total_births(config)) as bar:
        return evolve_stored_run(
            config, store, executor, progress=bar.update,
            on_generation=None if recording is None else recording.generation_stored,
        )


def _print_outcome(directory: Path, final: list[Any], rrd: Path | None) -> None:
    from ecosystem.life.population import best_of

    best = best_of(final)
    print(f"final population: {len(final)} individuals; best id {best.id}, "
          f"fitness {best.fitness:.3f}")
    print(f"database: {directory / 'run.sqlite'}")
    if rrd is not None:
        print(f"recording: {rrd}")
    print(f"report: tol report {directory}")


class RunProgressBar(StderrProgress):
    """Generation, births, best fitness and ETA of a run."""

    def __init__(self, total: int) -> None:
        super().__init__(
            total, head="generation {task.fields[generation]}", count_label="births", generation=0
        )

    def update(self, event: Any) -> None:
        best = "-" if event.best_fitness == float("-inf") else f"{event.best_fitness:.3f}"
        if event.births_done == event.resumed and event.resumed:
            # births found in the store: start the bar there, out of the speed estimate (ETA)
            self.progress.reset(self.task, total=event.births_total, completed=event.resumed)
        self.show(event.births_done, generation=event.generation, best=best)


# ----------------------------------------------------------------------------- replay


def run_replay(args: argparse.Namespace) -> int:
    from ecosystem.experiment.store import open_run

    if args.mp4 is not None and args.individual is None:
        raise UserError("--mp4 films one individual: give --individual ID")
    with open_run(args.run) as store:
        if args.individual is not None:
            return _replay_one(args, store)
        return _replay_many(args, store)


def _replay_one(args: argparse.Namespace, store: Any) -> int:
    from ecosystem.runs.replay import replay_individual

    row = store.individual(args.individual)
    path = args.rrd if args.rrd is not None else store.directory / f"individual-{row.id}.rrd"
    path = writable_output(path, "--rrd" if args.rrd is not None else None)
    mp4 = None if args.mp4 is None else writable_output(args.mp4, "--mp4")
    replay = replay_individual(store, row, path)
    if mp4 is not None:
        replay.update(_film(store, row, mp4, args))
    if args.json:
        print(json.dumps(replay))
    else:
        same = "same as stored" if replay["same_fitness"] else "DIFFERENT from stored"
        print(f"individual {row.id}: replayed fitness {replay['replayed_fitness']:.6f} "
              f"({same}: {replay['stored_fitness']:.6f}); reason {replay['reason']}")
        print(f"recording: {replay['rrd']}")
        if mp4 is not None:
            print(f"video: {mp4} ({replay['frames']} frames, {args.fps} fps, "
                  f"{args.size[0]}x{args.size[1]})")
    return 0 if replay["same_fitness"] else 1


def _film(store: Any, row: Any, mp4: Path, args: argparse.Namespace) -> dict[str, Any]:
    from ecosystem.experiment.config import parse_config
    from ecosystem.runs.replay import replay_outcome
    from ecosystem.runs.video import FilmRecorder, film_settings

    config = parse_config(store.config_toml, source=f"{store.directory}/config")
    film = FilmRecorder(fps=args.fps, size=args.size)
    sample_hz = film_settings(config.episode).sample_hz
    replay_outcome(row, config, recorder=film, sample_hz=sample_hz)
    return {"mp4": str(mp4), "frames": film.write(mp4)}


def _replay_many(args: argparse.Namespace, store: Any) -> int:
    from ecosystem.runs.replay import replay_individuals, rows_of_generation

    name = "all" if args.all else f"generation-{args.generation}"
    rows = rows_of_generation(store, None if args.all else args.generation)
    path = args.rrd if args.rrd is not None else store.directory / f"{name}.rrd"
    path = writable_output(path, "--rrd" if args.rrd is not None else None)
    replay = replay_individuals(store, rows, path, name=name)
    if args.json:
        print(json.dumps(replay))
    else:
        skipped = replay["not_replayable"]
        note = f" ({len(skipped)} without a body: {skipped})" if skipped else ""
        print(f"{len(rows)} individuals (ids {rows[0].id}..{rows[-1].id}) under "
              f"individuals/<id>{note}")
        print(f"recording: {replay['rrd']}")
    return 0


# ----------------------------------------------------------------------------- report


def run_report(args: argparse.Namespace) -> int:
    """``tol report`` of one run (``args.run``, ``args.png``, ``args.json``)."""
    from ecosystem.experiment.arena_store import is_arena_run
    from ecosystem.experiment.store import open_run
    from ecosystem.runs.report import plot_fitness, print_table, run_summary

    if is_arena_run(args.run):
        return run_arena_report(args)
    with open_run(args.run) as store:
        summary = run_summary(store)
    png: Path | None = args.png
    if png is None and not args.json:
        png = args.run / "fitness.png"  # the table comes with a plot; JSON only when asked
    if png is not None:
        plot_fitness(summary, writable_output(png))
    if args.json:
        print(json.dumps(summary), flush=True)
    else:
        from rich.console import Console

        print_table(summary, Console())
        if png is not None:
            print(f"plot: {png}", flush=True)
    _refuse_damage(args.run, summary)
    return 0


def _refuse_damage(run: Path, summary: dict[str, Any]) -> None:
    """After the report of what could be read: StoreError (exit 2) naming what was skipped."""
    from ecosystem.experiment.store_error import StoreError

    damaged = summary.get("damaged", [])
    if damaged:
        more = f" (and {len(damaged) - 1} more)" if len(damaged) > 1 else ""
        raise StoreError(
            f"{run}: the report skipped {len(damaged)} damaged part(s) of the database: "
            f"{damaged[0]}{more}"
        )


def run_arena_report(args: argparse.Namespace) -> int:
    """``tol report`` of an arena run: fitness over births (paper 001 Fig. 4), the population
    over time, and with ``--json`` the individuals and events."""
    from ecosystem.runs.arena_report import arena_report, plot_arena, report_json

    report = arena_report(args.run)
    png: Path | None = args.png
    if png is None and not args.json:
        png = args.run / "fitness.png"
    if png is not None:
        plot_arena(report, writable_output(png))
    if args.json:
        print(report_json(report))
        return 0
    counts = report["counts"]
    print(f"arena run {args.run} ({report['scheme']}): {counts['births']} births, "
          f"deaths {counts['deaths']}, matings {counts['matings']}, "
          f"miscarriages {counts['miscarriages']}, reseeds {counts['reseeds']}")
    for window in report["windows"]:
        median = "-" if window["median"] is None else f"{window['median']:.2f}"
        print(f"  births {window['first']:>4}-{window['last']:<4} "
              f"median speed {median} cm/s ({window['samples']} samples)")
    if png is not None:
        print(f"plot: {png}")
    return 0
