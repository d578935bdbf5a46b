"""Figures of the papers, drawn from saved results.

One function per paper figure, ``(result, ax) -> ax`` (or ``(result, fig)`` for multi-panel
figures); they read a :class:`~bodyschema.results.RunResult` loaded from disk and never
simulate.  :func:`save_figure` writes a figure atomically; :func:`draw` draws every figure of a
saved run through the plots module its experiment's spec names (``ExperimentSpec.figures``).
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from bodyschema.experiments import registry  # noqa: E402
from bodyschema.results import RunResult, atomic_path  # noqa: E402

__all__ = ["draw", "save_figure", "new_figure", "plt"]


def draw(result: RunResult, folder: str | os.PathLike[str]) -> list[Path]:
    """Draw every figure of the saved run ``result`` into ``folder`` (created if missing).

    The experiment's spec names its plots module (``ExperimentSpec.figures``); that module's
    ``draw_all(result, folder)`` draws the figures.
    """
    spec = registry.get(result.experiment)
    module = importlib.import_module(spec.figures)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return list(module.draw_all(result, folder))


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
