"""Colour-marker tracking and camera-to-body calibration (OpenCV, no simulator).

The tool-use robot tracks three coloured markers with one overhead camera: on the hand, on the tip
of the stick and on the target (paper section 6: "we simplified this problem by attaching colored
markers"). Each marker is found by an HSV threshold; its position in the image is the centroid
(image moments) of the largest connected blob of its colour, and a marker with no blob of at least
``min_area_px`` pixels is reported as not visible (NaN).

The colours are the body's (the paint is on the robot and the scene): a body states them as RGB
triples and :func:`marker_specs` turns them into HSV bands, so this module knows no particular
robot.

Image positions become body-frame positions (metres on the table plane, x parallel to the torso, y
forward) through a planar homography computed ONCE from calibration images (paper section 4.1: "we
pre-calculate the transformation from camera-centered coordinates to body-centered coordinates ...
using a set of perspective images collected with the camera before performing the actual
experiments"): a calibration marker is shown at a grid of known positions on the marker plane and
:func:`calibrate` fits ``cv2.findHomography`` from its pixel centroids to those positions.

Everything here takes arrays, so it runs unchanged on a real camera's frames.

Example:
    >>> import numpy as np
    >>> frame = np.zeros((240, 320, 3), np.uint8)
    >>> frame[100:110, 50:60] = (255, 0, 0)          # a red 10x10 blob
    >>> find_marker(frame, marker_spec("hand", (1.0, 0.0, 0.0))).round(1).tolist()
    [54.5, 104.5]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from bodyschema.errors import InputError, SensorError
from bodyschema.perception.lens_calibration import LensCalibration, undistort_pixels

__all__ = [
    "MarkerSpec",
    "marker_spec",
    "marker_specs",
    "find_marker",
    "find_marker_blob",
    "find_marker_axis",
    "Calibration",
    "calibrate",
    "MarkerTracker",
]

RGB = tuple[float, float, float]
"""A rendered colour, RGB in [0, 1]."""


@dataclass(frozen=True)
class MarkerSpec:
    """HSV bands (OpenCV scale: H in [0, 180), S and V in [0, 255]) of one marker colour.

    Attributes:
        name: Marker name.
        bands: One or more ``((h_lo, s_lo, v_lo), (h_hi, s_hi, v_hi))`` inclusive bands; red needs
            two because its hue wraps around 0.
        min_area_px: Smallest blob (pixels) accepted as the marker.
    """

    name: str
    bands: tuple[tuple[tuple[int, int, int], tuple[int, int, int]], ...]
    min_area_px: int = 4


def marker_spec(name: str, rgb: RGB, half_width: int = 12) -> MarkerSpec:
    """The HSV bands that find a saturated marker of colour ``rgb`` on a grey scene.

    Args:
        name: Marker name.
        rgb: The marker's rendered colour, RGB in [0, 1] (an emissive material renders exactly it).
        half_width: Hue tolerance on each side, OpenCV hue units (2 deg each).

    Returns:
        The spec: hue within ``half_width`` of the colour's, saturation >= 120 and value >= 90 (the
        grey table, arm and stick have saturation well below 120).
    """
    px = np.array([[[round(255 * c) for c in rgb]]], dtype=np.uint8)
    h = int(cv2.cvtColor(px, cv2.COLOR_RGB2HSV)[0, 0, 0])
    lo, hi = h - half_width, h + half_width
    s_lo, v_lo = 120, 90  # grey table, arm and stick have saturation well below 120
    bands: list[tuple[tuple[int, int, int], tuple[int, int, int]]] = []
    if lo < 0:  # hue wraps around 0 (red)
        bands.append(((lo + 180, s_lo, v_lo), (179, 255, 255)))
        lo = 0
    if hi > 179:
        bands.append(((0, s_lo, v_lo), (hi - 180, 255, 255)))
        hi = 179
    bands.append(((lo, s_lo, v_lo), (hi, 255, 255)))
    return MarkerSpec(name=name, bands=tuple(bands))


def marker_specs(colours: Mapping[str, RGB]) -> dict[str, MarkerSpec]:
    """One :func:`marker_spec` per named colour, ``{name: spec}`` in the order given."""
    return {n: marker_spec(n, c) for n, c in colours.items()}


def _check_frame(frame: np.ndarray) -> np.ndarray:
    img = np.asarray(frame)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
        raise InputError(
            f"camera frame has shape {img.shape} and dtype {img.dtype}; expected (H, W, 3) uint8 RGB"
        )
    return img


def _mask(hsv: np.ndarray, spec: MarkerSpec) -> np.ndarray:
    mask = cv2.inRange(hsv, np.array(spec.bands[0][0], np.uint8), np.array(spec.bands[0][1], np.uint8))
    for lo, hi in spec.bands[1:]:
        mask = cv2.bitwise_or(mask, cv2.inRange(hsv, np.array(lo, np.uint8), np.array(hi, np.uint8)))
    return mask


def find_marker(frame: np.ndarray, spec: MarkerSpec, *, hsv: np.ndarray | None = None) -> np.ndarray:
    """Pixel centroid of a marker in an RGB frame (:func:`find_marker_blob` without the area)."""
    return find_marker_blob(frame, spec, hsv=hsv)[0]


def find_marker_blob(
    frame: np.ndarray, spec: MarkerSpec, *, hsv: np.ndarray | None = None
) -> tuple[np.ndarray, int]:
    """Pixel centroid and area of a marker in an RGB frame.

    The centroid is the first image moment of the largest 8-connected blob of the marker's colour
    (the blob search runs only inside the bounding box of the colour's pixels, which keeps it cheap
    on small markers).

    Args:
        frame: RGB image, shape (H, W, 3), uint8.
        spec: The marker's colour bands.
        hsv: The frame already converted to HSV (saves a conversion when tracking several markers).

    Returns:
        ``(u, v)`` in pixels (column, row; pixel centres at integers), shape (2,), or ``[nan, nan]``
        when no blob of at least ``spec.min_area_px`` pixels has the marker's colour; and the blob's
        area, px (0 when none).
    """
    blob = _largest_blob(frame, spec, hsv)
    if blob is None:
        return np.full(2, np.nan), 0
    return blob[3], blob[4]


def _largest_blob(
    frame: np.ndarray, spec: MarkerSpec, hsv: np.ndarray | None
) -> tuple[np.ndarray, int, tuple[int, int], np.ndarray, int] | None:
    """The largest 8-connected blob of the marker's colour, searched inside the bounding box of the
    colour's pixels: ``(labels in the box, the blob's label, (x, y) of the box, centroid (u, v) px,
    area px)``, or ``None`` when no blob has ``spec.min_area_px`` pixels."""
    img = _check_frame(frame)
    if hsv is None:
        hsv = cv2.cvtColor(img, cv2.COLOR_RGB2HSV)
    mask = _mask(hsv, spec)
    pts = cv2.findNonZero(mask)
    if pts is None or len(pts) < spec.min_area_px:
        return None
    x, y, w, h = cv2.boundingRect(pts)
    roi = mask[y : y + h, x : x + w]
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(roi, connectivity=8)
    if n <= 1:
        return None
    best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    area = int(stats[best, cv2.CC_STAT_AREA])
    if area < spec.min_area_px:
        return None
    return labels, best, (x, y), np.asarray(centroids[best], dtype=float) + (x, y), area


def find_marker_axis(
    frame: np.ndarray, spec: MarkerSpec, *, hsv: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Pixel centroid and half-extent of a marker's blob along its long axis: the seen bar.

    For a bar of length ``L`` and width ``W`` the blob's second central moments are ``L^2 / 12``
    along it and ``W^2 / 12`` across, so ``sqrt(3 (l1 - l2))`` of the two principal moments
    ``l1 >= l2`` is ``sqrt(L^2 - W^2) / 2``: half the bar's length for a long bar (a little short of
    it, never beyond its ends), and zero for a disc, whose centre is then its whole extent.  The
    blob is the largest 8-connected one, as in :func:`find_marker_blob`.

    Args:
        frame: RGB image, shape (H, W, 3), uint8.
        spec: The marker's colour bands.
        hsv: The frame already converted to HSV.

    Returns:
        ``(centroid, half)`` in pixels: the centroid ``(u, v)``, shape (2,), and the vector from it
        to one end of the bar, shape (2,) (the other end is ``centroid - half``); both NaN when the
        marker is not seen.
    """
    blob = _largest_blob(frame, spec, hsv)
    if blob is None:
        return np.full(2, np.nan), np.full(2, np.nan)
    labels, best, (x, y), _, _ = blob
    rows, cols = np.nonzero(labels == best)
    uv = np.c_[cols + x, rows + y].astype(float)
    centre = uv.mean(axis=0)
    vals, vecs = np.linalg.eigh(np.cov(uv, rowvar=False, bias=True))  # ascending
    half = np.sqrt(3.0 * max(0.0, float(vals[1] - vals[0]))) * vecs[:, 1]
    return centre, half


