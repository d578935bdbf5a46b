"""Execute one run of a registered experiment and store it.

:func:`execute` is what ``bodyschema run`` (and every sweep cell) calls: it builds the configuration
(the ``--quick`` preset first, then the user's ``--set`` overrides), runs the protocol, times it,
writes the run folder as a whole (:mod:`bodyschema.results.store`), and draws the figures from the
saved files.

Where a run goes: ``DIR/<experiment>/<label>/seed-N`` where ``<label>`` names the settings that differ
from the defaults (``tool.length=0.2``; ``quick`` first for the quick preset; nothing for the defaults),
exactly as a sweep cell of the same settings is named, so runs of different settings never share a
folder. A completed folder with the same fingerprint (same code, same config) is reused; one with
another fingerprint is moved aside; ``overwrite=True`` runs again and replaces it.
"""

from __future__ import annotations

import os
import shlex
import shutil
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bodyschema import plots
from bodyschema._version import __version__
from bodyschema.config import Config, apply_overrides, flatten, parse_assignment
from bodyschema.errors import ResourceError
from bodyschema.experiments import registry
from bodyschema.results import RunResult, atomic_path, is_complete, load_run, save_run
from bodyschema.results.naming import config_label
from bodyschema.results.provenance import fingerprint, provenance
from bodyschema.results.store import (
    discard,
    ensure_writable,
    folder_lock,
    move_aside,
    read_fingerprint,
    staging_folder,
    write_error,
)

__all__ = [
    "build_config", "execute", "command_line", "RunPlan", "plan_run", "run_folder", "check_resources",
    "available_memory_bytes",
]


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


def run_folder(out: str | os.PathLike[str], experiment: str, label: str, seed: int) -> Path:
    """``out/<experiment>/<label>/seed-N`` (``out/<experiment>/seed-N`` for the defaults)."""
    base = Path(out) / experiment
    return (base / label if label else base) / f"seed-{int(seed)}"


@dataclass(frozen=True)
class RunPlan:
    """What a run would do, decided before it starts.

    Attributes:
        config: The resolved configuration.
        fingerprint: Its fingerprint (version, source, config).
        folder: The run folder.
        state: ``"new"`` (nothing there), ``"complete"`` (done with the same fingerprint: reused),
            ``"stale"`` (done with another fingerprint: moved aside first) or ``"incomplete"``.
        estimate: The experiment's estimate of robot time and memory (``None`` if it gives none).
    """

    config: Config
    fingerprint: str
    folder: Path
    state: str
    estimate: registry.Estimate | None = None


