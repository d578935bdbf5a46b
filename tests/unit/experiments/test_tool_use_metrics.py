"""The tool-use metrics that grade the robot's own judgements against the simulator's contacts."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from bodyschema.experiments.tool_use.metrics import tip_precision
from bodyschema.experiments.tool_use.records import DelayTrial, Swinging


def _swing(sources, at_tip):
    judged = [(k, SimpleNamespace(source=s, scores={}), {}) for k, s in enumerate(sources)]
    return Swinging(np.zeros(2), np.zeros(2), 0.0, [0.0] * len(sources), judged, list(at_tip))


def test_tip_precision_counts_only_the_hits_taken_as_tool_hits():
    """Of the hits the robot put on the stick's tip, the share at the tip by MuJoCo's contacts; hits it
    put elsewhere do not count, whatever they touched."""
    swing = _swing(["hand", "stick_tip"], [True, True])
    trials = [DelayTrial(0.0, [True, False, True], [True, True, False]), DelayTrial(1.0, [False], [True])]
    m, _ = tip_precision(swing, trials)
    assert m["tool_hits_taken"] == 3  # the swing's tip hit and two of the first trial's
    assert m["incorporation_tip_precision"] == 2 / 3
    assert m["incorporating_hit_at_tip"] is True


def test_a_shaft_hit_that_incorporated_the_stick_is_reported():
    m, _ = tip_precision(_swing(["stick_tip"], [False]), [])
    assert m["incorporation_tip_precision"] == 0.0 and m["incorporating_hit_at_tip"] is False
    m, _ = tip_precision(_swing(["hand"], [True]), [])
    assert m["incorporation_tip_precision"] is None and m["incorporating_hit_at_tip"] is None
