"""The body filter: the own body found by visuo-proprioceptive correlation (paper section III-C).

While the robot moves its arm at random, the visual motion of the arm goes with the motion felt in
the joints.  The correlation map, eq. (6), accumulates this on the visual field::

    I_vp(x, y, t) = gamma I_vp(x, y, t - dt) + alpha C(t)
    C(t) = +1  if |dq/dt| > p_u and I_v(x, y, t) > v_u   (seen moving while the joints move)
           -1  if |dq/dt| < p_l and I_v(x, y, t) > v_u   (seen moving while the joints are still)
            0  otherwise

with baseline 128 in [0, 255]: the decay pulls ``I_vp`` back to 128, so the body is marked high and
an independent mover low (unless it moves in step with the body).  :class:`BodyAppearance` then
stores the appearance of the extracted body (a colour histogram of the pixels marked high against
that of the whole scene), which finds the body in any frame *without the motion cue* (Fig. 9c);
:func:`hand_point` reads the hand's visual location off the body mask as the distal end of the arm.
"""

from __future__ import annotations

from typing import Protocol

import cv2
import numpy as np
from pydantic import model_validator

from bodyschema.config import Config, param
from bodyschema.errors import InputError

__all__ = [
    "BodyFilterConfig",
    "CorrelationMap",
    "BodyAppearance",
    "BodySegmenter",
    "hand_point",
    "geodesic_distance",
    "mask_iou",
    "components",
]

MIN_MOVING = 5  # fewest moving pixels on an arm that locate its hand by themselves

BASELINE = 128.0


class BodyFilterConfig(Config):
    """Parameters of eq. (6) and of the appearance model (the paper gives no values).

    The defaults are the values every action-mirroring result was made with (10 frames/s, arm
    moves of about 0.6 s, each followed by a 1.6 s pause).  This module's own defaults used to
    differ (``p_l`` 0.05, ``alpha`` 12, ``gamma`` 0.95) but no run ever used them: the experiment
    set all three.  Measured on the quick preset, seed 0: the former values change no metric, only
    Fig. 9b's map (``I_vp > 128 + margin`` covers 4828 instead of 5026 px).  ``min_area`` is in
    the pixels of the frames given (the experiment states it for a 320-pixel-wide image).
    """

    p_u: float = param(
        0.3,
        unit="rad/s",
        symbol="p_u",
        doc="joint speed above which the body counts as moving, eq. (6); at most 5 rad/s: the arm's "
        "servos never turn a joint faster, so a larger p_u never marks the body",
        gt=0,
        le=5.0,
    )
    p_l: float = param(
        0.1,
        unit="rad/s",
        symbol="p_l",
        doc="joint speed below which the body counts as still, eq. (6) (the experiment's value; the "
        "former default 0.05 changes no metric of the quick run); below p_u, at most 5 rad/s like p_u",
        gt=0,
        le=5.0,
    )
    v_u: float = param(
        20.0,
        symbol="v_u",
        doc="accumulated motion I_v that counts as seen motion, eq. (6); at most 1000: I_v of a moving "
        "pixel stays far below (a kernel's gain over 1 - gamma)",
        gt=0,
        le=1000.0,
    )
    alpha: float = param(
        6.0,
        symbol="alpha",
        doc="gain of C(t) per frame, eq. (6) [grey levels]; 6: a pixel seen moving through one 0.6 s "
        "move (6 frames) gains about 35 < margin, so only motion that goes with the joints over "
        "several moves marks the body (the former default 12 marks it after one move); at most 127: "
        "one frame then spans the whole grey range",
        gt=0,
        le=127.0,
    )
    gamma: float = param(
        0.985,
        symbol="gamma",
        doc="decay of I_vp towards the baseline per frame, eq. (6); 0.985 is a half-life of 46 frames "
        "(4.6 s at 10 frames/s), longer than a move and its pause (2.2 s), so the body stays marked "
        "while it rests (the former default 0.95 halves the mark in 1.4 s, within one pause)",
        gt=0,
        lt=1,
    )
    margin: float = param(
        40.0,
        doc="I_vp above 128 + margin marks the body (below 128 - margin: another mover) [grey levels]",
        gt=0,
        lt=127,
    )
    bins: int = param(8, doc="colour histogram bins per RGB channel of the appearance model", ge=2, le=64)
    ratio: float = param(
        1.5,
        doc="a colour is the body's when this many times more frequent on it than in the scene; at "
        "most 1000 (a colour only on the body is infinitely more frequent there, so any finite "
        "ratio keeps it)",
        gt=1.0,
        le=1000.0,
    )
    min_area: int = param(
        30,
        unit="px",
        doc="smallest body component kept by the appearance model; at most a 640x480 image",
        ge=1,
        le=307200,
    )
    still_frames: int = param(
        5,
        doc="frames the joints must have been still before seen motion counts against the body (the "
        "accumulated motion image lags the joints by its decay); at most 100 (10 s at 10 frames/s, "
        "longer than any pause)",
        ge=0,
        le=100,
    )

    @model_validator(mode="after")
    def _still_below_moving(self) -> BodyFilterConfig:
        if self.p_l >= self.p_u:
            raise ValueError(f"p_l={self.p_l:g} must be below p_u={self.p_u:g} (still below moving, eq. 6)")
        return self


