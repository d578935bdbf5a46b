"""The action-mirroring experiment end to end (quick preset), its config and its bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bodyschema.errors import ConfigError
from bodyschema.experiments import registry
from bodyschema.runs import build_config, execute

KEYS = (
    "mirroring_success_rate",
    "mirroring_success_by_action",
    "recognition_confusion",
    "body_mask_iou",
    "hand_tracking_error_px",
    "object_identification_rate",
    "visual_codes",
    "mirroring_success_ci",
    "mirroring_success_by_condition",
    "body_mask_iou_by_condition",
    "babbling_mirroring_success_rate",
    "babbling_success_by_actions",
    "babbling_codes",
    "onset_detection_rate",
    "false_onsets_per_min",
    "onsets_by_condition",
)


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("am")
    result, folder = execute("action-mirroring", seed=0, quick=True, out=out)
    return result, folder


def test_registered_with_paper_values():
    """The experiment is registered with Table IV's rates and Table III's codes as the paper's values."""
    spec = registry.get("action-mirroring")
    assert spec.paper["mirroring_success_by_action"] == {"hold": 0.6, "place": 0.6, "take": 0.8}
    assert spec.paper["visual_codes"]["take"]["final"] == [1, 0, 1]


def test_config_keys_and_bad_values():
    """The demonstrator keys exist; an unknown action or a bad colour is a ConfigError naming the key."""
    cfg = build_config(
        "action-mirroring",
        [
            "demonstrator.speed_scale=1.5",
            "demonstrator.side=left",
            "demonstrator.rgba=[1,0,0,1]",
            "demonstrator.trials_per_action=3",
        ],
    )
    assert cfg.demonstrator.side == "left" and cfg.demonstrator.rgba == [1.0, 0.0, 0.0, 1.0]
    with pytest.raises(ConfigError, match="actions"):
        build_config("action-mirroring", ['actions=["hold","juggle"]'])
    with pytest.raises(ConfigError, match="rgba"):
        build_config("action-mirroring", ["demonstrator.rgba=[2,0,0]"])
    with pytest.raises(ConfigError, match="side"):
        build_config("action-mirroring", ["demonstrator.side=under"])


def test_quick_run_writes_every_metric(quick_run):
    """A --quick run writes the issue's metric keys, the paper's values beside them, and the figures."""
    result, folder = quick_run
    doc = json.loads((folder / "metrics.json").read_text())
    for k in KEYS:
        assert k in doc["metrics"], k
    assert set(doc["metrics"]["mirroring_success_by_action"]) == {"hold", "place", "take"}
    assert doc["sim_time_s"] > 0 and doc["wall_time_s"] > 0
    figs = {p.name for p in (folder / "figures").glob("*.png")}
    assert {
        "fig9_body_perception.png",
        "fig13_feature_profiles.png",
        "fig14_touch_profiles.png",
        "table3_visual_codes.png",
        "table4_success.png",
    } <= figs


def test_quick_run_perceives_and_mirrors(quick_run):
    """The quick preset finds the body (IoU >= 0.8), identifies objects and mirrors some demonstrations.

    The person's stream is mirrored at 0.91 on the held-out seeds (README); on the quick preset's six
    demonstrations the count moves by one between MuJoCo 4.0.0 and 4.0.1 (2/6 and 3/6), so the checks
    are that mirroring and recognition work at all, not rates.
    """
    m = quick_run[0].metrics
    assert m["body_mask_iou"] >= 0.8
    assert m["object_identification_rate"] >= 0.9
    assert m["object_out_of_view_rejected"] is True
    assert m["mirroring_success_rate"] > 0
    assert m["onset_detection_rate"] >= 0.8  # the robot segments the stream itself
    assert m["false_onsets_per_min"] <= 2.0
    conf = np.asarray(m["recognition_confusion"]["matrix"])
    assert np.trace(conf[:, :3]) >= 1  # some recognised right (2 of 6 on 4.0.0, 3 on 4.0.1)
    codes = m["visual_codes"]
    assert codes["hold"]["final"][0] == 0 and codes["place"]["initial"][0] == 0  # object in hand
    assert codes["take"]["initial"][0] == 1 and codes["hold"]["initial"][0] == 1  # hand away at the start


def test_quick_run_reports_intervals_and_the_babbling_study(quick_run):
    """The default rate has its Wilson interval and n; the babbling study reports every vocabulary size."""
    m = quick_run[0].metrics
    low, high = m["mirroring_success_ci"]
    assert 0.0 <= low <= m["mirroring_success_rate"] <= high <= 1.0
    default = m["mirroring_success_by_condition"]["default"]
    assert default["n"] == 6 and default["rate"] == m["mirroring_success_rate"]
    assert set(m["babbling_success_by_actions"]) == {"2", "4"}  # quick: 4 babbled actions, 2 sizes
    assert all(v["n"] == 6 for v in m["babbling_success_by_actions"].values())
    stored = [v["stored"] for v in m["babbling_success_by_actions"].values()]
    assert stored == sorted(stored)  # a vocabulary only grows with more babbling
    assert len(m["babbling_codes"]) == 4 and all(c.startswith("{{L") for c in m["babbling_codes"])


def test_same_seed_same_metrics(quick_run, tmp_path):
    """Same seed and config give the same metrics."""
    from bodyschema.results import to_jsonable

    again, _ = execute("action-mirroring", seed=0, quick=True, out=tmp_path, figures=False)
    a = to_jsonable(quick_run[0].metrics)
    b = to_jsonable(again.metrics)
    assert a == b
