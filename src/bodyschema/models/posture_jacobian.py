"""``J_c`` as a function of posture, for tools whose working end is off the forearm's axis (ours).

Why: eq. (12) ``J_s(theta) = J_h(theta) J_c`` has a constant ``J_c`` only when the tool's end lies on
the forearm's axis (the paper's stick: ``[[1, 0], [k - 1, k]]``).  For a bent stick
``J_c(theta) = J_h^-1(theta) J_s(theta)`` changes with the elbow angle (by tens of percent over the
workspace), so the paper's constant perceptron (:mod:`.jacobian_learner`) cannot represent it: it
learns the average and errs by the spread.

What we choose: the same training pairs as the perceptron, ``x = J_h^-1 dr_s`` and ``dtheta`` at the
posture ``theta`` (the pair's midpoint, :func:`~.jacobian_learner.babbling_pairs`), and a radial-basis
network for the model ``x = J_c(theta) dtheta``:

    ``J_c(theta) = J_0 + J_h^-1(theta) sum_k phi_k(theta) C_k``

``J_0`` is eq. (14) over all pairs (``Theta' Theta^+``, the best constant ``J_c``); ``phi_k`` are
Gaussians of width ``length_scale_rad`` centred on a grid over the joint limits (the robot's own
range, spaced by the width); the 2 x 2 matrices ``C_k`` [m/rad] are fitted, by ridge regression on
the features ``phi_k(theta) dtheta_j`` in which the model is linear, to the residual displacement
of the end ``J_h (x - J_0 dtheta) = dr_s - J_h J_0 dtheta``.  The correction is learned on the
seen displacement ``dr_s`` rather than on ``x``: the camera's noise is in ``dr_s``, and
``J_h^-1`` amplifies it without bound near the straight-arm posture (theta2 -> 0), where the outer
edge of a tool's reach lies; and ``J_s = J_h J_c`` stays smooth there while ``J_c`` does not.
The ridge solution is computed from sums over the pairs seen (``F^T F``, ``F^T dr_s``, and eq. 14's
``sum x dtheta^T``, ``sum dtheta dtheta^T``), so learning is online, one babbling episode at a time,
with no pair stored; it equals scikit-learn's ``Ridge`` (no intercept) fitted to all the pairs at
once (a test checks it).  Far from every babbled
posture the correction fades and ``J_c`` falls back on ``J_0``.  The robot does not know that
``J_c`` depends only on the elbow: both angles go in.

Measured (``tests/unit/models/test_posture_jacobian.py``: 50 synthetic 25 s episodes at 2 Hz, the end
seen with 0.5 mm noise, a 12 cm stick bent 45 deg at its middle, 20 bases): over 200 held-out
babbled postures the model's ``J_c(theta)`` is 0.4 % off ``J_h^-1 J_s`` on average (0.6 % at worst),
the constant perceptron 9.3 % (18.7 % at worst); on a straight stick both recover
``[[1, 0], [k - 1, k]]``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.distance import cdist
from threadpoolctl import threadpool_limits

from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.models import kinematics

__all__ = ["PostureJacobianConfig", "PostureJacobian"]

FloatArray = NDArray[np.float64]


class PostureJacobianConfig(Config):
    """Parameters of the posture-dependent ``J_c`` (a radial-basis network over the joint angles)."""

    length_scale_rad: float = param(
        1.0,
        unit="rad",
        doc="width of each Gaussian basis over (theta1, theta2), and the spacing of their grid over the "
        "joint limits: J_s - J_h J_0 changes smoothly, and on the simulated robot 1 rad gave 1.3 % error "
        "against 2.4 % for 0.5 and 4 % for 0.3 (a bent tool, 50 episodes, seed 3); 0.05-3 rad",
        ge=0.05,
        le=3.0,
    )
    alpha: float = param(
        1e-3,
        unit="rad^2",
        doc="ridge regulariser of the basis weights (noise over signal in x = J_h^-1 dr_s); 1e-9 to 1",
        ge=1e-9,
        le=1.0,
    )


def _check(theta: ArrayLike, x: ArrayLike, dtheta: ArrayLike) -> tuple[FloatArray, ...]:
    arrs = tuple(np.atleast_2d(np.asarray(a, dtype=float)) for a in (theta, x, dtheta))
    if not all(a.shape == arrs[0].shape for a in arrs) or arrs[0].shape[-1] != 2:
        raise InputError(
            f"theta {arrs[0].shape}, x {arrs[1].shape}, dtheta {arrs[2].shape}: expected three (N, 2) arrays"
        )
    if not all(np.all(np.isfinite(a)) for a in arrs):
        raise InputError("theta, x and dtheta must be finite")
    return arrs


class PostureJacobian:
    """``J_c(theta)`` learned from babbling pairs by a radial-basis network (see the module docstring).

    Args:
        limits: Joint limits, shape (2, 2), rad (rows joints, columns lower/upper): the basis grid.
        l1: Upper-arm length, m (the hand's known kinematics, eq. 9).
        l2: Forearm length to the hand point, m.
        config: Basis width and regulariser.

    Attributes:
        jc0: The constant part (eq. 14 over the pairs), shape (2, 2); the identity before any pair.
        centres: The basis centres, shape (K, 2), rad.
        errors: Learning error of every pair seen, in order, before the model saw it (Fig. 13's).
        n_pairs: Pairs learned from.
    """

    def __init__(
        self, limits: ArrayLike, l1: float, l2: float, config: PostureJacobianConfig | None = None
    ) -> None:
        self.config = config or PostureJacobianConfig()
        self.l1, self.l2 = float(l1), float(l2)
        kinematics.jacobian(np.zeros(2), self.l1, self.l2)  # validates the lengths
        lim = np.asarray(limits, dtype=float)
        if lim.shape != (2, 2) or not np.all(lim[:, 0] < lim[:, 1]):
            raise InputError(f"limits {lim.tolist()}: expected (2, 2) rad, lower below upper")
        step = self.config.length_scale_rad
        axes = [np.arange(lo, hi + 0.5 * step, step) for lo, hi in lim]
        self.centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
        self.jc0 = np.eye(2)
        self.errors: list[float] = []
        n = 2 * len(self.centres)
        self._ff, self._fx = np.zeros((n, n)), np.zeros((n, 2))
        self._fjd = np.zeros((n, 2, 2, 2))  # sum_n f[n, k] J_h[n, i, l] dtheta[n, j]: see _fj0
        self._xd, self._dd = np.zeros((2, 2)), np.zeros((2, 2))
        self._c = np.zeros((len(self.centres), 2, 2))
        self.n_pairs = 0

    def _phi(self, theta: FloatArray) -> FloatArray:
        """The Gaussian bases at ``theta`` (M, 2), shape (M, K)."""
        d2 = cdist(theta, self.centres, "sqeuclidean")
        return np.exp(-0.5 * d2 / self.config.length_scale_rad**2)

    def _features(self, theta: FloatArray, dtheta: FloatArray) -> FloatArray:
        """``phi_k(theta) dtheta_j`` of each pair, shape (N, K * 2), column ``2 k + j``."""
        return (self._phi(theta)[:, :, None] * dtheta[:, None, :]).reshape(len(theta), -1)

    def add(self, theta: ArrayLike, x: ArrayLike, dtheta: ArrayLike) -> PostureJacobian:
        """Learn from more pairs: add them to the sums and solve for ``J_0`` and the ``C_k`` again.

        Args:
            theta: Posture of each pair [rad], shape (N, 2).
            x: ``J_h^-1 dr_s`` [rad], shape (N, 2).
            dtheta: Joint displacement [rad], shape (N, 2).
        """
        th, xx, dd = _check(theta, x, dtheta)
        f = self._features(th, dd)
        jh = kinematics.jacobian(th, self.l1, self.l2)
        self._ff += f.T @ f
        self._fx += f.T @ np.einsum("nij,nj->ni", jh, xx)  # F^T dr_s
        self._xd += xx.T @ dd
        self._dd += dd.T @ dd
        self.n_pairs += len(th)
        self.jc0 = self._xd @ np.linalg.pinv(self._dd)  # eq. (14): Theta' Theta^T (Theta Theta^T)^+
        self._fjd += np.einsum("nk,nil,nj->kilj", f, jh, dd)
        rhs = self._fx - self._fj0(self.jc0)  # F^T (dr_s - J_h J_0 dtheta)
        with threadpool_limits(1):  # a few hundred unknowns: threads only contend (50x slower measured)
            w = np.linalg.solve(self._ff + self.config.alpha * np.eye(len(self._ff)), rhs)  # (K * 2, 2)
        # w[2 k + j, i] = C_k[i, j]
        self._c = w.reshape(len(self.centres), 2, 2).transpose(0, 2, 1)
        return self

    def _fj0(self, jc0: FloatArray) -> FloatArray:
        """``F^T (J_h J_0 dtheta)``, shape (K * 2, 2), from the kept sums (linear in ``J_0``)."""
        return np.einsum("kilj,lj->ki", self._fjd, jc0)

    def update(self, theta: ArrayLike, x: ArrayLike, dtheta: ArrayLike) -> FloatArray:
        """Score new pairs with the current model, then learn from them (one babbling episode).

        Returns:
            The learning error of each new pair, ``|dtheta - J_c(theta)^-1 x| / |dtheta|``, shape (N,).
        """
        th, xx, dd = _check(theta, x, dtheta)
        pred = np.linalg.solve(self.jc(th), xx[..., None])[..., 0]
        errs = np.linalg.norm(dd - pred, axis=1) / np.maximum(np.linalg.norm(dd, axis=1), 1e-12)
        self.errors.extend(errs.tolist())
        self.add(th, xx, dd)
        return errs

    def jc(self, theta: ArrayLike) -> FloatArray:
        """``J_c`` at postures.

        Args:
            theta: Joint angles [rad], shape (2,) or (M, 2).

        Returns:
            ``J_c``, shape (2, 2) or (M, 2, 2).
        """
        th = np.asarray(theta, dtype=float)
        th2 = th.reshape(-1, 2)
        corr = np.einsum("mk,kij->mij", self._phi(th2), self._c)  # J_s - J_h J_0, m/rad
        out = self.jc0 + np.linalg.solve(kinematics.jacobian(th2, self.l1, self.l2), corr)
        return out[0] if th.ndim == 1 else out
