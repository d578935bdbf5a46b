"""A fast synthetic experiment, registered only by the tests, for the runner, CLI, report and sweeps.

Its metric ``value`` is ``mu + noise_std * N(0, 1)`` drawn from the run's ``protocol`` stream, so
its mean and spread over seeds are known exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import Field

from bodyschema.config import Config, param
from bodyschema.experiments import registry
from bodyschema.plots import new_figure, save_figure
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams

NAME = "synthetic"


class NoiseConfig(Config):
    mu: float = param(1.0, unit="", doc="mean of the metric")
    noise_std: float = param(0.5, unit="", doc="standard deviation of the metric", ge=0)


class SyntheticConfig(Config):
    noise: NoiseConfig = Field(default_factory=NoiseConfig)
    steps: int = param(50, doc="length of the series", ge=1)
    fail: bool = param(False, doc="raise inside the run (to test failure isolation)")


def run(cfg: SyntheticConfig, seed: int, ctx: registry.RunContext) -> RunResult:
    if cfg.fail:
        raise RuntimeError("synthetic failure requested by config")
    rng = RngStreams(seed)["protocol"]
    with ctx.phase("drawing", total=cfg.steps) as ph:
        xs = np.empty(cfg.steps)
        for i in range(cfg.steps):
            xs[i] = rng.normal()
            ph.advance()
    value = cfg.noise.mu + cfg.noise.noise_std * float(rng.normal())
    frame = np.zeros((16, 16, 3), np.uint8)
    ctx.add_frame(frame)
    return RunResult(
        experiment=NAME,
        seed=seed,
        config={},
        series={"x": xs, "nested": {"y": xs * 2}},
        metrics={"value": value, "passed": bool(value > 0), "per_axis": {"a": 1.0, "b": 2.0}},
        sim_time_s=float(cfg.steps),
    )


def draw_all(result: RunResult, folder: Path) -> list[Path]:
    fig, ax = new_figure()
    ax[0, 0].plot(result.series["x"])
    return [save_figure(fig, Path(folder) / "series.png")]


def estimate(cfg: SyntheticConfig) -> registry.Estimate:
    return registry.Estimate(robot_time_s=float(cfg.steps), memory_bytes=16.0 * cfg.steps, drivers=("steps",))


SPEC = registry.ExperimentSpec(
    name=NAME,
    title="A synthetic experiment",
    paper_file="",
    summary="Known mean and variance.",
    config_cls=SyntheticConfig,
    run=run,
    figures=__name__,
    comparisons=(
        registry.Comparison("value", "the value", paper=1.0, target=(">=", -100.0)),
        registry.Comparison("per_axis.a", "axis a", paper=1.0),
    ),
    paper={"value": 1.0},
    quick={"steps": 5},
    estimate=estimate,
)


def install() -> None:
    """Register the synthetic experiment (tests only)."""
    registry.register(SPEC)
