"""Hopf CPG (paper 000 eqs. 1-3): phase locking to the set shifts, modes, eqs. vs. ODE solver."""

from __future__ import annotations

import math

import numpy as np
import pytest
from brain_bodies import gecko_like, snake_like
from scipy.integrate import solve_ivp

from brains import make_brain
from brains.base import BrainError, Sensors
from brains.hopf import HopfController, HopfSpec

DT = 1.0 / 60.0


def _hopf(plan=None, **options) -> HopfSpec:  # type: ignore[no-untyped-def]
    spec = make_brain("hopf", plan or snake_like(8), **options)
    assert isinstance(spec, HopfSpec)
    return spec


def _step(controller: HopfController, seconds: float, n: int) -> np.ndarray:
    sensors = Sensors(time_s=0.0, joint_angles_rad=np.zeros(n), joint_velocities_rad_s=np.zeros(n))
    return np.array([controller.control(DT, sensors) for _ in range(round(seconds / DT))])


def _wrapped(angle: np.ndarray) -> np.ndarray:
    return np.remainder(angle + math.pi, 2 * math.pi) - math.pi


@pytest.mark.parametrize("mode", ["oscillate", "rotate"])
def test_phase_differences_converge_to_the_set_shifts(mode: str) -> None:
    """LocoKit set-up: 8 oscillators plus the clock at 0.7 Hz, all started in phase."""
    spec = _hopf(omega_hz=0.7, mode=mode)
    shifts = np.random.default_rng(0).uniform(-math.pi * 0.95, math.pi * 0.95, 8)
    controller = spec.controller(shifts)
    early = _wrapped(controller.phases()[1:] - controller.phases()[0] - shifts)
    _step(controller, 2.0, 8)
    after_2s = np.abs(_wrapped(controller.phases()[1:] - controller.phases()[0] - shifts)).max()
    _step(controller, 8.0, 8)
    locked = _wrapped(controller.phases()[1:] - controller.phases()[0] - shifts)
    assert np.abs(early).max() > 1.0  # they really started out of their shifts
    assert after_2s < 0.01  # tan(psi/2) decays as exp(-coupling_weight * t)
    assert np.abs(locked).max() < 1e-6


def test_polar_integration_solves_equations_1_to_3() -> None:
    """The controller's states agree with eqs. 1-3 in Cartesian form, solved by scipy."""
    spec = _hopf(snake_like(4), initial_radius=0.4, feedback_weight=1.5, gamma=2.0)
    shifts = np.array([0.5, -1.0, 2.0, 3.0])
    controller = spec.controller(shifts)
    weights, phi = spec.coupling(shifts)
    omega = 2 * math.pi * spec.omega_hz
    start = np.concatenate([controller.x, controller.y])

    def equations(_t: float, state: np.ndarray) -> np.ndarray:
        x, y = np.split(state, 2)
        r = np.sqrt(x * x + y * y)
        cross = x[:, None] * y[None, :] - x[None, :] * y[:, None]
        dot = x[:, None] * x[None, :] + y[:, None] * y[None, :]
        bracket = cross * np.cos(phi) - dot * np.sin(phi)
        omega_bar = omega + (weights / r[:, None] * bracket).sum(axis=1)
        growth = spec.gamma * (1.0 - r * r)  # mu = 1
        return np.concatenate([growth * x - omega_bar * y, growth * y + omega_bar * x])

    reference = solve_ivp(equations, (0.0, 3.0), start, rtol=1e-10, atol=1e-12).y[:, -1]
    _step(controller, 3.0, 4)
    np.testing.assert_allclose(np.concatenate([controller.x, controller.y]), reference, atol=2e-5)
    assert controller.radius == pytest.approx(np.ones(5), abs=1e-3)


@pytest.mark.parametrize("initial_phase", ["clock", "locked"])
def test_closed_form_star_matches_rk4(initial_phase: str) -> None:
    shifts = np.random.default_rng(3).uniform(-3.0, 3.0, 8)
    exact = _hopf(initial_phase=initial_phase).controller(shifts)
    general = _hopf(initial_phase=initial_phase, integrator="rk4").controller(shifts)
    a, b = _step(exact, 6.0, 8), _step(general, 6.0, 8)
    np.testing.assert_allclose(a, b, atol=1e-6)
    np.testing.assert_allclose(exact.theta, general.theta, atol=1e-6)


def test_oscillate_mode_amplitude_and_rest() -> None:
    spec = _hopf(mode="oscillate", amplitude_rad=0.4)
    targets = _step(spec.controller(spec.initial_parameters()), 5.0, 8)
    assert np.abs(targets[0]).max() < 0.05  # starts at the rest pose
    assert targets.max() == pytest.approx(0.4, abs=1e-3)
    assert targets.min() == pytest.approx(-0.4, abs=1e-3)
    still = _hopf(mode="oscillate", amplitude_rad=0.0)
    assert np.all(_step(still.controller(still.initial_parameters()), 3.0, 8) == 0.0)