@dataclass
class Calibration:
    """A pixel -> body-frame homography of the marker plane.

    Attributes:
        homography: 3x3 matrix mapping homogeneous pixels ``(u, v, 1)`` to body ``(x, y, 1)``.
        rms_error_m: Root-mean-square residual on the calibration points, m.
        max_error_m: Largest residual on the calibration points, m.
        n_points: Number of calibration points used.
    """

    homography: np.ndarray
    rms_error_m: float = float("nan")
    max_error_m: float = float("nan")
    n_points: int = 0
    extra: dict[str, Any] = field(default_factory=dict)
    lens: LensCalibration | None = None

    def to_body(self, pixels: np.ndarray) -> np.ndarray:
        """Map pixel coordinates to body-frame positions.

        Args:
            pixels: ``(u, v)`` pixels, shape (2,) or (N, 2); NaN rows stay NaN.

        Returns:
            Body-frame ``(x, y)`` in metres, same shape as ``pixels``.
        """
        p = np.asarray(pixels, dtype=float)
        flat = p.reshape(-1, 2)
        if self.lens is not None:  # the homography maps undistorted pixels
            flat = undistort_pixels(flat, self.lens)
        hom = np.c_[flat, np.ones(len(flat))] @ self.homography.T
        out = hom[:, :2] / hom[:, 2:3]
        return out.reshape(p.shape)

    def to_pixels(self, body_xy: np.ndarray) -> np.ndarray:
        """Map body-frame positions (m), shape (2,) or (N, 2), to pixels (inverse homography; with a
        lens calibration, the undistorted pixels)."""
        p = np.asarray(body_xy, dtype=float)
        flat = p.reshape(-1, 2)
        hom = np.c_[flat, np.ones(len(flat))] @ np.linalg.inv(self.homography).T
        return (hom[:, :2] / hom[:, 2:3]).reshape(p.shape)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (for saving with a run)."""
        return {
            "homography": self.homography.tolist(),
            "rms_error_m": self.rms_error_m,
            "max_error_m": self.max_error_m,
            "n_points": self.n_points,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Calibration:
        """Inverse of :meth:`to_dict`."""
        return cls(
            homography=np.asarray(data["homography"], dtype=float).reshape(3, 3),
            rms_error_m=float(data.get("rms_error_m", np.nan)),
            max_error_m=float(data.get("max_error_m", np.nan)),
            n_points=int(data.get("n_points", 0)),
        )


def calibrate(
    frames: Iterable[np.ndarray],
    body_xy: Sequence[Sequence[float]] | np.ndarray,
    spec: MarkerSpec,
    lens: LensCalibration | None = None,
) -> Calibration:
    """Fit the camera-to-body homography from calibration images.

    Args:
        frames: One RGB frame (H, W, 3) uint8 per calibration position, each showing the calibration
            marker.
        body_xy: Known body-frame positions of the calibration marker, shape (N, 2), m.
        spec: Colour of the calibration marker.
        lens: The lens's intrinsics and distortion (:mod:`~bodyschema.perception.lens_calibration`),
            or ``None`` for a pinhole camera: with it the homography is fitted to undistorted
            pixels, and :meth:`Calibration.to_body` undistorts before mapping.

    Returns:
        The calibration with its residuals on the calibration points.

    Raises:
        SensorError: If fewer than 4 calibration markers were seen or the fit is degenerate.
        InputError: If the number of frames and positions differ.
    """
    xy = np.asarray(body_xy, dtype=float).reshape(-1, 2)
    pix = np.array([find_marker(f, spec) for f in frames], dtype=float).reshape(-1, 2)
    if len(pix) != len(xy):
        raise InputError(f"{len(pix)} calibration frames but {len(xy)} positions; give one each")
    seen = np.all(np.isfinite(pix), axis=1)
    if seen.sum() < 4:
        raise SensorError(
            f"calibration marker seen in {int(seen.sum())} of {len(pix)} frames; need >= 4 "
            "(is the calibration grid inside the camera's view?)"
        )
    if lens is not None:
        pix = undistort_pixels(pix, lens)
    hmat, _ = cv2.findHomography(pix[seen], xy[seen], method=0)
    if hmat is None or not np.all(np.isfinite(hmat)):
        raise SensorError("calibration homography is degenerate (calibration points collinear?)")
    cal = Calibration(homography=np.asarray(hmat, dtype=float), n_points=int(seen.sum()))
    res = np.linalg.norm(cal.to_body(pix[seen]) - xy[seen], axis=1)  # pix already undistorted
    cal.lens = lens
    cal.rms_error_m = float(np.sqrt(np.mean(res**2)))
    cal.max_error_m = float(res.max())
    return cal


class MarkerTracker:
    """Finds named markers in frames and maps them to body-frame positions.

    Args:
        calibration: The camera-to-body calibration.
        specs: Colour bands by name (:func:`marker_specs` of the body's colours).
        names: Markers to track (default hand, stick tip and target).
    """

    def __init__(
        self,
        calibration: Calibration,
        specs: Mapping[str, MarkerSpec],
        names: Sequence[str] = ("hand", "stick_tip", "target"),
    ) -> None:
        specs = dict(specs)
        unknown = [n for n in names if n not in specs]
        if unknown:
            raise InputError(f"no colour spec for marker(s) {unknown}; known: {sorted(specs)}")
        self.calibration = calibration
        self.names = tuple(names)
        self.specs = {n: specs[n] for n in self.names}

    def pixels(self, frame: np.ndarray) -> dict[str, np.ndarray]:
        """Pixel centroid of each tracked marker, ``{name: (2,)}``; NaN when not visible."""
        img = _check_frame(frame)
        hsv = cv2.cvtColor(img, cv2.COLOR_RGB2HSV)
        return {n: find_marker(img, s, hsv=hsv) for n, s in self.specs.items()}

    def positions(self, frame: np.ndarray) -> dict[str, np.ndarray]:
        """Body-frame position of each tracked marker, ``{name: (2,)}`` in m; NaN when not visible."""
        return {n: self.calibration.to_body(p) for n, p in self.pixels(frame).items()}

    def observe(self, frame: np.ndarray) -> dict[str, tuple[np.ndarray, int]]:
        """Body-frame position (m, shape (2,), NaN when not visible) and blob area (px) of each marker."""
        img = _check_frame(frame)
        hsv = cv2.cvtColor(img, cv2.COLOR_RGB2HSV)
        out = {}
        for n, s in self.specs.items():
            pix, area = find_marker_blob(img, s, hsv=hsv)
            out[n] = (self.calibration.to_body(pix), area)
        return out

    def positions_array(self, frame: np.ndarray) -> np.ndarray:
        """Positions in ``names`` order, shape (len(names), 2), m; NaN rows for unseen markers."""
        pos = self.positions(frame)
        return np.stack([pos[n] for n in self.names])

    def bar(self, frame: np.ndarray, name: str) -> np.ndarray:
        """The seen bar of marker ``name`` on the table: from its centre to one end, shape (2,), m.

        The ends :func:`find_marker_axis` finds in the image, mapped to the table (undistorted
        first, with a lens calibration); half the vector between them.  Zero for a disc; NaN when
        the marker is not seen.
        """
        c, h = find_marker_axis(_check_frame(frame), self.specs[name])
        if not np.all(np.isfinite(c)):
            return np.full(2, np.nan)
        ends = self.calibration.to_body(np.stack([c + h, c - h]))
        return 0.5 * (ends[0] - ends[1])
