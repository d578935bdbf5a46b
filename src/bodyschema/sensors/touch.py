"""Binary touch switches from simulated normal forces.

The palm module of the tool-use robot carries two mechanical switches, A and B (paper Fig. 5). A
switch closes when the force pressing its pad exceeds a threshold and opens again when the force
falls below a lower release threshold (hysteresis, as a snap-action micro switch has). An optional
debounce requires the press (or release) condition for ``debounce`` consecutive samples before the
output changes, as a microcontroller reading a bouncing contact would.

The raw input is the normal force on each pad in newtons (from MuJoCo ``touch`` sensors); the
output is what the robot's hardware reports: one boolean per switch.

Example:
    >>> sw = TouchSwitches(threshold_n=0.3)
    >>> sw.update([0.0, 0.5]).tolist()
    [False, True]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bodyschema.errors import ConfigError, InputError

__all__ = ["TouchSwitches"]


class TouchSwitches:
    """A bank of thresholded, debounced switches with hysteresis.

    Args:
        threshold_n: Force (N) above which a switch closes; > 0.
        release_fraction: The switch opens below ``release_fraction * threshold_n``; in (0, 1].
        debounce: Consecutive samples that must agree before the output changes; >= 1.
        n: Number of switches.
    """

    def __init__(
        self,
        threshold_n: float,
        *,
        release_fraction: float = 0.5,
        debounce: int = 1,
        n: int = 2,
    ) -> None:
        if not np.isfinite(threshold_n) or threshold_n <= 0:
            raise ConfigError(f"switch threshold_n={threshold_n}: must be a positive force in N, e.g. 0.3")
        if not 0 < release_fraction <= 1:
            raise ConfigError(f"switch release_fraction={release_fraction}: must be in (0, 1], e.g. 0.5")
        if int(debounce) < 1:
            raise ConfigError(f"switch debounce={debounce}: must be an integer >= 1 sample")
        self.threshold_n = float(threshold_n)
        self.release_n = float(threshold_n) * float(release_fraction)
        self.debounce = int(debounce)
        self.n = int(n)
        self.reset()

    def reset(self) -> None:
        """Open every switch and clear the debounce counters."""
        self._state = np.zeros(self.n, dtype=bool)
        self._count = np.zeros(self.n, dtype=int)

    @property
    def state(self) -> np.ndarray:
        """Current switch outputs, shape (n,), bool (a copy)."""
        return self._state.copy()

    def update(self, forces: Sequence[float] | np.ndarray) -> np.ndarray:
        """Feed one sample of pad forces and return the switch outputs.

        Args:
            forces: Normal force on each pad, shape (n,), N (non-negative).

        Returns:
            Switch outputs after this sample, shape (n,), bool.

        Raises:
            InputError: If ``forces`` has the wrong shape or a non-finite value.
        """
        f = np.asarray(forces, dtype=float).reshape(-1)
        if f.shape != (self.n,):
            raise InputError(f"switch forces have shape {f.shape}; expected ({self.n},)")
        if not np.all(np.isfinite(f)):
            raise InputError(f"switch forces {f.tolist()} contain a non-finite value")
        wants = np.where(self._state, f >= self.release_n, f > self.threshold_n)
        differs = wants != self._state
        self._count = np.where(differs, self._count + 1, 0)
        flip = differs & (self._count >= self.debounce)
        self._state = np.where(flip, wants, self._state)
        self._count[flip] = 0
        return self._state.copy()
