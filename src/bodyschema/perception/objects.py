"""Objects: colour and shape cues, the cue histogram, a memory, and identification (section III-D).

An object is sensed by its motion.  Points sampled from a moving object are characterised by the
most similar of four colour cues ``c_1..c_4`` (points in the UV plane of YUV colour space) and by
the most similar of four edge directions ``e_1..e_4`` (0, 45, 90, 135 degrees).  The histogram of
the eight cues ``(c_1..c_4, e_1..e_4)`` represents the object; histograms are voted over a short
time and the principal cluster in this feature space is stored in the memory.

Identification (Fig. 5, 10) decomposes a frame into the eight cue channels and searches it by
recursive binary search: the current region is split into two overlapping halves along its longer
side, each half is scored by *channel-based matching* (the matching scores of the channels,
integrated with weights that favour the channels in which the object stands out from the scene),
and the search descends into the better half until the region has the object's size; the object
is then located at the centroid of its distinctive channels inside the final region.  A final score
below a threshold means "not found" (e.g. an object outside the view).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Annotated, Literal

import cv2
import numpy as np
from pydantic import Field

from bodyschema.config import Config, param
from bodyschema.errors import InputError, UnknownNameError

__all__ = [
    "CueConfig",
    "CueChannels",
    "cue_channels",
    "ObjectTemplate",
    "ObjectMemory",
    "Detection",
    "principal_cluster",
    "N_CUES",
]

N_CUES = 8

# Four UV prototypes: grey, and saturated red, green and blue (the chroma of strongly coloured
# things; pale colours such as skin stay nearer grey).
_Chroma = Annotated[float, Field(ge=-0.5, le=0.5)]  # U or V of OpenCV's YUV, scaled to [-0.5, 0.5]
_DEFAULT_UV = ((0.0, 0.0), (-0.10, 0.42), (-0.12, -0.30), (0.26, -0.12))


class CueConfig(Config):
    """Parameters of the cues and of the search (the paper names the cues, not their values).

    ``refine`` is in the pixels of the frames given (the action-mirroring experiment states it for
    a 320-pixel-wide image and scales it).
    """

    uv_prototypes: tuple[Annotated[tuple[_Chroma, _Chroma], Field(max_length=2)], ...] = param(
        _DEFAULT_UV,
        doc="the four colour cues c_1..c_4, points (U, V) in YUV space (R, G, B in [0, 1]): grey, "
        "and saturated red, green and blue; exactly four (the paper's c_1..c_4), each chroma in "
        "[-0.5, 0.5] (the range of U and V)",
        min_length=4,
        max_length=4,
    )
    edge_threshold: float = param(
        60.0,
        doc="Sobel gradient magnitude that makes a pixel an edge [grey levels / px]; at most 1443, "
        "the largest magnitude a 3x3 Sobel gives on 0-255 grey levels",
        gt=0,
        le=1443.0,
    )
    overlap: float = param(
        0.62,
        doc="each half of a split keeps this fraction of the parent's length (> 0.5 overlaps)",
        gt=0.5,
        lt=1,
    )
    stop_factor: float = param(
        1.6,
        doc="the search stops when the region is this many times the object's size; at most 20 (an "
        "object then fills a twentieth of the region, where the matching can no longer tell it)",
        gt=1,
        le=20.0,
    )
    min_score: float = param(
        0.35, doc="channel-matching score below which an object is not found", gt=0, lt=1
    )
    refine: int = param(
        3, unit="px", doc="shift of the final region in the last local search; at most 40 px", ge=1, le=40
    )
    surround: float = param(
        1.0,
        doc="a found region that, grown by the object's size on every side, holds more than 1 + "
        "this times the pixels of the object's most distinctive colour that the object itself has "
        "(surround_reference) is part of something larger "
        "of that colour, not the object (the robot knows the object's size from poking it): a glove "
        "of the ball's colour; the connected regions of that colour reaching into it are left out "
        "and the search runs again (at most twice; a third such match: not found); "
        "0 turns the test off. 1: twice the object's own. Cause (development seeds 1 and 2, the "
        "red glove): the binary search's halves, both full of red, went to the gloved hands resting "
        "at the top of the view, in every frame of the block; the ball's track stayed on a glove "
        "and the robot reached for it; at most 10",
        ge=0.0,
        le=10.0,
    )
    surround_reference: Literal["seen", "template"] = param(
        "seen",
        doc="what the surround test counts as the object's own pixels of its colour: 'seen', those "
        "inside a window of the object's size centred on that colour's centroid in the found region "
        "(an object alone lies within its window; so nothing learned enters the count); 'template', "
        "the memorised window's share of the colour times the window's area (the first rule). Cause: "
        "a ball memorised from a poke whose voted cues were 19 % red (the table's colour uncovered "
        "as it moved, 81 %) counted 18.5 px of its own against the 48-57 px it shows, so the ball "
        "itself was left out as part of something larger in every identification scene and the "
        "person's demonstrations on it failed (seed 104, traced after its held-out measurement)",
    )


@dataclass
class CueChannels:
    """A frame decomposed into the eight cue channels.

    Attributes:
        colour: Index of the nearest colour cue per pixel (H, W) int.
        edge: Edge direction per pixel (H, W) int, -1 where there is no edge.
        integral: Integral images of the eight binary channels (8, H + 1, W + 1).
        density: Fraction of the frame's pixels in each channel (8,).
    """

    colour: np.ndarray
    edge: np.ndarray
    integral: np.ndarray
    density: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.colour.shape  # type: ignore[return-value]

    def counts(self, x0: int, y0: int, x1: int, y1: int) -> np.ndarray:
        """Pixels of each channel in the box [x0, x1) x [y0, y1), shape (8,)."""
        h, w = self.shape
        x0, x1 = max(0, min(w, x0)), max(0, min(w, x1))
        y0, y1 = max(0, min(h, y0)), max(0, min(h, y1))
        s = self.integral
        return s[:, y1, x1] - s[:, y0, x1] - s[:, y1, x0] + s[:, y0, x0]

    def cues_at(self, points: np.ndarray) -> np.ndarray:
        """Cue histogram of a set of points (N, 2) [px] as fractions, shape (8,)."""
        p = np.asarray(points, int).reshape(-1, 2)
        h, w = self.shape
        p = p[(p[:, 0] >= 0) & (p[:, 0] < w) & (p[:, 1] >= 0) & (p[:, 1] < h)]
        out = np.zeros(N_CUES)
        if len(p) == 0:
            return out
        c = self.colour[p[:, 1], p[:, 0]]
        e = self.edge[p[:, 1], p[:, 0]]
        out[:4] = np.bincount(c, minlength=4)[:4]
        out[4:] = np.bincount(e[e >= 0], minlength=4)[:4]
        return out / len(p)


@functools.lru_cache(maxsize=8)
def _nearest_lut(proto: tuple[tuple[float, float], ...]) -> np.ndarray:
    """Nearest colour cue for every (U, V) cell of 4x4 grey levels: a (64, 64) table."""
    centres = (np.arange(64) * 4 + 1.5 - 128.0) / 255.0
    u, v = np.meshgrid(centres, centres, indexing="ij")
    pr = np.asarray(proto)
    d = (u[..., None] - pr[:, 0]) ** 2 + (v[..., None] - pr[:, 1]) ** 2
    return np.argmin(d, axis=2).astype(np.int64)


def cue_channels(frame: np.ndarray, params: CueConfig | None = None) -> CueChannels:
    """Decompose an RGB frame (H, W, 3) uint8 into the eight cue channels."""
    p = params or CueConfig()
    f = np.asarray(frame)
    if f.ndim != 3 or f.shape[2] != 3:
        raise InputError(f"frame of shape {f.shape}: expected (H, W, 3) RGB")
    proto = np.asarray(p.uv_prototypes, np.float32)
    if proto.shape != (4, 2):
        raise InputError(f"uv_prototypes of shape {proto.shape}: expected four (U, V) points")
    # U, V offset by 128, scaled by 255
    yuv = np.asarray(cv2.cvtColor(f.astype(np.uint8), cv2.COLOR_RGB2YUV), np.uint8)
    colour = _nearest_lut(tuple(map(tuple, proto.tolist())))[yuv[..., 1] >> 2, yuv[..., 2] >> 2]
    grey = cv2.cvtColor(f.astype(np.uint8), cv2.COLOR_RGB2GRAY).astype(np.float32)
    gx = cv2.Sobel(grey, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(grey, cv2.CV_32F, 0, 1, ksize=3)
    mag, ang = cv2.cartToPolar(gx, gy, angleInDegrees=True)
    edge = (((ang + 22.5) // 45.0).astype(np.int64)) % 4  # 0, 45, 90, 135 degrees (mod 180)
    edge[mag < p.edge_threshold] = -1
    integral = _integrals(colour, edge)
    density = integral[:, -1, -1] / float(colour.size)
    return CueChannels(colour=colour, edge=edge, integral=integral, density=density)


def _integrals(colour: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """Integral images of the four colour and four edge channels, shape (8, H + 1, W + 1)."""
    integral = np.empty((N_CUES, colour.shape[0] + 1, colour.shape[1] + 1), np.int32)
    for k in range(4):
        integral[k] = cv2.integral((colour == k).astype(np.uint8))
        integral[4 + k] = cv2.integral((edge == k).astype(np.uint8))
    return integral


def _without(
    ch: CueChannels, t: ObjectTemplate, box: tuple[int, int, int, int], weights: np.ndarray
) -> CueChannels:
    """The channels without the connected regions of the object's most distinctive colour that
    reach into ``box`` (x0, y0, x1, y1) [px] (grown by the object's size): their pixels, and the
    edges within a pixel of them, in no channel."""
    h, w = ch.shape
    ck = int(np.argmax(weights[:4]))
    tw, th = t.size
    x0, y0 = max(0, box[0] - tw), max(0, box[1] - th)
    x1, y1 = min(w, box[2] + tw), min(h, box[3] + th)
    _, lab = cv2.connectedComponents((ch.colour == ck).astype(np.uint8), connectivity=8)
    ids = np.unique(lab[y0:y1, x0:x1])
    drop = np.isin(lab, ids[ids > 0])
    colour, edge = ch.colour.copy(), ch.edge.copy()
    colour[drop] = -1
    edge[cv2.dilate(drop.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0] = -1
    return CueChannels(colour=colour, edge=edge, integral=_integrals(colour, edge), density=ch.density)


def principal_cluster(hists: np.ndarray, rng: np.random.Generator, k: int = 2, iters: int = 20) -> np.ndarray:
    """Mean of the largest cluster of cue histograms (k-means in the 8-D feature space).

    Args:
        hists: Voted histograms (N, 8).
        rng: Generator for the initial centres.
        k: Number of clusters.
        iters: k-means iterations.

    Returns:
        The principal cluster's mean histogram (8,).
    """
    h = np.asarray(hists, float).reshape(-1, N_CUES)
    if len(h) == 0:
        raise InputError("no cue histograms were voted: the object never moved in view")
    if len(h) <= k:
        return h.mean(axis=0)
    centres = h[rng.choice(len(h), size=k, replace=False)].copy()
    lab = np.zeros(len(h), int)
    for _ in range(iters):
        lab = np.argmin(((h[:, None, :] - centres[None]) ** 2).sum(axis=2), axis=1)
        for c in range(k):
            if np.any(lab == c):
                centres[c] = h[lab == c].mean(axis=0)
    big = int(np.argmax(np.bincount(lab, minlength=k)))
    return centres[big]


@dataclass
class ObjectTemplate:
    """A memorised object.

    Attributes:
        name: The object's name.
        hist: Cue densities inside the object's window (8,).
        size: Window width and height [px].
    """

    name: str
    hist: np.ndarray
    size: tuple[int, int]

    @property
    def area(self) -> float:
        return float(self.size[0] * self.size[1])


@dataclass
class Detection:
    """Where a memorised object was found.

    Attributes:
        name: Object name.
        position: Centroid (x, y) [px].
        box: Final search region (x0, y0, x1, y1) [px].
        score: Channel-matching score in [0, 1].
        steps: Binary-search steps taken.
    """

    name: str
    position: np.ndarray
    box: tuple[int, int, int, int]
    score: float
    steps: int


@dataclass
class ObjectMemory:
    """The memory of objects, and their identification in frames.

    Args:
        params: Cue and search parameters.
    """

    params: CueConfig = field(default_factory=CueConfig)
    templates: dict[str, ObjectTemplate] = field(default_factory=dict)

    def memorise(
        self, name: str, hists: np.ndarray, size: tuple[int, int], rng: np.random.Generator
    ) -> ObjectTemplate:
        """Store the principal cluster of voted histograms (N, 8) as object ``name``."""
        t = ObjectTemplate(name, principal_cluster(hists, rng), (max(4, int(size[0])), max(4, int(size[1]))))
        self.templates[name] = t
        return t

    def _weights(self, t: ObjectTemplate, ch: CueChannels) -> np.ndarray:
        w = t.hist / (ch.density + 1e-3)
        return w * t.hist

    def score(self, ch: CueChannels, name: str, box: tuple[int, int, int, int]) -> float:
        """Channel-based matching score of object ``name`` in region ``box``, in [0, 1]."""
        t = self.template(name)
        need = t.hist * t.area
        got = ch.counts(*box)
        w = self._weights(t, ch)
        return float(np.sum(w * np.minimum(got, need)) / max(np.sum(w * need), 1e-12))

    def template(self, name: str) -> ObjectTemplate:
        if name not in self.templates:
            raise UnknownNameError(f"unknown object {name!r}; memorised: {sorted(self.templates)}")
        return self.templates[name]

    def locate(
        self,
        frame_or_channels: np.ndarray | CueChannels,
        name: str,
        region: tuple[int, int, int, int] | None = None,
    ) -> Detection | None:
        """Find object ``name`` by recursive binary search with channel-based matching.

        Args:
            frame_or_channels: An RGB frame (H, W, 3) or its :class:`CueChannels`.
            name: A memorised object.
            region: Optional start region (x0, y0, x1, y1) [px]; the whole frame by default.

        A found region that is part of something larger of the object's colour (``surround``)
        is left out and the search runs again, at most twice.

        Returns:
            The detection, or None when the best final score is below ``min_score``.
        """
        ch = (
            frame_or_channels
            if isinstance(frame_or_channels, CueChannels)
            else cue_channels(frame_or_channels, self.params)
        )
        t = self.template(name)
        for _ in range(3):
            found = self._search(ch, name, region)
            if found is None:
                return None
            best, best_box, steps = found
            pos = self._centroid(ch, t, best_box)
            if not self._larger(ch, t, best_box, pos):
                break
            ch = _without(ch, t, best_box, self._weights(t, ch))  # part of something larger
        else:
            return None
        return Detection(name, pos, best_box, best, steps)

    def _larger(
        self, ch: CueChannels, t: ObjectTemplate, box: tuple[int, int, int, int], centre: np.ndarray
    ) -> bool:
        """The region round ``box`` (grown by the object's size on every side) when it holds more
        pixels of the object's distinctive colour than ``1 + surround`` times the object itself has
        (``surround_reference``: those in a window of the object's size centred on ``centre``, the
        colour's centroid in ``box``, or the memorised window's share of the colour times its area)."""
        k = self.params.surround
        if k <= 0:
            return False
        ck = int(np.argmax(self._weights(t, ch)[:4]))
        tw, th = t.size
        x0, y0, x1, y1 = box
        grown = (x0 - tw, y0 - th, x1 + tw, y1 + th)
        if self.params.surround_reference == "template":
            own = float(t.hist[ck]) * t.area
        else:  # the colour inside a window of the object's size centred on it
            cx, cy = centre
            wx0, wy0 = int(round(cx - tw / 2.0)), int(round(cy - th / 2.0))
            own = float(ch.counts(wx0, wy0, wx0 + tw, wy0 + th)[ck])
        return float(ch.counts(*grown)[ck]) > (1.0 + k) * max(own, 1.0)

    def _search(
        self, ch: CueChannels, name: str, region: tuple[int, int, int, int] | None
    ) -> tuple[float, tuple[int, int, int, int], int] | None:
        """The binary search and its final local refinement: (score, box, steps), or None when
        the best final score is below ``min_score``."""
        t = self.template(name)
        p = self.params
        h, w = ch.shape
        x0, y0, x1, y1 = region if region is not None else (0, 0, w, h)
        tw, th = t.size
        steps = 0
        while (x1 - x0) > p.stop_factor * tw or (y1 - y0) > p.stop_factor * th:
            if (x1 - x0) / tw >= (y1 - y0) / th:
                span = max(int(round((x1 - x0) * p.overlap)), int(p.stop_factor * tw))
                a, b = (x0, y0, x0 + span, y1), (x1 - span, y0, x1, y1)
            else:
                span = max(int(round((y1 - y0) * p.overlap)), int(p.stop_factor * th))
                a, b = (x0, y0, x1, y0 + span), (x0, y1 - span, x1, y1)
            x0, y0, x1, y1 = a if self.score(ch, name, a) >= self.score(ch, name, b) else b
            steps += 1
            if steps > 64:
                break
        best, best_box = -1.0, (x0, y0, x1, y1)
        r = p.refine
        for dy in range(-2 * r, 2 * r + 1, r):
            for dx in range(-2 * r, 2 * r + 1, r):
                bx = (x0 + dx, y0 + dy, x1 + dx, y1 + dy)
                s = self.score(ch, name, bx)
                if s > best:
                    best, best_box = s, bx
        if best < p.min_score:
            return None
        return best, best_box, steps

    def _centroid(self, ch: CueChannels, t: ObjectTemplate, box: tuple[int, int, int, int]) -> np.ndarray:
        h, w = ch.shape
        x0, y0, x1, y1 = max(0, box[0]), max(0, box[1]), min(w, box[2]), min(h, box[3])
        wts = self._weights(t, ch)
        ck = int(np.argmax(wts[:4]))  # the object's most distinctive colour channel
        sub = ch.colour[y0:y1, x0:x1] == ck
        ys, xs = np.nonzero(sub)
        if len(xs) == 0:
            return np.array([(x0 + x1) / 2.0, (y0 + y1) / 2.0])
        return np.array([xs.mean() + x0, ys.mean() + y0])

    def identify(
        self, frame_or_channels: np.ndarray | CueChannels, point: np.ndarray, radius: float = 12.0
    ) -> str | None:
        """Which memorised object is at ``point`` (x, y) [px] (best score in a window), or None."""
        ch = (
            frame_or_channels
            if isinstance(frame_or_channels, CueChannels)
            else cue_channels(frame_or_channels, self.params)
        )
        x, y = (int(round(v)) for v in point)
        best, arg = self.params.min_score, None
        for name, t in self.templates.items():
            tw, th = t.size
            box = (x - tw // 2, y - th // 2, x + tw - tw // 2, y + th - th // 2)
            s = self.score(ch, name, box)
            if s > best:
                best, arg = s, name
        return arg
