"""Where a result came from: the code, the configuration, the machine and the command.

Every ``metrics.json`` carries a ``provenance`` object and a ``fingerprint`` beside its ``metrics``
(like ``timings``, so the metrics stay the same bit for bit):

- ``source``: a SHA-256 of the package's own files (every ``.py``, ``.xml`` and asset below
  ``bodyschema/``, by relative path and content), and, when the package is a git checkout, its commit
  and whether the tree was dirty (uncommitted changes in the package's files);
- ``versions``: Python, NumPy, MuJoCo, OpenCV, scikit-learn, Gymnasium (and bodyschema);
- ``platform``, ``cpu_count``, the ``command`` line and the ``started`` time (UTC, ISO 8601).

The **fingerprint** of a run is a SHA-256 over the package version, the source hash and the
resolved configuration: two runs with the same fingerprint ran the same code on the same settings,
so a completed run folder with the same fingerprint can be reused, and one with another fingerprint
is stale (moved aside, never mixed in).
"""

from __future__ import annotations

import datetime as _dt
import functools
import hashlib
import importlib.metadata
import json
import os
import platform
import subprocess
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from bodyschema._version import __version__

__all__ = ["source_hash", "git_state", "fingerprint", "provenance", "PACKAGE_ROOT"]

PACKAGE_ROOT = Path(__file__).resolve().parents[1]
_SOURCE_SUFFIXES = {".py", ".xml", ".png", ".stl", ".obj", ".msh", ".json"}
_DISTRIBUTIONS = {
    "numpy": "numpy",
    "mujoco": "mujoco",
    "opencv": "opencv-python-headless",
    "scikit-learn": "scikit-learn",
    "gymnasium": "gymnasium",
}


@functools.lru_cache(maxsize=1)
def source_hash() -> str:
    """SHA-256 (hex) of the package's source files, by relative path and content (cached)."""
    h = hashlib.sha256()
    for path in sorted(PACKAGE_ROOT.rglob("*")):
        if not path.is_file() or path.suffix not in _SOURCE_SUFFIXES or "__pycache__" in path.parts:
            continue
        h.update(path.relative_to(PACKAGE_ROOT).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def git_state() -> dict[str, Any] | None:
    """``{"commit", "dirty"}`` of the git checkout holding the package, or ``None`` if there is none."""
    def git(*args: str) -> str | None:
        try:
            done = subprocess.run(
                ["git", "-C", str(PACKAGE_ROOT), *args],
                capture_output=True, text=True, timeout=10, check=False,
            )
        except (OSError, subprocess.SubprocessError):
            return None
        return done.stdout if done.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    if commit is None:
        return None
    status = git("status", "--porcelain", "--", ".")
    return {"commit": commit.strip(), "dirty": bool(status and status.strip())}


def fingerprint(config: Mapping[str, Any]) -> str:
    """The run fingerprint: SHA-256 (first 16 hex digits) of version, source and resolved config."""
    doc = json.dumps({"version": __version__, "source": source_hash(), "config": config}, sort_keys=True)
    return hashlib.sha256(doc.encode()).hexdigest()[:16]


def _version_of(dist: str) -> str | None:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return None


def provenance(command: Sequence[str] | None = None) -> dict[str, Any]:
    """The provenance object of a run started now (see the module docstring).

    Args:
        command: The command line (default: ``sys.argv``).
    """
    versions: dict[str, Any] = {"python": platform.python_version(), "bodyschema": __version__}
    versions.update({name: _version_of(dist) for name, dist in _DISTRIBUTIONS.items()})
    return {
        "source": {"sha256": source_hash(), "git": git_state()},
        "versions": versions,
        "platform": platform.platform(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "command": list(sys.argv if command is None else command),
        "started": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
    }
