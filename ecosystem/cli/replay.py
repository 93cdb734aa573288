"""``tol replay``: re-simulate stored individuals of a run and record them.

    tol replay RUN (--individual ID [--mp4 OUT [--fps F] [--size WxH]] | --generation G | --all)
               [--rrd OUT] [--json]

``--individual ID`` writes ``RUN/individual-ID.rrd`` (and with ``--mp4 OUT`` a video, rendered
off-screen), ``--generation G`` or ``--all`` one file (``RUN/generation-G.rrd``,
``RUN/all.rrd``) with one entity per individual (``individuals/<id>``). The exit code is 1 when
a replayed individual's fitness differs from the stored one.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ecosystem.cli.arguments import frame_rate, frame_size, non_negative_int, record_id
from ecosystem.cli.errors import UserError
from ecosystem.cli.outputs import writable_output


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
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


def run(args: argparse.Namespace) -> int:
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


__all__ = ["add_arguments", "run"]
