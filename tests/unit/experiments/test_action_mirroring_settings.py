"""Action-mirroring settings: bounded, checked together, estimated before a run (issue 15)."""

from __future__ import annotations

import pytest

from bodyschema.config import apply_overrides
from bodyschema.errors import ConfigError, ProtocolError, ResourceError
from bodyschema.experiments.action_mirroring import SPEC
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig
from bodyschema.experiments.action_mirroring.estimate import estimate
from bodyschema.runs import build_config, plan_run


def _cfg(*sets: str) -> ActionMirroringConfig:
    return apply_overrides(ActionMirroringConfig(), list(sets))


@pytest.mark.parametrize(
    "setting",
    [
        "demonstrator.trials_per_action=1e12",
        "robot.trials_per_action=1000",
        "body.babbling_moves=1e6",
        "objects.position_jitter=inf",
        "features.place_y=nan",
        "robot.touch_threshold=1e12",
        "robustness.speeds=[1e12]",
        "robustness.speeds=[0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5]",
        'robustness.sides=["behind"]',
        "robustness.rgbas=[[2,0,0]]",
        "demonstrator.rgba=[0.5]",
        "objects.uv_prototypes=[[0,0],[0,1],[0,0],[0,0]]",
        "objects.uv_prototypes=[[0,0]]",
        'actions=["hold","hold","hold","hold"]',
    ],
)
def test_out_of_range_values_are_refused_naming_the_key(setting):
    key = setting.split("=", 1)[0]
    with pytest.raises(ConfigError, match=key.split(".")[0]):
        _cfg(setting)


@pytest.mark.parametrize(
    ("settings", "names"),
    [
        (("body.p_l=0.5", "body.p_u=0.3"), "p_l"),
        (("motion.min_members=50", "motion.n_samples=20"), "min_members"),
        (("robot.grasp_height=0.12", "robot.approach_height=0.1"), "approach_height"),
        (("features.place_x=0.9",), "features.place_x"),
    ],
)
def test_related_settings_are_checked_together(settings, names):
    with pytest.raises(ConfigError, match=names):
        _cfg(*settings)


def test_a_place_point_inside_a_wide_image_is_accepted():
    """The place point's bound follows the camera's aspect: x = 0.85 is inside a 16:9 image."""
    cfg = _cfg("camera.width=320", "camera.height=180", "features.place_x=0.85")
    assert cfg.features.place_x == 0.85


def test_estimate_grows_with_the_settings_that_drive_it():
    off = "babbling.actions=0"
    quick = estimate(apply_overrides(build_config(SPEC.name, (), True), [off]))
    blocks = estimate(
        apply_overrides(build_config(SPEC.name, (), True), [off, "demonstrator.trials_per_action=6"])
    )
    full = estimate(_cfg(off))
    # measured without the babbling study, seed 1, the person's stream of blocks (commit 16643cb):
    # quick 265.5 s, quick with 6 blocks 477.9 s of robot time; the estimate upper-ish, not wild
    assert 265.5 <= quick.robot_time_s <= 1.5 * 265.5
    assert 477.9 <= blocks.robot_time_s <= 1.5 * 477.9
    # the full preset was last measured (2080 s) with the twin's clips, fewer conditions and no grasp
    # before a mirrored place, all of which the stream adds; not re-measured (over an hour a seed
    # here), so that measurement is kept as a floor only
    assert full.robot_time_s >= 2080
    assert estimate(ActionMirroringConfig()).robot_time_s > full.robot_time_s + 30 * 7.0
    more = estimate(_cfg("demonstrator.trials_per_action=40"))
    assert more.robot_time_s > full.robot_time_s + 20 * 3 * 10
    big = estimate(_cfg("camera.width=640", "camera.height=480"))
    assert big.memory_bytes > 10 * full.memory_bytes * 0.9
    assert "demonstrator.trials_per_action" in full.drivers


def test_a_run_that_would_not_fit_is_refused_before_it_starts(tmp_path):
    sets = [
        "demonstrator.trials_per_action=200",
        "robustness.trials_per_action=100",
        "camera.width=640",
        "camera.height=480",
    ]
    with pytest.raises(ResourceError, match="demonstrator.trials_per_action"):
        plan_run(SPEC.name, 0, sets, out=tmp_path)


def test_protocol_errors_name_the_step_and_the_settings():
    err = ProtocolError(
        "body discovery", "the finger wiggle found the hand at 0 postures", ("body.pause_time",)
    )
    assert str(err).startswith("body discovery: ") and "body.pause_time" in str(err)
    assert "\n" not in str(err)
