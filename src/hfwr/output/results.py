"""Output folders that cannot be mixed, cut or turned against the system: a lock per folder,
result sets published whole, and no symlink or device node followed or replaced.

One command's files (e.g. ``sweep.nc``, ``sweep.csv``, ``optimum.json``) form a *result set*:

1. :func:`locked_folder` takes an exclusive lock on the ``--out`` folder (the file
   :data:`LOCK_NAME` inside it, :mod:`filelock`); a second writer is refused at once with
   :class:`FolderBusy` (one line, exit 1) instead of interleaving its files with the first's.
   Under the lock, temporaries a killed run left behind are removed.
2. :func:`result_set` gives a staging folder inside ``--out``; the command writes every file
   there. If anything fails (a full disk, an error, an interrupt) the staging folder is removed
   and the previous result set stays as it was.
3. On success the previous set's manifest (:data:`MANIFEST_NAME`) is removed, every staged file
   is renamed over its target (a rename needs no space), files of the previous set that the new
   one does not have are removed, and the new manifest, listing each file with its size and
   SHA-256, is renamed into place **last**. A folder whose manifest is missing or does not
   match its files (:func:`verify_result_set`) holds no complete result set.

Paths inside ``--out`` are never followed out of it: a target that exists as a symlink, a
device node, a pipe or a folder is refused (:class:`hfwr.errors.InputError`, exit 2), and so is
a sub-folder that is a symlink.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import stat
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hfwr.errors import DataError, HfwrError, InputError

__all__ = [
    "LOCK_NAME",
    "MANIFEST_NAME",
    "STAGING_PREFIX",
    "FolderBusy",
    "ResultSet",
    "check_folder",
    "check_output_file",
    "file_sha256",
    "locked_folder",
    "result_set",
    "verify_result_set",
]

LOCK_NAME = ".hfwr.lock"
"""The lock file inside an output folder (held while a command writes there)."""

MANIFEST_NAME = "manifest.json"
"""The result set's manifest: written last; lists every file with its size and SHA-256."""

STAGING_PREFIX = ".hfwr-staging-"
"""Prefix of the staging folders inside an output folder."""

MANIFEST_FORMAT = "hfwr result set 1"


class FolderBusy(HfwrError):
    """Another hfwr command holds the output folder's lock (exit status 1)."""


def _kind(mode: int) -> str:
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device node"
    if stat.S_ISFIFO(mode):
        return "a named pipe"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def check_output_file(path: Path, option: str) -> None:
    """Refuse ``path`` as an output file unless it is missing or a regular file (not a link).

    Raises
    ------
    InputError
        ``option = path: is a symbolic link (or a device node, ...); hfwr writes regular files
        only``.
    """
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    if not stat.S_ISREG(mode):
        raise InputError(
            f"{option} = {path}: is {_kind(mode)}; hfwr writes regular files only and never "
            "replaces or follows a link, device or folder"
        )


def check_folder(path: Path, option: str, *, inside: Path | None = None) -> Path:
    """``path`` as an output folder: created if missing; refused if it is something else.

    With ``inside`` (a folder of results), ``path`` must not be a symbolic link: a link inside
    ``--out`` is never followed out of it.
    """
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        mode = None
    if mode is not None:
        if inside is not None and stat.S_ISLNK(mode):
            raise InputError(
                f"{option}: {path} is a symbolic link; hfwr does not follow links out of {inside}"
            )
        if not path.is_dir():
            raise InputError(f"{option} = {path}: is {_kind(mode)}, not a folder")
        return path
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError(f"{option} = {path}: cannot create the folder ({err.strerror})") from None
    return path


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes, as hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _remove_leftovers(folder: Path) -> None:
    """Staging folders a killed run left behind (called under the lock only)."""
    with os.scandir(folder) as entries:
        for entry in entries:
            if entry.name.startswith(STAGING_PREFIX) and entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path, ignore_errors=True)


@contextmanager
def locked_folder(folder: Path, option: str = "--out") -> Iterator[Path]:
    """Hold the exclusive lock of ``folder`` (created if missing) for the block.

    Raises
    ------
    FolderBusy
        At once, when another process holds the lock.
    """
    from filelock import FileLock, Timeout

    check_folder(folder, option)
    lock_path = folder / LOCK_NAME
    check_output_file(lock_path, f"{option} lock file")
    lock = FileLock(str(lock_path), timeout=0)
    try:
        lock.acquire()
    except Timeout:
        raise FolderBusy(
            f"{option} = {folder}: another hfwr command is writing there (it holds "
            f"{lock_path}); wait for it to finish or choose another folder"
        ) from None
    try:
        _remove_leftovers(folder)
        yield folder
    finally:
        lock.release()


