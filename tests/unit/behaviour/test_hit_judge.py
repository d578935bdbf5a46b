"""Tests of the online stick-hit judge on synthetic streams (no simulation)."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np

from bodyschema.behaviour.hit_judge import HitJudge


class _Memory:
    """Records what it is asked; attributes every touch to the stick tip."""

    def __init__(self) -> None:
        self.calls: list[tuple[np.ndarray, np.ndarray, dict[str, Any]]] = []

    def rationalize(self, t: np.ndarray, touch: np.ndarray, cands: dict[str, Any]) -> Any:
        self.calls.append((t, touch, cands))
        return SimpleNamespace(source="stick_tip", scores={"stick_tip": 1.0}, recalled=None)


def _sample(k: int, touching: bool) -> dict[str, Any]:
    tip = np.array([0.0, 0.30 - 0.005 * min(k, 20)])
    return {
        "t": 0.05 * (k + 1),
        "switches": np.array([touching, False]),
        "vision": {"hand": tip - [0, 0.12], "stick_tip": tip, "target": np.array([0.0, 0.2])},
    }


def test_decides_once_per_onset_after_the_visual_delay() -> None:
    """A touch starting at step 20 is judged exactly at step 20 + delay/dt, with history before it."""
    mem = _Memory()
    judge = HitJudge(mem, dt=0.05, before_s=0.5, after_s=1.5, stop_on_tip=False)  # type: ignore[arg-type]
    for k in range(80):
        judge(k, _sample(k, 20 <= k < 40), None)
        if k < 50:
            assert len(judge.decisions) == 0
    assert [d[0] for d in judge.decisions] == [20]
    t, touch, cands = mem.calls[0]
    assert len(t) == 10 + 30 + 1  # 0.5 s before the onset, 1.5 s after it
    assert touch[:10].sum() == 0 and touch[10:30, 0].all() and not touch[30:, 0].any()
    assert np.isclose(cands["stick_tip"][0][-1], 0.0)  # the tip sits on the target at the end


def test_stops_on_tip_and_ignores_a_held_press() -> None:
    """A continuing press is one onset; stop_on_tip asks to stop at its decision."""
    judge = HitJudge(_Memory(), dt=0.05, before_s=0.5, after_s=0.5, stop_on_tip=True)  # type: ignore[arg-type]
    stops = [judge(k, _sample(k, k >= 5), None) for k in range(30)]
    assert stops.index(True) == 5 + 10 and len(judge.decisions) == 1


def test_a_bar_tip_is_judged_by_its_point_nearest_the_target() -> None:
    """With tip_bar, the tip's distance is from the seen bar's nearest point (here the crossbar's end,
    2.5 cm from its centre, touching the target), held through frames that miss the bar."""
    mem = _Memory()
    seen = iter([np.array([0.025, 0.0])] * 25 + [np.full(2, np.nan)] * 100)
    judge = HitJudge(mem, 0.05, 0.5, 0.5, tip_bar=lambda frame: next(seen))  # type: ignore[arg-type]
    frame = np.zeros((2, 2, 3), np.uint8)
    for k in range(40):
        s = _sample(k, 20 <= k < 30)
        s["vision"]["target"] = np.array([0.025, 0.2])  # beside the centre, at the bar's end
        judge(k, s, frame)
    d_tip, d_hand = mem.calls[0][2]["stick_tip"][0], mem.calls[0][2]["hand"][0]
    assert np.isclose(d_tip[-1], 0.0) and np.isclose(d_hand[-1], np.hypot(0.025, 0.12))
    plain = _Memory()
    judge = HitJudge(plain, 0.05, 0.5, 0.5)  # type: ignore[arg-type]
    for k in range(40):
        s = _sample(k, 20 <= k < 30)
        s["vision"]["target"] = np.array([0.025, 0.2])
        judge(k, s, frame)
    assert np.isclose(plain.calls[0][2]["stick_tip"][0][-1], 0.025)  # the marker's centre
