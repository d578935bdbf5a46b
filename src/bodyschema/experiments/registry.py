"""The registry of paper experiments.

Each experiment module defines one :class:`ExperimentSpec` and calls :func:`register` at import.
:func:`get` looks a name up (with a "did you mean" error for a misspelt one) and :func:`names` lists
them; the built-in experiments are imported lazily on first use, so importing bodyschema stays cheap.

A spec is a thin assembler: ``run(config, seed, ctx)`` executes the paper's protocol from library
parts and returns a :class:`~bodyschema.results.RunResult`; ``figures`` names the
plots module whose ``draw_all(result, folder)`` draws the paper's figures from a *saved* result (the
plots layer sits above the experiments, so a spec names its module rather than importing it);
``sweep_presets`` are the papers' named sweeps; ``comparisons`` lists the rows of the table that
sets our numbers beside the paper's (and beside the targets we hold ourselves to).
"""

from __future__ import annotations

import contextlib
import difflib
import importlib
import operator
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.config import Config
from bodyschema.errors import UnknownNameError
from bodyschema.results import RunResult

__all__ = [
    "Comparison",
    "Estimate",
    "ExperimentSpec",
    "SweepPreset",
    "Phase",
    "RunContext",
    "register",
    "unregister",
    "get",
    "find",
    "names",
    "registered",
    "lookup_metric",
]

# Modules that define the built-in experiments (imported on first registry use).
BUILTIN_MODULES: tuple[str, ...] = (
    "bodyschema.experiments.tool_use",
    "bodyschema.experiments.cutaneo_motor",
    "bodyschema.experiments.action_mirroring",
)

_OPS: dict[str, Callable[[Any, Any], bool]] = {
    ">=": operator.ge,
    "<=": operator.le,
    ">": operator.gt,
    "<": operator.lt,
    "==": operator.eq,
}


@dataclass(frozen=True)
class Comparison:
    """One row of the ours-versus-paper table.

    Attributes:
        key: Dotted path into ``metrics`` (``"direction_correct.z"``).
        label: What the row shows, for a reader.
        paper: The paper's value (number or text), or ``None`` if the paper does not report it.
        target: Our acceptance target as ``(op, value)``, e.g. ``(">=", 0.95)``, or ``None``.
        unit: Unit of the value, for display.
    """

    key: str
    label: str
    paper: Any = None
    target: tuple[str, float] | None = None
    unit: str = ""

    def passes(self, value: Any) -> bool | None:
        """Whether ``value`` meets the target (``None`` if there is no target or no value)."""
        if self.target is None or value is None:
            return None
        op, ref = self.target
        try:
            return bool(_OPS[op](float(value), float(ref)))
        except (TypeError, ValueError):
            return None

    def target_text(self) -> str:
        return "" if self.target is None else f"{self.target[0]} {self.target[1]:g}"


@dataclass(frozen=True)
class Estimate:
    """What a run will need, estimated from its settings before it starts.

    Attributes:
        robot_time_s: Simulated robot time the protocol covers, s.
        memory_bytes: Peak memory the run allocates beyond the interpreter and libraries, bytes.
        drivers: The dotted config keys that drive the estimate most (named when a run is refused).
    """

    robot_time_s: float
    memory_bytes: float
    drivers: tuple[str, ...] = ()


@dataclass(frozen=True)
class SweepPreset:
    """A named sweep of one experiment: ``bodyschema sweep EXPERIMENT --preset NAME``.

    Attributes:
        name: Preset name.
        vary: ``--vary`` strings (validated against the config like any ``--vary``).
        doc: What the sweep asks.
    """

    name: str
    vary: tuple[str, ...]
    doc: str


@dataclass(frozen=True)
class ExperimentSpec:
    """A registered paper experiment.

    Attributes:
        name: Command-line name, e.g. ``"tool-use"``.
        title: The paper's title.
        paper_file: The paper's file name under ``shared/papers``.
        summary: One paragraph: what the experiment shows.
        config_cls: Its configuration class; defaults are the paper's settings.
        run: ``run(config, seed, ctx) -> RunResult`` (timing and provenance are filled in by the
            runner).
        figures: Dotted name of the module whose ``draw_all(result, folder) -> [png paths]`` draws
            the figures from a saved result (``"bodyschema.plots.tool_use"``).
        comparisons: Rows of the ours-versus-paper table.
        paper: The paper's values keyed like ``metrics`` (written to ``metrics.json``).
        quick: Dotted-key overrides of the ``--quick`` preset (small enough for the test suite).
        sweep_presets: The papers' named sweeps of this experiment.
        estimate: ``estimate(config) -> Estimate``: robot time and memory from the settings, checked
            before a run starts (``None``: not estimated).
    """

    name: str
    title: str
    paper_file: str
    summary: str
    config_cls: type[Config]
    run: Callable[[Any, int, RunContext], RunResult]
    figures: str
    comparisons: tuple[Comparison, ...] = ()
    paper: Mapping[str, Any] = field(default_factory=dict)
    quick: Mapping[str, Any] = field(default_factory=dict)
    sweep_presets: tuple[SweepPreset, ...] = ()
    estimate: Callable[[Any], Estimate] | None = None


