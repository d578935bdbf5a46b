"""Observing an action in a stream of camera frames: target, effector, features, vision code.

The observer assembles the perception parts for one observed action (section IV-A):

- the *target* is found in every frame by the object memory's binary search;
- the *own body* is segmented by its learned appearance (no motion cue), and the own hand is the
  body-mask centroid around where the visuo-motor context expects it for the current posture;
- the *other's effector* is what moves towards the target: of the accumulated motion area
  (flicker, disks, merging, eq. 4-5) outside the own body and the target, the part nearest to the
  target is the other's arm, and its distal end (farthest along the arm from where it enters the
  image) of the pixels that moved in this frame and are foreground now (not the place the hand
  has just left, not its shadow on the table: against a running background model) is the
  effector position;
- a target that vanishes at the other's effector is in its hand and goes where the hand goes
  until it is seen again; one that vanishes elsewhere keeps its last location;
- the action starts when an effector is within ``start_distance`` of the target (detected from
  ``d_e``, not given) and ends when the scene has been still for ``still_time`` (in a stream:
  still where it acts, the effector within ``start_distance`` of the target, or the target);
- the near side is the robot's own side when the robot acts (it knows its own body) and, when
  someone else acts, the direction of where its moving arm enters the image (``sides=entry``: a
  person at the table's corner comes in over two borders), or that border's midpoint.

All inputs are arrays; nothing here touches the simulator.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from bodyschema.errors import InputError
from bodyschema.perception.action_features import (
    FeatureProfile,
    approach_points,
    entry_points,
    features,
    near_side,
    normalise,
    observation_window,
    stream_windows,
    vision_margins,
)
from bodyschema.perception.body_filter import MIN_MOVING, BodySegmenter, components, hand_point
from bodyschema.perception.motion import MotionConfig, MotionImage, MotionSegments, segment_motion
from bodyschema.perception.objects import ObjectMemory, cue_channels
from bodyschema.perception.observer_config import ObserverConfig

__all__ = ["ObserverConfig", "Observation", "ActionObserver", "fill_target_track"]


@dataclass
class Observation:
    """The result of observing one action.

    Attributes:
        code: Vision code (2, 3) uint8, or None if no action was recognised in the stream.
        profile: Features inside the detected window, or None.
        reason: Why there is no code ("" when there is one).
        side: Near side used.
        t: Frame times (n,) [s].
        target_px: Target track (n, 2) [px] (NaN where not found).
        effector_px: Effector track (n, 2) [px] (NaN where not seen).
        window: ``(start, stop)`` sample indices of the action.
        left_view: The target left the view during the clip (see :func:`fill_target_track`).
        margins: How clearly each bit of ``code`` was seen (2, 3) (see ``vision_margins``), or None.
    """

    code: np.ndarray | None
    profile: FeatureProfile | None
    reason: str
    side: str
    t: np.ndarray
    target_px: np.ndarray
    effector_px: np.ndarray
    window: tuple[int, int] | None
    left_view: bool = False
    margins: np.ndarray | None = None

    def target_changed(self, min_px: float = 6.0) -> bool:
        """Whether the action changed the target's place in the image (a seen effect on it).

        True when the target moved inside the window (:meth:`target_moved`), or where it is seen at
        the window's start and at its end (the three samples up to the start, the last three) differ
        by more than ``min_px`` pixels, or it is seen at the start and hidden at the end (taken into
        the hand), or hidden at the start and seen at the end (set down from the hand).  A hand that
        passes over the target and leaves it where it was changes nothing.
        """
        if self.target_moved(min_px):
            return True
        if self.code is None or self.window is None:
            return False
        a, b = self.window
        found = np.all(np.isfinite(self.target_px), axis=1)
        lo = max(0, a - 2)
        before = np.nonzero(found[lo : a + 1])[0]
        end = np.nonzero(found[max(a, b - 3) : b])[0]
        if len(before) == 0 or len(end) == 0:
            return (len(before) == 0) != (len(end) == 0)
        p0 = self.target_px[lo + before[-1]]
        p1 = self.target_px[max(a, b - 3) + end].mean(axis=0)
        return float(np.linalg.norm(p1 - p0)) > min_px

    def target_moved(self, min_px: float = 6.0) -> bool:
        """Whether the target moved in the image during the action (a seen effect).

        True when the coded action's target track (where found) left its first position by more
        than ``min_px`` pixels.
        """
        if self.code is None or self.window is None:
            return False
        xt = self.target_px[self.window[0] : self.window[1]]
        xt = xt[np.all(np.isfinite(xt), axis=1)]
        return len(xt) > 1 and float(np.max(np.linalg.norm(xt - xt[0], axis=1))) > min_px


@dataclass
class ActionObserver:
    """Turns a frame stream into an :class:`Observation`.

    Args:
        memory: Object memory holding the target.
        appearance: Learned appearance of the own body.
        shape: Image (H, W).
        rng: Generator for the motion sampling.
        motion: Motion parameters.
        params: Observer parameters.
    """

    memory: ObjectMemory
    appearance: BodySegmenter
    shape: tuple[int, int]
    rng: np.random.Generator
    motion: MotionConfig = field(default_factory=MotionConfig)
    params: ObserverConfig = field(default_factory=ObserverConfig)

    def begin(self, target: str, agent: str) -> None:
        """Start observing an action on ``target`` by ``agent`` (``"self"`` or ``"other"``)."""
        if agent not in ("self", "other"):
            raise InputError(f"agent {agent!r}: expected 'self' or 'other'")
        self.memory.template(target)
        self.target, self.agent = target, agent
        self._prev: np.ndarray | None = None
        self._bg: np.ndarray | None = None  # the background model (effector_motion=foreground)
        self._t: list[float] = []
        self._xt: list[np.ndarray] = []
        self._xe: list[np.ndarray] = []
        self._act: list[bool] = []
        self._tmove: list[bool] = []  # the target moved since the previous frame
        self._side_mask = np.zeros(self.shape, bool)
        self._other = MotionImage((int(self.shape[0]), int(self.shape[1])), self.motion)
        self.last_body: np.ndarray | None = None

    def add(
        self, frame: np.ndarray, t: float, own_hand: np.ndarray | None = None, joint_speed: float = 0.0
    ) -> None:
        """Process one frame.

        Args:
            frame: RGB (H, W, 3) uint8.
            t: Time [s].
            own_hand: Where the visuo-motor context expects the own hand (x, y) [px] (self only).
            joint_speed: Norm of the own arm's joint velocity [rad/s].
        """
        p = self.params
        f = np.asarray(frame)
        if f.shape[:2] != tuple(self.shape):
            raise InputError(f"frame of shape {f.shape}: expected {self.shape} + (3,)")
        ch = cue_channels(f, self.memory.params)
        det = self.memory.locate(ch, self.target)
        xt = det.position if det is not None else np.full(2, np.nan)
        body = self.appearance.segment(f)
        self.last_body = body
        k = 2 * p.body_dilate + 1
        hide = cv2.dilate(body.astype(np.uint8), np.ones((k, k), np.uint8)) > 0
        if det is not None:
            x0, y0, x1, y1 = det.box
            hide[max(0, y0 - 2) : max(0, y1 + 2), max(0, x0 - 2) : max(0, x1 + 2)] = True
        xe = np.full(2, np.nan)
        moving = False
        if self.agent == "other" and self.params.effector_motion == "foreground":
            self._smooth = cv2.blur(f.astype(np.float32), (3, 3))
        if self._prev is not None:
            seg = segment_motion(f, self._prev, self.rng, self.motion, mask=~hide)
            moving = seg.count > 0
            if self.agent == "other":
                # the other's moving arm: the accumulated motion area outside the own body and the
                # target; its hand is the arm's distal end seen from where it enters the image
                area = self._other.update(seg, self.rng) > self.params.motion_level
                area &= ~hide
                comps = []
                ref = xt if det is not None else self._last_target()  # hidden (in the hand): last seen
                if seg.count > 0 and ref is not None and area.any():
                    h, w = self.shape
                    comps = [c for c in components(area) if len(c) >= self.params.min_arm_area]
                    entering = [
                        c
                        for c in comps
                        if np.any((c[:, 0] <= 1) | (c[:, 0] >= w - 2) | (c[:, 1] <= 1) | (c[:, 1] >= h - 2))
                    ]
                    comps = entering or comps
                if seg.count > 0 and ref is not None and area.any() and comps:
                    arm = min(comps, key=lambda c: float(np.min(np.sum((c - ref) ** 2, axis=1))))
                    sub = np.zeros(self.shape, bool)
                    sub[arm[:, 1].astype(int), arm[:, 0].astype(int)] = True
                    now = self._now_moving(f, seg, sub)
                    tip = None if now is None else hand_point(sub, root="border", moving=now)
                    if tip is not None:
                        xe = tip
                    self._side_mask |= sub
        if self.agent == "self" and own_hand is not None:
            xe = self._refine_hand(body, np.asarray(own_hand, float))
            moving = moving or joint_speed > 0.05
        tmove = False
        if len(self._xt) and det is not None and np.all(np.isfinite(self._xt[-1])):
            tmove = float(np.linalg.norm(xt - self._xt[-1])) > p.target_move
            moving = moving or tmove
        self._tmove.append(tmove)
        self._update_background(f, None if self._prev is None else seg.flicker)
        self._prev = f
        self._t.append(float(t))
        self._xt.append(xt)
        self._xe.append(xe)
        self._act.append(bool(moving))

    def _now_moving(self, frame: np.ndarray, seg: MotionSegments, arm: np.ndarray) -> np.ndarray | None:
        """The moving pixels (M, 2) [px] that place the other's hand (``effector_motion``), or None.

        With ``foreground``, the flicker image's bright pixels less those the current frame shows
        nearer the background than the previous frame did (the hand has just left them) and those
        that are the background darkened alike in red and green by a shadow's ratio; None (the hand
        not seen in this frame) when fewer than :data:`MIN_MOVING` are left on the arm ``arm``
        (H, W) bool: what moved there is a shadow or a place the arm left, not the hand.
        """
        p = self.params
        pts = seg.points
        if p.effector_motion == "flicker" or self._bg is None or self._prev is None or len(pts) == 0:
            return pts
        xi, yi = pts[:, 0].astype(int), pts[:, 1].astype(int)
        bg = self._bg[yi, xi]
        now = np.abs(frame[yi, xi].astype(np.float32) - bg).sum(axis=1)
        before = np.abs(self._prev[yi, xi].astype(np.float32) - bg).sum(axis=1)
        left = now < before
        shadow = self._shadow()[yi, xi]
        keep = pts[~(left | shadow)]
        on = arm[keep[:, 1].astype(int), keep[:, 0].astype(int)]
        if np.count_nonzero(on) < MIN_MOVING:
            return None
        if p.effector_blob == "largest":  # stray pixels (in the arm's shadow) are not the hand
            return _largest_group(keep[on], self.shape)
        return keep

    def _shadow(self) -> np.ndarray:
        """(H, W) bool: where the current frame is the background in shadow (``shadow_ratio`` and
        ``shadow_chroma`` on 3x3 means), grown by a pixel to take in the blurred rim of a shadow."""
        p = self.params
        lr = np.log(self._smooth[..., :2] + 2.0) - np.log(self._bg_smooth[..., :2] + 2.0)
        lo, hi = np.log(p.shadow_ratio[0]), np.log(p.shadow_ratio[1])
        dark = np.all((lr >= lo) & (lr <= hi), axis=2) & (np.abs(lr[..., 0] - lr[..., 1]) < p.shadow_chroma)
        return cv2.dilate(dark.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0

    def _update_background(self, frame: np.ndarray, flicker: np.ndarray | None) -> None:
        """The background model: the first frame, then a running average where nothing flickers."""
        if self.agent != "other" or self.params.effector_motion == "flicker":
            return
        f = frame.astype(np.float32)
        if self._bg is None or flicker is None:
            self._bg = f
        else:
            still = flicker <= self.motion.flicker_threshold
            self._bg[still] += self.params.background_rate * (f[still] - self._bg[still])
        self._bg_smooth = cv2.blur(self._bg, (3, 3))

    def _last_target(self) -> np.ndarray | None:
        """The target's last found location (x, y) [px], or None if it was never found."""
        for x in reversed(self._xt):
            if np.all(np.isfinite(x)):
                return x
        return None

    @property
    def last_effector(self) -> np.ndarray:
        """The effector position (x, y) [px] of the last frame added (NaN where not seen)."""
        if not self._xe:
            raise InputError("no frame has been added: call add() first")
        return self._xe[-1]

    def _refine_hand(self, body: np.ndarray, pred: np.ndarray) -> np.ndarray:
        h, w = self.shape
        r = self.params.hand_radius
        x0, x1 = int(max(0, pred[0] - r)), int(min(w, pred[0] + r + 1))
        y0, y1 = int(max(0, pred[1] - r)), int(min(h, pred[1] + r + 1))
        if x1 <= x0 or y1 <= y0:
            return pred
        ys, xs = np.nonzero(body[y0:y1, x0:x1])
        if len(xs) < 5:
            return pred
        pts = np.stack([xs + x0, ys + y0], axis=1).astype(float)
        near = np.linalg.norm(pts - pred, axis=1) <= r
        return pts[near].mean(axis=0) if near.sum() >= 5 else pred

    def finish(self) -> Observation:
        """Detect the action in the stream and code it."""
        tr = self._tracks()
        if isinstance(tr, Observation):
            return tr
        win = observation_window(tr.de, tr.act, self.params.start_distance, tr.still, tr.valid)
        if win is None or win[1] - win[0] < 3:
            tr.empty.reason = "nothing moved near the target"
            return tr.empty
        return self._code(tr, win)

    def finish_stream(self) -> list[Observation]:
        """Segment the whole stream into actions (:func:`stream_windows`) and code each one.

        Returns:
            One :class:`Observation` per window, in order (each with its ``window``); empty when
            nothing started near the target.  Whether a window acted on the target is the
            caller's judgement (:meth:`Observation.target_moved`).
        """
        tr = self._tracks()
        if isinstance(tr, Observation):
            return []
        p = self.params
        act = tr.act
        if p.stream_activity == "at_target":
            act = (act & (tr.de < p.start_distance)) | np.asarray(self._tmove, bool)
        wins = stream_windows(tr.de, act, p.start_distance, tr.still, tr.valid)
        return [self._code(tr, w) for w in wins]

    def _tracks(self) -> _Tracks | Observation:
        """The filled tracks, ``d_e`` and activity of the stream, or an empty observation saying why."""
        p = self.params
        t = np.asarray(self._t)
        xt = np.asarray(self._xt, float).reshape(-1, 2)
        xe = np.asarray(self._xe, float).reshape(-1, 2)
        side = p.own_side if self.agent == "self" else (near_side(self._side_mask) or "top")
        empty = Observation(None, None, "", side, t, xt, xe, None)
        if len(t) < 3:
            empty.reason = "too few frames"
            return empty
        # targets not found keep their last location (occlusion by the hand), unless they left the view
        xt_f, left = fill_target_track(xt, self.shape)
        empty.left_view = left
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
        still = max(1, int(round(p.still_time / max(dt, 1e-6))))
        # an effector unseen for longer than a still spell is at rest away from view: not filled
        xe_f = _fill_forward(xe, still if self.agent == "other" else None)
        last_seen = _fill_forward(xe)  # where the effector was last seen, however long ago
        if self.agent == "other" and p.hidden_target == "in_hand":
            xt_f = _carried(xt, xt_f, last_seen, p.hand_radius)
        valid = np.all(np.isfinite(xt_f), axis=1) & np.all(np.isfinite(xe_f), axis=1)
        if not valid.any():
            empty.reason = (
                "no effector seen near the target" if np.isfinite(xt_f).any() else "target not found"
            )
            return empty
        nt = normalise(xt_f, self.shape)
        ne = normalise(xe_f, self.shape)
        de = np.where(valid, np.linalg.norm(nt - ne, axis=1), np.inf)
        # the code's effector (and a hidden target in its hand): where it was last seen, however
        # long ago (its end state is where it went, not unknown; NaN made every bit of d_e it
        # touched 0)
        coded = normalise(last_seen, self.shape)
        return _Tracks(empty, nt, ne, de, np.asarray(self._act), valid, still, coded)

    def _code(self, tr: _Tracks, win: tuple[int, int]) -> Observation:
        """The features and vision code of the samples ``win`` of the tracks."""
        p, e = self.params, tr.empty
        a, b = win
        points = None
        if p.sides == "approach":
            seen = np.where(
                np.all(np.isfinite(e.effector_px), axis=1)[:, None],
                normalise(e.effector_px, self.shape),
                np.nan,
            )
            points = approach_points(seen, tr.nt, a, p.side_radius)
        elif p.sides == "entry" and self.agent == "other":
            points = entry_points(self._side_mask, p.side_radius)
        prof = features(e.t[a:b], tr.nt[a:b], tr.coded[a:b], e.side, p.side_radius, points)
        margins = vision_margins(prof, p.fraction, p.effector_threshold, p.side_threshold, p.effector_scale)
        code = (margins > 0).astype(np.uint8)
        return Observation(code, prof, "", e.side, e.t, e.target_px, e.effector_px, win, e.left_view, margins)


