"""Output paths of the ``tol`` commands, checked before the work that fills them."""

from __future__ import annotations

from pathlib import Path

from ecosystem.cli.errors import UserError


def writable_output(path: Path, option: str | None = None) -> Path:
    """``path``, once it is known that it can be written (tried, nothing left behind);
    UserError naming ``option`` and the path otherwise (a directory, an unwritable place)."""
    label = f"{option} {path}" if option else str(path)
    if path.is_dir():
        raise UserError(f"{label}: cannot write this file: it is a directory")
    existed = path.exists()
    created = _missing_parents(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("ab"):  # appends nothing: an existing file stays as it is
            pass
    except OSError as error:
        _remove(created)
        raise UserError(f"{label}: cannot write this file ({error.strerror})") from None
    if not existed:
        path.unlink()  # the parent directories stay: the work writes there next
    return path


def _missing_parents(path: Path) -> list[Path]:
    """The parent directories of ``path`` that do not exist yet, deepest first."""
    missing = []
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        missing.append(parent)
        parent = parent.parent
    return missing


def _remove(directories: list[Path]) -> None:
    """Remove the (empty) directories a check made, deepest first."""
    for directory in directories:
        try:
            directory.rmdir()
        except OSError:
            return


__all__ = ["writable_output"]
