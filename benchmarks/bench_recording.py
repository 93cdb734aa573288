"""What the run recording costs: bytes per individual and time per generation, with and without
every individual's episode, beside the evolution's own time per generation; and the cost of an
MP4 video of one episode.

    python benchmarks/bench_recording.py [--run DIR] [--workers 2] [--fps 30] [--size 640x480]

1. The default experiment (``experiments/default.toml``) is evolved without a recording into
   ``--run`` (default ``runs/bench-recording``; a finished run there is reused, an unfinished one
   resumed). Its time per generation is the gap between two generations' ``finished_at``.
2. The recording is then made from that stored run, generation after generation, exactly as
   ``tol evolve`` makes it while running (:class:`ecosystem.runs.run_recording.RunRecording`), in
   two variants: ``best`` (``recording.all_episodes = false``: each generation's best episode)
   and ``all`` (every individual's episode), the episodes re-simulated on a pool of
   ``--workers``. Per generation: the time to write its segment (the re-simulations and the
   Rerun logging), the time to merge it into ``run.rrd``, and the file's size after; the mean
   per generation leaves out generation 0 (it starts the pool, which a run has running already).
3. The best individual is filmed (``tol replay --mp4``) at ``--fps`` and ``--size``.

Results: ``benchmarks/results/recording.json`` and ``recording.md``. Wall-clock times depend on
the machine's load; the ratios of the variants, measured side by side in one process, are
fairer.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run from anywhere, no install

from ecosystem.cli.arguments import frame_size  # noqa: E402
from ecosystem.experiment.config import (  # noqa: E402
    EvolveConfig,
    config_to_toml,
    parse_config,
    with_overrides,
)
from ecosystem.experiment.store import RunStore  # noqa: E402
from ecosystem.life.individual import live  # noqa: E402
from ecosystem.life.learner_setup import with_learner_options  # noqa: E402
from ecosystem.life.population import evolve, total_births  # noqa: E402
from ecosystem.life.reproduction import Breeder  # noqa: E402
from ecosystem.runs import rrd_files  # noqa: E402
from ecosystem.runs.executors import open_executor  # noqa: E402
from ecosystem.runs.replay import replay_outcome  # noqa: E402
from ecosystem.runs.run_recording import RunRecording  # noqa: E402
from ecosystem.runs.video import FilmRecorder, film_settings  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results"


def evolved_run(directory: Path, workers: int) -> EvolveConfig:
    """The default experiment without a recording, evolved (or resumed) into ``directory``
    (closed again, so that its database is whole in ``run.sqlite``)."""
    config = with_learner_options(with_overrides(EvolveConfig(), {
        "recording.rrd": False, "execution.workers": workers}))
    if (directory / "run.sqlite").exists():
        store = RunStore.open(directory, writer=True)
        config = parse_config(store.config_toml, source=str(directory))
    else:
        store = RunStore.create(directory, config_toml=config_to_toml(config))
    with store:
        if len(store.individuals()) < total_births(config):
            with open_executor("local", workers=workers, scheduler=None) as executor:
                evolve(config, store, conceiver=Breeder(config=config), live=live,
                       executor=executor)
    return config


def evolution_seconds(store: RunStore) -> list[float]:
    """Wall time of each generation after the first (s): gaps between ``finished_at``."""
    ends = [g.finished_at for g in store.generations()]
    return [b - a for a, b in itertools.pairwise(ends)]


def record_variant(source: Path, config: EvolveConfig, all_episodes: bool,
                   workers: int) -> dict[str, Any]:
    """Make the run recording of the stored run at ``source`` generation by generation, its
    episodes re-simulated on a pool of ``workers`` (as ``tol evolve`` does)."""
    recording = dataclasses.replace(config.recording, rrd=True, all_episodes=all_episodes)
    config = dataclasses.replace(config, recording=recording)
    with tempfile.TemporaryDirectory() as scratch:
        copy = Path(scratch) / "run"
        copy.mkdir()
        for name in ("run.sqlite", "config.toml"):
            shutil.copy2(source / name, copy / name)
        with RunStore.open(copy, writer=True) as store, open_executor(
            "local", workers=workers, scheduler=None
        ) as executor:
            run_recording = RunRecording(store, config, executor=executor)
            rows = []
            for generation in store.generations():
                individuals = store.individuals()
                segment = rrd_files.segment_path(run_recording.path)
                held = len(run_recording.state.ids)
                started = time.perf_counter()
                state = run_recording._write_segment(segment, generation, individuals)
                written = time.perf_counter()
                run_recording._append(segment, state)
                merged = time.perf_counter()
                rows.append({
                    "generation": generation.generation,
                    "episodes": len(state.ids) - held,
                    "segment_s": written - started,
                    "merge_s": merged - written,
                    "rrd_bytes": run_recording.path.stat().st_size,
                })
            problem = rrd_files.verify(run_recording.path)
    episodes = sum(row["episodes"] for row in rows)
    total_bytes = rows[-1]["rrd_bytes"]
    return {
        "all_episodes": all_episodes,
        "generations": rows,
        "episodes": episodes,
        "rrd_bytes": total_bytes,
        "bytes_per_episode": total_bytes / max(episodes, 1),
        # generation 0 starts the worker pool, which a run has started already: left out
        "record_s_per_generation": sum(r["segment_s"] + r["merge_s"] for r in rows[1:])
        / max(len(rows) - 1, 1),
        "verified": problem is None,
    }


def film_best(store: RunStore, config: EvolveConfig, fps: int, size: tuple[int, int],
              out: Path) -> dict[str, Any]:
    best = max(store.individuals(), key=lambda row: (row.fitness, -row.id))
    film = FilmRecorder(fps=fps, size=size)
    started = time.perf_counter()
    replay_outcome(best, config, recorder=film, sample_hz=film_settings(config.episode).sample_hz)
    simulated = time.perf_counter()
    frames = film.write(out)
    done = time.perf_counter()
    return {"id": best.id, "fps": fps, "size": list(size), "frames": frames,
            "episode_s": config.episode.seconds, "simulate_s": simulated - started,
            "render_encode_s": done - simulated, "mp4_bytes": out.stat().st_size}


def markdown(result: dict[str, Any]) -> str:
    evolution = result["evolution_s_per_generation"]
    lines = [
        "| recording | episodes in run.rrd | run.rrd (bytes) | bytes per episode | "
        "recording s per generation (from 1) | evolution s per generation | "
        "recording / evolution |",
        "|---|---|---|---|---|---|---|",
    ]
    for variant in result["variants"]:
        name = "every individual" if variant["all_episodes"] else "each generation's best"
        per_generation = variant["record_s_per_generation"]
        lines.append(
            f"| {name} | {variant['episodes']} | {variant['rrd_bytes']:,} | "
            f"{variant['bytes_per_episode']:,.0f} | {per_generation:.2f} | {evolution:.2f} | "
            f"{per_generation / evolution:.1%} |")
    best, every = result["variants"]
    marginal = (every["rrd_bytes"] - best["rrd_bytes"]) / max(
        every["episodes"] - best["episodes"], 1)
    result["bytes_per_added_episode"] = marginal
    lines += ["", f"Each episode added to run.rrd costs {marginal:,.0f} bytes "
              f"({marginal / result['episode_s'] / 1000:.0f} kB per simulated second at 30 Hz)."]
    video = result["video"]
    lines += ["", f"MP4 of individual {video['id']} ({video['episode_s']:g} s episode): "
              f"{video['frames']} frames at {video['fps']} fps, {video['size'][0]}x"
              f"{video['size'][1]}, rendered and encoded in {video['render_encode_s']:.2f} s "
              f"({video['frames'] / video['render_encode_s']:.0f} frames/s), "
              f"{video['mp4_bytes']:,} bytes"]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--run", type=Path, default=ROOT / "runs" / "bench-recording")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--size", type=frame_size, default=(640, 480))
    args = parser.parse_args()
    config = evolved_run(args.run, args.workers)
    variants = [record_variant(args.run, config, all_episodes, args.workers)
                for all_episodes in (False, True)]
    with RunStore.open(args.run) as store:
        gaps = evolution_seconds(store)
        video = film_best(store, config, args.fps, args.size, args.run / "best.mp4")
    RESULTS.mkdir(parents=True, exist_ok=True)
    result = {
        "command": "python benchmarks/bench_recording.py " + " ".join(sys.argv[1:]),
        "births": total_births(config),
        "generations": len(gaps) + 1,
        "episode_s": config.episode.seconds,
        "workers": args.workers,
        "evolution_s_per_generation": sum(gaps) / len(gaps),
        "variants": variants,
        "video": video,
    }
    text = markdown(result)
    (RESULTS / "recording.json").write_text(json.dumps(result, indent=2) + "\n")
    (RESULTS / "recording.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
