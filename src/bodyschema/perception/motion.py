"""Motion perception from camera frames: flicker image, disk merging, accumulated motion image.

The paper's section III-B, step by step:

1. flicker image, eq. (1): ``I_f(x, y, t) = |I_m(x, y, t) - I_m(x, y, t - tau)|`` on the monochrome
   frames;
2. a set of points is sampled at random from the bright flicker pixels, and each gets a small disk
   ``D_i`` (centre, radius ``r_0``), eq. (2);
3. disks that intersect, eq. (3) ``|c_i - c_j| < r_i + r_j``, are merged into one disk whose members
   are all their points; its centre is the members' mean and its radius their distance deviation
   (root-mean-square distance from the centre, plus ``r_0``); merging repeats while a new disk
   appears.  The final centres ``S_c`` segment the moving objects (about one per mover);
4. the flicker pixels are assigned to their nearest centre, random points are interpolated inside
   each segment's outline, and the accumulated motion image is eq. (4)-(5) (kept in [0, 255] like an image):
   ``I_v(t) = gamma I_v(t - dt) + alpha sum_i K(x, y, x_i, y_i)`` with a Gaussian kernel ``K`` of
   width ``sigma``.

Everything works on arrays (no simulator), so it runs as well on synthetic frames or a robot's log.
Image coordinates are pixels, ``x`` to the right and ``y`` down.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from pydantic import model_validator
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from bodyschema.config import Config, param
from bodyschema.errors import InputError

__all__ = [
    "MotionConfig",
    "MotionSegments",
    "flicker_image",
    "to_gray",
    "merge_disks",
    "segment_motion",
    "MotionImage",
]


class MotionConfig(Config):
    """Parameters of motion perception (the paper gives the equations, not the values).

    Pixel sizes (``r0``, ``sigma``, ``fill_points``) are in the pixels of the frames the
    functions are given; the action-mirroring experiment states them for a 320-pixel-wide image
    and scales them to its camera.
    """

    flicker_threshold: float = param(
        18.0, doc="grey-level difference of a bright flicker pixel, eq. (1) [0-255]", gt=0, lt=255
    )
    n_samples: int = param(
        200,
        doc="points sampled from the bright flicker pixels per frame; at most 20000 (the disks' "
        "pairwise merging grows with the square of the count)",
        ge=10,
        le=20000,
    )
    r0: float = param(
        4.0,
        unit="px",
        symbol="r_i",
        doc="initial disk radius of a sampled point, eq. (2); at most 320 px (an image width)",
        gt=0,
        le=320.0,
    )
    min_members: int = param(
        4, doc="disks with fewer member points are dropped as noise; at most n_samples", ge=1, le=20000
    )
    gamma: float = param(
        0.5, symbol="gamma", doc="decay of the accumulated motion image per frame, eq. (4)", gt=0, lt=1
    )
    alpha: float = param(
        30.0,
        symbol="alpha",
        doc="gain of each point's kernel, eq. (4); at most 255 (one point then fills the grey range)",
        gt=0,
        le=255.0,
    )
    sigma: float = param(
        2.5,
        unit="px",
        symbol="sigma",
        doc="width of the Gaussian kernel K, eq. (5); at most 100 px (a third of an image width)",
        gt=0,
        le=100.0,
    )
    fill_points: int = param(
        300,
        doc="random points interpolated inside each moving segment per frame; at most 20000 (as n_samples)",
        ge=1,
        le=20000,
    )

    @model_validator(mode="after")
    def _members_of_samples(self) -> MotionConfig:
        if self.min_members > self.n_samples:
            raise ValueError(
                f"min_members={self.min_members} exceeds n_samples={self.n_samples}: no disk could survive"
            )
        return self


def to_gray(frame: np.ndarray) -> np.ndarray:
    """Monochrome image ``I_m`` (H, W) float32 in [0, 255] from an RGB (H, W, 3) uint8 frame."""
    f = np.asarray(frame)
    if f.ndim == 2:
        return f.astype(np.float32)
    if f.ndim != 3 or f.shape[2] != 3:
        raise InputError(f"frame of shape {f.shape}: expected (H, W, 3) RGB or (H, W) grey")
    return cv2.cvtColor(f.astype(np.uint8), cv2.COLOR_RGB2GRAY).astype(np.float32)


def flicker_image(frame: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Eq. (1): absolute difference of two monochrome frames, (H, W) float32."""
    a, b = to_gray(frame), to_gray(previous)
    if a.shape != b.shape:
        raise InputError(f"frames of shapes {a.shape} and {b.shape}: expected the same size")
    return np.abs(a - b)


