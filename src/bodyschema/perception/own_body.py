"""Body discovery from frames and joint speed: the body filter pipeline and the hand's location.

Section III-B/C of the paper, assembled for one camera (Fig. 9):

- :class:`BodyFilter` takes, frame by frame, the camera frame and the norm of the arm's joint
  velocity ``|dq/dt|``.  Motion perception (eqs. 1-5) accumulates the motion image ``I_v``; the
  visuo-proprioceptive correlation map ``I_vp`` (eq. 6) marks what moves with the joints; while
  the joints move, the colours of the pixels that are marked as body (now and over the whole
  history) and that changed in this frame are added to the stored appearance of the body
  (:class:`~bodyschema.perception.body_filter.BodyAppearance`), which then finds the body in any
  frame without the motion cue (Fig. 9c).
- :func:`hand_from_wiggle` locates the hand at a still posture: the fingers close while the arm
  rests, and what moved between a frame before and a frame after, inside the own body, is the
  hand (the hand synergy's own visuo-proprioceptive correlation).  The robot stores these
  locations against its postures: the visuo-motor context.

Arrays in, arrays out; nothing here touches the simulator.
"""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.errors import InputError
from bodyschema.perception.body_filter import BodyAppearance, BodyFilterConfig, CorrelationMap
from bodyschema.perception.motion import MotionConfig, MotionImage, segment_motion

__all__ = ["BodyFilter", "CorrelatedBody", "hand_from_wiggle"]


class BodyFilter:
    """Motion image, correlation map and body appearance, updated frame by frame.

    Args:
        shape: Image (H, W).
        motion: Motion-perception parameters (eqs. 1-5).
        params: Body-filter parameters (eq. 6 and the appearance model).
        rng: Generator for the motion sampling.

    Attributes:
        motion_image: The accumulated motion image ``I_v``.
        correlation: The correlation map ``I_vp``.
        appearance: The learned appearance of the body.
    """

    def __init__(
        self,
        shape: tuple[int, int],
        motion: MotionConfig,
        params: BodyFilterConfig,
        rng: np.random.Generator,
    ) -> None:
        self.shape = (int(shape[0]), int(shape[1]))
        self.motion_params = motion
        self.params = params
        self.rng = rng
        self.motion_image = MotionImage(self.shape, motion)
        self.correlation = CorrelationMap(self.shape, params)
        self.appearance = BodyAppearance(params)
        self._prev: np.ndarray | None = None

    def observe(
        self, frame: np.ndarray, joint_speed: float, *, correlate: bool = True, learn: bool = True
    ) -> bool:
        """Process one frame.

        Args:
            frame: RGB (H, W, 3) uint8.
            joint_speed: ``|dq/dt|`` of the arm at this frame [rad/s].
            correlate: Update ``I_vp`` (False while something other than the arm's joints moves the
                body, e.g. the fingers).
            learn: Add the marked body pixels to the appearance while the joints move (``> p_u``).

        Returns:
            Whether the frame was compared with a previous one (False for the first frame).
        """
        f = np.asarray(frame)
        if f.shape[:2] != self.shape:
            raise InputError(f"frame of shape {f.shape}: expected {self.shape} + (3,)")
        prev, self._prev = self._prev, f
        if prev is None:
            return False
        seg = segment_motion(f, prev, self.rng, self.motion_params)
        iv = self.motion_image.update(seg, self.rng)
        if correlate:
            self.correlation.update(iv, joint_speed)
        if learn and joint_speed > self.params.p_u:
            # colours where the image changed (not the blurred motion area: still things next to
            # the arm would pick up its motion)
            changed = seg.flicker > self.motion_params.flicker_threshold
            marked = self.correlation.body_region() & self.correlation.long_term_body()
            self.appearance.add(f, marked & changed)
        return True

    def snapshot(self) -> dict[str, np.ndarray]:
        """Copies of ``I_v``, ``I_vp``, the extracted body and the other movers' region (Fig. 9a, b)."""
        return {
            "motion": self.motion_image.image.copy(),
            "correlation": self.correlation.image.copy(),
            "extracted": self.correlation.body_region().copy(),
            "other": self.correlation.other_region().copy(),
        }

    def own_mask(self, frame: np.ndarray, min_correlation: float = 0.5) -> np.ndarray:
        """The body by appearance in ``frame``, only the parts that moved with the joints, (H, W) bool."""
        return self.correlation.own_components(self.appearance.segment(frame), min_correlation)


class CorrelatedBody:
    """The own body found by what moved with the joints (eq. 6), not by its colour alone.

    The appearance proposes body-coloured components; only those whose pixels' long-term
    visuo-proprioceptive correlation is the body's are kept
    (:meth:`~bodyschema.perception.body_filter.CorrelationMap.own_components`).  A still object of
    the body's colour was never seen moving and is dropped; a hand of the body's colour that moved
    while the joints were still is marked against the body and is dropped too.  The price: a part
    of the body that never moved (an arm that did not babble) is not found either.

    Args:
        appearance: The stored appearance of the body.
        correlation: The visuo-proprioceptive correlation map.
        min_correlation: Long-term correlation a component must reach.
    """

    def __init__(
        self, appearance: BodyAppearance, correlation: CorrelationMap, min_correlation: float = 0.5
    ) -> None:
        self.appearance, self.correlation, self.min_correlation = appearance, correlation, min_correlation

    @property
    def trained(self) -> bool:
        """Whether the appearance has learned any body pixel."""
        return self.appearance.trained

    def segment(self, frame: np.ndarray) -> np.ndarray:
        """The body in ``frame``: appearance components that moved with the joints, (H, W) bool."""
        return self.correlation.own_components(self.appearance.segment(frame), self.min_correlation)


def hand_from_wiggle(
    before: np.ndarray,
    after: np.ndarray,
    own: np.ndarray,
    rng: np.random.Generator,
    motion: MotionConfig,
    dilate: int,
) -> np.ndarray | None:
    """The hand's visual location from a finger movement at a still arm posture.

    Args:
        before: Frame before the fingers moved, RGB (H, W, 3).
        after: Frame after, same shape.
        own: The own body in ``after`` (H, W) bool (e.g. :meth:`BodyFilter.own_mask`).
        rng: Generator for the motion sampling.
        motion: Motion-perception parameters.
        dilate: Dilation of ``own`` before it bounds the motion [px].

    Returns:
        The mean (x, y) [px] of the largest moving segment inside the dilated body, or None when
        nothing moved there.
    """
    k = np.ones((2 * dilate + 1,) * 2, np.uint8)
    mask = cv2.dilate(np.asarray(own).astype(np.uint8), k) > 0
    seg = segment_motion(after, before, rng, motion, mask=mask)
    if seg.count == 0:
        return None
    big = int(np.argmax(np.bincount(seg.labels, minlength=seg.count)))
    return np.asarray(seg.points[seg.labels == big].mean(axis=0))
