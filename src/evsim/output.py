"""The one way the package writes its output files.

Every output goes through :func:`write_all`, after its paths were checked by
:func:`check_outputs` before any work:

- a regular file (or a new one) is written to a temporary file in the same folder and
  renamed over it at the end, so that it is never left half written; an existing
  file keeps its permission bits, a new one gets those the umask allows;
- a symbolic link is followed: its target is written, the link stays a link;
- a FIFO, a character device (``/dev/null``, a terminal) or ``-`` (standard output) is
  written straight into, never replaced;
- a path that is one of the run's inputs, or another output of the same run, is
  refused, as are a missing or read-only folder and a path that is a folder.

The outputs of one command are written all or none: each is produced in full first
(streams too, into a temporary file), and only then put in place.
"""

from __future__ import annotations

import os
import shutil
import stat
import sys
import tempfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from .errors import EvsimInputError

STDOUT = "-"
"""The path that means standard output."""

Writer = Callable[[str], None]
"""Writes an output to the file path it is given."""


@dataclass(frozen=True)
class Target:
    """Where one output goes, as checked by :func:`check_outputs`."""

    #: The path as the user gave it (for messages).
    given: str
    #: The option that named it (for messages).
    field: str
    #: The file actually written: the path with any symbolic links followed.
    resolved: Path | None
    #: Written straight into (a FIFO, a character device, standard output).
    stream: bool


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (a.exists() and b.exists() and a.samefile(b))
    except OSError:
        return False


def check_output(path: str, field: str) -> Target:
    """Check one output path before any work (see the module docstring)."""
    if path == STDOUT:
        return Target(path, field, None, True)
    given = Path(path)
    resolved = Path(os.path.realpath(given))
    if resolved.exists():
        mode = resolved.stat().st_mode
        if stat.S_ISDIR(mode):
            raise EvsimInputError("output path is a folder, not a file", source=path, field=field)
        if stat.S_ISFIFO(mode) or stat.S_ISCHR(mode):
            if not os.access(resolved, os.W_OK):
                raise EvsimInputError("output is not writable", source=path, field=field)
            return Target(path, field, resolved, True)
        if not stat.S_ISREG(mode):
            raise EvsimInputError(
                "output is neither a file, a FIFO nor a character device",
                source=path,
                field=field,
            )
    folder = resolved.parent
    if not folder.is_dir():
        raise EvsimInputError("output folder does not exist", source=path, field=field)
    if not os.access(folder, os.W_OK | os.X_OK):
        raise EvsimInputError("output folder is not writable", source=path, field=field)
    return Target(path, field, resolved, False)


def check_outputs(
    outputs: Sequence[tuple[str, str]], inputs: Iterable[str | os.PathLike[str]] = ()
) -> list[Target]:
    """Check every ``(path, option)`` output of a command before any work: each on its
    own (:func:`check_output`), none twice (through links too), none one of ``inputs``."""
    targets = [check_output(path, field) for path, field in outputs]
    sources = [Path(p) for p in inputs if str(p) != STDOUT]
    seen: list[Target] = []
    for t in targets:
        if t.resolved is None:
            if any(s.resolved is None for s in seen):
                raise EvsimInputError(
                    "two outputs go to standard output", source=t.given, field=t.field
                )
        else:
            for s in seen:
                if s.resolved is not None and _same_file(s.resolved, t.resolved):
                    raise EvsimInputError(
                        f"the same file as {s.field}", source=t.given, field=t.field
                    )
            for src in sources:
                if _same_file(src, t.resolved):
                    raise EvsimInputError(
                        "the output would overwrite an input of the run",
                        source=t.given,
                        field=t.field,
                    )
        seen.append(t)
    return targets


def _temporary(folder: Path, name: str) -> str:
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".part", dir=folder)
    os.close(fd)
    return tmp


def _put_in_place(tmp: str, t: Target, mask: int) -> None:
    assert t.resolved is not None
    if t.stream:
        with open(tmp, "rb") as src, open(t.resolved, "wb") as dst:
            shutil.copyfileobj(src, dst)
        return
    mode = t.resolved.stat().st_mode & 0o7777 if t.resolved.exists() else 0o666 & ~mask
    os.chmod(tmp, mode)
    os.replace(tmp, t.resolved)


def write_all(outputs: Sequence[tuple[Target, Writer]]) -> None:
    """Write every output (see the module docstring): all produced first, then put in
    place; if any writer fails, no output is touched. A failure of the file system (a
    full disk, say) is one :class:`~evsim.errors.EvsimInputError` naming the file."""
    mask = _umask()
    temps: list[tuple[str, Target]] = []
    current: Target | None = None
    try:
        for t, writer in outputs:
            current = t
            if t.stream or t.resolved is None:
                folder, name = Path(tempfile.gettempdir()), "stream"
            else:
                folder, name = t.resolved.parent, t.resolved.name
            tmp = _temporary(folder, name)
            temps.append((tmp, t))
            writer(tmp)
        for tmp, t in temps:
            current = t
            if t.resolved is None:
                sys.stdout.flush()
                with open(tmp, "rb") as src:
                    shutil.copyfileobj(src, sys.stdout.buffer)
                sys.stdout.buffer.flush()
            else:
                _put_in_place(tmp, t, mask)
    except OSError as exc:
        where = current.given if current is not None else ""
        field = current.field if current is not None else ""
        reason = exc.strerror or str(exc)
        raise EvsimInputError(
            f"cannot write the output: {reason}", source=where, field=field
        ) from None
    finally:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)