def test_learned_zero_amplitudes_give_zero_targets() -> None:
    spec = _hopf(learn_amplitudes=True, learn_frequency=True)
    vector = spec.initial_parameters(np.random.default_rng(1))
    assert spec.parameter_names()[:2] == ("0/phase", "0.0/phase")
    assert spec.parameter_names()[8] == "0/amplitude"
    assert spec.parameter_names()[-1] == "omega_hz"
    vector[8:16] = 0.0
    assert np.all(_step(spec.controller(vector), 2.0, 8) == 0.0)


def test_rotate_mode_turns_continuously_at_omega() -> None:
    spec = _hopf(mode="rotate", omega_hz=0.7)
    targets = _step(spec.controller(np.zeros(8)), 10.0, 8)
    assert np.abs(targets[0]).max() < 0.1
    steps = np.diff(targets, axis=0)
    assert np.abs(steps).max() < 0.1  # unwrapped: no 2*pi jumps
    rate = (targets[-1] - targets[-61]) / 1.0
    np.testing.assert_allclose(rate, -2 * math.pi * 0.7, rtol=1e-6)  # direction 1: decreasing
    reverse = _hopf(mode="rotate", direction=-1.0)
    assert _step(reverse.controller(np.zeros(8)), 1.0, 8)[-1, 0] > 0


def test_rotation_angle_is_atan2_of_the_state() -> None:
    spec = _hopf(mode="rotate")
    controller = spec.controller(np.linspace(-2, 2, 8))
    targets = _step(controller, 4.3, 8)
    expected = np.arctan2(controller.x[1:], controller.y[1:])
    np.testing.assert_allclose(_wrapped(targets[-1] - expected), 0.0, atol=1e-9)


def test_circular_setpoint_is_the_equivalent_nearest_the_measured_angle() -> None:
    unwrapped = _hopf(mode="rotate").controller(np.linspace(-2, 2, 8))
    circular = _hopf(mode="rotate", setpoint="circular").controller(np.linspace(-2, 2, 8))
    # a crank one and a half turns behind its setpoint, one slightly ahead, the rest on time
    angles = np.zeros(8)
    for _ in range(50):
        expected = unwrapped.control(DT, Sensors(time_s=0.0, joint_angles_rad=angles,
                                                 joint_velocities_rad_s=np.zeros(8)))
        angles = expected.copy()
        angles[0] += 3 * math.pi - 0.2
        angles[1] -= 0.1
        targets = circular.control(DT, Sensors(time_s=0.0, joint_angles_rad=angles,
                                               joint_velocities_rad_s=np.zeros(8)))
        assert np.all(np.abs(targets - angles) <= math.pi)
        np.testing.assert_allclose(_wrapped(targets - expected), 0.0, atol=1e-9)
    # the lagging crank is sent to the setpoint's nearest equivalent, not three turns on
    assert targets[0] - angles[0] == pytest.approx(0.2 - math.pi, abs=1e-9)
    assert targets[1] - angles[1] == pytest.approx(0.1, abs=1e-9)


def test_retune_changes_shifts_without_resetting_state() -> None:
    spec = _hopf()
    controller = spec.controller(np.zeros(8))
    _step(controller, 2.0, 8)
    before = controller.theta.copy()
    new_shifts = np.full(8, 1.0)
    controller.retune(new_shifts)
    np.testing.assert_array_equal(controller.theta, before)
    _step(controller, 8.0, 8)
    locked = _wrapped(controller.phases()[1:] - controller.phases()[0] - new_shifts)
    assert np.abs(locked).max() < 1e-5


def test_locked_start_begins_at_the_shifts() -> None:
    spec = _hopf(initial_phase="locked")
    shifts = np.linspace(-1, 1, 8)
    controller = spec.controller(shifts)
    np.testing.assert_allclose(controller.phases()[1:] - controller.phases()[0], shifts)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"mode": "spin"}, "mode"),
        ({"mode": "rotate", "learn_amplitudes": True}, "learn_amplitudes"),
        ({"omega_hz": 50.0}, "omega_hz"),
        ({"initial_phase": "late"}, "initial_phase"),
        ({"mode": "rotate", "setpoint": "modular"}, "setpoint"),
    ],
)
def test_bad_options_are_brain_errors(options: dict[str, object], message: str) -> None:
    with pytest.raises(BrainError, match=message):
        make_brain("hopf", gecko_like(), **options)
