"""The ``tol`` command: one module under ``ecosystem.cli`` per group of commands (``bodies``,
``simulate``, ``learn``, ``evolve``, ``replay``, ``report``, ...).

Each command module exposes ``add_arguments(command, parser)`` and ``run(args) -> int``. Errors
that are the user's exit with code 2 and one line on stderr, never a traceback: a bad argument
(argparse, with the checked number types of :mod:`ecosystem.cli.arguments`) before any work
starts, and a bad file, key, name or value found later, raised as :class:`UserError` or one of
the library error types, all of which derive from :class:`genome.errors.TolError`. Any other
exception is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

from genome.errors import TolError

# command name -> (module under ecosystem.cli, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "bodies": ("bodies", "list the reference bodies"),
    "body": ("bodies", "describe one body (reference name, genome JSON file, or - for stdin)"),
    "random-body": ("bodies", "write a random body genome as JSON to stdout"),
    "simulate": ("simulate", "simulate one body with one brain for one episode"),
    "learn": ("learn", "let a body learn to walk (infancy) with one learner"),
    "evolve": ("evolve", "run a population (the Triangle of Life)"),
    "replay": ("replay", "re-simulate a stored individual and record it"),
    "report": ("report", "summarize a run, or several runs and sweeps: tables, plots, JSON"),
    "replicate": ("replicate", "run an experiment over many seeds and a grid of settings"),
    "arena": ("arena", "a population living in one arena: born, learning, mating (paper 001)"),
    "locokit": ("locokit", "LocoKit quadruped experiments (paper 000)"),
    "hexapod": ("hexapod", "hexapod lookup-table automata experiments (paper 002)"),
    "biped": ("biped", "biped walking-pattern learning experiments (paper 003)"),
}


POOL_COMMANDS: frozenset[str] = frozenset({"learn", "evolve"})
"""Commands that run their work on a local worker pool unless told otherwise (``--workers 1``,
``--executor dask``): ``tol`` starts the pool's fork server once their arguments are parsed."""


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (exit code 2), like ``tol``'s own."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of ``tol``: every command, or with ``only`` every command listed but only that
    one's arguments added (only its module is imported, so a command starts without loading
    the others' libraries)."""
    from ecosystem import __version__

    parser = OneLineParser(prog="tol", description="Triangle of Life")
    parser.add_argument("--version", action="version", version=f"tol {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module_name, help_text) in COMMANDS.items():
        command_parser = sub.add_parser(name, help=help_text, description=help_text)
        if only is not None and name != only:
            continue
        module = _command_module(module_name)
        if module is not None:
            module.add_arguments(name, command_parser)
    return parser


def chosen_command(argv: Sequence[str]) -> str | None:
    """The command named on the command line ``argv`` (its first word that is not an option),
    or None when there is none or it is no command (the parser then reports it)."""
    word = next((a for a in argv if not a.startswith("-")), None)
    return word if word in COMMANDS else None


def likely_pool(args: argparse.Namespace) -> bool:
    """Whether the parsed command ``args`` will most likely make a local worker pool: a
    :data:`POOL_COMMANDS` command, a machine with several cores, no ``--workers 1`` and no Dask.
    Only a matter of speed: a pool made without it imports in its workers, and one started for
    nothing (a config file asking for one worker) only imported modules on another core."""
    if args.command not in POOL_COMMANDS:
        return False
    from ecosystem.runs.executors import default_workers

    return (default_workers() > 1 and getattr(args, "workers", None) != 1
            and getattr(args, "executor", None) in (None, "local")
            and getattr(args, "scheduler", None) is None)


def _command_module(module_name: str):  # type: ignore[no-untyped-def]
    try:
        return importlib.import_module(f"ecosystem.cli.{module_name}")
    except ModuleNotFoundError as error:
        if error.name == f"ecosystem.cli.{module_name}":
            return None
        raise


def _prepare_process(args: argparse.Namespace) -> None:
    """What this process of ``tol`` sets up before its command runs: its allocator keeps the
    memory of closed worlds (:mod:`ecosystem.sim.allocator`), and a command that will most
    likely make a worker pool starts the pool's fork server now, whose imports then run beside
    the command's own (:func:`ecosystem.runs.worker_start.start_fork_server_early`)."""
    from ecosystem.runs.lean_cma import keep_cma_import_lean
    from ecosystem.sim.allocator import keep_freed_memory

    keep_freed_memory()
    keep_cma_import_lean()
    if likely_pool(args):
        from ecosystem.runs.worker_start import start_fork_server_early

        start_fork_server_early()


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``tol`` with ``argv`` (default: the command line); the exit code."""
    arguments = list(sys.argv[1:] if argv is None else argv)
    command = chosen_command(arguments)
    parser = build_parser(only=command if command is not None else "")
    try:
        args = parser.parse_args(arguments)
    except SystemExit as exit_:  # --help (0) or a bad argument (2, already printed)
        return int(exit_.code or 0)
    _prepare_process(args)
    module = _command_module(COMMANDS[args.command][0])
    if module is None:
        print(f"tol: error: command {args.command!r} is not available in this build",
              file=sys.stderr)
        return 2
    try:
        code: int = module.run(args)
    except TolError as error:
        print(f"tol {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"tol {args.command}: interrupted", file=sys.stderr)
        return 130
    return code


def entry() -> NoReturn:
    """The ``tol`` program: :func:`main` on the command line, then the process exits with its
    code.

    Before the interpreter shuts down, the objects still alive are frozen out of the cyclic
    garbage collector: the interpreter's final collections would traverse every object of the
    libraries' modules (77,000 after ``tol learn gecko --brain cpg --learner cmaes``), 0.24-0.32 s
    of that command (``benchmarks/bench_startup.py``). Nothing is lost: the command has closed
    its stores and recordings, flushed its output and run its ``finally`` blocks, and
    ``atexit`` handlers still run. Only :func:`main`'s callers in a longer-lived process (tests,
    notebooks) keep their collector as it is."""
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    gc.freeze()
    sys.exit(code)


if __name__ == "__main__":
    entry()
