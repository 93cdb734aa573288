"""The allocator of a simulating process keeps what PyBullet frees: worlds after the first one
fault in almost no new pages."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from ecosystem.sim.allocator import runs_on_glibc

EPISODES_SCRIPT = """
import json, resource, sys
from bodies.library import reference_plan
from brains import make_brain
from ecosystem.sim.allocator import keep_freed_memory
from ecosystem.sim.episode import EpisodeSettings, run_episode

if sys.argv[1] == "kept" and not keep_freed_memory():
    sys.exit("the allocator refused the setting")
plan = reference_plan("gecko")
brain = make_brain("cpg", plan)
settings = EpisodeSettings(seconds=0.5, settle_s=0.1)
faults = []
for _ in range(6):
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    run_episode(plan, brain.controller(brain.initial_parameters()), settings)
    faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
print(json.dumps(faults))
"""


def page_faults_per_episode(mode: str) -> list[int]:
    """Minor page faults of each of six short gecko episodes in a fresh interpreter."""
    done = subprocess.run([sys.executable, "-c", EPISODES_SCRIPT, mode], capture_output=True,
                          text=True, timeout=300, check=True)
    return [int(n) for n in json.loads(done.stdout.strip().splitlines()[-1])]


@pytest.mark.skipif(not runs_on_glibc(), reason="the setting is glibc's")
def test_later_worlds_reuse_the_memory_of_earlier_ones() -> None:
    kept = page_faults_per_episode("kept")
    default = page_faults_per_episode("default")
    # glibc as it starts returns a world's big chunks to the kernel: every episode faults them in
    assert min(default[1:]) > 2_000
    # kept: the second world onwards finds its memory in the heap
    assert max(kept[1:]) < min(default[1:]) / 5
