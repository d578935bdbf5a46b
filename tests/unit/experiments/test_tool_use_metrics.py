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


def test_a_studied_tools_judged_hits_keep_each_hits_verdict_in_order():
    """A studied tool's series holds every judged hit, the swing's first and then each late-touch
    swing's, with its delay, whether it was taken, its grade and the stick tip's rationalization."""
    from bodyschema.experiments.tool_use.study import HIT_COLUMNS, ToolStudy, judged_hits
    from bodyschema.models.rationalization import CandidateScore

    far = CandidateScore(0.8, 0.1, 0.046, 0.033, 20.0, False, "distance at touch 0.046 m > ...")
    ok = CandidateScore(0.9, 0.05, 0.021, 0.033, 10.0, True, "consistent")
    judged = [
        (0, SimpleNamespace(source=None, details={"stick_tip": far}), {}),
        (1, SimpleNamespace(source="stick_tip", details={"stick_tip": ok}), {}),
    ]
    swing = Swinging(np.zeros(2), np.zeros(2), 0.0, [0.0, 1.0], judged, [False, True])
    lag = CandidateScore(0.9, -0.5, 0.021, 0.033, 10.0, False, "best-matching lag -0.50 s beyond ±0.25 s")
    late = [DelayTrial(0.5, [False], [True], [False], [lag]), DelayTrial(1.0, [True], [True])]
    study = ToolStudy("rake", swing, late, None, [], None, 0.0)
    hits, reasons = judged_hits(study)
    assert hits.shape == (4, len(HIT_COLUMNS))
    assert hits[:, 0].tolist() == [0.0, 0.0, 0.5, 1.0]  # delays
    assert hits[:, 1].tolist() == [0.0, 1.0, 0.0, 1.0]  # taken
    assert hits[:, 2].tolist() == [0.0, 1.0, 1.0, 1.0]  # at the tip
    assert hits[0, 5] == 0.046 and hits[1, 5] == 0.021 and hits[0, 6] == 0.033
    assert np.isnan(hits[3, 3:]).all()  # a trial without stored details
    assert reasons.tolist() == [far.reason, "consistent", "best-matching lag -0.50 s beyond +-0.25 s", ""]
    reasons.astype("S")  # the series file's strings are ASCII
