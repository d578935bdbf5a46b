"""A delay line between the palm switches and the robot's nervous system.

The tool-use paper's claim is that timing is crucial: a touch is attributed to a visual point only
if its timing agrees with the visuo-tactile relation learned with the bare hand.  The control
experiment injects a visuo-tactile delay: the robot receives its switch states ``delay_s`` late
while vision is on time.  :class:`TouchDelay` wraps an embodiment and delays ``palm_switches()``
by a whole number of control periods (one per ``move``); every other reading passes through
unchanged, so behaviours (which react to the switches they are given) see exactly what a robot with
slow touch would.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from bodyschema.errors import ConfigError

__all__ = ["TouchDelay"]


class TouchDelay:
    """Proxy of an embodiment whose ``palm_switches()`` lag by ``delay_s``.

    The delay line advances once per ``move()`` call (one control period), so ``delay_s`` is rounded
    to ``round(delay_s / control_dt)`` periods.  (A bare ``step(n)`` passes through to the body
    without advancing the line: behaviours command the body by ``move``.)

    Args:
        body: The embodiment (anything with ``move`` and ``palm_switches``).
        delay_s: Delay of touch behind vision, s (>= 0).
        control_dt: The control period the behaviours step with, s.
        crossed: Cross the two switches' wires (A reads B and B reads A): a touch whose timing is
            right but whose side of the palm is wrong, which only the approach direction can catch.
    """

    def __init__(self, body: Any, delay_s: float, control_dt: float, crossed: bool = False) -> None:
        if not np.isfinite(delay_s) or delay_s < 0:
            raise ConfigError(f"visuo-tactile delay {delay_s!r} s: must be a finite number >= 0")
        if control_dt <= 0:
            raise ConfigError(f"control period {control_dt!r} s: must be > 0")
        self._body = body
        self.crossed = bool(crossed)
        self.delay_steps = int(round(delay_s / control_dt))
        self._line: deque[np.ndarray] = deque(
            [np.zeros(2, bool)] * self.delay_steps, maxlen=self.delay_steps + 1
        )
        self._out = np.zeros(2, bool)

    def move(self, *args: Any, **kwargs: Any) -> None:
        """Move the body for one control period, then advance the delay line by one period."""
        self._body.move(*args, **kwargs)
        s = np.asarray(self._body.palm_switches(), bool).copy()
        self._line.append(s[::-1].copy() if self.crossed else s)
        self._out = self._line[0] if len(self._line) > self.delay_steps else np.zeros(2, bool)

    def palm_switches(self) -> np.ndarray:
        """Switch states A, B as they were ``delay_steps`` control periods ago (crossed: B, A), (2,) bool."""
        return self._out.copy()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._body, name)
