"""Rerun blueprints: the layout every recording of the project opens in.

One place builds them, from a few parts that new recordings compose:

* :func:`episode_views`: one episode under an entity prefix ``P`` (the layout of
  :mod:`ecosystem.runs.recorder`): the 3D body view (``P/world``), a plot per joint of its angle and
  target (``P/joints/<joint>``), and the fitness terms, the genome and the learning curve as tabs;
* :func:`episode_blueprint`: a file holding one episode (``tol simulate``, ``tol replay``);
* :func:`run_blueprint`: a run recording (``RUN/run.rrd``): the episodes of chosen individuals
  as tabs, the population of recorded bodies laid out by generation and slot, the population
  statistics, the lineage graph and the run summary;
* :func:`arena_blueprint`: an arena run (3D arena, population, fitness, events, family graph);
* :func:`life_blueprint`: a life on one clock (LocoKit): the episode views with the reward and
  the phase shifts per window;
* :func:`learning_blueprint`: a learning run (``tol learn``): the best episode and the learning
  curve.

A new recording (another robot, another study) calls :func:`episode_views` for each episode it
logs in the recorder's layout, adds its own views (:func:`series_view` for a scalar subtree) and
wraps them with :func:`blueprint`; :meth:`ecosystem.runs.recorder.RerunRecorder.send_blueprint`
writes the result into the file, where the viewer opens it as the default layout.
"""

from __future__ import annotations

from collections.abc import Sequence

import rerun as rr
import rerun.blueprint as rrb

EPISODE_TIMELINE = "sim_time"
"""The timeline episodes play on (seconds since the episode's start)."""
GENERATION_TIMELINE = "generation"
"""The timeline of a run's population statistics (one step per generation)."""


def _part(name: str) -> str:
    return str(rr.escape_entity_path_part(name))


def joint_plots(prefix: str, joint_names: Sequence[str]) -> rrb.Grid:
    """One plot per joint: its angle and its target (rad) over ``sim_time``."""
    views = [
        rrb.TimeSeriesView(name=f"{name} (rad)", origin=f"{prefix}/joints/{_part(name)}")
        for name in joint_names
    ]
    if not views:
        views = [rrb.TimeSeriesView(name="joints (rad)", origin=f"{prefix}/joints")]
    return rrb.Grid(*views, name="joint angle and target (rad)")


def episode_views(
    prefix: str, joint_names: Sequence[str], *, name: str = "body", extra: Sequence[rrb.View] = ()
) -> rrb.Horizontal:
    """The views of one episode under ``prefix``: 3D body on the left, joint plots and the
    fitness terms, genome and learning curve (tabs) on the right; ``extra`` views join the
    tabs."""
    tabs = rrb.Tabs(
        rrb.TextDocumentView(name="fitness terms", origin=f"{prefix}/fitness"),
        rrb.TextDocumentView(name="genome", origin=f"{prefix}/genome"),
        rrb.TimeSeriesView(name="learning curve (evaluation)", origin=f"{prefix}/learning_curve"),
        *extra,
    )
    return rrb.Horizontal(
        rrb.Spatial3DView(name=name, origin=f"{prefix}/world"),
        rrb.Vertical(joint_plots(prefix, joint_names), tabs, row_shares=[3, 2]),
        column_shares=[3, 2],
        name=name,
    )


def series_view(name: str, origin: str, contents: Sequence[str] | None = None) -> rrb.View:
    """A plot of the scalars under ``origin`` (or of the listed entity ``contents``)."""
    if contents is None:
        return rrb.TimeSeriesView(name=name, origin=origin)
    return rrb.TimeSeriesView(name=name, origin=origin, contents=list(contents))


def blueprint(*parts: rrb.Container | rrb.View, timeline: str = EPISODE_TIMELINE) -> rrb.Blueprint:
    """The whole layout: ``parts`` side by side (one part fills the window), panels expanded,
    the time panel on ``timeline``."""
    root = parts[0] if len(parts) == 1 else rrb.Horizontal(*parts)
    return rrb.Blueprint(root, rrb.TimePanel(timeline=timeline), collapse_panels=False)


