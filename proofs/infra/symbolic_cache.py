"""A content-keyed, authenticated disk cache for expensive symbolic results.

:func:`disk_cache` memoises a function of hashable arguments on disk.  The key is the
SHA-256 of the function's qualified name, its arguments, the *source text* of the
modules it depends on (so any edit of the derivation invalidates the entry), and the
sympy and Python versions.  Entries live under ``${XDG_CACHE_HOME:-~/.cache}/vehicle-workbench/``.

A cache directory can be shared (CI caches are shared between branches) or written by
someone else, so nothing read back is trusted:

* an entry is ``HMAC-SHA256(secret, key || payload) || payload``; the secret is a random
  per-user key kept *outside* the cache (``${XDG_CONFIG_HOME:-~/.config}/vehicle-workbench/
  cache.key``, mode 0600).  The tag is checked (constant time) before the payload is
  unpickled, so a crafted pickle never runs, and an altered or swapped valid entry is
  rejected;
* only regular files are read (``O_NOFOLLOW | O_NONBLOCK``, ``fstat``), at most
  :data:`MAX_ENTRY_BYTES`, so a FIFO, a device or a link never blocks or floods the read;
* the unpickled value must be of the declared type (``returns=``);
* on any doubt the value is recomputed and the entry rewritten (atomically: temporary
  file, then rename).  Where no secret can be kept (read-only home), the disk is not used.

Setting ``VEHICLE_WORKBENCH_CACHE=off`` bypasses the disk (results are still memoised in
the process).  Pickle is kept for the payload because the results are sympy objects
(which sympy pickles faithfully); the HMAC is what makes reading it back safe.

Examples
--------
>>> key = cache_key("proofs.example", ("vehicle_workbench.proofs.options",), (3,))
>>> len(key), key == cache_key("proofs.example", ("vehicle_workbench.proofs.options",), (4,))
(64, False)
"""

from __future__ import annotations

import functools
import hashlib
import hmac
import importlib.util
import os
import pickle
import platform
import secrets
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from vehicle_workbench.proofs.infra.safe_io import atomic_write_bytes, read_regular

__all__ = ["cache_dir", "cache_key", "disk_cache", "MAX_ENTRY_BYTES"]

T = TypeVar("T")

#: entries larger than this are not read (the chapter-3 pipeline's is about 1 MB)
MAX_ENTRY_BYTES = 256 * 2**20
_TAG = hashlib.sha256().digest_size


def cache_dir() -> Path:
    """``${XDG_CACHE_HOME:-~/.cache}/vehicle-workbench``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "vehicle-workbench"


def key_path() -> Path:
    """``${XDG_CONFIG_HOME:-~/.config}/vehicle-workbench/cache.key``: outside the cache."""
    base = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return Path(base) / "vehicle-workbench" / "cache.key"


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


def _secret() -> bytes | None:
    """The per-user HMAC key, created on first use; ``None`` where none can be kept."""
    path = key_path()
    data = read_regular(path, 1024)
    if data is not None and len(data) >= 32:
        return data
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:  # another process made it, or it is not a usable file
        data = read_regular(path, 1024)
        return data if data is not None and len(data) >= 32 else None
    except OSError:
        return None
    with os.fdopen(fd, "wb") as fh:
        fh.write(secrets.token_bytes(32))
    data = read_regular(path, 1024)
    return data if data is not None and len(data) >= 32 else None


def _tag(secret: bytes, key: str, payload: bytes) -> bytes:
    return hmac.new(secret, key.encode() + b"\0" + payload, hashlib.sha256).digest()


def _load(path: Path, key: str, secret: bytes, returns: type | tuple[type, ...]):
    """The authenticated, type-checked value of an entry, or ``None`` on any doubt."""
    data = read_regular(path, MAX_ENTRY_BYTES)
    if data is None or len(data) <= _TAG:
        return None
    tag, payload = data[:_TAG], data[_TAG:]
    if not hmac.compare_digest(tag, _tag(secret, key, payload)):
        return None
    try:
        value = pickle.loads(payload)  # authenticated: written by this user's workbench
    except Exception:  # noqa: BLE001 - an entry of an older format: recompute
        return None
    return value if isinstance(value, returns) else None


def _store(path: Path, key: str, secret: bytes, value) -> None:
    """Write atomically (temporary file + rename); a failure leaves no partial entry."""
    try:
        payload = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        atomic_write_bytes(path, _tag(secret, key, payload) + payload, follow_links=False)
    except Exception:  # noqa: BLE001 - read-only or full disk: the result is still returned
        pass


def disk_cache(
    *modules: str, returns: type | tuple[type, ...] = object
) -> Callable[[Callable[..., T]], Callable[..., T]]:
    """Decorator: memoise on disk, keyed on the source of ``modules`` (and the
    function's own module) and the positional arguments.

    Parameters
    ----------
    *modules : str
        Import names of the modules the result depends on.
    returns : type or tuple of type
        The type every value read back must have; anything else is recomputed.

    Returns
    -------
    callable
        The decorator.
    """

    def decorate(fn: Callable[..., T]) -> Callable[..., T]:
        deps = tuple(dict.fromkeys((fn.__module__, *modules)))

        @functools.cache
        def cached(*args):
            if os.environ.get("VEHICLE_WORKBENCH_CACHE", "").lower() == "off":
                return fn(*args)
            secret = _secret()
            if secret is None:
                return fn(*args)
            key = cache_key(f"{fn.__module__}.{fn.__qualname__}", deps, args)
            path = cache_dir() / f"{fn.__name__}-{key[:40]}.pickle"
            value = _load(path, key, secret, returns)
            if value is not None:
                return value
            value = fn(*args)
            _store(path, key, secret, value)
            return value

        cached.__wrapped__ = fn
        cached.__doc__ = fn.__doc__
        return cached

    return decorate
