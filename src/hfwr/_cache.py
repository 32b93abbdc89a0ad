"""Where numba keeps its compiled cache: a per-user folder, never the installed package.

numba writes the cache of ``@njit(cache=True)`` functions beside their source by default,
i.e. into the installed package's ``__pycache__``: a read-only install (a system site-packages,
a container layer) then recompiles in every process and a shared install is written to by
every user. :func:`configure_numba_cache` sets ``NUMBA_CACHE_DIR`` to the user's cache folder
(``platformdirs.user_cache_dir("hfwr")/numba``, e.g. ``~/.cache/hfwr/numba``), unless the user
has set it; it runs when :mod:`hfwr` is imported, before numba is.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["configure_numba_cache", "numba_cache_dir"]


def numba_cache_dir() -> Path:
    """The per-user folder for numba's cache (created); a temporary folder if it cannot be."""
    from platformdirs import user_cache_dir

    for folder in (
        Path(user_cache_dir("hfwr", appauthor=False)) / "numba",
        Path(tempfile.gettempdir()) / f"hfwr-numba-{os.getuid() if hasattr(os, 'getuid') else 0}",
    ):
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(folder, os.W_OK):
            return folder
    return folder


def configure_numba_cache() -> None:
    """Set ``NUMBA_CACHE_DIR`` to :func:`numba_cache_dir` unless the user has set it."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    os.environ["NUMBA_CACHE_DIR"] = str(numba_cache_dir())
