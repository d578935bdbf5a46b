"""Learning the stick's extension of the hand controller, ``J_c`` (paper section 4.3, Fig. 13).

What the paper says:
    ``J_s(theta) = J_h(theta) J_c`` (12).  Stacking movements, ``Theta' = J_c Theta`` (13) and
    ``J_c = Theta' Theta^+`` (14), with columns ``(J_h^-1 dr_s)[t]`` (15) and ``dtheta[t]`` (16).
    "We use a simple two-layered perceptron whose input and output are ``J_h^-1 dr_s[t]`` and
    ``dtheta[t]``"; it "works as the extensional transformation ``J_c^-1`` for the controller of the
    hand".  The pairs are fed every 500 ms during 25 s joint-babbling episodes, 50 repetitions,
    "with a fixed learning coefficient"; the learning error converges fast (Fig. 13 right, 2 Hz).

What we choose:
    * The perceptron is linear with no bias: ``dtheta_hat = W x``, ``x = J_h^-1 dr_s``; ``W`` is
      2x2 and approximates ``J_c^-1``; the learned ``J_c`` is ``W^-1`` (:attr:`JacobianLearner.jc`).
    * It starts from ``W = I``: before learning, the stick is driven by the hand's own controller.
    * The delta rule with a fixed coefficient ``eta``, normalised by the input's squared length
      (NLMS) so that the same ``eta`` works for any babbling amplitude::

          W <- W + eta (dtheta - W x) x^T / (|x|^2 + eps)

      (``normalized=False`` gives the plain LMS rule ``W <- W + eta (dtheta - W x) x^T``.)
    * The learning error of a pair is ``|dtheta - W x| / |dtheta|`` before the update (Fig. 13).
    * Pairs come from a stream by :func:`babbling_pairs`: ``dtheta`` between consecutive samples
      and ``J_h^-1`` at the midpoint posture (second-order accurate).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.models import kinematics

__all__ = [
    "JacobianLearnerConfig",
    "JacobianLearner",
    "batch_jc",
    "babbling_pairs",
    "babbling_pairs_at",
    "relative_error",
]

FloatArray = NDArray[np.float64]


class JacobianLearnerConfig(Config):
    """Parameters of the J_c perceptron."""

    eta: float = param(
        0.03,
        unit="",
        symbol="η",
        doc="fixed learning coefficient of the delta rule (paper: fixed, value not given); 0.03 converges "
        "within ~100 pairs (two 25 s episodes at 2 Hz) and keeps the fluctuation of J_c near 2%"
        "; below 2, where the normalized update diverges",
        gt=0,
        le=1.9,
    )
    normalized: bool = param(True, doc="divide the update by |x|^2 (NLMS), making eta scale-free")
    eps: float = param(
        1e-8, unit="rad^2", doc="regulariser of the NLMS denominator; at most 1 rad^2", gt=0, le=1
    )
    period_s: float = param(
        0.5,
        unit="s",
        paper=0.5,
        doc="sampling period of the training pairs (paper: 500 ms); 0.01-25 s: within one babbling episode",
        ge=0.01,
        le=25,
    )


def _pairs(x: ArrayLike, dtheta: ArrayLike) -> tuple[FloatArray, FloatArray]:
    xx = np.atleast_2d(np.asarray(x, dtype=float))
    dd = np.atleast_2d(np.asarray(dtheta, dtype=float))
    if xx.shape != dd.shape or xx.shape[-1] != 2:
        raise InputError(f"x {xx.shape} and dtheta {dd.shape}: expected two (N, 2) arrays of equal shape")
    if not (np.all(np.isfinite(xx)) and np.all(np.isfinite(dd))):
        raise InputError("x and dtheta must be finite")
    return xx, dd


def batch_jc(x: ArrayLike, dtheta: ArrayLike) -> FloatArray:
    """Eq. (14): ``J_c = Theta' Theta^+`` from stacked movements.

    Args:
        x: ``J_h^-1 dr_s`` of each movement [rad], shape (N, 2) (the columns of ``Theta'``).
        dtheta: Joint displacements [rad], shape (N, 2) (the columns of ``Theta``).

    Returns:
        ``J_c``, shape (2, 2).
    """
    xx, dd = _pairs(x, dtheta)
    return xx.T @ np.linalg.pinv(dd.T)


def relative_error(jc: ArrayLike, jc_ref: ArrayLike) -> float:
    """Frobenius relative error ``|J - J_ref| / |J_ref|``."""
    a, b = np.asarray(jc, dtype=float), np.asarray(jc_ref, dtype=float)
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def babbling_pairs(
    theta: ArrayLike, r_s: ArrayLike, l1: float, l2: float, min_step: float = 1e-6
) -> tuple[FloatArray, FloatArray]:
    """Training pairs ``(J_h^-1 dr_s, dtheta)`` from a sampled babbling stream (:func:`babbling_pairs_at`
    without the postures)."""
    return babbling_pairs_at(theta, r_s, l1, l2, min_step)[1:]


def babbling_pairs_at(
    theta: ArrayLike, r_s: ArrayLike, l1: float, l2: float, min_step: float = 1e-6
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Training pairs ``(J_h^-1 dr_s, dtheta)`` from a sampled babbling stream, with their postures.

    Args:
        theta: Joint angles (the efference copy) [rad], shape (T, 2), sampled every training period.
        r_s: Seen stick-tip positions [m] at the same times, shape (T, 2).
        l1: Proximal link length [m].
        l2: Distal link length (hand) [m].
        min_step: Pairs with ``|dtheta|`` below this [rad] are dropped (no movement, no information).

    Returns:
        ``(theta_mid, x, dtheta)``, each shape (N, 2), N <= T - 1: the midpoint posture of each pair
        (where ``J_h`` was taken), ``J_h^-1 dr_s`` and ``dtheta``; pairs with non-finite vision or a
        singular hand Jacobian are dropped.
    """
    th = np.asarray(theta, dtype=float)
    rs = np.asarray(r_s, dtype=float)
    if th.ndim != 2 or th.shape[1] != 2 or rs.shape != th.shape:
        raise InputError(f"theta {th.shape} and r_s {rs.shape}: expected two (T, 2) arrays of equal shape")
    dth = np.diff(th, axis=0)
    drs = np.diff(rs, axis=0)
    mid = 0.5 * (th[1:] + th[:-1])
    jh = kinematics.jacobian(mid, l1, l2)
    det = np.linalg.det(jh)
    ok = (np.abs(det) > 1e-9) & np.all(np.isfinite(drs), axis=1) & (np.linalg.norm(dth, axis=1) > min_step)
    x = np.full_like(drs, np.nan)
    if ok.any():
        x[ok] = np.linalg.solve(jh[ok], drs[ok][..., None])[..., 0]
    return mid[ok], x[ok], dth[ok]


class JacobianLearner:
    """Linear two-layer perceptron learning ``J_c^-1`` online (Fig. 13).

    Args:
        config: Learning parameters.

    Attributes:
        weights: ``W``, shape (2, 2), the learned ``J_c^-1`` (starts at the identity).
        errors: Learning error of every pair seen, in order (Fig. 13 right).
    """

    def __init__(self, config: JacobianLearnerConfig | None = None) -> None:
        self.config = config or JacobianLearnerConfig()
        self.weights = np.eye(2)
        self.errors: list[float] = []

    @property
    def jc(self) -> FloatArray:
        """The learned ``J_c = W^-1``, shape (2, 2)."""
        return np.asarray(np.linalg.inv(self.weights), dtype=np.float64)

    def controller(self, jh_inv_dr: ArrayLike) -> FloatArray:
        """Joint displacement for a desired tip displacement already mapped by ``J_h^-1``.

        Args:
            jh_inv_dr: ``J_h^-1 dr`` [rad], shape (2,) or (N, 2).

        Returns:
            ``dtheta = W J_h^-1 dr`` [rad], same shape.
        """
        x = np.asarray(jh_inv_dr, dtype=float)
        return x @ self.weights.T

    def update(self, x: ArrayLike, dtheta: ArrayLike) -> FloatArray:
        """Apply the delta rule to pairs in order.

        Args:
            x: ``J_h^-1 dr_s`` [rad], shape (2,) or (N, 2).
            dtheta: Joint displacements [rad], same shape.

        Returns:
            The learning errors of these pairs (before each update), shape (N,).
        """
        xx, dd = _pairs(x, dtheta)
        cfg = self.config
        w = self.weights
        errs = np.empty(len(xx))
        for k in range(len(xx)):
            e = dd[k] - w @ xx[k]
            errs[k] = float(np.linalg.norm(e)) / max(float(np.linalg.norm(dd[k])), 1e-12)
            gain = cfg.eta / (xx[k] @ xx[k] + cfg.eps) if cfg.normalized else cfg.eta
            w += gain * np.outer(e, xx[k])
        self.errors.extend(errs.tolist())
        return errs

    def reset(self) -> None:
        """Back to the hand controller (``W = I``), errors cleared."""
        self.weights = np.eye(2)
        self.errors.clear()
