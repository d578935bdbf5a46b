"""The ARTS array's space-variant layout (paper 001, Fig. 8): where its 16 x 16 sites lie.

Layout: the paper gives the extent and "a resolution from 1.8 mm in the fovea to 4.4 mm in the
periphery".  Fifteen gaps cannot range from 1.8 to 4.4 mm inside 29.2 mm (two 4.4 mm edge gaps and
thirteen 1.8 mm gaps already need 32.2 mm), so we read the resolution as the diagonal of a cell: gaps
grow from 1.8/sqrt(2) = 1.27 mm at the centre to 4.4/sqrt(2) = 3.11 mm at the edge as
``g(m) = g_f + (g_p - g_f) (m / 7)^q`` (m = gaps from the centre), with ``q`` solved per axis so the
extents are exactly 29.2 and 30.7 mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bodyschema.errors import ConfigError

__all__ = ["ArtsLayout", "gap_profile", "N_SITES"]

N_SITES = 16


def gap_profile(extent: float, fovea: float, periphery: float, n_sites: int = N_SITES) -> np.ndarray:
    """Gaps between adjacent sites along one axis, shape (n_sites - 1,), m.

    Args:
        extent: Distance between the first and last site, m.
        fovea: Gap at the centre, m.
        periphery: Gap at the edges, m.
        n_sites: Number of sites on the axis.

    Raises:
        ConfigError: If the extent cannot be met with gaps between ``fovea`` and ``periphery``.
    """
    n_gaps = n_sites - 1
    half = n_gaps // 2
    m = np.abs(np.arange(n_gaps) - half) / half

    def total(q: float) -> float:
        return float(np.sum(fovea + (periphery - fovea) * m**q))

    lo_q, hi_q = 1e-3, 60.0
    if not total(hi_q) <= extent <= total(lo_q):
        raise ConfigError(
            f"array extent {extent * 1e3:.2f} mm cannot be met by {n_gaps} gaps from "
            f"{fovea * 1e3:.2f} to {periphery * 1e3:.2f} mm (possible {total(hi_q) * 1e3:.2f}-"
            f"{total(lo_q) * 1e3:.2f} mm)"
        )
    for _ in range(80):  # total(q) decreases with q
        mid = 0.5 * (lo_q + hi_q)
        if total(mid) > extent:
            lo_q = mid
        else:
            hi_q = mid
    q = 0.5 * (lo_q + hi_q)
    return fovea + (periphery - fovea) * m**q


@dataclass(frozen=True)
class ArtsLayout:
    """Site positions of the space-variant array on the pad (nominal, as designed).

    Attributes:
        extent_x: Extent across the finger, m (paper 2.92 cm).
        extent_y: Extent along the finger, m (paper 3.07 cm).
        resolution_fovea: Cell diagonal in the fovea, m (paper 1.8 mm).
        resolution_periphery: Cell diagonal at the periphery, m (paper 4.4 mm).
    """

    extent_x: float = 0.0292
    extent_y: float = 0.0307
    resolution_fovea: float = 0.0018
    resolution_periphery: float = 0.0044

    def axis(self, extent: float) -> np.ndarray:
        """Site coordinates along one axis, centred on 0, shape (16,), m."""
        s2 = math.sqrt(2.0)
        g = gap_profile(extent, self.resolution_fovea / s2, self.resolution_periphery / s2)
        pos = np.concatenate([[0.0], np.cumsum(g)])
        return pos - pos[-1] / 2.0

    @property
    def x(self) -> np.ndarray:
        """Site x coordinates (lateral), shape (16,), m."""
        return self.axis(self.extent_x)

    @property
    def y(self) -> np.ndarray:
        """Site y coordinates (along the finger), shape (16,), m."""
        return self.axis(self.extent_y)

    @staticmethod
    def _cell(pos: np.ndarray) -> np.ndarray:
        gaps = np.diff(pos)
        return 0.5 * (np.concatenate([[gaps[0]], gaps]) + np.concatenate([gaps, [gaps[-1]]]))

    def cell_areas(self) -> np.ndarray:
        """Area of the pad each site stands for (its Voronoi cell), shape (16, 16) [i, j], m^2."""
        return np.outer(self._cell(self.x), self._cell(self.y))

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """Site coordinates as two (16, 16) arrays indexed [i, j] (i along x, j along y), m."""
        return np.meshgrid(self.x, self.y, indexing="ij")
