"""Judging stick hits online while the arm swings (tool-use paper, section 5, second experiment).

"When the robot accidentally hits the target with the tip of the stick, it obtains concurrent
tactile and visual information ... If the visual and tactile feedback is temporally consistent with
the stored information, the robot becomes aware of the extension of its hand."  :class:`HitJudge`
is that step as a per-step callback of the swing: it keeps the robot's own record of touch and
vision, spots each touch onset, and once the memory's visual delay has passed after the onset asks
the visuo-tactile memory which candidate point (hand or stick tip) the touch came from.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bodyschema.models.rationalization import Decision
from bodyschema.models.visuotactile_memory import VisuotactileMemory
from bodyschema.perception.approach import distance_and_direction, nearest_on_bar

__all__ = ["HitJudge", "Judged", "own_lag"]

Judged = tuple[int, Decision, dict[str, Any]]
"""One judged hit: ``(onset step, the memory's decision, the window shown to it for Fig. 12)``."""


class HitJudge:
    """Rationalizes each stick hit online, ``delay_s`` after its onset, while the arm swings.

    Used as the ``on_step`` callback of :func:`~bodyschema.behaviour.babbling.swing_until_hits`: it
    keeps the robot's own record of touch and vision, spots each touch onset (a switch closing
    after both were open), and once the learned visual delay has passed asks the memory whether the
    hand or the stick tip made that touch.  It asks to stop the swing after ``max_judged``
    decisions or, with ``stop_on_tip``, at the first hit attributed to the stick tip.

    Args:
        mem: The trained visuo-tactile memory.
        dt: Control period, s.
        before_s: History before an onset handed to rationalization, s.
        after_s: Time after the onset to wait before deciding, s (the memory's visual delay).
        max_judged: Stop after this many decisions (``None``: no limit).
        stop_on_tip: Stop at the first hit attributed to the stick tip.
        tip_bar: For a tool whose end is a bar (the rake's crossbar, painted with a bar marker):
            reads the seen bar from a frame, ``frame -> (2,)`` the vector from the tip marker's
            centre to one end, m (:meth:`~bodyschema.perception.markers.MarkerTracker.bar`; NaN
            unseen).  The stick tip's seen point is then the point of the bar nearest the target
            (:func:`~bodyschema.perception.approach.nearest_on_bar`): the tracked centre plus the
            bar last seen, kept through frames that miss it.  ``None``: the tip marker's centre.
    """

    def __init__(
        self,
        mem: VisuotactileMemory,
        dt: float,
        before_s: float,
        after_s: float,
        max_judged: int | None = None,
        stop_on_tip: bool = False,
        tip_bar: Callable[[np.ndarray], np.ndarray] | None = None,
    ) -> None:
        self.mem, self.dt = mem, dt
        self.n_before = int(round(before_s / dt))
        self.n_after = int(round(after_s / dt))
        self.max_judged, self.stop_on_tip = max_judged, stop_on_tip
        self.t: list[float] = []
        self.sw: list[np.ndarray] = []
        self.vis: dict[str, list[np.ndarray]] = {"hand": [], "stick_tip": [], "target": []}
        self.pending: list[int] = []
        self.decisions: list[Judged] = []
        """Every judged hit, in order: ``(onset step, decision, window)``."""
        self.open_since = 0
        self.tip_bar = tip_bar
        self.bar: list[np.ndarray] = []
        """The tip's seen bar at each step (centre to one end, m; zero without ``tip_bar``)."""
        self._bar_seen = np.zeros(2)

    def __call__(self, k: int, sample: dict[str, Any], frame: np.ndarray | None) -> bool:
        sw = np.asarray(sample["switches"], bool)
        self.t.append(float(sample["t"]))
        self.sw.append(sw)
        for name in self.vis:
            self.vis[name].append(np.asarray(sample["vision"][name], float))
        if self.tip_bar is not None and frame is not None:
            half = np.asarray(self.tip_bar(frame), float)
            if np.all(np.isfinite(half)):
                self._bar_seen = half
        self.bar.append(self._bar_seen.copy())
        if sw.any() and k > 0 and not self.sw[-2].any() and self.open_since >= 2:
            self.pending.append(k)
        self.open_since = 0 if sw.any() else self.open_since + 1
        stop = False
        while self.pending and k - self.pending[0] >= self.n_after:
            onset = self.pending.pop(0)
            dec, window = self._judge(onset, k)
            self.decisions.append((onset, dec, window))
            if self.stop_on_tip and dec.source == "stick_tip":
                stop = True
            if self.max_judged is not None and len(self.decisions) >= self.max_judged:
                stop = True
        return stop

    def _judge(self, onset: int, now: int) -> tuple[Decision, dict[str, Any]]:
        lo = max(0, onset - self.n_before)
        sl = slice(lo, now + 1)
        t = np.asarray(self.t[sl])
        touch = np.asarray(self.sw[sl], float)
        touch[: onset - lo] = 0.0  # the onset is this hit's first closed step
        target = np.asarray(self.vis["target"][sl])
        cands: dict[str, Any] = {}
        for name in ("hand", "stick_tip"):
            seen = np.asarray(self.vis[name][sl])
            if name == "stick_tip" and self.tip_bar is not None:
                seen = nearest_on_bar(seen, np.asarray(self.bar[sl]), target)
            d, phi = distance_and_direction(seen, target)
            cands[name] = (d, phi)
        decision = self.mem.rationalize(t, touch, cands)
        window = {
            "t": t - self.t[onset],
            "touch": touch,
            "d_tip": cands["stick_tip"][0],
            "d_hand": cands["hand"][0],
            "phi_tip": cands["stick_tip"][1],
        }
        if decision.recalled is not None:
            window["d_recalled"] = decision.recalled.d_hat
            window["phi_recalled"] = decision.recalled.phi_hat
        return decision, window


def own_lag(
    mem: VisuotactileMemory,
    reaches: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
    dt: float,
    before_s: float,
    after_s: float,
) -> float:
    """The median best lag of the memory's recall on the robot's own on-time touches, s.

    Each reach ``(t, d, phi, touch)`` (times s, (T,); the hand's distance m and approach direction
    rad, (T,); switches, (T, 2)) is judged as :class:`HitJudge` judges a hit: the window from
    ``before_s`` before its first touch to ``after_s`` after it, the hand the only candidate.  The
    hand made these touches, so their lag is the recall's own timing offset (0 if none is defined).
    """
    lags = []
    n_before, n_after = int(round(before_s / dt)), int(round(after_s / dt))
    for t, d, phi, touch in reaches:
        closed = np.asarray(touch, float).reshape(len(t), -1)
        on = np.flatnonzero(closed.any(axis=1))
        if len(on) == 0:
            continue
        lo, hi = max(0, int(on[0]) - n_before), min(len(t), int(on[0]) + n_after + 1)
        dec = mem.rationalize(t[lo:hi], closed[lo:hi], {"hand": (d[lo:hi], phi[lo:hi])})
        lags.append(dec.details["hand"].lag_s)
    lags = [x for x in lags if np.isfinite(x)]
    return float(np.median(lags)) if lags else 0.0