@dataclass
class ResultSet:
    """A result set being written: put files under ``staging``; after the ``with`` block
    ``published`` lists their final paths (inside ``folder``)."""

    folder: Path
    command: str
    staging: Path
    published: list[Path] = field(default_factory=list)

    def path(self, name: str) -> Path:
        """The staging path of the file ``name`` (relative, inside the set)."""
        rel = Path(name)
        if rel.is_absolute() or ".." in rel.parts or not rel.parts:
            raise ValueError(f"result-set file names are relative and stay inside: {name!r}")
        target = self.staging / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        return target

    def staged_files(self) -> list[Path]:
        """Every regular file under the staging folder, relative to it, in the order written."""
        found: list[tuple[int, Path]] = []
        for root, _dirs, files in os.walk(self.staging):
            for name in files:
                p = Path(root) / name
                if not name.startswith(".") and p.is_file() and not p.is_symlink():
                    found.append((p.stat().st_mtime_ns, p.relative_to(self.staging)))
        return [rel for _, rel in sorted(found)]

    def final(self, staged: Path) -> Path:
        """The final path of a staging path (or of one relative to the staging folder)."""
        rel = staged.relative_to(self.staging) if staged.is_absolute() else staged
        return self.folder / rel


def _read_manifest(folder: Path) -> dict[str, Any] | None:
    path = folder / MANIFEST_NAME
    try:
        if not stat.S_ISREG(os.lstat(path).st_mode):
            return None
        doc = json.loads(path.read_text("utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and isinstance(doc.get("files"), dict) else None


def _check_targets(rs: ResultSet, names: list[Path]) -> None:
    """Refuse before any rename: a target or a sub-folder that is not a plain file/folder."""
    for rel in names:
        parent = rs.folder
        for part in rel.parts[:-1]:
            parent = parent / part
            check_folder(parent, "--out", inside=rs.folder)
        check_output_file(rs.folder / rel, f"--out file {rel}")
    check_output_file(rs.folder / MANIFEST_NAME, f"--out file {MANIFEST_NAME}")


def _publish(rs: ResultSet) -> None:
    """Rename the staged files into place, manifest last (see the module docstring)."""
    from hfwr import __version__
    from hfwr.output.io import write_json

    names = rs.staged_files()
    _check_targets(rs, names)
    entries = {
        rel.as_posix(): {
            "bytes": (rs.staging / rel).stat().st_size,
            "sha256": file_sha256(rs.staging / rel),
        }
        for rel in names
    }
    manifest_tmp = write_json(
        rs.staging / f".{MANIFEST_NAME}",
        {
            "format": MANIFEST_FORMAT,
            "command": rs.command,
            "hfwr_version": __version__,
            "written_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "files": entries,
        },
    )
    old = _read_manifest(rs.folder)
    (rs.folder / MANIFEST_NAME).unlink(missing_ok=True)  # from here on: no complete set
    for rel in names:
        os.replace(rs.staging / rel, rs.folder / rel)
    for stale in sorted(set((old or {}).get("files", {})) - set(entries)):
        rel = Path(stale)
        if rel.is_absolute() or ".." in rel.parts:
            continue
        target = rs.folder / rel
        try:
            if stat.S_ISREG(os.lstat(target).st_mode):
                target.unlink()
        except FileNotFoundError:
            pass
    os.replace(manifest_tmp, rs.folder / MANIFEST_NAME)
    rs.published = [rs.folder / rel for rel in names]


@contextmanager
def result_set(folder: Path, command: str) -> Iterator[ResultSet]:
    """Stage one command's files in ``folder`` and publish them whole when the block succeeds.

    Call it under :func:`locked_folder`. On any exception the staging folder is removed and
    the previous result set is left as it was.
    """
    staging = Path(tempfile.mkdtemp(prefix=STAGING_PREFIX, dir=folder))
    rs = ResultSet(folder=folder, command=command, staging=staging)
    try:
        yield rs
        _publish(rs)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def verify_result_set(folder: str | os.PathLike[str]) -> dict[str, Path]:
    """The files of the complete result set in ``folder``, checked against its manifest.

    Raises
    ------
    DataError
        When the manifest is missing or a file is missing or differs from it (the set was
        never completed, or was altered).
    """
    root = Path(folder)
    doc = _read_manifest(root)
    if doc is None or doc.get("format") != MANIFEST_FORMAT:
        raise DataError(f"{root}: no complete result set (no valid {MANIFEST_NAME})")
    out: dict[str, Path] = {}
    for name, entry in doc["files"].items():
        path = root / name
        try:
            ok = stat.S_ISREG(os.lstat(path).st_mode) and file_sha256(path) == entry["sha256"]
        except (OSError, KeyError, TypeError):
            ok = False
        if not ok:
            raise DataError(f"{root}: {name} is missing or differs from {MANIFEST_NAME}")
        out[name] = path
    return out
