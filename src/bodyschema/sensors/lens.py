"""A camera lens and sensor between MuJoCo's ideal pinhole render and the robot's frames.

MuJoCo renders a perfect pinhole image.  A real table-top robot's CCD camera has a lens with radial
distortion and a noisy sensor; the tool-use paper pre-calibrates the lens before the experiments
(section 4.1).  :class:`Lens` turns a rendered frame into what such a camera reports:

* radial distortion in OpenCV's model, ``x_d = x_u (1 + k1 r_u^2)`` on normalized image coordinates
  (``k1 < 0``: barrel), applied by resampling the rendered frame (``cv2.remap``, bilinear);
* additive Gaussian sensor noise of ``noise_std`` grey levels per channel (rounded to whole grey
  levels), clipped to 0-255.  Drawing 230 k normal numbers a frame costs ~5 ms, so the noise comes
  from a bank of ``NOISE_BANK`` fields drawn once (each ``NOISE_PAD`` px larger than the frame); each
  frame takes one at a random offset: 1024 distinct fields, independent from pixel to pixel.

Cost, measured on the 2-core machine: the remap about 0.3 ms a 320x240 frame, the noise about 1 ms.

The intrinsics of the render are known (square pixels, focal length from the camera's vertical
field of view, principal point at the image centre); the robot does not use them: it recovers them,
with the distortion, by calibration (:mod:`bodyschema.perception.lens_calibration`).
"""

from __future__ import annotations

from typing import Literal

import cv2
import numpy as np

from bodyschema.config import Config, param

__all__ = ["LensConfig", "CameraConfig", "Lens", "pinhole_matrix"]

NOISE_BANK = 4
"""Noise fields drawn once per lens."""
NOISE_PAD = 16
"""Extra rows and columns of each noise field (the random offsets), px."""


class LensConfig(Config):
    """The camera's lens and sensor, and how the robot calibrates them (the paper gives no values)."""

    distortion_k1: float = param(
        -0.2,
        doc="radial distortion k1 (OpenCV's model; negative: barrel; 0: none, the pinhole render). -0.2: "
        "a small camera's barrel (pixels at the image's side edges pulled in by about 5 %; paper silent, it "
        "calibrates its lens). Within "
        "+-0.4: beyond, the corners of the 320x240 view fold over",
        ge=-0.4,
        le=0.4,
    )
    noise_std: float = param(
        2.0,
        unit="grey levels",
        doc="std of the sensor's Gaussian noise per channel (0: none; 2: a CCD in good light, paper silent); "
        "at most 40 of 255",
        ge=0.0,
        le=40.0,
    )
    lens_calibration: Literal["homography", "opencv"] = param(
        "opencv",
        doc="'homography': the table homography alone (enough for a pinhole camera); 'opencv': first "
        "intrinsics and distortion by OpenCV's standard procedure from a rendered checkerboard in "
        "several poses, then the homography on undistorted pixels (needed with distortion_k1 != 0)",
    )


class CameraConfig(LensConfig):
    """The lens and sensor (:class:`LensConfig`) and the shutter: how long each frame integrates.

    A body given a plain :class:`LensConfig` takes its frames in an instant (no motion blur), as before.
    """

    exposure_s: float = param(
        0.03,
        unit="s",
        doc="exposure of each frame, ending when the frame is taken: the scene's motion over it is "
        "integrated (motion blur). 0.03 s: a CCD's indoor auto-exposure near 1/30 s, within the 50 ms "
        "frame interval of the 20 Hz camera (the paper gives no shutter time; Table 1's dt = 0.05 s is the "
        "frame rate); 0: an instantaneous frame. At most 0.2 s (the longest frame interval)",
        ge=0.0,
        le=0.2,
    )
    exposure_max_subframes: int = param(
        8,
        doc="most renders averaged into one exposed frame; the body renders as many as keep consecutive "
        "renders within 2 px of marker motion (one when the arm is still; sensors.exposure), at most this "
        "many; 1-32",
        ge=1,
        le=32,
    )


def pinhole_matrix(width: int, height: int, fovy_deg: float) -> np.ndarray:
    """The intrinsic matrix of a square-pixel pinhole camera with vertical field of view ``fovy_deg``.

    Returns:
        ``K``, shape (3, 3): ``f = (height / 2) / tan(fovy / 2)`` px, principal point at the centre
        (pixel centres at integer coordinates).
    """
    f = (0.5 * height) / np.tan(np.radians(fovy_deg) / 2)
    return np.array([[f, 0.0, 0.5 * width - 0.5], [0.0, f, 0.5 * height - 0.5], [0.0, 0.0, 1.0]])


class Lens:
    """Distortion and noise applied to rendered frames.

    Args:
        width: Image width, px.
        height: Image height, px.
        fovy_deg: The render's vertical field of view, deg.
        config: Distortion and noise.
        rng: Draws the sensor noise (needed when ``noise_std > 0``).
    """

    def __init__(
        self,
        width: int,
        height: int,
        fovy_deg: float,
        config: LensConfig,
        rng: np.random.Generator | None = None,
    ) -> None:
        self.config = config
        self.matrix = pinhole_matrix(width, height, fovy_deg)
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self._maps: tuple[np.ndarray, np.ndarray] | None = None
        self._noise: np.ndarray | None = None
        if config.noise_std > 0:
            shape = (NOISE_BANK, height + NOISE_PAD, width + NOISE_PAD, 3)
            self._noise = np.rint(config.noise_std * self._rng.standard_normal(shape)).astype(np.int16)
        if config.distortion_k1 != 0.0:
            self._maps = self._distortion_maps(width, height, config.distortion_k1)

    @property
    def active(self) -> bool:
        """Whether frames are changed at all (otherwise :meth:`apply` returns them untouched)."""
        return self._maps is not None or self.config.noise_std > 0

    def _distortion_maps(self, width: int, height: int, k1: float) -> tuple[np.ndarray, np.ndarray]:
        """For every distorted output pixel, the ideal (rendered) pixel it shows (fixed-point inverse)."""
        f, cx, cy = self.matrix[0, 0], self.matrix[0, 2], self.matrix[1, 2]
        u, v = np.meshgrid(np.arange(width, dtype=float), np.arange(height, dtype=float))
        xd, yd = (u - cx) / f, (v - cy) / f
        xu, yu = xd.copy(), yd.copy()
        for _ in range(30):
            scale = 1.0 + k1 * (xu * xu + yu * yu)
            xu, yu = xd / scale, yd / scale
        return (xu * f + cx).astype(np.float32), (yu * f + cy).astype(np.float32)

    def apply(self, frame: np.ndarray) -> np.ndarray:
        """The frame the camera reports for a rendered ``frame`` (H, W, 3) uint8."""
        if not self.active:
            return frame
        out = frame
        if self._maps is not None:
            out = cv2.remap(
                out, self._maps[0], self._maps[1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE
            )
        if self._noise is not None:
            k, dy, dx = self._rng.integers(0, (NOISE_BANK, NOISE_PAD, NOISE_PAD))
            h, w = out.shape[:2]
            noisy = out.astype(np.int16) + self._noise[k, dy : dy + h, dx : dx + w]
            out = np.clip(noisy, 0, 255).astype(np.uint8)
        return np.ascontiguousarray(out)
