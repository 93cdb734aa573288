"""The arena: a population living in one PyBullet world, born, learning, mating and dying there.

:class:`Arena` runs one arena experiment (:mod:`ecosystem.experiment.arena_config`) in one
:class:`~ecosystem.sim.arena.ArenaWorld`. Every control step all robots act; at every check tick
(10 Hz of simulated time) the arena

1. removes the robots the world flagged (flung, NaN, exploding, tipped: they die with that cause);
2. ends the windows that are over: an infant's window fitness goes to its learner and the next
   candidate starts; after its last infancy window it becomes an adult running its best candidate
   (``mature`` event); an adult's window enters its fitness (:mod:`ecosystem.life.arena.resident`);
3. lets the population scheme act (:mod:`~ecosystem.life.arena.central` or
   :mod:`~ecosystem.life.arena.autonomous`): births, matings, deaths, reseeding;
4. takes the census once per simulated second, hands link poses to the observer at its rate, and
   stores a checkpoint every ``arena.checkpoint_interval_s``.

**Randomness.** Every draw comes from a stream of the root seed and the individual's id: its
conception (parents' tournament, variation, fresh brain values: the breeder's streams of
generation 0 and slot ``id``, :func:`ecosystem.life.individual.rng_for`), its learner and its
placement (:class:`~ecosystem.life.arena.streams.ArenaStream`). The same seed gives the same arena
run.

**Genotypes.** A conception carries its genotype as a value and the one development of its body
(:class:`~ecosystem.life.individual.Conception`); every resident holds its genotype and, once it
has matured, its learned brain genome (what a child inherits of them:
:func:`~ecosystem.life.inheritance.passed_on`), and the arena hands parents to the breeder as
:class:`~ecosystem.life.inheritance.Parent` values. JSON text appears only in the stored rows.

**Checkpoints and resume.** A checkpoint is the pickled :class:`ArenaState` with the world's
snapshot (:meth:`~ecosystem.sim.arena.ArenaWorld.snapshot`). The running arena continues from
the very checkpoint it stored (it unpickles it and rebuilds its world from it), exactly as a
resumed process does, so a run killed at any moment and resumed from its last checkpoint goes on
bit-identically to one never interrupted; the events it replays are already stored and skipped.

**Storage and observation.** Every event is stored as it happens with the individual rows it
changes (:class:`~ecosystem.experiment.arena_store.ArenaStore`) and handed to the observer
(:class:`ArenaObserver`, the hook that the Rerun recording implements in ``ecosystem.runs``).
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from brains.base import Controller
from ecosystem.experiment.arena_config import ArenaConfig
from ecosystem.experiment.arena_rows import ArenaEvent, ArenaIndividual, CensusRow
from ecosystem.experiment.arena_store import ArenaStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.life.arena.autonomous import AutonomousReproduction
from ecosystem.life.arena.birth_placement import Placement, place
from ecosystem.life.arena.central import CentralSelection
from ecosystem.life.arena.resident import ADULT, Resident, window_speed_cm_s
from ecosystem.life.arena.streams import ArenaStream
from ecosystem.life.individual import Conception, EmbodimentError, describe, embody
from ecosystem.life.inheritance import Parent, passed_on
from ecosystem.life.learner_setup import make_infancy_learner
from ecosystem.life.reproduction import Breeder
from ecosystem.life.windows import WindowLearning
from ecosystem.sim.arena import ArenaSettings, ArenaSnapshot, ArenaWorld
from ecosystem.sim.episode import CHECK_HZ, EpisodeSettings
from genome.errors import TolError

CENSUS_INTERVAL_S = 1.0
"""Simulated time between two census rows (s)."""


class ArenaObserver(Protocol):
    """What the arena tells a recording as it runs (all times simulated seconds)."""

    pose_interval_ticks: int
    """Check ticks between two :meth:`poses` calls (0: never)."""

    def event(self, event: ArenaEvent, residents: dict[int, Resident]) -> None: ...

    def poses(self, time_s: float, poses: dict[int, np.ndarray],
              residents: dict[int, Resident]) -> None:
        """``poses[id]``: (L, 7) link frames (position, quaternion xyzw) of robot ``id``."""
        ...

    def census(self, row: CensusRow) -> None: ...


@dataclass(kw_only=True)
class ArenaState:
    """Everything of an arena run but its PyBullet world (picklable; a checkpoint)."""

    config: ArenaConfig
    residents: dict[int, Resident] = field(default_factory=dict)
    scheme: CentralSelection | AutonomousReproduction | None = None
    next_id: int = 0
    next_seq: int = 0
    births: int = 0
    deaths: int = 0
    next_census_s: float = 0.0
    next_checkpoint_s: float = 0.0
    world: ArenaSnapshot | None = None


class Arena:
    """One arena run (see the module doc). Start with :meth:`new` or :meth:`resume`, then
    :meth:`run`."""

    def __init__(self, state: ArenaState, world: ArenaWorld, store: ArenaStore | None,
                 observer: ArenaObserver | None):
        self.state = state
        self.world = world
        self.store = store
        self.observer = observer
        self._breeder = Breeder(config=state.config.breeding_config())

    # ------------------------------------------------------------------ starting

    @classmethod
    def new(cls, config: ArenaConfig, *, store: ArenaStore | None = None,
            observer: ArenaObserver | None = None) -> Arena:
        """A fresh arena with its initial population (stored as births at t = 0)."""
        state = ArenaState(config=config)
        state.scheme = (CentralSelection.start(config.central.insertion_interval_s)
                        if config.arena.scheme == "central" else AutonomousReproduction())
        arena = cls(state, ArenaWorld(arena_settings(config)), store, observer)
        arena._spawn_initial()
        arena._checkpoint()
        return arena

    @classmethod
    def resume(cls, store: ArenaStore, *, observer: ArenaObserver | None = None,
               config: ArenaConfig | None = None) -> Arena:
        """The arena of ``store`` from its last checkpoint (``config``: the stored one with
        other runtime sections, e.g. recording)."""
        checkpoint = store.latest_checkpoint()
        if checkpoint is None:
            if config is None:
                raise TolError(f"{store.directory}: no checkpoint to resume from")
            return cls.new(config, store=store, observer=observer)
        time_s, _, blob = checkpoint
        try:
            state: ArenaState = pickle.loads(blob)
        except Exception as error:  # a damaged blob can fail in any unpickling step
            raise StoreError(
                f"{store.directory}: the checkpoint at {time_s:g} s cannot be read ({error})"
            ) from None
        if config is not None:
            state.config = config
        world = ArenaWorld(arena_settings(state.config))
        assert state.world is not None
        world.restore(state.world)
        state.world = None
        return cls(state, world, store, observer)

    def _spawn_initial(self) -> None:
        a = self.config.arena
        radius = (self.config.central.placement_radius_m if a.scheme == "central"
                  else 0.5 * a.size_m * math.sqrt(2.0))
        while len(self.residents) < a.initial_population:
            placement = self.free_placement(self.next_id, (0.0, 0.0), radius)
            if placement is None:
                raise TolError(
                    f"arena.initial_population: no room for {a.initial_population} robots "
                    f"(arena.size_m {a.size_m}, arena.spawn_clearance_m {a.spawn_clearance_m})"
                )
            self.give_birth(self.conceive_random(self.new_id()), placement, "initial")

    # ------------------------------------------------------------------ running

    @property
    def config(self) -> ArenaConfig:
        return self.state.config

    @property
    def time_s(self) -> float:
        return self.world.time_s

    @property
    def residents(self) -> dict[int, Resident]:
        return self.state.residents

    @property
    def births(self) -> int:
        return self.state.births

    @property
    def next_id(self) -> int:
        return self.state.next_id

    @property
    def finished(self) -> bool:
        scheme = self.state.scheme
        assert scheme is not None
        return scheme.finished(self) or not self.residents

    def run(self, *, until_s: float | None = None) -> None:
        """Run until the scheme's end (or ``until_s`` of simulated time, or extinction)."""
        per_check = self.world.settings.episode.controls_per_check
        while not self.finished and (until_s is None or self.time_s < until_s - 1e-9):
            for key, reason in self.world.step():
                self.kill(key, reason)
            if self.world.step_index % per_check == 0:
                self._tick()
        if self.finished:
            self._finish()

    def _tick(self) -> None:
        for resident in self.residents.values():
            self._advance_windows(resident)
        scheme = self.state.scheme
        assert scheme is not None
        scheme.tick(self)
        if self.time_s >= self.state.next_census_s - 1e-9:
            self._census()
        observer = self.observer
        tick = self.world.step_index // self.world.settings.episode.controls_per_check
        if observer is not None and observer.pose_interval_ticks and (
            tick % observer.pose_interval_ticks == 0
        ):
            observer.poses(self.time_s, {k: self.world.link_poses(k) for k in self.residents},
                           self.residents)
        if self.time_s >= self.state.next_checkpoint_s - 1e-9:
            self._checkpoint()

    # ------------------------------------------------------------------ windows

    def _advance_windows(self, resident: Resident) -> None:
        robot = self.world.robots[resident.id]
        if not robot.settled:
            return
        elapsed = self.time_s - resident.window_start_s
        if resident.in_window and elapsed >= self.config.arena.window_s - 1e-9:
            self._end_window(resident)
        if not resident.in_window:
            self._start_window(resident)

    def _start_window(self, resident: Resident) -> None:
        if resident.phase != ADULT and resident.learning is not None:
            candidate = resident.learning.next_candidate()
            self.world.set_controller(resident.id, resident.brain.controller_for(candidate))
        elif self.world.robots[resident.id].controller is None:
            self.world.set_controller(resident.id, self._adult_controller(resident))
        resident.window_start_s = self.time_s
        x, y, _ = self.world.robots[resident.id].position_m
        resident.window_start_xy = (x, y)

    def _end_window(self, resident: Resident) -> None:
        x, y, _ = self.world.robots[resident.id].position_m
        speed = window_speed_cm_s(resident.window_start_xy, (x, y),
                                  self.time_s - resident.window_start_s)
        resident.window_start_s = math.nan
        if resident.phase == ADULT:
            resident.adult_windows.append(speed)
            return
        learning = resident.learning
        assert learning is not None
        learning.observe(speed)
        if learning.done:
            self._mature(resident)

    def _mature(self, resident: Resident) -> None:
        learning = resident.learning
        assert learning is not None
        resident.phase = ADULT
        resident.infancy_fitness = float(learning.best_fitness)
        learned = resident.brain.learned_genome(learning.best_parameters)
        resident.learned = learned
        self.world.set_controller(resident.id, self._adult_controller(resident))
        self.emit("mature", resident.id, (), infancy_fitness=resident.infancy_fitness)

    def _adult_controller(self, resident: Resident) -> Controller:
        best = resident.learning.best_parameters if resident.learning is not None else None
        return resident.brain.controller_for(resident.born_candidate if best is None else best)

    # ------------------------------------------------------------------ births and deaths

    def new_id(self) -> int:
        self.state.next_id += 1
        return self.state.next_id - 1

    def rng(self, individual_id: int, stream: ArenaStream) -> np.random.Generator:
        sequence = np.random.SeedSequence(self.config.experiment.seed,
                                          spawn_key=(individual_id, int(stream)))
        return np.random.default_rng(sequence)

    def positions_xy(self, ids: Sequence[int]) -> np.ndarray:
        return self.world.positions_xy(ids)

    def free_placement(self, individual_id: int, centre_xy: tuple[float, float],
                       radius_m: float) -> Placement | None:
        return place(
            self.rng(individual_id, ArenaStream.PLACEMENT), centre_xy=centre_xy, radius_m=radius_m,
            occupied_xy=self.world.positions_xy(list(self.residents)),
            clearance_m=self.config.arena.spawn_clearance_m,
            half_size_m=0.5 * self.config.arena.size_m,
        )

    def conceive_random(self, individual_id: int) -> Conception:
        """A founder: a random body (or ``arena.founder_body``) with a random brain."""
        if self.config.arena.founder_body:
            from bodies.library import reference_genome

            return self._breeder.conceive_with_body(
                reference_genome(self.config.arena.founder_body), individual_id=individual_id,
                generation=0, slot=individual_id,
            )
        return self._breeder.conceive_random(individual_id=individual_id, generation=0,
                                             slot=individual_id)

    def conceive_by_tournament(self, pool: Sequence[Resident], individual_id: int) -> Conception:
        parents = [self._parent(r) for r in sorted(pool, key=lambda r: r.id)]
        return self._breeder.conceive_child(parents, individual_id=individual_id, generation=0,
                                            slot=individual_id)

    def conceive_from(self, a: Resident, b: Resident, individual_id: int) -> Conception:
        return self._breeder.conceive_pair(self._parent(a), self._parent(b),
                                           individual_id=individual_id, generation=0,
                                           slot=individual_id)

    def _parent(self, resident: Resident) -> Parent:
        genotype = passed_on(resident.genotype, resident.learned,
                             self.config.experiment.inheritance)
        return Parent(id=resident.id, genotype=genotype, fitness=resident.fitness)

    def give_birth(self, conception: Conception, placement: Placement,
                   origin: str) -> Resident | str:
        try:
            resident = self._embody(conception, origin)
        except EmbodimentError as error:
            self.emit("miscarriage", conception.id, conception.parents, reason=str(error),
                      body_genome=conception.genotype_json[0])
            return str(error)
        self.world.add(resident.id, resident.plan, x_m=placement.x_m, y_m=placement.y_m,
                       yaw_rad=placement.yaw_rad)
        self.residents[resident.id] = resident
        if origin != "initial":
            self.state.births += 1
        self.emit("birth", resident.id, resident.parents, origin=origin,
                  x_m=placement.x_m, y_m=placement.y_m, yaw_rad=placement.yaw_rad,
                  population=len(self.residents),
                  population_fitness=[r.fitness for r in self.residents.values() if r.measured])
        return resident

    def _embody(self, conception: Conception, origin: str) -> Resident:
        body = embody(conception.genotype, conception.development)
        if not body.plan.active_joints:
            raise EmbodimentError("brain: the body has no active joint")
        born = body.born_parameters()
        resident = Resident(
            id=conception.id, parents=conception.parents, origin=origin, born_s=self.time_s,
            genotype=conception.genotype, plan=body.plan,
            brain=body.brain, born_candidate=born, descriptors=describe(body.plan),
        )
        if self.config.experiment.inheritance == "darwinian":
            resident.phase = ADULT
            return resident
        try:
            setup = make_infancy_learner(
                self.config.infancy.learner, body.brain,
                rng=self.rng(conception.id, ArenaStream.LEARNER),
                start_rng=self.rng(conception.id, ArenaStream.LEARNER_START), x0=born,
                options=dict(self.config.infancy.options),
                evaluations=self.config.infancy.evaluations,
            )
        except TolError as error:
            raise EmbodimentError(f"learner: {error}") from error
        resident.brain = setup.brain
        resident.born_candidate = setup.initial if setup.initial is not None else born
        resident.learning = WindowLearning(learner=setup.learner,
                                           budget=self.config.infancy.evaluations,
                                           initial=setup.initial)
        return resident

    def kill(self, resident_id: int, cause: str) -> None:
        resident = self.residents.pop(resident_id)
        self.world.remove(resident_id)
        self.state.deaths += 1
        detail = {"cause": cause, "age_s": resident.age_s(self.time_s), "fitness": resident.fitness}
        self._log("death", resident_id, (), detail,
                  (resident.record(died_s=self.time_s, cause=cause),))

    # ------------------------------------------------------------------ events and storage

    def emit(self, kind: str, subject: int | None, others: tuple[int, ...] = (),
             **detail: Any) -> None:
        """Log an event with the row of its living subject (if any)."""
        living = self.residents.get(subject) if subject is not None else None
        self._log(kind, subject, others, detail, (living.record(),) if living else ())

    def _log(self, kind: str, subject: int | None, others: tuple[int, ...],
             detail: dict[str, Any], rows: tuple[ArenaIndividual, ...]) -> None:
        """Number the event, store it with ``rows`` and hand it to the observer."""
        event = ArenaEvent(seq=self.state.next_seq, time_s=self.time_s, kind=kind,
                           subject=subject, others=tuple(others), detail=_plain(detail))
        self.state.next_seq += 1
        if self.store is not None:
            self.store.record(event, rows)
        if self.observer is not None:
            self.observer.event(event, self.residents)

    def _census(self) -> None:
        adults = [r.fitness for r in self.residents.values() if r.phase == ADULT and r.measured]
        row = CensusRow(
            time_s=round(self.time_s, 9), population=len(self.residents), adults=len(adults),
            births=self.state.births, deaths=self.state.deaths,
            median_fitness=float(np.median(adults)) if adults else math.nan,
            best_fitness=float(np.max(adults)) if adults else math.nan,
        )
        self.state.next_census_s += CENSUS_INTERVAL_S
        if self.store is not None:
            self.store.write_census(row)
        if self.observer is not None:
            self.observer.census(row)

    def _checkpoint(self) -> None:
        """Store the state, then continue from the stored bytes (see the module doc)."""
        self.state.next_checkpoint_s = self.time_s + self.config.arena.checkpoint_interval_s
        self.state.world = self.world.snapshot()
        blob = pickle.dumps(self.state, protocol=pickle.HIGHEST_PROTOCOL)
        if self.store is not None:
            self.store.save_checkpoint(self.time_s, self.state.next_seq, blob)
        self.state = pickle.loads(blob)
        assert self.state.world is not None
        self.world.restore(self.state.world)
        self.state.world = None

    def _finish(self) -> None:
        if self.store is None:
            return
        for resident in self.residents.values():
            self.store.write_individual(resident.record())
        self.store.set_meta("finished_s", repr(self.time_s))

    def close(self) -> None:
        self.world.close()


def arena_settings(config: ArenaConfig) -> ArenaSettings:
    """The simulator's arena settings for an arena config."""
    a = config.arena
    episode = EpisodeSettings(seconds=a.window_s, settle_s=a.settle_s, timestep_s=a.timestep_s,
                              steps_per_control=a.steps_per_control, sample_hz=CHECK_HZ)
    return ArenaSettings(size_m=a.size_m, tipped_s=a.tipped_s, episode=episode)


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.floating | float):
        return float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


__all__ = ["CENSUS_INTERVAL_S", "Arena", "ArenaObserver", "ArenaState", "arena_settings"]