def merge_disks(
    points: np.ndarray, r0: float, max_rounds: int = 50
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Iteratively merge intersecting disks, eqs. (2)-(3).

    Args:
        points: Sampled points (N, 2) [px].
        r0: Initial radius of each point's disk [px].
        max_rounds: Safety bound on the number of merge rounds.

    Returns:
        ``(centres (K, 2), radii (K,), labels (N,))`` with ``labels[i]`` the final disk of point i.
    """
    pts = np.asarray(points, float).reshape(-1, 2)
    n = len(pts)
    if n == 0:
        return np.zeros((0, 2)), np.zeros(0), np.zeros(0, dtype=int)
    labels = np.arange(n)
    centres = pts.copy()
    radii = np.full(n, float(r0))
    for _ in range(max_rounds):
        d = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
        touch = d < np.abs(radii[:, None] + radii[None, :])
        np.fill_diagonal(touch, False)
        if not touch.any():
            break
        # connected components of the intersection graph: each becomes one disk
        m, comp = connected_components(csr_matrix(touch), directed=False)
        labels = comp[labels]
        counts = np.bincount(labels, minlength=m).astype(float)
        centres = (
            np.stack([np.bincount(labels, pts[:, 0], m), np.bincount(labels, pts[:, 1], m)], 1)
            / counts[:, None]
        )
        sq = np.sum((pts - centres[labels]) ** 2, axis=1)
        radii = np.sqrt(np.bincount(labels, sq, m) / counts) + r0
    return centres, radii, labels


@dataclass
class MotionSegments:
    """One frame's motion segmentation.

    Attributes:
        flicker: The flicker image (H, W).
        centres: Disk centres ``S_c`` (K, 2) [px], one per moving object.
        radii: Their radii (K,) [px].
        points: Bright flicker pixels (M, 2) [px], each assigned to its nearest centre.
        labels: Segment of each of ``points`` (M,).
    """

    flicker: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    points: np.ndarray
    labels: np.ndarray

    @property
    def count(self) -> int:
        """``N_c``, the number of moving segments."""
        return int(len(self.centres))


def segment_motion(
    frame: np.ndarray,
    previous: np.ndarray,
    rng: np.random.Generator,
    params: MotionConfig | None = None,
    mask: np.ndarray | None = None,
) -> MotionSegments:
    """Segment the moving objects between two frames.

    Args:
        frame: Current frame (H, W, 3) uint8 or (H, W).
        previous: Frame ``tau`` earlier, same shape.
        rng: Random generator for the point sampling.
        params: Motion parameters.
        mask: Optional (H, W) bool; only flicker pixels where it is True are used.

    Returns:
        The segmentation; no motion gives zero segments.
    """
    p = params or MotionConfig()
    fl = flicker_image(frame, previous)
    bright = fl > p.flicker_threshold
    if mask is not None:
        bright &= np.asarray(mask, bool)
    ys, xs = np.nonzero(bright)
    allpts = np.stack([xs, ys], axis=1).astype(float)
    if len(allpts) < p.min_members:
        return MotionSegments(fl, np.zeros((0, 2)), np.zeros(0), allpts, np.zeros(len(allpts), dtype=int))
    take = rng.choice(len(allpts), size=min(p.n_samples, len(allpts)), replace=False)
    centres, radii, labels = merge_disks(allpts[take], p.r0)
    counts = np.bincount(labels, minlength=len(centres))
    keep = counts >= p.min_members
    centres, radii = centres[keep], radii[keep]
    if len(centres) == 0:
        return MotionSegments(fl, centres, radii, allpts, np.zeros(len(allpts), dtype=int))
    d = np.linalg.norm(allpts[:, None, :] - centres[None, :, :], axis=2)
    lab = np.argmin(d, axis=1)
    return MotionSegments(fl, centres, radii, allpts, lab)


@dataclass
class MotionImage:
    """The accumulated motion image ``I_v``, eq. (4)-(5).

    Args:
        shape: Image (H, W).
        params: Motion parameters (``gamma``, ``alpha``, ``sigma``, ``fill_points``).
    """

    shape: tuple[int, int]
    params: MotionConfig = field(default_factory=MotionConfig)

    def __post_init__(self) -> None:
        self.image = np.zeros(self.shape, dtype=np.float32)

    def update(self, seg: MotionSegments, rng: np.random.Generator) -> np.ndarray:
        """Decay ``I_v`` and add the kernels of points covering this frame's motion areas.

        The points are the flicker pixels plus random points inside each segment's outline
        (its convex hull), so a moving object's whole area lights up, not only its edges.

        Returns:
            ``I_v`` (H, W) float32 (a view kept by this object).
        """
        p = self.params
        h, w = self.shape
        acc = np.zeros(self.shape, dtype=np.float32)
        pts = [seg.points]
        for c in range(seg.count):
            mem = seg.points[seg.labels == c]
            if len(mem) < 3:
                continue
            hull = cv2.convexHull(mem.astype(np.int32))
            area = np.zeros(self.shape, np.uint8)
            cv2.fillConvexPoly(area, hull, 1)
            ys, xs = np.nonzero(area)
            take = rng.choice(len(xs), size=min(p.fill_points, len(xs)), replace=False)
            pts.append(np.stack([xs[take], ys[take]], axis=1).astype(float))
        allp = np.concatenate(pts) if pts else np.zeros((0, 2))
        if len(allp):
            xi = np.clip(allp[:, 0].astype(int), 0, w - 1)
            yi = np.clip(allp[:, 1].astype(int), 0, h - 1)
            np.add.at(acc, (yi, xi), 1.0)
            # sum_i K(x, y, x_i, y_i): an unnormalised Gaussian (peak 1) around every point
            acc = cv2.GaussianBlur(acc, (0, 0), p.sigma) * (2 * np.pi * p.sigma**2)
        self.image = np.clip(p.gamma * self.image + p.alpha * acc, 0.0, 255.0)
        return self.image

    def reset(self) -> None:
        """Clear the accumulated image."""
        self.image[:] = 0.0
