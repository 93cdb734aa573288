"""The Rerun viewer a run streams its recording to as it goes: one the user started (``--connect
URL``) or one the run serves itself (``--serve``: a gRPC server in the run's process, and a web
viewer page that opens it).

Recordings reach the viewer through a gRPC sink on the viewer's URL
(``rerun+http://HOST:PORT/proxy``); a served viewer keeps what it was sent (up to
``server_memory_limit``), so a viewer opened late still sees the run from its start.
"""

from __future__ import annotations

import socket
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING
from urllib.parse import quote, urlparse

from genome.errors import TolError

if TYPE_CHECKING:
    import rerun as rr

DEFAULT_URL = "rerun+http://127.0.0.1:9876/proxy"
"""Where ``rerun`` (a native viewer) listens by default."""
DEFAULT_GRPC_PORT = 9876
DEFAULT_WEB_PORT = 9090
CONNECT_TIMEOUT_S = 2.0


class ViewerError(TolError):
    """No viewer answers at the URL given, or the server cannot start."""


def viewer_address(url: str) -> tuple[str, int]:
    """(host, port) of a viewer URL; ViewerError if it is not ``rerun+http://HOST:PORT/...``."""
    parsed = urlparse(url)
    if parsed.scheme not in ("rerun+http", "rerun+https", "rerun") or not parsed.hostname:
        raise ViewerError(f"--connect {url}: not a Rerun viewer URL "
                              f"(like {DEFAULT_URL})")
    try:
        port = parsed.port
    except ValueError:
        port = None
    if port is None:
        raise ViewerError(f"--connect {url}: the URL names no port (like {DEFAULT_URL})")
    return parsed.hostname, port


def check_viewer_answers(url: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """ViewerError unless something accepts connections at the viewer URL's address."""
    host, port = viewer_address(url)
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            pass
    except OSError as error:
        raise ViewerError(
            f"--connect {url}: no Rerun viewer answers there ({error}); start one with "
            "`rerun` (or `rerun --serve-web`) or use --serve"
        ) from None


def send_recording(url: str, path: Path, *, recording_id: str) -> bool:
    """Stream the recording file ``path`` to the viewer at ``url`` as recording ``recording_id``
    (what a resumed run recorded before); False when the viewer cannot be reached."""
    import rerun as rr

    from ecosystem.runs.recorder import APPLICATION_ID

    stream = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
    stream.set_sinks(rr.GrpcSink(url))
    try:
        stream.log_file_from_path(path)
        stream.flush(timeout_sec=30.0)
    except RuntimeError:
        return False
    finally:
        stream.disconnect()
    return True


@dataclass
class Viewer:
    """The viewer a run streams to: ``url`` for gRPC sinks, ``web_url`` to open in a browser
    (served viewers only). Close it at the end of the run (a served viewer stops then)."""

    url: str
    web_url: str | None = None
    _server: rr.RecordingStream | None = None

    @classmethod
    def connect(cls, url: str) -> Viewer:
        """A viewer that already runs at ``url`` (checked to answer)."""
        check_viewer_answers(url)
        return cls(url=url)

    @classmethod
    def serve(cls, grpc_port: int = DEFAULT_GRPC_PORT, web_port: int | None = DEFAULT_WEB_PORT
              ) -> Viewer:
        """Serve a viewer from this process: gRPC on ``grpc_port`` and (unless ``web_port`` is
        None) the web viewer on ``web_port``, both on all interfaces of this machine."""
        import rerun as rr

        from ecosystem.runs.recorder import APPLICATION_ID

        server = rr.RecordingStream(APPLICATION_ID, recording_id="live-server")
        try:
            url = server.serve_grpc(grpc_port=grpc_port)
            web_url = None
            if web_port is not None:
                rr.serve_web_viewer(web_port=web_port, open_browser=False, connect_to=url)
                web_url = f"http://127.0.0.1:{web_port}/?url={quote(url, safe='')}"
        except (RuntimeError, OSError) as error:
            server.disconnect()
            raise ViewerError(
                f"--serve: cannot serve a viewer on port {grpc_port} / {web_port}: {error}"
            ) from None
        return cls(url=url, web_url=web_url, _server=server)

    @property
    def served(self) -> bool:
        """Whether this process serves the viewer (:meth:`serve`)."""
        return self._server is not None

    def close(self) -> None:
        if self._server is not None:
            self._server.disconnect()
            self._server = None


@dataclass(frozen=True, kw_only=True)
class ViewerRequest:
    """The viewer a run asks for: the one running at ``connect_url``, or (None) one served from
    the run's process on ``grpc_port`` and ``web_port`` (None: no web page)."""

    connect_url: str | None = None
    grpc_port: int = DEFAULT_GRPC_PORT
    web_port: int | None = DEFAULT_WEB_PORT


@contextmanager
def open_viewer(request: ViewerRequest) -> Iterator[Viewer]:
    """The viewer of ``request``, checked to answer (ViewerError); a served one stops when the
    block ends."""
    if request.connect_url is not None:
        viewer = Viewer.connect(request.connect_url)
    else:
        viewer = Viewer.serve(request.grpc_port, request.web_port)
    try:
        yield viewer
    finally:
        viewer.close()


__all__ = [
    "DEFAULT_GRPC_PORT",
    "DEFAULT_URL",
    "DEFAULT_WEB_PORT",
    "Viewer",
    "ViewerError",
    "ViewerRequest",
    "check_viewer_answers",
    "open_viewer",
    "send_recording",
    "viewer_address",
]
