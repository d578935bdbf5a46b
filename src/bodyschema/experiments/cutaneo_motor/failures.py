"""Which settings feed each protocol step, and the one-line error when a step fails on them.

``with step_failures("calibration"): ...`` turns what a step raises when the settings leave it nothing
to work with (no contact, a fit without data, a diverged simulation, a degenerate classifier fit)
into :class:`~bodyschema.errors.ProtocolError` naming the step and the settings that feed it (exit
code 2).  A configuration error passes unchanged; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from bodyschema.errors import ConfigError, InputError, ProtocolError, SensorError

__all__ = ["FEEDS", "step_failures"]

# the settings that feed each step, named when the step fails (ProtocolError)
FEEDS: dict[str, tuple[str, ...]] = {
    "calibration": (
        "ft.noise_std_n",
        "finger.pad.modulus",
        "finger.kp_lin",
        "curvature.r_min_mm",
        "curvature.r_max_mm",
    ),
    "circular reaction": ("movement.start_force_min_n", "movement.force_low_n", "movement.z_max_mm"),
    "curvature classification": ("curvature.train_per_class", "classifier.l2", "classifier.hidden"),
    "tactile servoing": ("servo.start_force_min_n", "servo.max_moves", "servo.distance_threshold"),
    "linking": ("servo.start_force_min_n", "servo.max_moves", "servo.link_threshold"),
    "curvature estimation": ("estimation.step_deg", "estimation.target_shift_mm", "estimation.max_steps"),
    "robustness": ("robustness.noise_levels", "robustness.dead_levels", "robustness.n_movements"),
    "re-adaptation": ("damage.dead_fraction", "damage.remount_deg", "damage.gain_drift"),
}
# what a step raises when a setting leaves it nothing to work with (not a bug: the settings' doing)
_SETTING_FAILURES = (InputError, SensorError, np.linalg.LinAlgError, ValueError)


@contextmanager
def step_failures(name: str) -> Iterator[None]:
    """Turn a step's failure caused by the settings into a one-line ProtocolError naming them."""
    try:
        yield
    except ConfigError:
        raise
    except _SETTING_FAILURES as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ProtocolError(name, reason, FEEDS[name]) from exc
