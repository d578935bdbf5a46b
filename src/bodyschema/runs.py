"""Execute one run of a registered experiment and store it.

:func:`execute` is what ``bodyschema run`` (and every sweep cell) calls: it builds the configuration
(the ``--quick`` preset first, then the user's ``--set`` overrides), runs the protocol, times it,
writes the run folder atomically, and draws the figures from the saved files.
"""

from __future__ import annotations

import shlex
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from bodyschema import plots
from bodyschema._version import __version__
from bodyschema.config import Config, apply_overrides
from bodyschema.experiments import registry
from bodyschema.results import RunResult, atomic_path, load_run, run_dir, save_run

__all__ = ["build_config", "execute", "command_line"]


def build_config(name: str, overrides: Iterable[str] = (), quick: bool = False) -> Config:
    """The configuration of experiment ``name`` with the quick preset and overrides applied."""
    spec = registry.get(name)
    cfg = spec.config_cls()
    if quick and spec.quick:
        cfg = apply_overrides(cfg, dict(spec.quick))
    overrides = list(overrides)
    if overrides:
        cfg = apply_overrides(cfg, overrides)
    return cfg


def command_line(
    name: str, seed: int, overrides: Sequence[str] = (), quick: bool = False, out: str | None = None
) -> str:
    """The ``bodyschema run`` command that reproduces a run."""
    parts = ["bodyschema", "run", name, "--seed", str(seed)]
    for o in overrides:
        parts += ["--set", o]
    if quick:
        parts.append("--quick")
    if out is not None:
        parts += ["--out", str(out)]
    return " ".join(shlex.quote(p) for p in parts)


def execute(
    name: str,
    seed: int = 0,
    overrides: Sequence[str] = (),
    *,
    quick: bool = False,
    out: str | Path = "results",
    ctx: registry.RunContext | None = None,
    figures: bool = True,
    folder: str | Path | None = None,
) -> tuple[RunResult, Path]:
    """Run experiment ``name`` with ``seed`` and write ``out/name/seed-N``.

    Args:
        name: Registered experiment name.
        seed: Run seed.
        overrides: ``--set`` strings.
        quick: Apply the experiment's quick preset first.
        out: Results root.
        ctx: Progress / video context (a silent one by default).
        figures: Draw the figures after saving.
        folder: Write the run into this folder instead of ``out/name/seed-N`` (sweep cells use it).

    Returns:
        The saved result (as read back from disk, without series) and its folder.
    """
    spec = registry.get(name)
    cfg = build_config(name, overrides, quick)
    ctx = ctx or registry.RunContext()
    t0 = time.perf_counter()
    result = spec.run(cfg, int(seed), ctx)
    wall = time.perf_counter() - t0
    result.experiment = spec.name
    result.seed = int(seed)
    result.config = cfg.to_dict()
    result.wall_time_s = wall
    result.package_version = __version__
    result.command = command_line(name, seed, overrides, quick)
    merged: dict[str, Any] = dict(spec.paper)
    merged.update(result.paper)
    result.paper = merged
    folder = Path(folder) if folder is not None else run_dir(out, spec.name, seed)
    # Remove an older metrics.json first: the folder counts as complete only once all is new.
    old = folder / "metrics.json"
    if old.exists():
        old.unlink()
    if ctx.video and ctx.frames:
        write_video(ctx.frames, folder / "video.mp4", fps=ctx.video_fps)
    save_run(result, folder)
    if figures:
        plots.draw(load_run(folder), folder / "figures")
    return result, folder


def write_video(frames: Sequence[Any], path: Path, fps: float = 20.0) -> Path:
    """Encode RGB frames (H, W, 3) uint8 as an H.264 MP4, atomically."""
    import imageio.v2 as imageio

    with atomic_path(path) as tmp:
        tmp_mp4 = tmp.with_suffix(".mp4")
        writer = imageio.get_writer(
            str(tmp_mp4),
            fps=fps,
            codec="libx264",
            quality=7,
            macro_block_size=1,
            ffmpeg_log_level="error",
        )
        try:
            for fr in frames:
                writer.append_data(fr)
        finally:
            writer.close()
        tmp_mp4.replace(tmp)
    return path
