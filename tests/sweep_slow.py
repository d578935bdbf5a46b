"""A slow synthetic experiment for the sweep tests: each run sleeps, so a sweep can be killed mid-way.

Registered only by tests/test_sweeps.py.  Its metric ``value`` is ``N(0, 1)`` from the run's
``protocol`` stream; ``sleep_s`` sets how long a run takes.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bodyschema.config import Config, param
from bodyschema.experiments import registry
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams

NAME = "slow-synthetic"


class SlowConfig(Config):
    sleep_s: float = param(0.3, unit="s", doc="wall time each run sleeps", ge=0)
    scale: float = param(1.0, doc="factor on the metric", gt=0)


def run(cfg: SlowConfig, seed: int, ctx: registry.RunContext) -> RunResult:
    time.sleep(cfg.sleep_s)
    value = cfg.scale * float(RngStreams(seed)["protocol"].normal())
    return RunResult(
        experiment=NAME, seed=seed, config={}, metrics={"value": value},
        series={"x": np.arange(3.0)}, sim_time_s=1.0,
    )


def draw_all(result: RunResult, folder: Path) -> list[Path]:
    return []


SPEC = registry.ExperimentSpec(
    name=NAME, title="A slow synthetic experiment", paper_file="", summary="Sleeps, then draws N(0, 1).",
    config_cls=SlowConfig, run=run, figures=__name__, paper={"value": 0.0},
)


def install() -> None:
    registry.register(SPEC)
