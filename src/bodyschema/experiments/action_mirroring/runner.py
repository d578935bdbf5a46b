"""The action-mirroring run: the protocol's steps in order, then the record."""

from __future__ import annotations

import time

import numpy as np

from bodyschema.embodiments.humanoid import OBJECTS
from bodyschema.errors import ProtocolError
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig
from bodyschema.experiments.action_mirroring.grading import Grader
from bodyschema.experiments.action_mirroring.metrics import result
from bodyschema.experiments.action_mirroring.protocol import (
    build_vocabulary,
    discover_body,
    discover_objects,
)
from bodyschema.experiments.action_mirroring.session import Session
from bodyschema.experiments.action_mirroring.stream import demonstration_stream
from bodyschema.experiments.action_mirroring.studies import babbling_study, how_far
from bodyschema.experiments.registry import RunContext
from bodyschema.results import RunResult

__all__ = ["run"]


def run(cfg: ActionMirroringConfig, seed: int, ctx: RunContext) -> RunResult:
    """Execute the protocol (steps 1-6) and assemble the run's record."""
    t0 = time.perf_counter()
    s = Session(cfg, seed, ctx)
    g = Grader(s)
    try:
        fig9 = discover_body(s, g)
        discover_objects(s)
        ident = g.identification_test()
        if len(s.memory.templates) < len(OBJECTS):
            missing = sorted(set(OBJECTS) - set(s.memory.templates))
            raise ProtocolError(
                "object discovery",
                f"objects {missing} were never seen moving while poked",
                ("objects.presentations", "objects.salience.min_area", "objects.salience.min_points"),
            )
        vocab = build_vocabulary(s, g)
        d = cfg.demonstrator
        i0 = len(g.iou)
        trials = demonstration_stream(
            s, g, d.trials_per_action, d, s.streams["demonstrations"], "default"
        ).trials
        far = how_far(s, g)
        far.default_iou = float(np.mean(g.iou[i0:])) if len(g.iou) > i0 else None
        babbled = babbling_study(s, g, trials)
    finally:
        s.body.close()
    wall = time.perf_counter() - t0
    return result(seed, cfg.actions, fig9, ident, vocab, trials, far, g, s, wall, babbled)
