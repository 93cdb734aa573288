"""The live-viewer options that ``tol evolve`` and ``tol arena`` share.

    --connect [URL]   stream to a running Rerun viewer (default rerun+http://127.0.0.1:9876/proxy)
    --serve           serve a viewer from the run: gRPC on --grpc-port, web page on --web-port
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from ecosystem.cli.arguments import port
from ecosystem.cli.errors import UserError
from ecosystem.runs.live import (
    DEFAULT_GRPC_PORT,
    DEFAULT_URL,
    DEFAULT_WEB_PORT,
    LiveViewer,
    check_viewer_answers,
)


def add_live_arguments(parser: argparse.ArgumentParser, recording: str) -> None:
    """``--connect [URL]``, ``--serve``, ``--grpc-port``, ``--web-port``; ``recording`` names
    the file that is written as well (for the help)."""
    parser.add_argument("--connect", nargs="?", const=DEFAULT_URL, default=None, metavar="URL",
                        help=f"also stream {recording} to the Rerun viewer at URL as the run goes "
                        f"(default {DEFAULT_URL}: a `rerun` started on this machine)")
    parser.add_argument("--serve", action="store_true",
                        help="serve a live viewer from the run and print the address to open "
                        "(a web page, or `rerun --connect URL`)")
    parser.add_argument("--grpc-port", type=port, default=DEFAULT_GRPC_PORT,
                        help=f"port of the served gRPC stream (--serve; {DEFAULT_GRPC_PORT})")
    parser.add_argument("--web-port", type=port, default=DEFAULT_WEB_PORT,
                        help=f"port of the served web viewer (--serve; {DEFAULT_WEB_PORT})")


def check_live_arguments(args: argparse.Namespace) -> None:
    """UserError for options that contradict each other, LiveViewerError for a ``--connect``
    URL where no viewer answers: before anything starts."""
    if args.connect is not None and args.serve:
        raise UserError("--connect and --serve exclude each other: give one")
    if args.connect is not None:
        check_viewer_answers(args.connect)


def check_live_recording(args: argparse.Namespace, recording_on: bool) -> None:
    """UserError for a live view of a run that does not record (``recording_on`` False)."""
    if (args.connect is not None or args.serve) and not recording_on:
        raise UserError("--connect/--serve stream the recording, which this run turns off "
                        "(recording.rrd = false)")


@contextmanager
def live_viewer(args: argparse.Namespace) -> Iterator[LiveViewer | None]:
    """The viewer the options ask for (None without them), checked to answer; the address to
    open is printed on stderr for ``--serve``. A served viewer stops when the block ends."""
    if args.connect is not None:
        yield LiveViewer.connect(args.connect)
        return
    if not args.serve:
        yield None
        return
    viewer = LiveViewer.serve(args.grpc_port, args.web_port)
    try:
        print(f"live viewer: open {viewer.web_url}", file=sys.stderr, flush=True)
        print(f"  or run: rerun --connect {viewer.url}", file=sys.stderr, flush=True)
        yield viewer
    finally:
        viewer.close()


__all__ = ["add_live_arguments", "check_live_arguments", "check_live_recording", "live_viewer"]
