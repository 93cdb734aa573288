"""The GA on the simulated hexapod (paper 002 sec. 5): the same run whatever the number of
workers its trials are spread over, progress after every trial, and ``--workers`` in the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bodies.library import reference_plan
from ecosystem.cli.main import main
from ecosystem.runs.executors import open_executor
from ecosystem.studies.hexapod.walking import (
    HexapodTrialSettings,
    WalkingGaProgress,
    WalkingGaResult,
    evolve_walking,
    walking_ga_trials,
)

SHORT = HexapodTrialSettings(steps=4, settle_s=0.2)
"""Trials of 4 automaton steps (2 s): enough for tables to travel different distances."""


def _essence(result: WalkingGaResult) -> tuple[object, ...]:
    return (result.best_distance_m, result.best_table.tolist(), result.best_per_generation,
            result.mean_per_generation, result.evaluations, result.simulated_s)


@pytest.fixture(scope="module")
def plan():
    return reference_plan("hexapod")


@pytest.fixture(scope="module")
def in_process(plan) -> tuple[WalkingGaResult, list[WalkingGaProgress]]:
    events: list[WalkingGaProgress] = []
    result = evolve_walking(plan, SHORT, 3, generations=3, population=6, keep=2,
                            progress=events.append)
    return result, events


def test_the_trials_on_two_workers_give_the_same_run(plan, in_process):
    events: list[WalkingGaProgress] = []
    with open_executor("local", workers=2) as executor:
        spread = evolve_walking(plan, SHORT, 3, generations=3, population=6, keep=2,
                                executor=executor, progress=events.append)
    assert _essence(spread) == _essence(in_process[0])
    assert [e.trials_done for e in events] == [e.trials_done for e in in_process[1]]
    assert events[-1].best_m == in_process[1][-1].best_m == spread.best_distance_m


def test_progress_counts_every_trial_and_the_best_so_far(in_process):
    result, events = in_process
    total = walking_ga_trials(3, 6, 2)
    assert total == result.evaluations == 6 + 2 * 4
    assert [e.trials_done for e in events] == list(range(1, total + 1))
    assert {e.trials_total for e in events} == {total}
    assert [e.generations_done for e in events] == [0] * 6 + [1] * 4 + [2] * 4
    bests = [e.best_m for e in events]
    assert bests == list(np.maximum.accumulate(bests)) and bests[-1] == result.best_distance_m
    assert len(set(bests)) > 1  # the tables differ in how far they walk


def test_learn_ga_on_two_workers_is_the_run_in_this_process(capsys, plan):
    options = ["--option", "population=2", "--option", "keep=2", "--option", "generations=1"]
    code = main(["learn", "hexapod", "--brain", "ca", "--learner", "ga", *options,
                 "--workers", "2", "--seed", "4", "--json"])
    report = json.loads(capsys.readouterr().out)
    alone = evolve_walking(plan, HexapodTrialSettings(), 4, generations=1, population=2, keep=2)
    assert code == 0 and report["best_table"] == alone.best_table.tolist()
    assert report["curve"] == alone.best_per_generation and report["evaluations"] == 2


def test_hexapod_ga_refuses_zero_workers(capsys):
    assert main(["hexapod", "ga", "--workers", "0"]) == 2
    assert "argument --workers: must be an integer in [1," in capsys.readouterr().err


class _Stopped(Exception):
    """Raised in place of the GA, once the command has said what it is about to run."""


def test_a_very_long_ga_is_announced_before_it_starts(capsys, monkeypatch):
    import ecosystem.studies.hexapod.walking as walking

    def not_run(*args: object, **kwargs: object) -> None:
        raise _Stopped

    monkeypatch.setattr(walking, "evolve_walking", not_run)
    with pytest.raises(_Stopped):
        main(["hexapod", "ga", "--generations", "5000", "--workers", "1"])
    trials = walking_ga_trials(5000, 50, 15)
    assert f"tol hexapod ga: note: a large request, {trials:,} episodes" in capsys.readouterr().err
