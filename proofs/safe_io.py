"""File input and output that never blocks, floods or half-writes.

Two rules, shared by every reader and writer of the workbench:

* :func:`read_regular` reads only a regular file (``O_NOFOLLOW | O_NONBLOCK`` and
  ``fstat``), at most ``limit`` bytes: a FIFO, a device such as ``/dev/zero`` or a
  symbolic link is refused at once instead of blocking or filling memory.
* :func:`atomic_write_bytes` / :func:`atomic_write_text` write a temporary file in the
  target's folder and rename it over the target, so an interrupted run never leaves a
  complete-looking but truncated output; :func:`output_problem` says, before a long run,
  why such a write would fail.

Examples
--------
>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> atomic_write_text(folder / "a.txt", "hello\\n")
>>> read_regular(folder / "a.txt", 100)
b'hello\\n'
>>> read_regular(folder / "a.txt", 3) is None
True
"""
from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

__all__ = ["read_regular", "regular_file_problem", "output_problem", "atomic_write_bytes",
           "atomic_write_text"]


def regular_file_problem(path: Path, limit: int) -> str | None:
    """Why ``path`` cannot be read as a regular file of at most ``limit`` bytes, or ``None``.

    Parameters
    ----------
    path : Path
        The file.
    limit : int
        The largest size accepted, in bytes.

    Returns
    -------
    str or None
        A short reason ("no such file", "not a regular file", "larger than ... bytes").
    """
    try:
        info = os.stat(path)
    except FileNotFoundError:
        return "no such file"
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    if not stat.S_ISREG(info.st_mode):
        return "not a regular file"
    if info.st_size > limit:
        return f"larger than {limit} bytes"
    return None


def read_regular(path: Path, limit: int) -> bytes | None:
    """The bytes of a regular file of at most ``limit`` bytes, else ``None``; never blocks.

    Parameters
    ----------
    path : Path
        The file to read.
    limit : int
        The largest size accepted, in bytes.

    Returns
    -------
    bytes or None
        The content, or ``None`` for a missing, special, linked, unreadable or too large file.
    """
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        return None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode) or info.st_size > limit:
            return None
        with os.fdopen(fd, "rb", closefd=False) as fh:
            data = fh.read(limit + 1)
        return data if len(data) <= limit else None
    except OSError:
        return None
    finally:
        os.close(fd)


def output_problem(path: Path, directory: bool = False) -> str | None:
    """Why ``path`` (a file, or a folder with ``directory``) cannot be written, or ``None``.

    Outputs are written through a temporary file in the target's folder
    (:func:`atomic_write_bytes`), so that folder (or, where it does not exist yet, its
    nearest existing ancestor) must take a new file: a probe file is made there and
    removed at once.  An existing target must be a regular file (or a folder with
    ``directory``): a device, a FIFO or a folder is never written over.

    Parameters
    ----------
    path : Path
        The output.
    directory : bool
        Whether the output is a folder (a report with figures) rather than a file.

    Returns
    -------
    str or None
        A short reason ("exists and is not a regular file", "cannot write in ..."), or
        ``None`` when the output can be written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> output_problem(folder / "new" / "report.json") is None
    True
    >>> output_problem(folder)
    'exists and is not a regular file'
    """
    path = Path(path)
    if path.exists():
        if directory and not path.is_dir():
            return "exists and is not a folder"
        if not directory and not path.is_file():
            return "exists and is not a regular file"
    folder = path if directory else path.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        return f"{folder} is not a folder"
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return f"cannot write in {folder} ({exc.strerror or type(exc).__name__})"
    return None


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    Parameters
    ----------
    path : Path
        The target; its folder is created if missing.
    data : bytes
        The whole content.

    Raises
    ------
    OSError
        When the folder cannot be made or written; no partial target is left.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    """:func:`atomic_write_bytes` of ``text`` encoded as UTF-8.

    Parameters
    ----------
    path : Path
        The target.
    text : str
        The whole content.
    """
    atomic_write_bytes(path, text.encode("utf-8"))
