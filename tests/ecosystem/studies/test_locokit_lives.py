"""Independent LocoKit jobs on worker processes: results in order, whatever the workers, and
progress counted step by step."""

from __future__ import annotations

from ecosystem.runs.executors import make_executor
from ecosystem.studies.locokit.experiments import optimize_leg_job
from ecosystem.studies.locokit.legs import DEFAULT_LEG_LIMITS, LegSpsaSettings
from ecosystem.studies.locokit.lives import Job, run_jobs

SETTINGS = LegSpsaSettings(iterations=2)


def leg_jobs() -> list[Job]:
    return [
        Job(function=optimize_leg_job,
            kwargs={"seed": seed, "settings": SETTINGS, "limits": DEFAULT_LEG_LIMITS},
            steps=SETTINGS.iterations)
        for seed in (3, 4)
    ]


def test_jobs_give_the_same_results_in_order_on_one_process_or_two_workers() -> None:
    reports: list[tuple[int, int]] = []
    here = run_jobs(leg_jobs(), progress=lambda done, total: reports.append((done, total)))
    with make_executor(workers=2) as executor:
        pooled: list[tuple[int, int]] = []
        spread = run_jobs(leg_jobs(), executor=executor,
                          progress=lambda done, total: pooled.append((done, total)))
    assert [r.curve for r in here] == [r.curve for r in spread]
    assert [r.best for r in here] == [r.best for r in spread]
    assert len({r.curve for r in here}) == 2  # two seeds, two different runs
    for steps in (reports, pooled):
        assert steps[0] == (0, 4) and steps[-1] == (4, 4)
        done = [d for d, _ in steps]
        assert done == sorted(done) and len(done) == 5  # every step reported, once
