"""File input and output that never blocks, floods or half-writes.

Two rules, shared by every reader and writer of the workbench:

* :func:`read_regular` reads only a regular file (``O_NOFOLLOW | O_NONBLOCK`` and
  ``fstat``), at most ``limit`` bytes: a FIFO, a device such as ``/dev/zero`` or a
  symbolic link is refused at once instead of blocking or filling memory.
* :func:`atomic_write_bytes` / :func:`atomic_write_text` write a temporary file in the
  target's folder and rename it over the target (a symbolic link is written through, to
  its target, and stays a link; nothing under /dev, /proc or /sys is written), so an
  interrupted run never leaves a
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

__all__ = [
    "read_regular",
    "regular_file_problem",
    "output_problem",
    "output_target",
    "atomic_write_bytes",
    "atomic_write_text",
    "SYSTEM_ROOTS",
    "shown",
]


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


#: Folders whose entries are devices or kernel interfaces, never an output's place.
SYSTEM_ROOTS = ("/dev", "/proc", "/sys")


def _under_system(path: Path) -> bool:
    text = os.path.abspath(path)
    return any(text == root or text.startswith(root + os.sep) for root in SYSTEM_ROOTS)


def output_target(path: Path) -> Path:
    """The file an output named ``path`` is written to: ``path`` with every symbolic
    link followed (a link is written *through*, never replaced).

    Parameters
    ----------
    path : Path
        The output as named.

    Returns
    -------
    Path
        The resolved target (it need not exist yet).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> (folder / "link.json").symlink_to(folder / "real.json")
    >>> output_target(folder / "link.json") == (folder / "real.json").resolve()
    True
    """
    return Path(os.path.realpath(path))


def output_problem(path: Path, directory: bool = False) -> str | None:
    """Why ``path`` (a file, or a folder with ``directory``) cannot be written, or ``None``.

    Outputs are written through a temporary file in the target's folder
    (:func:`atomic_write_bytes`), so that folder (or, where it does not exist yet, its
    nearest existing ancestor) must take a new file: a probe file is made there and
    removed at once.  A symbolic link is followed to its target
    (:func:`output_target`); the target, if it exists, must be a regular file (or a
    folder with ``directory``): a device, a FIFO or a folder is never written over, and
    nothing under ``/dev``, ``/proc`` or ``/sys`` is written at all (``/dev/stdout``
    with stdout redirected is a link to the redirect's file).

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
    >>> output_problem(pathlib.Path("/dev/stdout"))
    'is a device or system path (under /dev, /proc or /sys); name a regular file'
    """
    path = Path(path)
    target = output_target(path)
    if _under_system(path) or _under_system(target):
        return (
            "is a device or system path (under "
            + ", ".join(SYSTEM_ROOTS[:-1])
            + f" or {SYSTEM_ROOTS[-1]}); name a regular file"
        )
    if target.is_symlink():  # resolution stopped on a link: a loop of links
        return "is a symbolic link that does not resolve (a loop of links)"
    if path.is_symlink() and not target.exists() and not target.parent.is_dir():
        return f"is a link to {target}, whose folder does not exist"
    if target.exists():
        if directory and not target.is_dir():
            return "exists and is not a folder"
        if not directory and not target.is_file():
            return "exists and is not a regular file"
    folder = target if directory else target.parent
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


def _new_file_mode(target: Path) -> int:
    """The mode a written output gets: that of the file it replaces, else what the umask
    gives a new file (``mkstemp`` makes 0600)."""
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def atomic_write_bytes(path: Path, data: bytes, *, follow_links: bool = True) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    Parameters
    ----------
    path : Path
        The target, symbolic links followed (the link stays, its target is written);
        its folder is created if missing.  A new file gets the mode the umask gives,
        a replaced one keeps its own.
    data : bytes
        The whole content.
    follow_links : bool
        ``False``: a link at ``path`` is replaced by the file instead.

    Raises
    ------
    OSError
        When the folder cannot be made or written; no partial target is left.
    """
    # through links (a user's output link is never replaced), unless told otherwise (a
    # cache entry that is a link is replaced: the cache never writes outside its folder)
    path = output_target(Path(path)) if follow_links else Path(path)
    if _under_system(path):
        raise OSError(f"{path}: is a device or system path; name a regular file")
    if follow_links and path.is_symlink():
        raise OSError(f"{path}: is a symbolic link that does not resolve (a loop of links)")
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = _new_file_mode(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, mode)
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


def shown(value) -> str:
    r"""A user's text or path for a one-line message: control characters escaped.

    Examples
    --------
    >>> shown("model.toml"), shown("a\nb")
    ('model.toml', 'a\\nb')
    """
    text = str(value)
    if text.isprintable():
        return text
    return text.encode("unicode_escape", "backslashreplace").decode("ascii")
