"""Population codes of scalars by Gaussian kernels, thresholded to +-1 neuron states.

Both associative memories of the tool-use paper see their analogue inputs through banks of Gaussian
kernels (the GNN: 10 kernels of the approach direction phi; the NNN: 20 kernels of the distance
d[t] and 20 of the integrated touch p[t]).  A kernel's value ``g_k = exp(-(x - x_k)^2 / 2 sigma^2)``
lies in (0, 1]; the neuron it feeds takes the state ``sgn(g_k - mu)`` with ``mu = 0.5`` (eq. 1 with
only the external input), so a value is represented by the +-1 pattern of a "bump" of active
neurons around it.

Decoding (the paper does not say how it reads a value back) is by best match: the value on a fine
grid whose code agrees best with the given signs (the average of the tied best values).  A state
with no active neuron decodes to NaN.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bodyschema.errors import ConfigError

__all__ = ["GaussianCode", "CircularGaussianCode"]

FloatArray = NDArray[np.float64]


class GaussianCode:
    """Gaussian-kernel code of a scalar on an interval.

    Args:
        lo: Lower end of the coded interval (centre of the first kernel), in the value's unit.
        hi: Upper end (centre of the last kernel).
        n: Number of kernels (neurons).
        width: Kernel standard deviation in units of the kernel spacing ``(hi - lo) / (n - 1)``.
        threshold: Kernel value above which a neuron is active (+1); the paper's ``mu``.
        grid: Number of grid values used for decoding.

    Values outside ``[lo, hi]`` are clipped before coding.
    """

    def __init__(
        self,
        lo: float,
        hi: float,
        n: int,
        width: float = 4.0,
        threshold: float = 0.5,
        grid: int = 401,
    ) -> None:
        if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            raise ConfigError(f"code range [{lo}, {hi}]: expected finite lo < hi")
        if int(n) < 2:
            raise ConfigError(f"n={n}: a Gaussian code needs at least 2 kernels")
        if not width > 0:
            raise ConfigError(f"width={width}: kernel width must be > 0 (units of kernel spacing)")
        if not 0 < threshold < 1:
            raise ConfigError(f"threshold={threshold}: must be in (0, 1), kernel values are in (0, 1]")
        self.lo, self.hi, self.n = float(lo), float(hi), int(n)
        self.centers = np.linspace(self.lo, self.hi, self.n)
        self.sigma = float(width) * (self.hi - self.lo) / (self.n - 1)
        self.threshold = float(threshold)
        self._grid = np.linspace(self.lo, self.hi, int(grid))
        self._grid_codes = self.encode(self._grid)

    def _delta(self, x: FloatArray) -> FloatArray:
        return x[..., None] - self.centers

    def kernels(self, x: ArrayLike) -> FloatArray:
        """Kernel values ``g_k(x)`` in (0, 1], shape (..., n)."""
        xv = np.clip(np.asarray(x, dtype=float), self.lo, self.hi)
        return np.exp(-0.5 * (self._delta(xv) / self.sigma) ** 2)

    def encode(self, x: ArrayLike) -> FloatArray:
        """+-1 neuron states ``sgn(g_k(x) - threshold)``, shape (..., n)."""
        return np.where(self.kernels(x) > self.threshold, 1.0, -1.0)

    def decode(self, states: ArrayLike) -> FloatArray:
        """Best-matching value of neuron states (signs of ``states`` are used), shape (...).

        Args:
            states: Neuron states or potentials, shape (..., n); only their signs matter.

        Returns:
            Decoded values; NaN where no neuron is active.
        """
        s = np.sign(np.asarray(states, dtype=float))
        if s.shape[-1] != self.n:
            raise ConfigError(f"states have {s.shape[-1]} neurons; this code has {self.n}")
        score = s @ self._grid_codes.T  # (..., G)
        best = score.max(axis=-1, keepdims=True)
        tie = score >= best - 1e-9
        value = (tie * self._grid).sum(axis=-1) / tie.sum(axis=-1)
        return np.where((s > 0).any(axis=-1), value, np.nan)


class CircularGaussianCode(GaussianCode):
    """Gaussian-kernel code of an angle [rad]; kernels evenly spaced on the circle.

    Args:
        n: Number of kernels; centres at ``2 pi k / n``.
        width: Kernel standard deviation in units of the spacing ``2 pi / n``.
        threshold: Activation threshold on the kernel value (``mu``).
        grid: Number of grid angles used for decoding.
    """

    def __init__(self, n: int, width: float = 1.0, threshold: float = 0.5, grid: int = 720) -> None:
        if int(n) < 2:
            raise ConfigError(f"n={n}: a circular code needs at least 2 kernels")
        if not width > 0:
            raise ConfigError(f"width={width}: kernel width must be > 0 (units of kernel spacing)")
        if not 0 < threshold < 1:
            raise ConfigError(f"threshold={threshold}: must be in (0, 1), kernel values are in (0, 1]")
        self.lo, self.hi, self.n = 0.0, 2.0 * np.pi, int(n)
        self.centers = 2.0 * np.pi * np.arange(self.n) / self.n
        self.sigma = float(width) * 2.0 * np.pi / self.n
        self.threshold = float(threshold)
        self._grid = 2.0 * np.pi * np.arange(int(grid)) / int(grid)
        self._grid_codes = self.encode(self._grid)

    def _delta(self, x: FloatArray) -> FloatArray:
        return (x[..., None] - self.centers + np.pi) % (2.0 * np.pi) - np.pi

    def kernels(self, x: ArrayLike) -> FloatArray:
        """Kernel values of angles ``x`` [rad] (any real value), shape (..., n)."""
        xv = np.asarray(x, dtype=float)
        return np.exp(-0.5 * (self._delta(xv) / self.sigma) ** 2)

    def decode(self, states: ArrayLike) -> FloatArray:
        """Circular mean [rad, in [0, 2 pi)] of the centres of the active neurons; NaN if none."""
        s = np.asarray(states, dtype=float)
        if s.shape[-1] != self.n:
            raise ConfigError(f"states have {s.shape[-1]} neurons; this code has {self.n}")
        act = (s > 0).astype(float)
        sx = act @ np.cos(self.centers)
        sy = act @ np.sin(self.centers)
        ang = np.arctan2(sy, sx) % (2.0 * np.pi)
        return np.where(act.sum(axis=-1) > 0, ang, np.nan)
