"""Marker tracks that survive occlusion: a constant-velocity Kalman filter per marker (OpenCV).

A marker the camera does not find in a frame (hidden by something passing over it, smeared by the
exposure below the colour threshold, cut by the view's edge) is not a marker that vanished.
:class:`MarkerTracks` wraps a :class:`~bodyschema.perception.markers.MarkerTracker` and keeps one
``cv2.KalmanFilter`` per marker on the table plane, state ``(x, y, vx, vy)`` (m, m/s), measurement
``(x, y)``, process noise from ``accel_std`` (the discrete white-noise-acceleration model,
``Q = G G^T accel_std^2`` with ``G = (dt^2 / 2, dt)`` per axis) and measurement noise
``measurement_std``:

* **seen and inside the gate**: the filter is corrected and the measured position itself is
  reported (the filter is for the gaps; smoothing the seen positions would delay them);
* **not seen**: the prediction is reported while the last accepted sighting is at most ``coast_s``
  old (counted as a *coasted* frame); after that NaN (*lost*), and NaN at once when the track is
  stale (no frame for ``stale_s``: what was not watched is not predicted);
* **seen outside the gate** (squared Mahalanobis distance of the innovation above ``gate_chi2``; 9.21
  is the 99 % point of chi-square with 2 degrees of freedom): the prediction is reported and the
  measurement counted as *gated*; ``reacquire_after`` consecutive gated measurements, or any
  measurement after the track was lost or stale (no update for ``stale_s``: the experimenter moved
  things while the robot was not looking), start the track afresh at the measurement (*reacquired*);
* **partly hidden**: a blob smaller than ``partial_area`` of the marker's usual area has a biased
  centroid (the visible part's); it is bridged like an unseen frame (counted as *partial*): on the
  rendered occlusion test the partly covered frame's 4 mm error otherwise bends the track's velocity.

Not done: moving each position on by the track's velocity times half the exposure (a smeared
marker's centroid is nearer its mid-exposure position than its end one). Measured on a rendered
0.17 m/s sweep, 30 ms exposure: the seen hand lags MuJoCo's by 1.3 mm, and the lead left it at
1.3-1.5 mm (the half-exposure lead, 2.6 mm, overshoots the smaller lag).

Time comes from the robot's clock (``clock()``, s), so the filter's step is the true interval between
frames, whatever rate the behaviour looks at.  The counters (:attr:`MarkerTracks.counts`) are what
the robot itself can tell about its vision; whether a missed marker was truly hidden is for grading.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import cv2
import numpy as np

from bodyschema.config import Config, param
from bodyschema.perception.markers import Calibration, MarkerSpec, MarkerTracker

__all__ = ["TrackingConfig", "MarkerKalman", "MarkerTracks", "TrackCounts"]


class TrackingConfig(Config):
    """The marker tracks' filter (paper silent: it tracks markers frame by frame)."""

    enabled: bool = param(
        True, doc="track each marker with a Kalman filter through missed frames (False: frame by frame)"
    )
    accel_std: float = param(
        1.0,
        unit="m/s^2",
        doc="std of the unmodelled acceleration over one frame: the arm's servos start and stop a swing "
        "at up to ~3 m/s^2, which the gate (about 5 mm at 20 Hz) still passes; a larger value trusts "
        "the noisy velocity more through a gap (on 0.5 mm noise: 1.5 mm off one frame into a gap at 1, "
        "2.4 mm at 3); 0.01-100",
        ge=0.01,
        le=100,
    )
    measurement_std: float = param(
        0.001,
        unit="m",
        doc="std of a seen marker position (the vision error survey's ~0.5 mm, rounded up); 0.1-20 mm",
        ge=1e-4,
        le=0.02,
    )
    gate_chi2: float = param(
        9.21,
        doc="gate on the innovation's squared Mahalanobis distance (9.21: chi-square 99 %, 2 dof); 1-100",
        ge=1.0,
        le=100.0,
    )
    coast_s: float = param(
        0.5,
        unit="s",
        doc="longest a marker is predicted while unseen before it is reported lost; 0-5 s",
        ge=0.0,
        le=5.0,
    )
    stale_s: float = param(
        0.3,
        unit="s",
        doc="a track not updated for this long restarts at the next measurement (the scene may have "
        "been rearranged meanwhile); 0.05-10 s",
        ge=0.05,
        le=10.0,
    )
    reacquire_after: int = param(
        2, doc="consecutive measurements outside the gate that restart the track; 1-20", ge=1, le=20
    )
    partial_area: float = param(
        0.5,
        doc="a blob smaller than this share of the marker's usual area (a running mean over its full "
        "sightings) is partly hidden and its centroid biased: not used, the frame is bridged like an "
        "unseen one; 0: every blob is used",
        ge=0.0,
        le=1.0,
    )