@dataclass
class _Tracks:
    """A stream's tracks after filling: normalised target and effector, ``d_e``, activity, and the
    effector the code uses (``coded``: filled forward without a limit)."""

    empty: Observation
    nt: np.ndarray
    ne: np.ndarray
    de: np.ndarray
    act: np.ndarray
    valid: np.ndarray
    still: int
    coded: np.ndarray


def fill_target_track(xt: np.ndarray, shape: tuple[int, int], band: float = 6.0) -> tuple[np.ndarray, bool]:
    """The target's track with its gaps filled, and whether it left the view.

    A target not found in a frame is taken to be occluded (by the hand) and keeps its last seen
    location, unless it was last seen within ``band`` pixels of the image border and never found
    again: then it left the view, and from then on it is placed on the border where it left (the
    nearest border point to its last location), so the distances to the near and far points
    follow it out instead of freezing it inside the image.

    Args:
        xt: Target track (n, 2) [px], NaN where not found.
        shape: Image (H, W).
        band: Distance from the border [px] within which a vanishing target left the view.

    Returns:
        ``(filled (n, 2), left_view)``.
    """
    x = np.asarray(xt, float).reshape(-1, 2)
    out = _fill_forward(x)
    found = np.nonzero(np.all(np.isfinite(x), axis=1))[0]
    if len(found) == 0 or found[-1] == len(x) - 1:
        return out, False
    h, w = shape
    px, py = x[found[-1]]
    gaps = {"left": px, "right": (w - 1) - px, "top": py, "bottom": (h - 1) - py}
    edge = min(gaps, key=gaps.__getitem__)
    if gaps[edge] > band:
        return out, False
    at = np.array([px, py])
    if edge in ("left", "right"):
        at[0] = 0.0 if edge == "left" else w - 1.0
    else:
        at[1] = 0.0 if edge == "top" else h - 1.0
    out[found[-1] + 1 :] = at
    return out, True


