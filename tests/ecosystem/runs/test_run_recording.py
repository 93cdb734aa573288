"""The run recording grows as generations are stored: valid after a kill at any moment, resumed
without duplicates, every individual under ``individuals/<id>``, streamed to a viewer,
replays of a generation in one file, MP4 videos of an episode."""

from __future__ import annotations

import shutil
import signal
import socket
import subprocess
import time
from collections import Counter
from pathlib import Path

import imageio.v2 as imageio
import pytest
from rerun.chunk import RrdReader

from ecosystem.cli.main import main
from ecosystem.experiment.config import EvolveConfig, config_to_toml
from ecosystem.experiment.store import RunStore
from ecosystem.runs import rrd_files
from ecosystem.runs.run_recording import (
    PENDING_KEY,
    STATE_KEY,
    RecordingState,
    settled_state,
)
from tests.ecosystem.killed_commands import kill_when, stored_rows
from tests.ecosystem.rrd_reading import rows_per_entity, view_origins
from tests.ecosystem.tiny_evolve import Scalar, write_tiny_evolve

TINY_SETTINGS: dict[str, Scalar] = {"experiment.seed": 5, "execution.workers": 1}
"""Six individuals in generations 0, 1, 2; episodes of 0.4 s (13 samples at 30 Hz)."""


