"""The action-mirroring config: nested component configs, the same keys as before, pixel scaling."""

from __future__ import annotations

import pytest

from bodyschema.config import apply_overrides, flatten
from bodyschema.errors import ConfigError
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig, at_camera_scale
from bodyschema.perception.body_filter import BodyFilterConfig
from bodyschema.perception.motion import MotionConfig

# Every dotted key of the configuration before the components owned their configs.
KEYS_BEFORE = """
actions body.alpha body.babbling_moves body.gamma body.margin body.move_time body.p_l body.p_u
body.pause_time body.ratio body.train_fraction body.v_u camera.fovy camera.frame_interval
camera.height camera.width demonstrator.path_jitter demonstrator.rgba demonstrator.side
demonstrator.speed_jitter demonstrator.speed_scale demonstrator.start_jitter
demonstrator.trials_per_action features.effector_threshold features.fraction features.place_x
features.place_y features.side_radius features.side_threshold features.start_distance
features.still_time motion.alpha motion.flicker_threshold motion.gamma motion.n_samples motion.r0
motion.sigma objects.min_score objects.position_jitter objects.presentations objects.queries
robot.babbling_codes robot.speed robot.trials_per_action robot.vocabulary robustness.rgbas
robustness.sides robustness.speeds robustness.trials_per_action
""".split()


def test_every_earlier_key_still_exists_with_its_value():
    """The sections grew (the components' other fields) but kept every key and default of the results."""
    keys = flatten(ActionMirroringConfig())
    assert set(KEYS_BEFORE) <= set(keys)
    assert (keys["body.p_l"], keys["body.alpha"], keys["body.gamma"]) == (0.1, 6.0, 0.985)
    assert keys["camera.width"] == 160 and keys["robot.speed"] == 0.25


def test_sections_are_the_components_configs():
    """One default per parameter: the body section's filter fields are BodyFilterConfig's own defaults."""
    cfg = ActionMirroringConfig()
    assert isinstance(cfg.body, BodyFilterConfig) and isinstance(cfg.motion, MotionConfig)
    for name in BodyFilterConfig.model_fields:
        assert getattr(cfg.body, name) == getattr(BodyFilterConfig(), name), name


def test_pixel_sizes_scale_with_the_width_and_keep_their_floors():
    """At 320 px the sizes are as stated; at 160 px lengths halve and areas quarter, down to their floors."""
    full = at_camera_scale(
        apply_overrides(ActionMirroringConfig(), ["camera.width=320", "camera.height=240"])
    )
    assert full.px == 1.0 and full.motion.r0 == 4.0 and full.body_filter.min_area == 30
    half = at_camera_scale(ActionMirroringConfig())
    assert half.px == 0.5
    assert (half.motion.r0, half.motion.sigma, half.motion.fill_points) == (2.0, 1.25, 75)
    assert half.body_filter.min_area == 7 and half.observer.hand_radius == 7.0
    assert (half.observer.body_dilate, half.observer.min_arm_area, half.cues.refine) == (2, 5, 2)
    assert (half.salience.min_area, half.salience.max_jump, half.salience.min_points) == (7, 12.5, 3)
    small = at_camera_scale(apply_overrides(ActionMirroringConfig(), ["camera.width=64", "camera.height=48"]))
    assert small.motion.fill_points == 30 and small.body_filter.min_area == 4 and small.cues.refine == 1


def test_overrides_reach_the_components():
    """A --set on a section key changes the component's config; a bad value is a ConfigError."""
    cfg = apply_overrides(ActionMirroringConfig(), ["body.p_l=0.05", "objects.salience.min_points=12"])
    parts = at_camera_scale(cfg)
    assert parts.body_filter.p_l == 0.05 and parts.salience.min_points == 3  # 12 / 4, floor 3
    with pytest.raises(ConfigError, match="body.gamma"):
        apply_overrides(ActionMirroringConfig(), ["body.gamma=1.5"])
    with pytest.raises(ConfigError, match="robot.speed"):
        apply_overrides(ActionMirroringConfig(), ["robot.speed=0"])


def test_the_study_of_conditions_runs_one_kind_alone():
    """Each of the study's condition lists may be empty (that kind tried not at all), so one condition
    runs alone; the other lists of the experiment still refuse the empty list."""
    from bodyschema.experiments.action_mirroring.studies import _conditions

    cfg = apply_overrides(
        ActionMirroringConfig(),
        [
            "robustness.speeds=[]",
            "robustness.sides=[left]",
            "robustness.rgbas=[]",
            "robustness.hands=[]",
            "robustness.twin=false",
        ],
    )
    assert _conditions(cfg.robustness, cfg.demonstrator) == [("side", "left", {"side": "left"})]
    with pytest.raises(ConfigError):
        apply_overrides(ActionMirroringConfig(), ["actions=[]"])