@dataclass
class TrackCounts:
    """What one marker's track did, frame by frame (all counts of frames)."""

    frames: int = 0
    seen: int = 0
    partial: int = 0
    coasted: int = 0
    lost: int = 0
    gated: int = 0
    reacquired: int = 0
    gaps_s: list[float] = field(default_factory=list)
    """Every run of unseen frames that ended with the marker seen again: the time between the two
    sightings around it, s."""
    _run: int = 0
    _last_seen: float | None = None

    def as_dict(self) -> dict[str, object]:
        """The counts as plain data."""
        keys = ("frames", "seen", "partial", "coasted", "lost", "gated", "reacquired")
        return {**{k: getattr(self, k) for k in keys}, "gaps_s": list(self.gaps_s)}


class MarkerKalman:
    """One marker's constant-velocity Kalman filter on the table plane (``cv2.KalmanFilter``)."""

    def __init__(self, config: TrackingConfig) -> None:
        self.config = config
        self.kf = cv2.KalmanFilter(4, 2, 0, cv2.CV_64F)
        self.kf.measurementMatrix = np.array([[1, 0, 0, 0], [0, 1, 0, 0]], np.float64)
        self.kf.measurementNoiseCov = np.eye(2) * config.measurement_std**2
        self.t: float | None = None
        """Time of the last correction, s (None: no track)."""
        self.seen_at: float | None = None
        """Time of the last accepted measurement, s."""
        self._gated = 0
        self.area_ref: float | None = None
        """Running mean blob area of the marker's full sightings, px."""
        self.counts = TrackCounts()

    def _start(self, t: float, z: np.ndarray) -> None:
        self.kf.statePost = np.array([[z[0]], [z[1]], [0.0], [0.0]])
        speed = 0.3  # m/s: a fresh track's velocity is unknown, up to a swing's speed
        self.kf.errorCovPost = np.diag([1.0, 1.0, 0.0, 0.0]) * self.config.measurement_std**2 + np.diag(
            [0.0, 0.0, speed**2, speed**2]
        )
        self.t, self.seen_at, self._gated = t, t, 0
        self.area_ref = None

    def _predict(self, t: float) -> np.ndarray:
        dt = max(0.0, t - (self.t if self.t is not None else t))
        f = np.eye(4)
        f[0, 2] = f[1, 3] = dt
        g = np.array([dt * dt / 2, dt])  # a constant acceleration over the step, std accel_std
        q1 = np.outer(g, g) * self.config.accel_std**2
        q = np.zeros((4, 4))
        q[np.ix_([0, 2], [0, 2])] = q1
        q[np.ix_([1, 3], [1, 3])] = q1
        self.kf.transitionMatrix, self.kf.processNoiseCov = f, q
        return self.kf.predict()[:2, 0].copy()

    def _gate(self, z: np.ndarray) -> bool:
        h = self.kf.measurementMatrix
        s = h @ self.kf.errorCovPre @ h.T + self.kf.measurementNoiseCov
        nu = z - (h @ self.kf.statePre)[:, 0]
        return float(nu @ np.linalg.solve(s, nu)) <= self.config.gate_chi2

    def update(self, t: float, z: np.ndarray, area: int | None = None) -> np.ndarray:
        """The reported position at time ``t`` (s) for the measurement ``z`` (m, shape (2,); NaN: unseen)
        of a blob of ``area`` px (None: unknown, always used)."""
        c, cfg = self.counts, self.config
        c.frames += 1
        seen = bool(np.all(np.isfinite(z)))
        ref = self.area_ref
        if seen and area is not None and ref is not None and area < cfg.partial_area * ref:
            c.partial += 1
            seen, z = False, np.full(2, np.nan)
        out = self._update(t, z, seen)
        if area is not None and seen and np.array_equal(out, z):  # a full sighting used
            self.area_ref = float(area) if self.area_ref is None else 0.9 * self.area_ref + 0.1 * area
        return out

    @property
    def velocity(self) -> np.ndarray:
        """The track's velocity, shape (2,), m/s (zero without a track)."""
        return self.kf.statePost[2:4, 0].copy() if self.t is not None else np.zeros(2)

    def _update(self, t: float, z: np.ndarray, seen: bool) -> np.ndarray:
        c, cfg = self.counts, self.config
        if seen:
            if c._run and c._last_seen is not None:
                c.gaps_s.append(t - c._last_seen)
            c.seen, c._run, c._last_seen = c.seen + 1, 0, t
        else:
            c._run += 1
        stale = self.t is None or t - self.t > cfg.stale_s  # nobody looked for a while
        lost = self.seen_at is not None and t - self.seen_at > cfg.coast_s + 1e-9
        if seen and (stale or lost):
            c.reacquired += int(lost and not stale)  # a restart after a look away is no re-acquisition
            self._start(t, z)
            return z.copy()
        if self.t is None or (stale and not seen):  # no track, or none kept across a look away
            c.lost += int(self.t is not None)
            return np.full(2, np.nan)
        pred = self._predict(t)
        if seen and self._gate(z):
            self.kf.correct(z.reshape(2, 1).astype(np.float64))
            self.t, self.seen_at, self._gated = t, t, 0
            return z.copy()
        if seen:
            c.gated += 1
            self._gated += 1
            if self._gated >= cfg.reacquire_after:
                c.reacquired += 1
                self._start(t, z)
                return z.copy()
        self._coast(t)
        if lost:
            c.lost += 1
            return np.full(2, np.nan)
        c.coasted += 1
        return pred

    def _coast(self, t: float) -> None:
        """Carry the prediction as the state (no correction)."""
        self.kf.statePost = self.kf.statePre.copy()
        self.kf.errorCovPost = self.kf.errorCovPre.copy()
        self.t = t