class Phase:
    """Progress of one phase of a run; ``advance()`` as work completes."""

    def __init__(self, ctx: RunContext, name: str, total: int | None) -> None:
        self.ctx, self.name, self.total, self.done = ctx, name, total, 0

    def advance(self, n: int = 1) -> None:
        self.done += n
        if self.ctx.on_progress is not None:
            self.ctx.on_progress(self.name, self.done, self.total)


class RunContext:
    """What a running experiment may use besides its config and seed.

    Args:
        on_progress: Callback ``(phase, done, total)``; the CLI draws progress bars from it.
        on_phase: Callback ``(phase, total)`` when a phase starts.
        video: Whether camera frames should be collected for ``video.mp4``.
        video_fps: Frame rate of the video, in frames per second.
    """

    def __init__(
        self,
        on_progress: Callable[[str, int, int | None], None] | None = None,
        on_phase: Callable[[str, int | None], None] | None = None,
        video: bool = False,
        video_fps: float = 20.0,
    ) -> None:
        self.on_progress = on_progress
        self.on_phase = on_phase
        self.video = video
        self.video_fps = video_fps
        self.frames: list[np.ndarray] = []

    @contextlib.contextmanager
    def phase(self, name: str, total: int | None = None) -> Iterator[Phase]:
        """Announce a phase of ``total`` steps and yield its :class:`Phase`."""
        if self.on_phase is not None:
            self.on_phase(name, total)
        ph = Phase(self, name, total)
        yield ph
        if total is not None and ph.done < total:
            ph.advance(total - ph.done)

    def add_frame(self, frame: np.ndarray) -> None:
        """Keep an RGB frame (H, W, 3) uint8 for the video, if video was asked for."""
        if self.video:
            self.frames.append(np.asarray(frame, dtype=np.uint8).copy())


_REGISTRY: dict[str, ExperimentSpec] = {}
_loaded = False


def register(spec: ExperimentSpec) -> ExperimentSpec:
    """Add ``spec`` to the registry (replacing a spec of the same name)."""
    _REGISTRY[spec.name] = spec
    return spec


def unregister(name: str) -> None:
    """Remove a registered experiment (used by tests that register synthetic ones)."""
    _REGISTRY.pop(name, None)


def _load_builtins() -> None:
    global _loaded
    if _loaded:
        return
    _loaded = True
    for mod in BUILTIN_MODULES:
        try:
            importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            if exc.name != mod:  # a real missing dependency inside the module
                raise


def registered() -> set[str]:
    """Names registered so far, without importing the built-in experiments."""
    return set(_REGISTRY)


def names() -> list[str]:
    """Names of all registered experiments, sorted."""
    _load_builtins()
    return sorted(_REGISTRY)


def get(name: str) -> ExperimentSpec:
    """The spec named ``name``.

    Raises:
        UnknownNameError: With the closest registered name.
    """
    if name in _REGISTRY:  # already registered: no need to import the built-in modules
        return _REGISTRY[name]
    _load_builtins()
    if name in _REGISTRY:
        return _REGISTRY[name]
    close = difflib.get_close_matches(name, list(_REGISTRY), n=1, cutoff=0.3)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    known = ", ".join(sorted(_REGISTRY)) or "none"
    raise UnknownNameError(f"unknown experiment {name!r}{hint} (known: {known})")


def find(name: str) -> ExperimentSpec | None:
    """The spec named ``name``, or ``None`` when no such experiment is registered.

    For readers of saved results (reports, figures), which show a run of an experiment that is not
    registered in this process without its paper values rather than failing.
    """
    if name not in _REGISTRY:
        _load_builtins()
    return _REGISTRY.get(name)


def lookup_metric(metrics: Mapping[str, Any], key: str) -> Any:
    """Value at dotted ``key`` in nested ``metrics``, or ``None`` if absent."""
    node: Any = metrics
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    return node
