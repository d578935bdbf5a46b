"""Figures of the papers, drawn from saved results.

One function per paper figure, ``(result, ax) -> ax`` (or ``(result, fig)`` for multi-panel
figures); they read a :class:`~bodyschema.experiments.results.RunResult` loaded from disk and never
simulate.  :func:`save_figure` writes a figure atomically.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from bodyschema.experiments.results import atomic_path  # noqa: E402

__all__ = ["save_figure", "new_figure", "plt"]


def new_figure(nrows: int = 1, ncols: int = 1, size: tuple[float, float] = (6.0, 4.0)):  # type: ignore[no-untyped-def]
    """A figure and axes with bodyschema's defaults."""
    fig, axes = plt.subplots(nrows, ncols, figsize=size, squeeze=False, constrained_layout=True)
    return fig, axes


def save_figure(fig: Figure, path: str | os.PathLike[str], dpi: int = 110) -> Path:
    """Save ``fig`` as PNG at ``path`` atomically and close it."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    plt.close(fig)
    return path
