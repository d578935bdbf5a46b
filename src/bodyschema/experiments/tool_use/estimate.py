"""What a tool-use run needs, from its settings alone: robot time and peak memory (checked before it runs).

Robot time is the sum of the protocol's phases at their longest (every swing runs to its
``*_swing_max_s``, every reach to its planned duration plus its holds); the real run stops swings
early at the first tip hit, so it takes less (measured, seed 0, with the bent stick and the rake
studied after the straight stick: quick 854 s of robot time against an estimate of 1231 s; paper
preset 4431 s against 5914 s).

Memory: a fixed part (the MuJoCo model and data, the EGL renderer and its 320 x 240 frame
buffers, the figures drawn at the end: peak RSS measured 183 MB above the imported package for a
quick run of 6 k control steps and 196 MB for a paper-preset run of 31 k steps, seed 1, on this
2-core machine; the estimate says 285 and 350 MB), plus
what grows with the run: every control step keeps its record (time, three tracked and three true
marker positions, joint command and angles, switches, contact geom; counted as 2 kB in Python
objects), the internal simulation of every candidate reach keeps ``duration / reach.sim_dt``
samples, and the NNN holds ``(n_d + n_p)^2`` weights and one learning pattern per control step of
each episode; the lens's noise bank is 2 MB.  Video frames (``--video``) are not counted: the
settings do not say whether a video is made (the run context does); a video keeps every frame of
the reaches and swings (230 kB each).
"""

from __future__ import annotations

import math

from bodyschema.experiments import registry
from bodyschema.experiments.tool_use.config import ToolUseConfig

__all__ = ["estimate", "robot_time_s"]

FIXED_BYTES = 260e6
"""Model, renderer, frame buffers and figures (measured at most 183-196 MB in all; rounded up)."""
STEP_BYTES = 2.0e3
"""Bytes kept per control step (records, witness notes, judge history; measured growth ~0.5 kB)."""
SIM_SAMPLE_BYTES = 200.0
"""Bytes per internally simulated sample of a candidate reach (command, prediction, time)."""
TEST_PATH_M = 0.5
"""Longest test reach path: across the stick's zone from the rest posture, m."""


def _reach_s(length_m: float, speed: float, cfg: ToolUseConfig) -> float:
    return max(cfg.reach.min_duration_s, 1.5 * length_m / speed)


def robot_time_s(cfg: ToolUseConfig) -> dict[str, float]:
    """Robot time of each phase at its longest, s.

    Args:
        cfg: The run's configuration.

    Returns:
        ``{phase: seconds}`` for calibration, hand, swing, delays, pokes, controller, tests and the
        study of the other tool shapes.
    """
    pr, dt = cfg.protocol, cfg.timing.control_period_s
    hand_reach = pr.move_s + pr.still_s + _reach_s(pr.reach_start_m, pr.reach_speed, cfg) + pr.hold_s
    swing = pr.move_s + cfg.swing.move_s + cfg.swing.after_hit_s
    poke = pr.move_s + cfg.poke.duration_s + cfg.memory.delay_s + cfg.poke.settle_s
    test = pr.move_s + _reach_s(TEST_PATH_M, pr.test_reach_speed, cfg) + pr.test_hold_s
    return {
        "calibration": 49 * 2 * dt,
        "hand": pr.hand_targets * len(pr.approach_deg) * hand_reach,
        "swing": swing + pr.swing_max_s,
        "delays": (len(pr.delay_sweep_s) + int(pr.crossed_hits > 0)) * (swing + pr.delay_swing_max_s),
        "pokes": pr.poke_decoys * poke,
        "controller": pr.jacobian_episodes * (pr.move_s + cfg.babbling.duration_s),
        "tests": pr.n_test_targets * test,
        "study": _study_s(cfg, swing, test),
    }


def _study_s(cfg: ToolUseConfig, swing: float, test: float) -> float:
    """The studied tools' robot time at its longest (each: swing, late swings, babbling, reaches), s."""
    st, pr = cfg.study, cfg.protocol
    n_tools = len([s for s in st.shapes if s != cfg.tool.shape])
    one = (
        swing
        + pr.swing_max_s
        + len(st.delays_s) * (swing + pr.delay_swing_max_s)
        + st.jacobian_episodes * (pr.move_s + cfg.babbling.duration_s)
        + st.n_test_targets * test
    )
    return n_tools * one


def estimate(cfg: ToolUseConfig) -> registry.Estimate:
    """Robot time and peak memory of a run with ``cfg`` (an upper-ish estimate; see the module docstring).

    Args:
        cfg: The run's configuration.

    Returns:
        The estimate, naming the settings that drive it.
    """
    phases = robot_time_s(cfg)
    total = sum(phases.values())
    steps = total / cfg.timing.control_period_s
    pr = cfg.protocol
    n_dirs = max(len(pr.test_approach_deg), len(pr.approach_deg))
    longest_reach = _reach_s(TEST_PATH_M, min(pr.test_reach_speed, pr.reach_speed), cfg)
    sim = 2 * n_dirs * math.ceil(longest_reach / cfg.reach.sim_dt) * SIM_SAMPLE_BYTES
    n = cfg.memory.n_d + cfg.memory.n_p
    episode_steps = (
        phases["hand"] / max(1, pr.hand_targets * len(pr.approach_deg)) / cfg.timing.control_period_s
    )
    nnn = 8.0 * (n * n + 4 * n * episode_steps * pr.hand_targets * len(pr.approach_deg))
    memory = FIXED_BYTES + steps * STEP_BYTES + sim + nnn + 16.0 * cfg.reach.n_points * n_dirs
    drivers = (
        "protocol.swing_max_s",
        "protocol.delay_swing_max_s",
        "protocol.jacobian_episodes",
        "protocol.n_test_targets",
        "timing.control_period_s",
    )
    return registry.Estimate(robot_time_s=total, memory_bytes=memory, drivers=drivers)
