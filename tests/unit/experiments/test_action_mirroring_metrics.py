"""Action-mirroring metrics: Wilson intervals, success by condition, the babbling study's sizes."""

from __future__ import annotations

import math

import pytest

from bodyschema.config import apply_overrides
from bodyschema.errors import ConfigError
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig
from bodyschema.experiments.action_mirroring.metrics import (
    BabblingStudy,
    HowFar,
    rate_with_interval,
    wilson_interval,
)
from bodyschema.experiments.action_mirroring.studies import checkpoints


def test_wilson_interval_matches_the_textbook_values():
    """10/15 (the paper's overall rate): 0.417-0.848; 0 and n successes stay inside [0, 1], not empty."""
    low, high = wilson_interval(10, 15)
    assert low == pytest.approx(0.4171, abs=1e-4) and high == pytest.approx(0.8482, abs=1e-4)
    assert wilson_interval(0, 5)[0] == 0.0 and 0.4 < wilson_interval(0, 5)[1] < 0.45
    assert wilson_interval(5, 5)[1] == 1.0 and wilson_interval(5, 5)[0] > 0.5
    assert all(math.isnan(x) for x in wilson_interval(0, 0))


def test_interval_narrows_with_more_trials_and_holds_the_rate():
    wide, narrow = wilson_interval(9, 10), wilson_interval(90, 100)
    assert narrow[1] - narrow[0] < wide[1] - wide[0]
    for k, n in [(1, 3), (27, 30), (30, 30), (0, 30)]:
        low, high = wilson_interval(k, n)
        assert low <= k / n <= high


def test_rate_with_interval_counts_n():
    r = rate_with_interval([True, True, False, True])
    assert r["rate"] == 0.75 and r["n"] == 4 and r["ci"][0] < 0.75 < r["ci"][1]
    assert rate_with_interval([]) == {"rate": None, "ci": None, "n": 0}


def test_success_by_condition_names_each_condition_with_its_n():
    far = HowFar(
        kinds=["speed", "side"],
        names=["0.5", "left"],
        rates=[0.5, 1.0],
        outcomes=[[True, False], [True, True, True]],
        ious=[0.9, None],
        default_iou=0.95,
    )
    by = far.by_condition()
    assert set(by) == {"speed 0.5", "side left"}
    assert by["speed 0.5"]["n"] == 2 and by["side left"]["rate"] == 1.0
    assert far.iou_by_condition() == {"default": 0.95, "speed 0.5": 0.9, "side left": None}


def test_vocabulary_sizes_are_evenly_spaced_and_end_with_all_actions():
    assert checkpoints(30, 3) == [10, 20, 30]
    assert checkpoints(4, 2) == [2, 4]
    assert checkpoints(5, 1) == [5]
    assert checkpoints(3, 3) == [1, 2, 3]


def test_babbling_study_reports_each_size_and_the_whole_vocabulary():
    study = BabblingStudy(sizes=[2, 4], stored=[1, 3], outcomes=[[False, True], [False, True], [True, True]])
    by = study.by_size()
    assert by["2"]["rate"] == pytest.approx(1 / 3) and by["4"]["rate"] == 1.0 and by["4"]["stored"] == 3
    assert study.final()["rate"] == 1.0 and study.final()["n"] == 3
    assert BabblingStudy().final()["rate"] is None


def test_babbling_checkpoints_need_as_many_actions():
    with pytest.raises(ConfigError, match="checkpoints"):
        apply_overrides(ActionMirroringConfig(), ["babbling.actions=2", "babbling.checkpoints=3"])
    cfg = apply_overrides(ActionMirroringConfig(), ["babbling.actions=0", "babbling.checkpoints=3"])
    assert cfg.babbling.actions == 0  # the study is skipped, the sizes do not matter