class CorrelationMap:
    """The visuo-proprioceptive correlation map ``I_vp`` of eq. (6).

    Args:
        shape: Image (H, W).
        params: Filter parameters.
    """

    def __init__(self, shape: tuple[int, int], params: BodyFilterConfig | None = None) -> None:
        self.params = params or BodyFilterConfig()
        self.image = np.full(shape, BASELINE, dtype=np.float32)
        self.total = np.zeros(shape, dtype=np.float32)  # long-term sum of C(t) (no decay)
        self.seen = np.zeros(shape, dtype=np.float32)  # frames in which each pixel was seen moving
        self._still = 0  # consecutive frames with still joints

    def update(self, motion: np.ndarray, joint_speed: float) -> np.ndarray:
        """One step of eq. (6).

        Args:
            motion: Accumulated motion image ``I_v`` (H, W).
            joint_speed: ``|dq/dt|``, the norm of the joint velocity vector [rad/s].

        Returns:
            ``I_vp`` (H, W) float32 in [0, 255].
        """
        p = self.params
        iv = np.asarray(motion)
        if iv.shape != self.image.shape:
            raise InputError(f"motion image of shape {iv.shape}: expected {self.image.shape}")
        seen = iv > p.v_u
        c = np.zeros_like(self.image)
        self._still = self._still + 1 if joint_speed < p.p_l else 0
        if joint_speed > p.p_u:
            c[seen] = 1.0
        elif self._still > p.still_frames:
            c[seen] = -1.0
        self.image = np.clip(BASELINE + p.gamma * (self.image - BASELINE) + p.alpha * c, 0.0, 255.0)
        self.total += c
        self.seen += seen
        return self.image

    def body_region(self) -> np.ndarray:
        """Pixels marked as the own body, (H, W) bool."""
        return self.image > BASELINE + self.params.margin

    def long_term_body(self, min_correlation: float = 0.5, min_seen: float = 3.0) -> np.ndarray:
        """Pixels whose seen motion went with the joints' motion, over the whole history, (H, W) bool.

        The long-term mean of ``C`` where motion was seen: about 1 for the body (it moves only
        when the joints do), near 0 or below for an independent mover.
        """
        corr = self.total / np.maximum(self.seen, 1.0)
        return (corr >= min_correlation) & (self.seen >= min_seen)

    def own_components(self, mask: np.ndarray, min_correlation: float = 0.4) -> np.ndarray:
        """The components of a body mask whose pixels' long-term correlation is the body's, (H, W) bool.

        A component (e.g. of an appearance mask) is kept when the mean long-term correlation of its
        pixels that were ever seen moving reaches ``min_correlation``.
        """
        m = np.asarray(mask, np.uint8)
        n, lab = cv2.connectedComponents(m, connectivity=8)
        corr = self.total / np.maximum(self.seen, 1.0)
        keep = np.zeros(n, bool)
        for c in range(1, n):
            sel = (lab == c) & (self.seen >= 3)
            keep[c] = bool(sel.any()) and float(corr[sel].mean()) >= min_correlation
        return keep[lab]

    def other_region(self) -> np.ndarray:
        """Pixels marked as an independent mover, (H, W) bool."""
        return self.image < BASELINE - self.params.margin


