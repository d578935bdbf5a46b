"""Metrics and series of the action-mirroring experiment, from the protocol's records.

The records are :class:`Trial` (one demonstration, its observation, recall and the robot's
execution), :class:`Vocabulary` (the robot's own actions) and :class:`HowFar` (the robustness
study); :func:`result` assembles them with the grader's measurements into the run's
:class:`~bodyschema.results.RunResult` (the keys of ``metrics.json`` and ``series.h5``).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.experiments.action_mirroring.grading import Grader
from bodyschema.experiments.action_mirroring.session import Session
from bodyschema.perception.action_observer import Observation
from bodyschema.results import RunResult

__all__ = ["Trial", "Vocabulary", "HowFar", "summarise", "modal_codes", "profile_series", "result"]


@dataclass
class Trial:
    """One demonstration and the robot's mirrored execution.

    Attributes:
        action: The action demonstrated.
        target: The object acted on.
        speed: The demonstrator's speed factor.
        observation: What the robot observed.
        recalled: The recalled action's (graded) name, ``"none"`` if nothing was recalled.
        demo_effect: The demonstration's effect on the object (graded from the scene).
        robot_effect: The robot's execution's effect.
    """

    action: str
    target: str
    speed: float
    observation: Observation
    recalled: str
    demo_effect: str
    robot_effect: str

    @property
    def success(self) -> bool:
        """The robot's execution had the demonstration's effect (and the demonstration had one)."""
        return self.demo_effect != "none" and self.robot_effect == self.demo_effect


@dataclass
class Vocabulary:
    """The robot's own actions, observed and stored in the mirror.

    Attributes:
        effects: (name, graded effect) of every kept execution.
        codes: (name, vision code (6,)) of every stored pair.
        profiles: Feature profiles of the first observation of each action.
        touch: Finger touch ``T_i`` beside ``d_e`` for the first observation of each action.
    """

    effects: list[tuple[str, str]] = field(default_factory=list)
    codes: list[tuple[str, np.ndarray]] = field(default_factory=list)
    profiles: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    touch: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)


@dataclass
class HowFar:
    """Success rates of demonstrators unlike the default: (kind, name, rate) per condition."""

    kinds: list[str] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    rates: list[float] = field(default_factory=list)

    def summary(self) -> dict[str, dict[str, float]]:
        out: dict[str, dict[str, float]] = {}
        for kind, name, rate in zip(self.kinds, self.names, self.rates, strict=True):
            out.setdefault(kind, {})[name] = rate
        return out

    def series(self) -> dict[str, np.ndarray]:
        if not self.rates:
            return {}
        return {"kind": np.array(self.kinds), "name": np.array(self.names), "rate": np.array(self.rates)}


def summarise(trials: list[Trial], actions: list[str]) -> dict[str, Any]:
    """Success by action, the recognition confusion matrix and the rates of Table IV."""
    by = {a: [t for t in trials if t.action == a] for a in actions}
    rate = {a: (float(np.mean([t.success for t in v])) if v else None) for a, v in by.items()}
    conf = {a: dict(Counter(t.recalled for t in v)) for a, v in by.items()}
    labels = [*actions, "none"]
    matrix = [[conf[a].get(b, 0) for b in labels] for a in actions]
    return {
        "success_rate": float(np.mean([t.success for t in trials])) if trials else None,
        "by_action": rate,
        "confusion": {"labels": labels, "rows": list(actions), "matrix": matrix},
        "recognition_rate": float(np.mean([t.recalled == t.action for t in trials])) if trials else None,
        "demo_effect_rate": float(np.mean([t.demo_effect == t.action for t in trials])) if trials else None,
        "not_recognised": int(sum(t.recalled == "none" for t in trials)),
    }


def modal_codes(pairs: list[tuple[str, np.ndarray]]) -> dict[str, dict[str, list[int]]]:
    """The most frequent vision code of each name, as Table III's (initial, final) rows."""
    out = {}
    for label in dict.fromkeys(p[0] for p in pairs):
        rows = [tuple(int(x) for x in c) for name, c in pairs if name == label]
        best = Counter(rows).most_common(1)[0][0]
        out[label] = {"initial": list(best[:3]), "final": list(best[3:])}
    return out


def profile_series(o: Observation) -> dict[str, np.ndarray]:
    """An observation's feature profile (Fig. 13), time from the action's start."""
    p = o.profile
    assert p is not None
    return {"t": p.t - p.t[0], "d_e": p.d_e, "d_n": p.d_n, "d_f": p.d_f, "v_t": p.v_t, "v_e": p.v_e}


def _mean(values: list[float]) -> float | None:
    return float(np.mean(values)) if values else None


def _trial_series(trials: list[Trial]) -> dict[str, np.ndarray]:
    codes = [t.observation.code.ravel() if t.observation.code is not None else np.full(6, -1) for t in trials]
    return {
        "action": np.array([t.action for t in trials]),
        "recalled": np.array([t.recalled for t in trials]),
        "success": np.array([t.success for t in trials]),
        "speed": np.array([t.speed for t in trials]),
        "codes": np.array(codes),
    }


def result(
    seed: int,
    actions: list[str],
    fig9: dict[str, Any],
    ident: dict[str, Any],
    vocab: Vocabulary,
    trials: list[Trial],
    how_far: HowFar,
    grades: Grader,
    session: Session,
    wall: float,
) -> RunResult:
    """The run's record: metrics (``metrics.json``) and series (``series.h5``)."""
    summary = summarise(trials, actions)
    seen = [(t.action, t.observation.code.ravel()) for t in trials if t.observation.code is not None]
    iou, err = grades.iou, grades.hand_err
    metrics: dict[str, Any] = {
        "mirroring_success_rate": summary["success_rate"],
        "mirroring_success_by_action": summary["by_action"],
        "recognition_confusion": summary["confusion"],
        "recognition_rate": summary["recognition_rate"],
        "demonstration_effect_rate": summary["demo_effect_rate"],
        "not_recognised": summary["not_recognised"],
        "body_mask_iou": _mean(iou),
        "hand_tracking_error_px": _mean(err),
        "hand_tracking_error_median_px": float(np.median(err)) if err else None,
        "object_identification_rate": ident["rate"],
        "object_localisation_error_px": float(np.mean(ident["errors"])) if len(ident["errors"]) else None,
        "object_out_of_view_rejected": ident["out_of_view_rejected"],
        "visual_codes": modal_codes(vocab.codes),
        "visual_codes_human": modal_codes(seen),
        "self_action_success_rate": _mean([e[1] == e[0] for e in vocab.effects]),
        "vocabulary_size": len(session.mirror),
        "visuomotor_samples": len(session.reach),
        "frames_rendered": session.frames,
        "robustness": how_far.summary(),
    }
    human: dict[str, dict[str, np.ndarray]] = {}
    for t in trials:
        if t.action not in human and t.observation.profile is not None:
            human[t.action] = profile_series(t.observation)
    series: dict[str, Any] = {
        "fig9": {k: np.asarray(v) for k, v in fig9.items()},
        "profiles_robot": vocab.profiles,
        "touch_robot": vocab.touch,
        "profiles_human": human,
        "trials": _trial_series(trials),
        "robustness": how_far.series(),
        "identification_errors_px": ident["errors"],
    }
    return RunResult(
        experiment="action-mirroring",
        seed=seed,
        config={},
        metrics=metrics,
        series=series,
        sim_time_s=session.sim_time,
        timings={"wall_s": wall, "speedup": session.sim_time / wall if wall > 0 else None},
    )
