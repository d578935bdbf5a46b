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

__all__ = [
    "Trial",
    "Vocabulary",
    "HowFar",
    "BabblingStudy",
    "wilson_interval",
    "rate_with_interval",
    "summarise",
    "modal_codes",
    "profile_series",
    "result",
]

WILSON_Z = 1.959963984540054  # the normal quantile of a two-sided 95 % interval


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
        start: Where the object stood at the start, world (2,) [m] (the experimenter's record).
        holding: Whether the demonstration started with the object in hand (place).
    """

    action: str
    target: str
    speed: float
    observation: Observation
    recalled: str
    demo_effect: str
    robot_effect: str
    start: np.ndarray | None = None
    holding: bool = False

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


def wilson_interval(successes: int, n: int, z: float = WILSON_Z) -> tuple[float, float]:
    """Wilson score interval of a binomial rate (95 % by default); ``(nan, nan)`` for ``n = 0``.

    Unlike the normal approximation it stays inside [0, 1] and is not empty at 0 or ``n``
    successes, which matters for the small counts of a robot experiment.
    """
    if n <= 0:
        return (float("nan"), float("nan"))
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    low = 0.0 if successes <= 0 else max(0.0, float(centre - half))  # exact ends, no rounding residue
    high = 1.0 if successes >= n else min(1.0, float(centre + half))
    return (low, high)


def rate_with_interval(outcomes: list[bool]) -> dict[str, Any]:
    """``{"rate", "ci": [low, high], "n"}`` of a list of successes (Wilson 95 %)."""
    n, k = len(outcomes), int(sum(bool(x) for x in outcomes))
    low, high = wilson_interval(k, n)
    return {"rate": k / n if n else None, "ci": [low, high] if n else None, "n": n}


@dataclass
class HowFar:
    """Success of demonstrators unlike the default: (kind, name, rate, outcomes) per condition."""

    kinds: list[str] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    rates: list[float] = field(default_factory=list)
    outcomes: list[list[bool]] = field(default_factory=list)
    ious: list[float | None] = field(default_factory=list)
    default_iou: float | None = None

    def by_condition(self) -> dict[str, dict[str, Any]]:
        """``{"<kind> <name>": {"rate", "ci", "n"}}`` of every condition studied."""
        return {
            f"{kind} {name}": rate_with_interval(out)
            for kind, name, out in zip(self.kinds, self.names, self.outcomes, strict=True)
        }

    def iou_by_condition(self) -> dict[str, float | None]:
        """The mean own-body mask IoU graded while each condition's demonstrations were watched."""
        names = [f"{k} {n}" for k, n in zip(self.kinds, self.names, strict=True)]
        return {"default": self.default_iou, **dict(zip(names, self.ious, strict=True))}

    def summary(self) -> dict[str, dict[str, float]]:
        out: dict[str, dict[str, float]] = {}
        for kind, name, rate in zip(self.kinds, self.names, self.rates, strict=True):
            out.setdefault(kind, {})[name] = rate
        return out

    def series(self) -> dict[str, np.ndarray]:
        if not self.rates:
            return {}
        return {"kind": np.array(self.kinds), "name": np.array(self.names), "rate": np.array(self.rates)}


@dataclass
class BabblingStudy:
    """Mirroring through a babbled vocabulary: success per demonstration at each vocabulary size.

    Attributes:
        sizes: Numbers of babbled actions whose vocabulary was tried (ascending).
        stored: Pairs stored in each of those vocabularies.
        outcomes: Per demonstration, success at each size.
        codes: The babbled codes, in order (the paper's notation).
    """

    sizes: list[int] = field(default_factory=list)
    stored: list[int] = field(default_factory=list)
    outcomes: list[list[bool]] = field(default_factory=list)
    codes: list[str] = field(default_factory=list)

    def by_size(self) -> dict[str, dict[str, Any]]:
        """``{"<k>": {"rate", "ci", "n", "stored"}}`` for every vocabulary size ``k``."""
        out = {}
        for i, k in enumerate(self.sizes):
            out[str(k)] = {**rate_with_interval([o[i] for o in self.outcomes]), "stored": self.stored[i]}
        return out

    def final(self) -> dict[str, Any]:
        """Success with the whole babbled vocabulary (``rate`` None when the study did not run)."""
        if not self.sizes:
            return {"rate": None, "ci": None, "n": 0}
        return rate_with_interval([o[-1] for o in self.outcomes])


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


def _onsets(grades: Grader) -> dict[str, Any]:
    """The default stream's onset metrics, and every condition's."""
    by = {k: v.metrics() for k, v in grades.streams.items()}
    default = by.get("default", {})
    return {
        "onset_detection_rate": default.get("onset_detection_rate"),
        "false_onsets_per_min": default.get("false_onsets_per_min"),
        "stream_minutes": default.get("stream_minutes"),
        "onsets_by_condition": by,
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
    babbled: BabblingStudy | None = None,
) -> RunResult:
    """The run's record: metrics (``metrics.json``) and series (``series.h5``)."""
    summary = summarise(trials, actions)
    seen = [(t.action, t.observation.code.ravel()) for t in trials if t.observation.code is not None]
    iou, err = grades.iou, grades.hand_err
    default = rate_with_interval([t.success for t in trials])
    metrics: dict[str, Any] = {
        "mirroring_success_rate": summary["success_rate"],
        "mirroring_success_ci": default["ci"],
        "mirroring_success_n": default["n"],
        "mirroring_success_by_condition": {"default": default, **how_far.by_condition()},
        "mirroring_success_by_action": summary["by_action"],
        "recognition_confusion": summary["confusion"],
        "recognition_rate": summary["recognition_rate"],
        "demonstration_effect_rate": summary["demo_effect_rate"],
        "not_recognised": summary["not_recognised"],
        "targets_left_view": int(sum(t.observation.left_view for t in trials)),
        "body_mask_iou": _mean(iou),
        "body_mask_iou_by_condition": how_far.iou_by_condition(),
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
    metrics.update(_onsets(grades))
    babbled = babbled or BabblingStudy()
    final = babbled.final()
    metrics["babbling_mirroring_success_rate"] = final["rate"]
    metrics["babbling_mirroring_success_ci"] = final["ci"]
    metrics["babbling_success_by_actions"] = babbled.by_size()
    metrics["babbling_codes"] = list(babbled.codes)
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
        "object_track": grades.object_track("default"),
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
