"""Two faults of the ARTS array's construction (paper 001, Fig. 8), in NumPy.

**Crosstalk of a passive strip grid.**  The ARTS array is two piezoresistive polymer layers with
perpendicular conductive strips; a site is the crossing of row i and column j, read by driving row
i and sensing column j.  The other crossings are not isolated (no diode per site): current also
flows from row i through a pressed crossing (i, l) into column l, back up through (k, l) into row
k and down through (k, j) into column j.  Each such path is three conductances in series, so the
site reads, besides its own conductance ``G_ij``, the ghost

    ghost_ij = sum_{k != i, l != j} 1 / (1/G_il + 1/G_kl + 1/G_kj)

The scan electronics reduce it (grounding the unread lines: the zero-potential method), leaving a
fraction ``crosstalk`` of it: ``G'_ij = G_ij + crosstalk * ghost_ij``.  A path needs three pressed
crossings, so a press lights a ghost at the fourth corner of any rectangle whose three other corners
it presses (the passive grid's ghosting); unpressed crossings of a force-sensing resistor are open
(megaohms against kilohms pressed), so two isolated points make no ghost.  Readings stand in for
conductances (an FSR's conductance grows about linearly with force).

**Hysteresis and creep of the polymer.**  Each site's reading lags its static response: an internal
state ``s`` relaxes towards the static reading ``r`` with time constant ``tau`` (creep), and the
site reports ``(1 - h) r + h s``: lower while the load rises, higher while it falls (a loading/
unloading loop of relative width about ``h``), and a still press drifts towards ``r``.  An unloaded
site reads 0 (a force-sensing resistor without load is an open contact), so the memory never shows
as a touch.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["grid_ghosts", "apply_crosstalk", "Creep"]


def grid_ghosts(conductance: np.ndarray) -> np.ndarray:
    """The sneak-path conductance of every crossing of a passive grid, shape (R, C) like the input.

    Only rows and columns with a conducting crossing carry sneak current, so the sum runs over that
    sub-grid (a contact covers a few rows and columns: about 0.2 ms a frame).

    Args:
        conductance: Conductance of each crossing (any unit, >= 0; 0 = open), shape (R, C).
    """
    full = np.asarray(conductance, dtype=float)
    out = np.zeros_like(full)
    rows = np.flatnonzero(np.any(full > 0, axis=1))
    cols = np.flatnonzero(np.any(full > 0, axis=0))
    if rows.size < 2 or cols.size < 2:
        return out
    g = full[np.ix_(rows, cols)]
    with np.errstate(divide="ignore"):
        inv = np.where(g > 0, 1.0 / np.maximum(g, 1e-300), np.inf)
    # over the sub-grid: the sum over every k, l of 1/(1/G_il + 1/G_kl + 1/G_kj) (an open crossing's
    # inf makes its path 0), less the terms k == i and l == j, which are no sneak paths
    with np.errstate(divide="ignore"):
        total = np.einsum(
            "ijkl->ij", 1.0 / (inv[:, None, None, :] + inv[None, None, :, :] + inv.T[None, :, :, None])
        )
        row = np.sum(1.0 / (2.0 * inv[:, None, :] + inv[:, :, None]), axis=2)  # k == i: sum over l
        col = np.sum(1.0 / (2.0 * inv.T[None, :, :] + inv[:, :, None]), axis=2)  # l == j: sum over k
        both = 1.0 / (3.0 * inv)  # k == i and l == j, counted in both
    out[np.ix_(rows, cols)] = np.maximum(total - row - col + both, 0.0)
    return out


def apply_crosstalk(readings: np.ndarray, crosstalk: float) -> np.ndarray:
    """Readings of a grid whose scan leaves a fraction ``crosstalk`` of the sneak paths, same shape."""
    r = np.asarray(readings, dtype=float)
    if crosstalk <= 0:
        return r
    return r + crosstalk * grid_ghosts(np.maximum(r, 0.0))


class Creep:
    """Per-site hysteresis and creep: a state relaxing to the static reading with time constant tau.

    Args:
        hysteresis: Weight ``h`` of the lagging state in the reading, in [0, 1).
        tau_s: Relaxation time constant, s.
        shape: Sites, e.g. (16, 16).
    """

    def __init__(self, hysteresis: float, tau_s: float, shape: tuple[int, int]) -> None:
        self.h = float(hysteresis)
        self.tau = float(tau_s)
        self.state = np.zeros(shape)

    def read(self, static: np.ndarray, dt_s: float) -> np.ndarray:
        """The reading after ``dt_s`` seconds at the static response ``static``, same shape."""
        if self.h <= 0:
            return np.asarray(static, dtype=float)
        a = 1.0 - math.exp(-max(dt_s, 0.0) / self.tau)
        self.state += a * (static - self.state)
        # an unloaded force-sensing resistor is open: the polymer's memory shows only under load
        return np.where(static > 0, (1.0 - self.h) * static + self.h * self.state, 0.0)
