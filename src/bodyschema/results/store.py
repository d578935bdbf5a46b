"""Run folders on disk: one writer at a time, whole folders or none, nothing overwritten unasked.

A run is written into a hidden staging folder beside its final one (``.seed-N.partial``) and renamed
onto ``seed-N`` only once its ``metrics.json`` and figures are written, so a run folder is either
complete or absent; an interrupted run, a full disk or a failure leaves at most the hidden staging
folder, which the next attempt removes. While a process writes a run folder it holds a lock
(``.seed-N.lock`` beside it, ``fcntl.flock``): a second writer refuses with one line instead of
interleaving files. The operating system releases the lock of a process that dies, so a lock file left
by a dead process is simply taken over.

A completed folder whose fingerprint differs from the run about to be made is **moved aside**, never
deleted: ``seed-N`` becomes ``seed-N.stale-<fingerprint>`` (``seed-N.stale-<fingerprint>-2`` if that
exists). Readers (report, sweeps) take only ``seed-N`` folders; ``bodyschema runs`` lists the stale
ones too.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import re
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

from bodyschema.errors import InputError

__all__ = [
    "RunLockedError",
    "OutputError",
    "staging_folder",
    "lock_path",
    "folder_lock",
    "exclusive_lock",
    "discard",
    "move_aside",
    "read_fingerprint",
    "ensure_writable",
    "is_run_folder_name",
    "write_error",
]

_RUN_NAME = re.compile(r"seed-\d+")


class RunLockedError(InputError):
    """Another live process is writing this run folder."""


class OutputError(InputError):
    """The output folder cannot be written (permission, a file in the way, a full disk)."""


def is_run_folder_name(name: str) -> bool:
    """Whether ``name`` is a current run folder's name (``seed-N``; not staging, not stale)."""
    return _RUN_NAME.fullmatch(name) is not None


def staging_folder(folder: str | os.PathLike[str]) -> Path:
    """The hidden folder a run is written into before it is renamed onto ``folder``."""
    f = Path(folder)
    return f.parent / f".{f.name}.partial"


def lock_path(folder: str | os.PathLike[str]) -> Path:
    """The lock file of a run folder (beside it, hidden)."""
    f = Path(folder)
    return f.parent / f".{f.name}.lock"


def write_error(path: str | os.PathLike[str], exc: OSError) -> OutputError:
    """One line for an ``OSError`` met while writing ``path``."""
    reason = {
        errno.ENOSPC: "the disk is full",
        errno.EDQUOT: "the disk quota is exceeded",
        errno.EACCES: "permission denied",
        errno.EPERM: "permission denied",
        errno.EROFS: "the file system is read-only",
        errno.ENOTDIR: "a file stands where a folder should be",
        errno.EEXIST: "a file stands where a folder should be",
    }.get(exc.errno or 0, exc.strerror or str(exc))
    return OutputError(f"cannot write {path}: {reason}; choose another --out or free the space")


def ensure_writable(folder: str | os.PathLike[str]) -> Path:
    """Create ``folder`` (and its parents) and check a file can be written in it.

    Raises:
        OutputError: With one line naming the folder and the reason.
    """
    f = Path(folder)
    try:
        f.mkdir(parents=True, exist_ok=True)
        probe = f / f".write-probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise write_error(f, exc) from None
    return f


@contextlib.contextmanager
def exclusive_lock(
    path: str | os.PathLike[str], busy: Callable[[str], Exception], remove: bool = False
) -> Iterator[None]:
    """Hold an exclusive ``fcntl.flock`` on the file ``path`` for the ``with`` block.

    The file records the holder (``process N``). With ``remove`` it is deleted on release; a lock
    taken on a file that another process deleted meanwhile is taken again on the new file, so two
    processes never both hold the lock.

    Raises:
        Exception: ``busy(holder)`` when another live process holds it.
        OutputError: If the lock file cannot be created.
    """
    path = Path(path)
    while True:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fh = open(path, "a+")  # noqa: SIM115 - held for the block
        except OSError as exc:
            raise write_error(path.parent, exc) from None
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "another process"
            fh.close()
            raise busy(holder) from None
        try:
            same = os.stat(path).st_ino == os.fstat(fh.fileno()).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        fh.close()  # the holder removed this file as we opened it: lock the current one
    with fh:
        try:
            fh.seek(0)
            fh.truncate()
            fh.write(f"process {os.getpid()}")
            fh.flush()
            yield
        finally:
            if remove:
                with contextlib.suppress(OSError):
                    path.unlink()
            fcntl.flock(fh, fcntl.LOCK_UN)


def folder_lock(folder: str | os.PathLike[str]) -> contextlib.AbstractContextManager[None]:
    """Hold the write lock of run folder ``folder`` for the ``with`` block.

    Raises:
        RunLockedError: If another live process holds it.
        OutputError: If the lock file cannot be created.
    """

    def busy(holder: str) -> Exception:
        return RunLockedError(
            f"{folder}: {holder} is writing this run right now; wait for it or use another --out"
        )

    return exclusive_lock(lock_path(folder), busy, remove=True)


def read_fingerprint(folder: str | os.PathLike[str]) -> str:
    """The fingerprint recorded in ``folder/metrics.json`` (``""`` if absent or unreadable)."""
    try:
        doc = json.loads((Path(folder) / "metrics.json").read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return ""
    value = doc.get("fingerprint") if isinstance(doc, dict) else None
    return value if isinstance(value, str) else ""


def move_aside(folder: str | os.PathLike[str], tag: str) -> Path:
    """Rename ``folder`` to ``<folder>.stale-<tag>`` (with a counter if taken); returns the new path."""
    f = Path(folder)
    tag = tag or "unknown"
    target = f.with_name(f"{f.name}.stale-{tag}")
    n = 2
    while target.exists():
        target = f.with_name(f"{f.name}.stale-{tag}-{n}")
        n += 1
    os.replace(f, target)
    return target


def discard(folder: str | os.PathLike[str]) -> None:
    """Remove a staging folder (missing is fine)."""
    shutil.rmtree(folder, ignore_errors=True)