def _carried(xt: np.ndarray, xt_f: np.ndarray, xe_f: np.ndarray, radius: float) -> np.ndarray:
    """The filled target track with each gap where the target vanished at the effector (within
    ``radius`` px of its last sighting then or a frame later) following the effector (n, 2) [px]."""
    out = xt_f.copy()
    found = np.all(np.isfinite(xt), axis=1)
    n = len(xt)
    i = 0
    while i < n:
        if found[i] or i == 0 or not found[i - 1]:
            i += 1
            continue
        j = i
        while j < n and not found[j]:
            j += 1
        gap = np.linalg.norm(xe_f[i - 1 : i + 1] - xt[i - 1], axis=1)  # as it vanished, and just after
        if np.any(gap <= radius):
            seg = xe_f[i:j]
            ok = np.all(np.isfinite(seg), axis=1)
            out[i:j][ok] = seg[ok]
        i = j
    return out


def _largest_group(pts: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """The points (M, 2) [px] of the largest 8-connected group of ``pts``, each grown by a pixel."""
    xi, yi = pts[:, 0].astype(int), pts[:, 1].astype(int)
    m = np.zeros(shape, np.uint8)
    m[yi, xi] = 1
    _, lab = cv2.connectedComponents(cv2.dilate(m, np.ones((3, 3), np.uint8)), connectivity=8)
    ids = lab[yi, xi]
    return pts[ids == np.bincount(ids).argmax()]


def _fill_forward(x: np.ndarray, max_gap: int | None = None) -> np.ndarray:
    """Rows not found (NaN) keep the last found row, for at most ``max_gap`` rows (None: no limit)."""
    out = x.copy()
    last = np.full(x.shape[1], np.nan)
    gap = 0
    for i in range(len(out)):
        if np.all(np.isfinite(out[i])):
            last, gap = out[i], 0
        else:
            gap += 1
            out[i] = last if max_gap is None or gap <= max_gap else np.nan
    return out