class MarkerTracks:
    """A :class:`~bodyschema.perception.markers.MarkerTracker` whose markers are tracked through gaps.

    Args:
        tracker: Finds the markers frame by frame.
        clock: The robot's clock, s (e.g. ``lambda: arm.time``).
        config: The filter's settings.


    Same interface as the tracker (``positions``, ``positions_array``, ``pixels``, ``calibration``,
    ``names``, ``specs``); each call of :meth:`positions` is one frame of every track.
    """

    def __init__(self, tracker: MarkerTracker, clock: Callable[[], float], config: TrackingConfig) -> None:
        self.tracker = tracker
        self.clock = clock
        self.config = config
        self.filters = {n: MarkerKalman(config) for n in tracker.names}

    @property
    def calibration(self) -> Calibration:
        """The camera-to-body calibration."""
        return self.tracker.calibration

    @property
    def names(self) -> tuple[str, ...]:
        """The tracked markers."""
        return self.tracker.names

    @property
    def specs(self) -> Mapping[str, MarkerSpec]:
        """Colour bands by name."""
        return self.tracker.specs

    def pixels(self, frame: np.ndarray) -> dict[str, np.ndarray]:
        """The frame's pixel centroids (untracked), ``{name: (2,)}``."""
        return self.tracker.pixels(frame)

    def positions(self, frame: np.ndarray) -> dict[str, np.ndarray]:
        """Body-frame position of each marker in this frame, ``{name: (2,)}`` m: seen, predicted or NaN."""
        t = float(self.clock())
        out = {}
        for n, (z, area) in self.tracker.observe(frame).items():
            out[n] = self.filters[n].update(t, np.asarray(z, dtype=float), area)
        return out

    def positions_array(self, frame: np.ndarray) -> np.ndarray:
        """Positions in ``names`` order, shape (len(names), 2), m."""
        pos = self.positions(frame)
        return np.stack([pos[n] for n in self.names])

    @property
    def counts(self) -> dict[str, TrackCounts]:
        """Each marker's counters."""
        return {n: f.counts for n, f in self.filters.items()}
