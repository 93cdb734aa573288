"""The ``ca`` brain on the hexapod: registry, genomes, joint targets of the basis behaviours."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import BrainError, brain_options, make_brain
from brains.base import GenomeVariation, Sensors
from brains.ca import CaBrain
from genome.table import TableGenome


@pytest.fixture(scope="module")
def plan():
    return reference_plan("hexapod")


def _sensors(t: float) -> Sensors:
    return Sensors(time_s=t, joint_angles_rad=np.zeros(12), joint_velocities_rad_s=np.zeros(12))


def test_ca_is_made_for_the_hexapod_only(plan):
    brain = make_brain("ca", plan, discretization="4-zone")
    assert isinstance(brain, CaBrain) and brain.n_parameters == 384
    assert "automaton_period_s" in brain_options("ca")
    with pytest.raises(BrainError, match="hexapod"):
        make_brain("ca", reference_plan("gecko"))
    with pytest.raises(BrainError, match="unknown discretization"):
        make_brain("ca", plan, discretization="9-zone")


def test_genomes_round_trip_through_candidates(plan):
    brain = make_brain("ca", plan)
    rng = np.random.default_rng(0)
    genome = brain.random_genome(rng)
    candidate = brain.born_candidate(genome)
    assert brain.learned_genome(candidate) == genome
    variation = GenomeVariation(crossover_probability=1.0, mutation_rate=0.0, mutation_sigma=0.0)
    child = brain.child_genome(genome, brain.random_genome(rng), rng, rng, variation)
    assert isinstance(child, TableGenome) and child.layout == "binary"
    other = TableGenome.from_array("4-zone", 4, np.zeros(384, dtype=int))
    with pytest.raises(BrainError, match="layout '4-zone'"):
        brain.born_candidate(other)


def test_always_advance_steps_the_legs_through_their_zones(plan):
    brain = make_brain("ca", plan, automaton_period_s=0.5)
    controller = brain.controller(np.ones(135, dtype=int))
    dt = 1.0 / 60.0
    targets = [controller.control(dt, _sensors(i * dt)) for i in range(int(1.5 / dt))]
    disc = brain.disc
    assert [disc.format_states(s) for s in controller.history] == ["CBBCCB", "ACCAAC", "BAABBA"]
    final = targets[-1].reshape(6, 2)  # in zone B/A: FL at B (lowered, front), FR at A (raised)
    assert np.allclose(final[0], [disc.swing_rad[1], disc.lift_rad[1]])
    assert np.allclose(final[1], [disc.swing_rad[0], disc.lift_rad[0]])


def test_a_raising_move_lifts_before_it_swings(plan):
    brain = make_brain("ca", plan)
    disc = brain.disc
    c, a = disc.parse_states("CCCCCC"), disc.parse_states("AAAAAA")
    move = brain.move_controller(c, a)
    early = move.control(0.05, _sensors(0.0)).reshape(6, 2)
    assert np.allclose(early[:, 0], disc.swing_rad[2])
    assert np.allclose(early[:, 1], disc.lift_rad[0])
    late = brain.move_controller(c, a)
    late.time_s = 0.45
    assert np.allclose(late.control(0.05, _sensors(0.45)).reshape(6, 2)[:, 0], disc.swing_rad[0])


def _targets_as_first_written(brain: CaBrain, previous: np.ndarray, states: np.ndarray,
                              phase: float) -> np.ndarray:
    """The joint targets as the controller first computed them, afresh at every control step."""
    disc = brain.disc
    swing, lift = np.asarray(disc.swing_rad), np.asarray(disc.lift_rad)
    s0, s1, l0, l1 = swing[previous], swing[states], lift[previous], lift[states]
    early = phase < brain.move_phase_fraction
    swing_target = np.where(early & (l1 > l0), s0, s1)
    lift_target = np.where(early & (l1 < l0), l0, l1)
    return np.stack([swing_target, lift_target], axis=-1).reshape(-1)


@pytest.mark.parametrize("name", ["binary", "3-zone", "4-zone"])
def test_targets_match_the_per_step_computation_bit_for_bit(plan, name):
    brain = make_brain("ca", plan, discretization=name, automaton_period_s=0.3)
    controller = brain.controller(brain.initial_parameters(np.random.default_rng(5)))
    dt = 1.0 / 240.0
    for i in range(int(6.0 / dt)):  # an episode of 20 automaton steps
        step = int(controller.time_s / brain.automaton_period_s + 1e-9)
        phase = controller.time_s / brain.automaton_period_s - step
        targets = controller.control(dt, _sensors(i * dt))
        previous = controller.history[max(step - 1, 0)]
        expected = _targets_as_first_written(brain, previous, controller.history[step], phase)
        assert targets.tobytes() == expected.tobytes() and targets.dtype == expected.dtype
    assert len({brain.disc.format_states(s) for s in controller.history}) > 2  # the legs moved


def test_targets_are_computed_once_per_automaton_step(plan, monkeypatch):
    import brains.ca

    calls: list[int] = []
    original = brains.ca.move_targets

    def counted(*args: object) -> brains.ca.MoveTargets:
        calls.append(1)
        return original(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(brains.ca, "move_targets", counted)
    brain = make_brain("ca", plan, automaton_period_s=0.5)
    controller = brain.controller(np.ones(135, dtype=int))
    dt = 1.0 / 60.0
    targets = [controller.control(dt, _sensors(i * dt)) for i in range(int(1.5 / dt))]
    assert len(calls) == 3 == len(controller.history)
    with pytest.raises(ValueError, match="read-only"):
        targets[0][0] = 1.0  # shared between control steps, so nobody may change them
    move = brain.move_controller(brain.initial, controller.history[1])
    for i in range(30):
        move.control(dt, _sensors(i * dt))
    assert len(calls) == 4