def _quantise(frame: np.ndarray, bins: int) -> np.ndarray:
    f = np.asarray(frame)
    if f.ndim != 3 or f.shape[2] != 3:
        raise InputError(f"frame of shape {f.shape}: expected (H, W, 3) RGB")
    q = (f.astype(np.int32) * bins) // 256
    return (q[..., 0] * bins + q[..., 1]) * bins + q[..., 2]


class BodyAppearance:
    """The stored appearance of the extracted body: colour histograms, body against scene.

    Args:
        params: Filter parameters (``bins``, ``ratio``, ``min_area``).
    """

    def __init__(self, params: BodyFilterConfig | None = None) -> None:
        self.params = params or BodyFilterConfig()
        n = self.params.bins**3
        self.body_hist = np.zeros(n)
        self.scene_hist = np.zeros(n)
        self._table: np.ndarray | None = None

    def add(self, frame: np.ndarray, body: np.ndarray) -> None:
        """Accumulate one frame: the pixels marked as body and all pixels of the scene."""
        idx = _quantise(frame, self.params.bins)
        b = np.asarray(body, bool)
        if b.shape != idx.shape:
            raise InputError(f"body mask of shape {b.shape}: expected {idx.shape}")
        self.body_hist += np.bincount(idx[b], minlength=self.body_hist.size)
        self.scene_hist += np.bincount(idx.ravel(), minlength=self.scene_hist.size)
        self._table = None

    @property
    def trained(self) -> bool:
        """Whether any body pixel has been seen."""
        return bool(self.body_hist.sum() > 0)

    def _lookup(self) -> np.ndarray:
        if self._table is None:
            pb = self.body_hist / max(self.body_hist.sum(), 1.0)
            ps = self.scene_hist / max(self.scene_hist.sum(), 1.0)
            self._table = (pb > self.params.ratio * ps) & (self.body_hist >= 3)
        return self._table

    def segment(self, frame: np.ndarray) -> np.ndarray:
        """The body in ``frame`` from appearance alone, (H, W) bool.

        Raises:
            InputError: If no body has been learned yet.
        """
        if not self.trained:
            raise InputError("the body appearance is empty: learn it from the correlation map first")
        m = self._lookup()[_quantise(frame, self.params.bins)].astype(np.uint8)
        k = np.ones((3, 3), np.uint8)
        m = cv2.morphologyEx(m, cv2.MORPH_OPEN, k)
        m = cv2.morphologyEx(m, cv2.MORPH_CLOSE, k)
        n, lab, stats, _ = cv2.connectedComponentsWithStats(m, connectivity=8)
        keep = np.zeros(n, bool)
        keep[1:] = stats[1:, cv2.CC_STAT_AREA] >= self.params.min_area
        return keep[lab]


class BodySegmenter(Protocol):
    """Anything that finds the own body in a frame: :class:`BodyAppearance` or a filtered one."""

    @property
    def trained(self) -> bool: ...

    def segment(self, frame: np.ndarray) -> np.ndarray: ...


def components(mask: np.ndarray) -> list[np.ndarray]:
    """Connected components of ``mask`` as pixel lists (N_k, 2) in (x, y), largest first."""
    n, lab = cv2.connectedComponents(np.asarray(mask, np.uint8), connectivity=8)
    out = []
    for c in range(1, n):
        ys, xs = np.nonzero(lab == c)
        out.append(np.stack([xs, ys], axis=1).astype(float))
    out.sort(key=len, reverse=True)
    return out


def geodesic_distance(mask: np.ndarray, seed: np.ndarray, limit: int = 2000) -> np.ndarray:
    """Distance [px, 8-connected steps] from ``seed`` (x, y) to every pixel of ``mask`` through the mask.

    Pixels not reachable inside the mask get -1.
    """
    m = np.asarray(mask, np.uint8)
    dist = np.full(m.shape, -1, np.int32)
    front = np.zeros_like(m)
    x, y = int(seed[0]), int(seed[1])
    if not m[y, x]:
        return dist
    front[y, x] = 1
    reached = front.copy()
    k = np.ones((3, 3), np.uint8)
    dist[y, x] = 0
    for step in range(1, limit):
        grown = np.asarray(cv2.dilate(reached, k), np.uint8) & m
        new = grown & (1 - reached)
        if not new.any():
            break
        dist[new.astype(bool)] = step
        reached = grown
    return dist


