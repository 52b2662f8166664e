"""A content-keyed disk cache for expensive symbolic results.

:func:`disk_cache` memoises a function of hashable arguments on disk.  The key is the
SHA-256 of the function's qualified name, its arguments, the *source text* of the
modules it depends on (so any edit of the derivation invalidates the entry), and the
sympy and Python versions.  Entries are pickles under
``${XDG_CACHE_HOME:-~/.cache}/vehicle-workbench/``; a missing, unreadable or corrupt
entry is recomputed silently, and a failed write is ignored.  Setting
``VEHICLE_WORKBENCH_CACHE=off`` bypasses the disk (results are still memoised in the
process).

Examples
--------
>>> key = cache_key("proofs.example", ("vehicle_workbench.proofs.options",), (3,))
>>> len(key), key == cache_key("proofs.example", ("vehicle_workbench.proofs.options",), (4,))
(64, False)
"""
from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import pickle
import platform
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

__all__ = ["cache_dir", "cache_key", "disk_cache"]

T = TypeVar("T")


def cache_dir() -> Path:
    """``${XDG_CACHE_HOME:-~/.cache}/vehicle-workbench``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "vehicle-workbench"


def _source(module: str) -> bytes:
    loaded = sys.modules.get(module)
    path = getattr(loaded, "__file__", None)
    if path is None:
        spec = importlib.util.find_spec(module)
        path = None if spec is None else spec.origin
    if path is None:
        raise ImportError(f"disk_cache: no source for module {module!r}")
    return Path(path).read_bytes()


def cache_key(name: str, modules: tuple[str, ...], args: tuple) -> str:
    """SHA-256 of the name, the arguments, the modules' source and the versions."""
    import sympy

    digest = hashlib.sha256()
    for part in (name, repr(args), sympy.__version__, platform.python_version()):
        digest.update(part.encode() + b"\0")
    for module in modules:
        digest.update(module.encode() + b"\0" + _source(module) + b"\0")
    return digest.hexdigest()


def _store(path: Path, value) -> None:
    """Write atomically (temporary file + rename); a failure leaves no partial entry."""
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, delete=False) as fh:
            tmp = fh.name
            pickle.dump(value, fh, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
    except Exception:  # read-only or full disk: the result is still returned
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def disk_cache(*modules: str) -> Callable[[Callable[..., T]], Callable[..., T]]:
    """Decorator: memoise on disk, keyed on the source of ``modules`` (and the
    function's own module) and the positional arguments."""
    def decorate(fn: Callable[..., T]) -> Callable[..., T]:
        deps = tuple(dict.fromkeys((fn.__module__, *modules)))

        @functools.cache
        def cached(*args):
            if os.environ.get("VEHICLE_WORKBENCH_CACHE", "").lower() == "off":
                return fn(*args)
            key = cache_key(f"{fn.__module__}.{fn.__qualname__}", deps, args)
            path = cache_dir() / f"{fn.__name__}-{key[:40]}.pickle"
            try:
                with open(path, "rb") as fh:
                    return pickle.load(fh)
            except Exception:  # missing or corrupt entry: recompute
                pass
            value = fn(*args)
            _store(path, value)
            return value
        cached.__wrapped__ = fn
        cached.__doc__ = fn.__doc__
        return cached
    return decorate
