"""A life stopped in the middle of its infancy, as the run store keeps it.

A population run lets an individual live in parts (:func:`ecosystem.life.individual.live` with
``pause_at``): every ``execution.infancy_checkpoint_every`` evaluations the life stops at a
checkpoint, the run's main process stores it (:meth:`ecosystem.experiment.store.RunStore.
save_checkpoint`) and lets the life go on from it. A run killed in the middle of an infancy
therefore resumes from the individual's last checkpoint, and ends exactly as a run that was never
killed (the learner's state, random state included, the curve, the best so far and its episode
are all in the checkpoint).
"""

from __future__ import annotations

import pickle
import time
from dataclasses import dataclass

from ecosystem.experiment.run_rows import CheckpointRow
from ecosystem.experiment.store_error import StoreError
from ecosystem.life.learning import InfancyCheckpoint


@dataclass(frozen=True, kw_only=True)
class LifeCheckpoint:
    """Individual ``individual_id`` (genotype ``body_json``/``brain_json`` as born) paused in its
    infancy; ``wall_s`` is the wall time its life took so far, in seconds."""

    individual_id: int
    body_json: str
    brain_json: str
    infancy: InfancyCheckpoint
    wall_s: float

    @property
    def evaluations(self) -> int:
        return self.infancy.evaluations


def checkpoint_row(checkpoint: LifeCheckpoint) -> CheckpointRow:
    """The store's row of ``checkpoint``."""
    return CheckpointRow(
        individual_id=checkpoint.individual_id,
        evaluations=checkpoint.evaluations,
        saved_at=time.time(),
        state=pickle.dumps(checkpoint, protocol=pickle.HIGHEST_PROTOCOL),
    )


def checkpoint_from_row(row: CheckpointRow, source: str) -> LifeCheckpoint:
    """The checkpoint a row holds; StoreError naming ``source`` and the individual if it is not
    one (damaged, or written by other code)."""
    try:
        checkpoint = pickle.loads(row.state)
    except Exception as error:  # any unpickling failure means the row is unusable
        raise StoreError(
            f"{source}: the infancy checkpoint of individual {row.individual_id} is damaged "
            f"({type(error).__name__}: {error})"
        ) from None
    if not isinstance(checkpoint, LifeCheckpoint) or (
        checkpoint.individual_id != row.individual_id
    ):
        raise StoreError(
            f"{source}: the infancy checkpoint of individual {row.individual_id} is not one"
        )
    return checkpoint


__all__ = ["LifeCheckpoint", "checkpoint_from_row", "checkpoint_row"]