def available_memory_bytes() -> float:
    """Memory this machine can give a new run now (``MemAvailable``; all of RAM where unknown)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


def check_resources(name: str, estimate: registry.Estimate, available: float | None = None) -> None:
    """Refuse a run whose estimated memory does not fit this machine.

    Raises:
        ResourceError: One line with what it would need, what there is, and the settings to lower.
    """
    have = available_memory_bytes() if available is None else available
    if estimate.memory_bytes > have:
        lower = f"; lower {', '.join(estimate.drivers)}" if estimate.drivers else ""
        raise ResourceError(
            f"{name}: these settings need about {estimate.memory_bytes / 2**30:.3g} GiB of memory and this "
            f"machine has {have / 2**30:.3g} GiB available{lower}"
        )


def plan_run(
    name: str,
    seed: int = 0,
    overrides: Sequence[str] = (),
    *,
    quick: bool = False,
    out: str | os.PathLike[str] = "results",
    folder: str | os.PathLike[str] | None = None,
) -> RunPlan:
    """Validate a run's settings, estimate what it needs and find its folder and state.

    Nothing runs and nothing is written.

    Raises:
        ConfigError: A setting is invalid.
        ResourceError: The run would not fit this machine's memory.
    """
    spec = registry.get(name)
    cfg = build_config(spec.name, overrides, quick)
    fp = fingerprint(cfg.to_dict())
    if folder is None:
        flat = flatten(cfg)
        keys = list(dict.fromkeys(parse_assignment(o)[0] for o in overrides))
        base = flatten(build_config(spec.name, (), quick))
        label = config_label([(k, flat[k]) for k in keys], base, quick)
        folder = run_folder(out, spec.name, label, seed)
    folder = Path(folder)
    if is_complete(folder):
        state = "complete" if read_fingerprint(folder) == fp else "stale"
    else:
        state = "incomplete" if folder.exists() else "new"
    estimate = spec.estimate(cfg) if spec.estimate is not None else None
    if estimate is not None:
        check_resources(spec.name, estimate)
    return RunPlan(cfg, fp, folder, state, estimate)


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
    overwrite: bool = False,
) -> tuple[RunResult, Path]:
    """Run experiment ``name`` with ``seed`` into its run folder (see the module docstring).

    Args:
        name: Registered experiment name.
        seed: Run seed.
        overrides: ``--set`` strings.
        quick: Apply the experiment's quick preset first.
        out: Results root.
        ctx: Progress / video context (a silent one by default).
        figures: Draw the figures after saving.
        folder: Write the run into this folder instead of the one its settings name (sweep cells).
        overwrite: Run again even when a complete run of the same fingerprint is there.

    Returns:
        The result (with its series) and its folder; for a complete run that is reused, the result
        as read back from its folder.

    Raises:
        RunLockedError: Another process is writing the same run folder.
        OutputError: The folder cannot be written (one line; nothing half-written is left).
    """
    spec = registry.get(name)
    plan = plan_run(spec.name, seed, overrides, quick=quick, out=out, folder=folder)
    ensure_writable(plan.folder.parent)
    with folder_lock(plan.folder):
        # decided again under the lock: another process may have finished it meanwhile
        plan = plan_run(spec.name, seed, overrides, quick=quick, out=out, folder=plan.folder)
        if plan.state == "complete" and not overwrite:
            return load_run(plan.folder), plan.folder
        result = _run(spec, plan, int(seed), list(overrides), quick, ctx or registry.RunContext())
        _store(result, plan, ctx, figures, overwrite)
    return result, plan.folder


def _run(
    spec: registry.ExperimentSpec, plan: RunPlan, seed: int, overrides: list[str], quick: bool,
    ctx: registry.RunContext,
) -> RunResult:
    started = provenance()
    t0 = time.perf_counter()
    result = spec.run(plan.config, seed, ctx)
    result.wall_time_s = time.perf_counter() - t0
    result.experiment = spec.name
    result.seed = seed
    result.config = plan.config.to_dict()
    result.package_version = __version__
    result.command = command_line(spec.name, seed, overrides, quick)
    result.fingerprint = plan.fingerprint
    result.provenance = started
    merged: dict[str, Any] = dict(spec.paper)
    merged.update(result.paper)
    result.paper = merged
    return result


def _store(
    result: RunResult, plan: RunPlan, ctx: registry.RunContext | None, figures: bool, overwrite: bool
) -> None:
    """Write the run into its staging folder, then put it in place of the old one."""
    stage = staging_folder(plan.folder)
    discard(stage)
    try:
        if ctx is not None and ctx.video and ctx.frames:
            write_video(ctx.frames, stage / "video.mp4", fps=ctx.video_fps)
        save_run(result, stage)
        if figures:
            plots.draw(load_run(stage), stage / "figures")
        if plan.folder.exists():
            if plan.state == "complete" and overwrite:
                shutil.rmtree(plan.folder)
            else:  # stale or incomplete: kept beside the new run
                move_aside(plan.folder, read_fingerprint(plan.folder) or "incomplete")
        os.replace(stage, plan.folder)
    except OSError as exc:
        discard(stage)
        raise write_error(plan.folder, exc) from None
    except BaseException:
        discard(stage)
        raise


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