def episode_blueprint(prefix: str, joint_names: Sequence[str], *, name: str = "body"
                      ) -> rrb.Blueprint:
    """The layout of a file holding one episode under ``prefix``."""
    return blueprint(episode_views(prefix, joint_names, name=name))


def population_views() -> rrb.Vertical:
    """A run's population: fitness per generation (best, mean, median and every individual),
    the lineage graph, diversity, evaluations and the summary."""
    fitness = series_view(
        "fitness per generation (timeline: generation)", "population",
        ["population/best", "population/mean", "population/median", "population/fitness"],
    )
    return rrb.Vertical(
        fitness,
        rrb.Tabs(
            rrb.GraphView(name="lineage (x: generation, y: fitness)", origin="lineage"),
            series_view("diversity", "population/diversity"),
            series_view("evaluations (cumulative)", "population/evaluations"),
            rrb.TextDocumentView(name="run summary", origin="run/summary"),
        ),
        row_shares=[2, 3],
        name="population",
    )


def run_blueprint(shown: Sequence[tuple[str, str, Sequence[str]]]) -> rrb.Blueprint:
    """A run recording's layout. ``shown``: (prefix, tab name, joint names) of the individuals
    whose episodes open as tabs (the best ones, newest first); beside them a 3D view of every
    recorded body (origin ``individuals``, one cell per generation and slot)."""
    tabs = [episode_views(prefix, joints, name=title) for prefix, title, joints in shown]
    everyone = rrb.Spatial3DView(name="all recorded bodies (rows: generations)",
                                 origin="individuals")
    return blueprint(rrb.Horizontal(rrb.Tabs(*tabs, everyone), population_views(),
                                    column_shares=[3, 2]))


def individuals_blueprint(shown: Sequence[tuple[str, str, Sequence[str]]]) -> rrb.Blueprint:
    """A file of several individuals' episodes (``tol replay RUN --generation G``): a tab per
    individual and one 3D view of them all."""
    tabs = [episode_views(prefix, joints, name=title) for prefix, title, joints in shown]
    everyone = rrb.Spatial3DView(name="all (rows: generations)", origin="individuals")
    return blueprint(rrb.Tabs(*tabs, everyone))


def life_blueprint(prefix: str, joint_names: Sequence[str]) -> rrb.Blueprint:
    """A life on one clock (LocoKit): the episode views, the reward and the phase shifts."""
    extra = [series_view("reward per window (cm/s)", "learning/reward_cm_s"),
             series_view("phase shifts (rad)", "learning/phase")]
    return blueprint(episode_views(prefix, joint_names, name="life", extra=extra))


def learning_blueprint(prefix: str, joint_names: Sequence[str]) -> rrb.Blueprint:
    """A learning run (``tol learn``): the best episode's views, with the learning curve (every
    evaluation and the best so far, ``evaluation`` timeline) and the summary as tabs."""
    extra = [series_view("learning curve (timeline: evaluation)", "learning",
                         ["learning/fitness", "learning/best_so_far"]),
             rrb.TextDocumentView(name="learning summary", origin="learning/summary")]
    return blueprint(episode_views(prefix, joint_names, name="best episode", extra=extra))


def arena_blueprint() -> rrb.Blueprint:
    """3D arena on the left; population, fitness, text log and family graph on the right."""
    return blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="arena", origin="arena"),
            rrb.Vertical(
                rrb.TimeSeriesView(name="population", origin="population"),
                rrb.TimeSeriesView(name="fitness (cm/s)", origin="fitness"),
                rrb.TextLogView(name="events", origin="log"),
                rrb.GraphView(name="family", origin="family"),
            ),
            column_shares=[3, 2],
        )
    )


__all__ = [
    "EPISODE_TIMELINE",
    "GENERATION_TIMELINE",
    "arena_blueprint",
    "blueprint",
    "episode_blueprint",
    "episode_views",
    "individuals_blueprint",
    "joint_plots",
    "learning_blueprint",
    "life_blueprint",
    "population_views",
    "run_blueprint",
    "series_view",
]
