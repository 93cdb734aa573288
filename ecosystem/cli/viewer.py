"""The viewer options that ``tol evolve`` and ``tol arena`` share.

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
from ecosystem.runs.viewer import (
    DEFAULT_GRPC_PORT,
    DEFAULT_URL,
    DEFAULT_WEB_PORT,
    Viewer,
    ViewerRequest,
    check_viewer_answers,
    open_viewer,
)


def add_viewer_arguments(parser: argparse.ArgumentParser, recording: str) -> None:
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


def requested_viewer(args: argparse.Namespace) -> ViewerRequest | None:
    """The viewer the options ask for (None without them). UserError for options that
    contradict each other, ViewerError for a ``--connect`` URL where no viewer answers: before
    anything starts."""
    if args.connect is not None and args.serve:
        raise UserError("--connect and --serve exclude each other: give one")
    if args.connect is not None:
        check_viewer_answers(args.connect)
        return ViewerRequest(connect_url=args.connect)
    if args.serve:
        return ViewerRequest(grpc_port=args.grpc_port, web_port=args.web_port)
    return None


def check_viewer_recording(request: ViewerRequest | None, recording_on: bool) -> None:
    """UserError for a viewer of a run that does not record (``recording_on`` False)."""
    if request is not None and not recording_on:
        raise UserError("--connect/--serve stream the recording, which this run turns off "
                        "(recording.rrd = false)")


def print_served_address(viewer: Viewer) -> None:
    """The address to open a served viewer at, on stderr (nothing for a connected one)."""
    if not viewer.served:
        return
    print(f"live viewer: open {viewer.web_url}", file=sys.stderr, flush=True)
    print(f"  or run: rerun --connect {viewer.url}", file=sys.stderr, flush=True)


@contextmanager
def opened_viewer(request: ViewerRequest | None) -> Iterator[Viewer | None]:
    """The viewer of ``request`` (None without one), its address printed when it is served; a
    served viewer stops when the block ends."""
    if request is None:
        yield None
        return
    with open_viewer(request) as viewer:
        print_served_address(viewer)
        yield viewer


__all__ = [
    "add_viewer_arguments",
    "check_viewer_recording",
    "opened_viewer",
    "print_served_address",
    "requested_viewer",
]
