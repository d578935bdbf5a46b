"""The visuo-motor context: arm postures against the hand's visual location.

Before acting, the robot builds a correspondence between its arm's motor coordinates and where it
then sees its hand (section IV-C: "the robot previously built a correspondence between the arm
joint angles and the visual location of the hand").  The target state of an arm synergy is then
decoded from a seen location: the posture whose hand appears there.  Both directions are local
linear regressions on the ``k`` nearest stored samples (distance-weighted least squares), which
interpolate between babbled postures instead of snapping to one (the inverse by Gauss-Newton on
the forward fits); outside the babbled range the
result is kept within the neighbours' range rather than extrapolated.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bodyschema.errors import InputError

__all__ = ["VisuomotorContext"]


@dataclass
class VisuomotorContext:
    """Stored (motor coordinates, visual location) pairs.

    Args:
        k: Neighbours used by each local regression.
    """

    k: int = 10
    motor: list[np.ndarray] = field(default_factory=list)
    visual: list[np.ndarray] = field(default_factory=list)

    def add(self, motor: np.ndarray, visual: np.ndarray) -> None:
        """Store one sample: motor coordinates (m,) and the hand's visual location (2,)."""
        m, v = np.asarray(motor, float).ravel(), np.asarray(visual, float).ravel()
        if v.size != 2 or not np.all(np.isfinite(v)) or not np.all(np.isfinite(m)):
            raise InputError(
                f"visuo-motor sample motor={m}, visual={v}: expected finite values, visual (x, y)"
            )
        self.motor.append(m)
        self.visual.append(v)

    def __len__(self) -> int:
        return len(self.motor)

    @staticmethod
    def _fit(
        x: np.ndarray, xs: np.ndarray, ys: np.ndarray, k: int
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Weighted local linear fit at ``x``: value (n,), Jacobian (n, m), neighbour indices."""
        d = np.linalg.norm(xs - x, axis=1)
        idx = np.argsort(d)[: min(k, len(d))]
        w = 1.0 / (d[idx] + 1e-6 * max(1.0, float(d[idx].max())))
        a = np.hstack([xs[idx] - x, np.ones((len(idx), 1))])
        sw = np.sqrt(w)[:, None]
        sol, *_ = np.linalg.lstsq(a * sw, ys[idx] * sw, rcond=None)
        return sol[-1], sol[:-1].T, idx

    @classmethod
    def _local_linear(cls, x: np.ndarray, xs: np.ndarray, ys: np.ndarray, k: int) -> np.ndarray:
        val, _, idx = cls._fit(x, xs, ys, k)
        # no wild extrapolation: stay within the neighbours' range (widened by a fifth)
        lo, hi = ys[idx].min(axis=0), ys[idx].max(axis=0)
        pad = 0.2 * (hi - lo)
        return np.clip(val, lo - pad, hi + pad)

    def _check(self) -> None:
        if len(self.motor) < 3:
            raise InputError(f"the visuo-motor context holds {len(self.motor)} samples: babble the arm first")

    def forward(self, motor: np.ndarray) -> np.ndarray:
        """Expected visual location (2,) of the hand at motor coordinates (m,)."""
        self._check()
        return self._local_linear(
            np.asarray(motor, float), np.stack(self.motor), np.stack(self.visual), self.k
        )

    def inverse(self, visual: np.ndarray, iterations: int = 8) -> np.ndarray:
        """Motor coordinates (m,) whose hand appears at ``visual`` (2,).

        The forward map (motor -> visual, the direction in which the measurement noise lies) is
        inverted by Gauss-Newton steps on its local linear fits, starting from the stored posture
        whose hand appeared nearest.  Regressing motor on the noisy visual locations directly would
        bias the answer towards the neighbours' mean (regression dilution).
        """
        self._check()
        target = np.asarray(visual, float)
        ms, vs = np.stack(self.motor), np.stack(self.visual)
        m = ms[int(np.argmin(np.linalg.norm(vs - target, axis=1)))].copy()
        lo, hi = ms.min(axis=0), ms.max(axis=0)
        pad = 0.1 * (hi - lo)
        for _ in range(iterations):
            val, jac, _ = self._fit(m, ms, vs, self.k)
            err = target - val
            if float(np.linalg.norm(err)) < 1e-3:
                break
            m = np.clip(m + np.linalg.lstsq(jac, err, rcond=None)[0], lo - pad, hi + pad)
        return m

    def prune(self, factor: float = 3.0, floor: float = 2.0) -> int:
        """Drop samples that disagree with their neighbours (e.g. a mis-located hand).

        Each sample's visual location is predicted from the others (leave-one-out local linear
        regression); samples whose error exceeds ``factor`` times the median error (and ``floor``
        pixels) are removed.

        Returns:
            The number of samples removed.
        """
        if len(self.motor) <= self.k + 2:
            return 0
        m, v = np.stack(self.motor), np.stack(self.visual)
        err = np.empty(len(m))
        for i in range(len(m)):
            keep = np.arange(len(m)) != i
            err[i] = float(np.linalg.norm(self._local_linear(m[i], m[keep], v[keep], self.k) - v[i]))
        bad = err > max(factor * float(np.median(err)), floor)
        self.motor = [x for x, b in zip(self.motor, bad, strict=True) if not b]
        self.visual = [x for x, b in zip(self.visual, bad, strict=True) if not b]
        return int(bad.sum())

    def nearest_reachable(self, visual: np.ndarray) -> np.ndarray:
        """The stored visual location (2,) nearest to ``visual`` (for targets outside the babbled area)."""
        self._check()
        v = np.stack(self.visual)
        return v[int(np.argmin(np.linalg.norm(v - np.asarray(visual, float), axis=1)))]
