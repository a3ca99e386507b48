"""The user's cache folder for files a run can always remake (TVLQR gains, parsed plans):
``$XDG_CACHE_HOME/acromonk_bt/<kind>``, ``~/.cache`` by default; never beside the shipped
files, which may be read-only. Each file is ``<key>.npz`` holding its own key; a file that
is missing, unreadable or another key's is ignored (and remade by the caller)."""

from __future__ import annotations

import logging
import os
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import numpy as np

from acromonk_bt.atomic import atomic_write

log = logging.getLogger(__name__)

T = TypeVar("T")


def user_cache_dir(kind: str) -> Path:
    """``$XDG_CACHE_HOME/acromonk_bt/<kind>`` (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "acromonk_bt" / kind


def load_cached(
    kind: str, key: str, read: Callable[[np.lib.npyio.NpzFile], T], what: str
) -> T | None:
    """``read`` of the arrays stored under ``key``, or None when there is no such file or
    it is not valid (``read`` raises ValueError or KeyError for one it rejects); ``what``
    names the cache in the warning."""
    path = user_cache_dir(kind) / f"{key}.npz"
    try:
        with np.load(path, allow_pickle=False) as stored:
            if str(stored["key"]) != key:
                raise ValueError("the file holds another key")
            return read(stored)
    except FileNotFoundError:
        return None
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        log.warning("ignoring the %s cache file %s (%s); remaking it", what, path, exc)
        return None


def save_cached(kind: str, key: str, arrays: dict[str, np.ndarray], what: str) -> None:
    """Store ``arrays`` under ``key`` (atomically); a cache that cannot be written is only
    logged: the run goes on with what it computed."""
    folder = user_cache_dir(kind)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with atomic_write(folder / f"{key}.npz", binary=True) as handle:
            np.savez(handle, key=np.array(key), **arrays)
    except OSError as exc:
        log.warning("cannot write the %s cache in %s (%s)", what, folder, exc)
