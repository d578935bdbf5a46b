"""Circular reaction: random feature-enhancement micro-movements and what they did to touch.

Piaget's circular reaction as the paper applies it (Fig. 4): the finger makes random micro-movements
along z, theta and alpha (x, y and gamma held), senses the tactile patterns before (T_t) and after
(T_t+1), and the sign of each encoder's change is the teacher of the motor maps (eq. 6).

Movements are chained in short walks from random starts (a random cone height, pose offset and
force), restarting when the pose leaves the working range or the contact is lost.
:class:`CircularReactionConfig` holds the movements' and the starts' ranges; :func:`collect_movements`
records movements (test sets, Table I) and :func:`train_coordination` learns from them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from pydantic import model_validator

from bodyschema.behaviour.touch import Touch, Toucher
from bodyschema.config import Config, param
from bodyschema.embodiments.touch_rig import MICRO_MOVEMENT_JOINTS
from bodyschema.errors import InputError
from bodyschema.models.feature_maps import CutaneoMotorCoordination
from bodyschema.perception.tactile_features import FeatureChange, feature_change

__all__ = [
    "CircularReactionConfig",
    "sample_micro_movement",
    "collect_movements",
    "train_coordination",
]


class CircularReactionConfig(Config):
    """Random feature-enhancement micro-movements and where their walks start (paper silent on sizes)."""

    angle_min_deg: float = param(
        0.0,
        unit="deg",
        ge=0,
        le=5.0,
        doc="smallest rotation along theta/alpha (at most angle_max_deg); 0: amplitudes are drawn from "
        "zero, so Table I covers changes below the sensor's resolution, where the paper's errors and "
        "undetermined answers live (its Fig. 13); 0.5 keeps every change two map units from zero",
    )
    angle_max_deg: float = param(
        2.0,
        unit="deg",
        gt=0,
        le=5.0,
        doc="largest rotation; above ~2 deg a rotation about the contact presses the curved pad in "
        "as much as the smallest z step lifts it; at most 5 deg, beyond which a micro-movement is "
        "an exploratory one (the contact leaves the 10 mm cones' patch)",
    )
    z_min_mm: float = param(
        0.0,
        unit="mm",
        ge=0,
        le=1.0,
        doc="smallest shift along z (at most z_max_mm); 0: from zero, like angle_min_deg",
    )
    z_max_mm: float = param(
        0.3,
        unit="mm",
        gt=0,
        le=1.0,
        doc="largest shift along z; at most 1 mm, the whole indentation of a 13 N press (about 0.9 mm)",
    )
    start_angle_deg: float = param(
        4.0,
        unit="deg",
        ge=0,
        le=10.0,
        doc="random offset of theta/alpha at a start; at most 10 deg, beyond which the 29 mm array "
        "no longer holds the contact of a 30 mm cone",
    )
    walk: int = param(
        8, ge=1, le=1000, doc="movements chained from one random start (1000: a walk longer than any run)"
    )
    start_force_min_n: float = param(
        4.0, unit="N", gt=0, le=20, doc="smallest force of random starts (below start_force_max_n)"
    )
    start_force_max_n: float = param(
        16.0,
        unit="N",
        gt=0,
        le=20,
        doc="largest force of random starts; at most 20 N, the array's range and the F/T safety limit",
    )
    angle_limit_deg: float = param(
        9.0,
        unit="deg",
        gt=0,
        le=20.0,
        doc="offset of theta or alpha from the start pose that ends a walk; at most 20 deg, where the "
        "pad's edge would touch",
    )
    frames_per_reading: int = param(
        1,
        ge=1,
        le=50,
        doc="50 Hz frames averaged into each reading of a walk (its start and the touch after every "
        "micro-movement), the finger held still meanwhile; paper silent: 1, one frame per reading. "
        "More frames lower only the array's own noise, which does not set the centroid's noise "
        "floor (theta's stayed 21 um with 4 frames): on dev seeds 0-4, 4 frames gave theta "
        "0.943 / 0.0026 wrong against 0.937 / 0.0042, but alpha 0.957 against 0.961 and a slower "
        "180-degree re-adaptation (seed 4 not recovered in 3000 movements); at most 50 (1 s)",
    )
    force_low_n: float = param(
        1.5,
        unit="N",
        ge=0,
        le=10.0,
        doc="force below which a walk ends (contact nearly lost); below start_force_min_n",
    )

    @model_validator(mode="after")
    def _check_ranges(self) -> CircularReactionConfig:
        if self.angle_min_deg > self.angle_max_deg:
            raise ValueError(f"angle_min_deg={self.angle_min_deg} exceeds angle_max_deg={self.angle_max_deg}")
        if self.z_min_mm > self.z_max_mm:
            raise ValueError(f"z_min_mm={self.z_min_mm} exceeds z_max_mm={self.z_max_mm}")
        if self.start_force_min_n > self.start_force_max_n:
            raise ValueError(
                f"start_force_min_n={self.start_force_min_n} exceeds "
                f"start_force_max_n={self.start_force_max_n}"
            )
        if self.force_low_n >= self.start_force_min_n:
            raise ValueError(
                f"force_low_n={self.force_low_n} must lie below start_force_min_n={self.start_force_min_n} "
                "(every walk would end at its start)"
            )
        if self.start_angle_deg >= self.angle_limit_deg:
            raise ValueError(
                f"start_angle_deg={self.start_angle_deg} must lie below "
                f"angle_limit_deg={self.angle_limit_deg}"
            )
        return self

    @property
    def angle_range(self) -> tuple[float, float]:
        """Smallest and largest rotation, rad."""
        return math.radians(self.angle_min_deg), math.radians(self.angle_max_deg)

    @property
    def z_range(self) -> tuple[float, float]:
        """Smallest and largest z shift, m."""
        return self.z_min_mm * 1e-3, self.z_max_mm * 1e-3


def sample_micro_movement(rng: np.random.Generator, config: CircularReactionConfig) -> np.ndarray:
    """A random micro-movement (d_alpha, d_theta, d_z), shape (3,), rad, rad, m."""
    sign = rng.choice([-1.0, 1.0], size=3)
    a_min, a_max = config.angle_range
    z_min, z_max = config.z_range
    mag = np.array([rng.uniform(a_min, a_max), rng.uniform(a_min, a_max), rng.uniform(z_min, z_max)])
    return sign * mag


class _Walker:
    """Chains random micro-movements, restarting when the pose leaves the working range."""

    def __init__(
        self,
        toucher: Toucher,
        rng: np.random.Generator,
        config: CircularReactionConfig,
        radii: tuple[float, float],
    ) -> None:
        if not 0 < radii[0] <= radii[1]:
            raise InputError(f"start radii {radii} m: expected 0 < r_min <= r_max")
        self.toucher, self.rng, self.config, self.radii = toucher, rng, config, radii
        self.angle = math.radians(config.start_angle_deg)
        self.angle_limit = math.radians(config.angle_limit_deg)
        self.left = 0
        self.touch: Touch | None = None
        self.ref = np.zeros(6)

    def _restart(self) -> None:
        c = self.config
        for _ in range(20):
            r = self.rng.uniform(self.radii[0], self.radii[1])
            th, al = self.rng.uniform(-self.angle, self.angle, size=2)
            f = self.rng.uniform(c.start_force_min_n, c.start_force_max_n)
            self.ref = self.toucher.finger.standard_pose(r)
            touch = self.toucher.start(r, th, al, f, c.frames_per_reading)
            if touch.features is not None:
                self.touch, self.left = touch, c.walk
                return
        raise InputError("circular reaction: no contact after 20 random starts; check the scene")

    def step(
        self, fields: list[np.ndarray] | None = None
    ) -> tuple[FeatureChange, np.ndarray, np.ndarray, Touch, Touch] | None:
        if self.left <= 0 or self.touch is None:
            self._restart()
        assert self.touch is not None
        finger = self.toucher.finger
        before = self.touch
        f_before = finger.penetration_field() if fields is not None else None
        delta = sample_micro_movement(self.rng, self.config)
        after = self.toucher.micro_move(delta, self.config.frames_per_reading)
        if fields is not None:
            assert f_before is not None
            fields[:] = [f_before, finger.penetration_field()]
        self.left -= 1
        self.touch = after
        enc = after.encoders - before.encoders
        teacher = np.sign(np.array([enc[j] for j in MICRO_MOVEMENT_JOINTS]))
        off = after.encoders - self.ref
        limit = self.toucher.max_force
        if (
            after.features is None
            or after.force_ft > limit
            or after.force_ft < self.config.force_low_n
            or abs(off[4]) > self.angle_limit
            or abs(off[5]) > self.angle_limit
        ):
            self.left = 0  # restart next time
        change = feature_change(before.features, after.features)
        if change is None or after.force_ft > limit:
            return None
        return change, teacher, delta, before, after


def collect_movements(
    toucher: Toucher,
    rng: np.random.Generator,
    n: int,
    config: CircularReactionConfig,
    radii: tuple[float, float],
    on_step: Callable[[], None] | None = None,
    keep_fields: bool = False,
) -> dict[str, np.ndarray]:
    """Record ``n`` random micro-movements with contact before and after.

    Args:
        toucher: The fingertip with its array, felt through eq. (1).
        rng: Generator of the starts and the movements.
        n: Movements to record.
        config: Ranges of the movements and the starts.
        radii: Smallest and largest cone radius a walk starts on, m.
        on_step: Called after each recorded movement (progress).
        keep_fields: Also return the penetration fields before and after each movement, so the
            same touches can be sensed again through another (e.g. degraded) array.

    Returns:
        ``change`` (n, 3) feature changes (dx m, dy m, dp), ``teacher`` (n, 3) encoder signs and
        ``delta`` (n, 3) commanded movements, both in (alpha, theta, z) order; with ``keep_fields``
        also ``field_before`` and ``field_after`` (n, nv, nu), m.
    """
    walker = _Walker(toucher, rng, config, radii)
    ch: list[np.ndarray] = []
    te: list[np.ndarray] = []
    de: list[np.ndarray] = []
    fb: list[np.ndarray] = []
    fa: list[np.ndarray] = []
    fields: list[np.ndarray] | None = [] if keep_fields else None
    while len(ch) < n:
        out = walker.step(fields)
        if out is None:
            continue
        ch.append(out[0].as_array())
        te.append(out[1])
        de.append(out[2])
        if fields is not None:
            fb.append(fields[0])
            fa.append(fields[1])
        if on_step is not None:
            on_step()
    out_ = {"change": np.array(ch), "teacher": np.array(te), "delta": np.array(de)}
    if keep_fields:
        out_["field_before"], out_["field_after"] = np.array(fb), np.array(fa)
    return out_


def train_coordination(
    coord: CutaneoMotorCoordination,
    toucher: Toucher,
    rng: np.random.Generator,
    iterations: int,
    test_set: dict[str, np.ndarray],
    config: CircularReactionConfig,
    radii: tuple[float, float],
    eval_every: int = 100,
    on_step: Callable[[], None] | None = None,
) -> dict[str, np.ndarray]:
    """Learn the motor maps by circular reaction for ``iterations`` movements (eq. 6).

    Every ``eval_every`` iterations the maps are scored on the fixed ``test_set`` (the paper's
    "fixed number of randomly generated test cases", Fig. 11).  ``config`` and ``radii`` are those
    of :func:`collect_movements`.

    Returns:
        ``iteration`` (E,), ``errors`` (E, 3) fraction not correct (wrong or undetermined) and
        ``wrong`` (E, 3), per degree of freedom (alpha, theta, z).
    """
    walker = _Walker(toucher, rng, config, radii)
    its, errs, wrongs = [], [], []

    def evaluate(it: int) -> None:
        sc = coord.score(test_set["change"], test_set["teacher"])
        its.append(it)
        errs.append(1.0 - sc["correct"])
        wrongs.append(sc["wrong"])

    evaluate(0)
    done = 0
    while done < iterations:
        out = walker.step()
        if out is None:
            continue
        coord.learn(out[0].as_array(), out[1])
        done += 1
        if on_step is not None:
            on_step()
        if done % eval_every == 0 or done == iterations:
            evaluate(done)
    return {"iteration": np.array(its), "errors": np.array(errs), "wrong": np.array(wrongs)}