def hand_point(
    mask: np.ndarray,
    near: np.ndarray | None = None,
    distal_fraction: float = 0.12,
    root: str = "lowest",
    moving: np.ndarray | None = None,
) -> np.ndarray | None:
    """The hand's visual location: the distal end of the arm component of a body mask.

    The arm's root is where it enters the image (its lowest pixel, the robot's side of the view,
    or its border pixels); the hand is the centroid of the component's pixels farthest from the
    root *along the arm* (geodesic distance inside the mask, so a folded elbow is not mistaken for
    the hand): the outer ``distal_fraction`` of the distance range.

    Args:
        mask: Body mask (H, W) bool.
        near: Optional expected location (2,) [px]; the component closest to it is the arm.
        distal_fraction: Fraction of the distance range counted as the distal end.
        root: ``"lowest"``: the arm enters at its lowest pixel (the robot's own arm, whose body is
            below the view); ``"border"``: at its pixel nearest the image border (another agent).
        moving: Optional pixels (M, 2) [px] that move in the current frame.  When at least
            :data:`MIN_MOVING` of them lie on the arm, the hand is the distal end of those alone:
            a mask accumulated over time (a motion trail) reaches as far as the hand went, not
            where it is now, so a hand withdrawing from a target would otherwise stay on it.

    Returns:
        (x, y) [px], or None if the mask is empty.
    """
    comps = components(mask)
    if not comps:
        return None
    h, w = np.asarray(mask).shape
    if near is not None:
        nr = np.asarray(near, float)
        comp = min(comps[:4], key=lambda c: float(np.min(np.sum((c - nr) ** 2, axis=1))))
    else:
        comp = comps[0]
    x0, y0 = comp.min(axis=0).astype(int)
    x1, y1 = comp.max(axis=0).astype(int)
    sub = np.zeros((y1 - y0 + 1, x1 - x0 + 1), bool)
    sub[comp[:, 1].astype(int) - y0, comp[:, 0].astype(int) - x0] = True
    if root == "border":
        gap = np.minimum.reduce([comp[:, 0], w - 1 - comp[:, 0], comp[:, 1], h - 1 - comp[:, 1]])
        start = comp[int(np.argmin(gap))]
    else:
        start = comp[np.argmax(comp[:, 1])]
    root_px = start - (x0, y0)
    dist = geodesic_distance(sub, root_px)
    ys, xs = np.nonzero(dist >= 0)
    d = dist[ys, xs].astype(float)
    if moving is not None:
        xs, ys, d = _moving_on_arm(dist, np.asarray(moving, float).reshape(-1, 2) - (x0, y0), (xs, ys, d))
    hi = float(d.max())
    sel = d >= hi * (1.0 - distal_fraction)
    return np.array([xs[sel].mean() + x0, ys[sel].mean() + y0])


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two (H, W) bool masks (1.0 when both are empty)."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    union = np.count_nonzero(a | b)
    return 1.0 if union == 0 else float(np.count_nonzero(a & b) / union)


def _moving_on_arm(
    dist: np.ndarray, pts: np.ndarray, whole: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (x, y, geodesic distance) of the moving pixels ``pts`` (M, 2) that lie on the arm whose
    distance map is ``dist`` (-1 off the arm); ``whole`` (all the arm's pixels) if too few do."""
    h, w = dist.shape
    xi, yi = np.round(pts[:, 0]).astype(int), np.round(pts[:, 1]).astype(int)
    inside = (xi >= 0) & (yi >= 0) & (xi < w) & (yi < h)
    xi, yi = xi[inside], yi[inside]
    d = dist[yi, xi]
    on = d >= 0
    if int(on.sum()) < MIN_MOVING:
        return whole
    return xi[on], yi[on], d[on].astype(float)
