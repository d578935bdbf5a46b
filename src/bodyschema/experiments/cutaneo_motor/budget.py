"""What a cutaneo-motor run needs, from its settings, before it starts: robot time and peak memory.

Robot time counts the protocol's movements (each ``finger.settle_s`` plus one 50 Hz frame) and presses
(the arm's ``pose.transfer_s`` from the last press, about eight settles: measured 0.38-0.68 s at
the default 0.06 s settle, and the hold ``pose.dwell_s``), each step at
its most expensive (every servo run and its refinement to ``max_moves`` in every round, every
rotation to ``max_steps``), so it is an upper estimate: measured against seed 0, the paper preset
estimates 15016 s for its 14587 s of robot time (1.03x; the servo and the rotations stop early, the
walks restart more often than every ``movement.walk`` movements).

Memory counts what the protocol keeps: the penetration fields of the curvature presses and of the
robustness movements (``nv x nu`` float64 each, 17.7 kB on the default 0.7 mm grid), their
patterns, the force log (one Python tuple per frame, about 120 B), the video frames with ``--video``
(one 240 x 320 RGB frame per 40 learning movements and per servo trial, counted always), and a
fixed 150 MB for the MuJoCo model, the renderer, the sampling matrices and the classifier.
Measured peak resident memory (``/usr/bin/time -v``, seed 0): 0.30 GB for the imports and the
set-up alone, 0.27 GB for the whole quick run and 0.29 GB for the whole paper run, so the run's
own allocations are tens of MB; this function gives 0.16 GB (quick) and 0.25 GB (paper), an upper
estimate that grows with the sizes the settings ask for.
"""

from __future__ import annotations

import math

from bodyschema.experiments.cutaneo_motor.config import (
    CALIBRATION_FORCES_N,
    CALIBRATION_RADII,
    CutaneoMotorConfig,
)
from bodyschema.experiments.registry import Estimate
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ

__all__ = ["estimate", "PRESS_SETTLES", "FIXED_BYTES"]

PRESS_SETTLES = 8  # settles of one press (descent and force iterations), measured at the defaults
FIXED_BYTES = 150e6  # model, renderer, scene, classifier, sampling matrices: bytes
_FORCE_LOG_ENTRY = 120.0  # bytes per logged frame (a tuple of two floats in a list)
_VIDEO_FRAME = 240 * 320 * 3  # bytes


def _robot_time(cfg: CutaneoMotorConfig) -> float:
    frame = 1.0 / FRAME_RATE_HZ
    move = cfg.finger.settle_s + frame
    press = cfg.pose.transfer_s + PRESS_SETTLES * cfg.finger.settle_s + cfg.pose.dwell_s + frame
    tr, cv, sv, es, ad = cfg.training, cfg.curvature, cfg.servo, cfg.estimation, cfg.adaptation
    walk = cfg.movement.walk

    def walking(n: int) -> float:  # movements of random walks with their restarting presses
        return n * move + math.ceil(n / walk) * press

    pattern = press + cv.frames_per_pattern * frame
    t = CALIBRATION_RADII * len(CALIBRATION_FORCES_N) * (press + frame)
    t += walking(tr.n_test) + walking(tr.iterations) + walking(tr.n_eval)
    t += cv.n_classes * (cv.train_per_class + cv.test_per_class) * pattern
    rounds = sv.rounds if sv.restore_force else 1
    stages = 2 if sv.refine else 1  # the servo and its refinement, each up to max_moves
    still = cv.frames_per_pattern * frame
    t += sv.trials * (pattern + (stages - 1) * sv.max_moves * move)
    t += sv.trials * rounds * (sv.max_moves * move + press + still)
    t += 2 * sv.link_trials * (2 * pattern + stages * sv.max_moves * move + still)  # and the decoys
    t += (2 * es.n_calibration + es.n_test) * (press + es.max_steps * move)
    t += walking(cfg.robustness.n_movements)
    t += walking(tr.n_test) + walking(ad.iterations)
    if ad.per_damage:  # step 7: four damages, each a re-adaptation (tested on Table I's fields)
        t += 4 * walking(ad.iterations)
    return t


def estimate(cfg: CutaneoMotorConfig) -> Estimate:
    """Robot time (s) and peak memory (bytes) of a run with ``cfg`` (see the module docstring)."""
    robot_time = _robot_time(cfg)
    pad = cfg.finger.pad
    nu = 2 * int(pad.grid_half_u / pad.grid_pitch) + 2
    nv = 2 * int(pad.grid_half_v / pad.grid_pitch) + 2
    field = nu * nv * 8.0
    cv, rb = cfg.curvature, cfg.robustness
    presses = cv.n_classes * (cv.train_per_class + cv.test_per_class)
    levels = len(rb.noise_levels) + len(rb.dead_levels)
    memory = FIXED_BYTES
    memory += presses * (field + 256 * 8.0 * 3)  # fields, patterns and one level's re-sensed patterns
    memory += 2 * rb.n_movements * field + levels * rb.n_movements * 64.0
    memory += robot_time * FRAME_RATE_HZ * _FORCE_LOG_ENTRY
    video_frames = (cfg.training.iterations // 40) + cfg.servo.trials
    memory += video_frames * _VIDEO_FRAME  # kept only with --video; counted always (upper estimate)
    drivers = (
        "training.iterations",
        "adaptation.iterations",
        "curvature.train_per_class",
        "robustness.n_movements",
        "finger.pad.grid_pitch",
    )
    return Estimate(robot_time_s=robot_time, memory_bytes=memory, drivers=drivers)