def assert_verifies(path: Path) -> None:
    problem = rrd_files.verify(path)
    assert problem is None, problem


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@pytest.fixture(scope="module")
def tiny_config(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_tiny_evolve(tmp_path_factory.mktemp("config"), TINY_SETTINGS)


@pytest.fixture(scope="module")
def finished_run(tiny_config: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    run_dir = tmp_path_factory.mktemp("runs") / "tiny"
    assert main(["evolve", str(tiny_config), "--run", str(run_dir)]) == 0
    return run_dir


def assert_whole_run_recording(path: Path) -> None:
    """Every generation once, every individual's episode once (13 samples), a layout."""
    assert_verifies(path)
    rows = rows_per_entity(path)
    assert rows["/population/best"] == 3
    assert rows["/population/fitness"] == 6
    for individual in range(1, 7):
        assert rows[f"/individuals/{individual}/world/body/base"] in (0, 13), individual
        assert rows[f"/individuals/{individual}/about"] == 1
    assert sum(rows[f"/individuals/{i}/world/body/base"] for i in range(1, 7)) >= 13 * 4
    origins = view_origins(path)
    best = {o for kind, o in origins if kind == "3D" and o.endswith("/world")}
    assert best and best <= {f"individuals/{i}/world" for i in range(1, 7)}
    assert {("3D", "individuals"), ("Graph", "lineage"), ("TimeSeries", "population")} <= origins


def test_finished_run_holds_every_generation_and_individual_once(finished_run: Path) -> None:
    assert_whole_run_recording(finished_run / "run.rrd")
    leftovers = [p.name for p in finished_run.iterdir() if p.name.startswith(".run.rrd")]
    assert leftovers == []


def test_killed_run_keeps_a_valid_recording_and_resume_appends_once(
    tiny_config: Path, tmp_path: Path
) -> None:
    run_dir = tmp_path / "killed"
    # killed as soon as generation 1 is stored: while it is being recorded, or just after
    kill_when(["evolve", str(tiny_config), "--run", str(run_dir)],
              lambda: stored_rows(run_dir / "run.sqlite", "generations") >= 2)
    assert (run_dir / "run.rrd").exists()  # generation 0 was recorded before generation 1 began
    assert_verifies(run_dir / "run.rrd")
    assert 1 <= rows_per_entity(run_dir / "run.rrd")["/population/best"] <= 2
    assert main(["evolve", "--run", str(run_dir), "--resume"]) == 0
    assert_whole_run_recording(run_dir / "run.rrd")


def _store(tmp_path: Path) -> RunStore:
    return RunStore.create(tmp_path / "run", config_toml=config_to_toml(EvolveConfig()))


def test_an_interrupted_rename_is_completed(tmp_path: Path) -> None:
    with _store(tmp_path) as store:
        path = store.directory / "run.rrd"
        path.write_bytes(b"old")
        rrd_files.next_path(path).write_bytes(b"new")
        store.set_meta(STATE_KEY, RecordingState(generations=1, ids=(1,)).to_json())
        store.set_meta(PENDING_KEY, RecordingState(generations=2, ids=(1, 3)).to_json())
        state = settled_state(store, path)
        assert (state.generations, state.ids) == (2, (1, 3))
        assert path.read_bytes() == b"new" and not rrd_files.next_path(path).exists()
        assert RecordingState.from_json(store.meta(STATE_KEY)) == state


def test_a_finished_rename_is_accounted_and_leftovers_go(tmp_path: Path) -> None:
    with _store(tmp_path) as store:
        path = store.directory / "run.rrd"
        path.write_bytes(b"new")
        rrd_files.segment_path(path).write_bytes(b"half a segment")
        store.set_meta(STATE_KEY, RecordingState(generations=1).to_json())
        store.set_meta(PENDING_KEY, RecordingState(generations=2).to_json())
        assert settled_state(store, path).generations == 2
        assert path.read_bytes() == b"new" and not rrd_files.segment_path(path).exists()


def test_a_merge_cut_short_is_dropped(tmp_path: Path) -> None:
    with _store(tmp_path) as store:
        path = store.directory / "run.rrd"
        path.write_bytes(b"old")
        rrd_files.next_path(path).write_bytes(b"half a merge")  # before the pending state
        store.set_meta(STATE_KEY, RecordingState(generations=1).to_json())
        store.set_meta(PENDING_KEY, RecordingState(generations=1).to_json())
        assert settled_state(store, path).generations == 1
        assert path.read_bytes() == b"old" and not rrd_files.next_path(path).exists()


def test_a_recording_without_an_account_is_made_again(tmp_path: Path) -> None:
    with _store(tmp_path) as store:
        path = store.directory / "run.rrd"
        path.write_bytes(b"written at the end by older code")
        assert settled_state(store, path, "rid") == RecordingState(recording_id="rid")
        assert not path.exists()


class SavingViewer:
    """``rerun --port P --save FILE``: a headless viewer that writes what it receives."""

    def __init__(self, path: Path) -> None:
        self.port, self.path = free_port(), path
        self.process = subprocess.Popen(
            [*rrd_files.rerun_command("--port", str(self.port), "--save", str(path))],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wait_for_port(self.port)
        self.url = f"rerun+http://127.0.0.1:{self.port}/proxy"

    def received(self) -> Counter[str]:
        self.process.send_signal(signal.SIGINT)  # it writes its footer and ends
        self.process.wait(timeout=30)
        return rows_per_entity(self.path)


def wait_for_port(port: int, timeout_s: float = 30.0) -> None:
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            return
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.1)


@pytest.mark.filterwarnings("ignore:RRD file has no footer")
def test_connect_streams_the_run_to_a_viewer(tiny_config: Path, tmp_path: Path) -> None:
    viewer = SavingViewer(tmp_path / "received.rrd")
    try:
        assert main(["evolve", str(tiny_config), "--run", str(tmp_path / "run"),
                     "--connect", viewer.url]) == 0
    finally:
        rows = viewer.received()
    assert rows["/population/best"] == 3
    assert rows["/lineage"] >= 1


@pytest.mark.filterwarnings("ignore:RRD file has no footer")
def test_a_viewer_of_a_resumed_run_sees_it_from_its_start(
    finished_run: Path, tmp_path: Path
) -> None:
    run_dir = tmp_path / "copy"
    shutil.copytree(finished_run, run_dir, ignore=shutil.ignore_patterns("run.lock", "*.mp4"))
    viewer = SavingViewer(tmp_path / "received.rrd")
    try:
        assert main(["evolve", "--run", str(run_dir), "--resume", "--connect", viewer.url]) == 0
    finally:
        rows = viewer.received()
    assert rows["/population/best"] == 3  # what run.rrd held, sent once
    assert rows["/individuals/3/world/body/base"] == 13
    assert_whole_run_recording(run_dir / "run.rrd")  # nothing appended twice
    assert [s.recording_id for s in RrdReader(viewer.path).recordings()] == ["tiny-5-tiny"]


def test_a_recording_served_over_http_for_a_remote_browser(finished_run: Path) -> None:
    """The command the README gives for a remote machine: ``rerun --serve-web RUN/run.rrd``."""
    import urllib.request

    web_port, grpc_port = free_port(), free_port()
    server = subprocess.Popen(
        rrd_files.rerun_command("--serve-web", str(finished_run / "run.rrd"),
                                "--web-viewer-port", str(web_port), "--port", str(grpc_port)),
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_port(web_port)
        with urllib.request.urlopen(f"http://127.0.0.1:{web_port}/", timeout=10) as answer:
            assert answer.status == 200
            assert b"<html" in answer.read(2000).lower()
        wait_for_port(grpc_port)
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(timeout=30)


def test_connect_to_no_viewer_is_one_line_and_exit_2(
    tiny_config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    url = f"rerun+http://127.0.0.1:{free_port()}/proxy"
    for argv, fragment in (
        (["--connect", url], "no Rerun viewer answers there"),
        (["--connect", "http://nowhere"], "not a Rerun viewer URL"),
        (["--connect", url, "--serve"], "exclude each other"),
        (["--serve", "--set", "recording.rrd=false"], "recording.rrd = false"),
    ):
        assert main(["evolve", str(tiny_config), "--run", str(tmp_path / "new"), *argv]) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1 and "Traceback" not in err
        assert not (tmp_path / "new").exists()


def test_resuming_with_no_viewer_leaves_the_run_as_it_was(
    finished_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def listing() -> list[tuple[str, int, int]]:
        return sorted((p.name, p.stat().st_size, p.stat().st_mtime_ns)
                      for p in finished_run.iterdir())

    before = listing()
    url = f"rerun+http://127.0.0.1:{free_port()}/proxy"
    assert main(["evolve", "--run", str(finished_run), "--resume", "--connect", url]) == 2
    assert "no Rerun viewer answers there" in capsys.readouterr().err
    assert listing() == before


def test_served_viewer_answers_over_http() -> None:
    import urllib.request
    from urllib.parse import quote

    from ecosystem.runs.viewer import Viewer

    web_port = free_port()
    viewer = Viewer.serve(grpc_port=free_port(), web_port=web_port)
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{web_port}/", timeout=10) as answer:
            assert answer.status == 200
            assert b"<html" in answer.read(2000).lower()
        assert viewer.web_url is not None and quote(viewer.url, safe="") in viewer.web_url
    finally:
        viewer.close()


def test_replay_of_a_generation_and_of_all_in_one_file(finished_run: Path, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["replay", str(finished_run), "--generation", "1", "--rrd",
                 str(tmp_path / "g1.rrd")]) == 0
    assert "individuals (ids 3..4)" in capsys.readouterr().out
    rows = rows_per_entity(tmp_path / "g1.rrd")
    assert_verifies(tmp_path / "g1.rrd")
    assert {e.split("/")[2] for e in rows if e.startswith("/individuals/")} == {"3", "4"}
    assert main(["replay", str(finished_run), "--all", "--json"]) == 0
    assert_verifies(finished_run / "all.rrd")
    every = rows_per_entity(finished_run / "all.rrd")
    assert {e.split("/")[2] for e in every if e.startswith("/individuals/")} == \
        {str(i) for i in range(1, 7)}
    (finished_run / "all.rrd").unlink()
    assert main(["replay", str(finished_run), "--generation", "9"]) == 2
    assert "no individuals of generation 9" in capsys.readouterr().err


def test_replay_mp4_has_the_frames_and_size_asked_for(finished_run: Path, tmp_path: Path) -> None:
    video = tmp_path / "best.mp4"
    assert main(["replay", str(finished_run), "--individual", "3", "--rrd",
                 str(tmp_path / "3.rrd"), "--mp4", str(video), "--fps", "10",
                 "--size", "96x64"]) == 0
    reader = imageio.get_reader(video)
    try:
        assert reader.count_frames() == 5  # 0.4 s at 10 fps, both ends
        assert reader.get_meta_data()["size"] == (96, 64)
        frame = reader.get_data(0)
    finally:
        reader.close()
    assert frame.shape == (64, 96, 3) and frame.std() > 5  # a picture, not a blank


def test_simulate_mp4_and_the_episode_layout(tmp_path: Path) -> None:
    video, rrd = tmp_path / "gecko.mp4", tmp_path / "gecko.rrd"
    assert main(["simulate", "gecko", "--seconds", "1", "--mp4", str(video), "--fps", "12",
                 "--size", "64x48", "--rrd", str(rrd)]) == 0
    origins = view_origins(rrd)
    assert {("3D", "episode/world"), ("TextDocument", "episode/fitness")} <= origins
    joints = {o for kind, o in origins if kind == "TimeSeries" and o.startswith("episode/joints/")}
    assert len(joints) == 6  # a plot of angle and target per joint of the gecko
    reader = imageio.get_reader(video)
    try:
        assert reader.count_frames() == 13
        assert reader.get_meta_data()["size"] == (64, 48)
    finally:
        reader.close()


def test_bad_video_options_are_one_line_and_exit_2(
    finished_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = sorted(p.name for p in finished_run.iterdir())
    for argv, fragment in (
        (["replay", str(finished_run), "--generation", "1", "--mp4", str(tmp_path / "x.mp4")],
         "--mp4 films one individual"),
        (["replay", str(finished_run), "--individual", "3", "--mp4", str(tmp_path / "x.mp4"),
          "--size", "33x20"], "must be even"),
        (["replay", str(finished_run), "--individual", "3", "--mp4", str(tmp_path),
          "--fps", "10"], "it is a directory"),
        (["simulate", "gecko", "--mp4", str(tmp_path / "x.mp4"), "--fps", "0"], "[1, 240]"),
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1, err
    assert sorted(p.name for p in finished_run.iterdir()) == before
