"""The salient blob, and the cue histograms of an object the robot pushes (section III-D, Fig. 10).

"An object is sensed by its motion": before it knows an object, the robot looks for the coloured
(non-grey) blob outside its own body nearest to the centre of its view (:func:`salient_blob`) and
pushes it.  :class:`PokedObject` follows that blob from frame to frame while it is pushed; whenever
it moves, the moving points inside it (motion outside the own body) are characterised by the
eight colour and shape cues, and their histogram is one vote for the object's memory.

Arrays in, arrays out; nothing here touches the simulator.
"""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.config import Config, param
from bodyschema.perception.body_filter import BodySegmenter, components
from bodyschema.perception.motion import MotionConfig, segment_motion
from bodyschema.perception.objects import CueChannels, CueConfig, cue_channels

__all__ = ["SalienceConfig", "salient_blob", "PokedObject"]

Blob = tuple[np.ndarray, tuple[int, int]]


class SalienceConfig(Config):
    """How a poked blob is found and followed (the paper is silent).

    Pixel sizes are in the pixels of the frames given; the action-mirroring experiment states them
    for a 320-pixel-wide image and scales them to its camera.
    """

    min_area: int = param(
        30,
        unit="px",
        doc="smallest coloured blob that counts as an object; at most a 640x480 image",
        ge=1,
        le=307200,
    )
    max_jump: float = param(
        25.0,
        unit="px",
        doc="a blob farther than this from the followed one in the next frame is another blob; at most "
        "800 px (a 640x480 image's diagonal)",
        gt=0,
        le=800.0,
    )
    min_move: float = param(
        1.0,
        unit="px",
        doc="blob displacement per frame that counts as moving; at most 100 px (a pushed object moves a few)",
        gt=0,
        le=100.0,
    )
    min_points: int = param(
        8,
        doc="fewest moving points inside the blob for a cue histogram to be voted; at most 20000 (the "
        "most points motion sampling gives)",
        ge=1,
        le=20000,
    )


def salient_blob(
    channels: CueChannels, body: np.ndarray, min_area: int, near: np.ndarray | None = None
) -> Blob | None:
    """The coloured blob outside the own body nearest to the view's centre (or to ``near``).

    Args:
        channels: The frame's cue channels.
        body: The own body (H, W) bool (those pixels are not candidates).
        min_area: Smallest blob [px].
        near: Optional reference point (x, y) [px]; the image centre by default.

    Returns:
        ``(centre (x, y) [px], (width, height) [px] of its box plus a 3-pixel margin)``, or None.
    """
    h, w = channels.shape
    mask = (channels.colour != 0) & ~np.asarray(body, bool)
    ref = np.array([w / 2.0, h / 2.0]) if near is None else np.asarray(near, float)
    best = None
    for comp in components(mask):
        if len(comp) < min_area:
            continue
        c = comp.mean(axis=0)
        gap = float(np.linalg.norm(ref - c))
        if best is None or gap < best[0]:
            x0, y0 = comp.min(axis=0)
            x1, y1 = comp.max(axis=0)
            best = (gap, c, (int(x1 - x0) + 3, int(y1 - y0) + 3))
    return None if best is None else (best[1], best[2])


class PokedObject:
    """Follows a pushed blob and votes the cue histograms of its moving points.

    Args:
        centre: Where the blob was before the push (x, y) [px].
        frame: The frame it was found in, RGB (H, W, 3).
        appearance: The own body's appearance (its pixels are neither blob nor object motion).
        cues: Cue parameters.
        motion: Motion-perception parameters.
        params: How the blob is followed.
        rng: Generator for the motion sampling.
    """

    def __init__(
        self,
        centre: np.ndarray,
        frame: np.ndarray,
        appearance: BodySegmenter,
        cues: CueConfig,
        motion: MotionConfig,
        params: SalienceConfig,
        rng: np.random.Generator,
    ) -> None:
        self.centre = np.asarray(centre, float)
        self._prev = np.asarray(frame)
        self.appearance, self.cues, self.motion, self.params, self.rng = appearance, cues, motion, params, rng

    def add(self, frame: np.ndarray) -> np.ndarray | None:
        """Follow the blob into ``frame``; the cue histogram (8,) of its moving points if it moved."""
        p = self.params
        ch = cue_channels(frame, self.cues)
        body = self.appearance.segment(frame)
        now = salient_blob(ch, body, p.min_area, near=self.centre)
        prev, self._prev = self._prev, np.asarray(frame)
        if now is None or float(np.linalg.norm(now[0] - self.centre)) > p.max_jump:
            return None
        moved = float(np.linalg.norm(now[0] - self.centre)) > p.min_move
        self.centre = now[0]
        if not moved:
            return None
        body_mask = cv2.dilate(body.astype(np.uint8), np.ones((3, 3), np.uint8))
        seg = segment_motion(frame, prev, self.rng, self.motion, mask=body_mask == 0)
        if seg.count == 0:
            return None
        w, h = now[1]
        inside = (np.abs(seg.points[:, 0] - now[0][0]) <= w) & (np.abs(seg.points[:, 1] - now[0][1]) <= h)
        if inside.sum() < p.min_points:
            return None
        return ch.cues_at(seg.points[inside])
