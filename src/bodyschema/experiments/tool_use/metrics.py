"""The tool-use run's metrics and series, from the protocol's step records.

One function per step, each returning ``(metrics, series)``; :func:`assemble` joins them in the
order ``metrics.json`` has always had.  The keys shared with the paper's values
(``stick_incorporated``, ``incorporation_sim_time_s``, ...) are listed in the spec's comparisons.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.experiments.tool_use.grading import jc_theory
from bodyschema.experiments.tool_use.records import (
    ControllerLearning,
    CrossedTrial,
    DelayTrial,
    HandLearning,
    Swinging,
    TestReach,
)
from bodyschema.models.jacobian_learner import relative_error

__all__ = [
    "hand_learning",
    "incorporation",
    "timing_control",
    "tip_precision",
    "direction",
    "controller",
    "tool_reaching",
    "decisions_by_margin",
    "vision",
    "tracking",
    "assemble",
]

Out = tuple[dict[str, Any], dict[str, Any]]
"""``(metrics, series)`` of one step."""


def hand_learning(rec: HandLearning) -> Out:
    """Fig. 11 (the first touching reach from each direction, aligned at contact) and the reach counts."""
    fig11: dict[str, Any] = {}
    for r in rec.reaches:
        key = f"phi{int(r.phi_deg)}"
        if r.touched and key not in fig11:
            on = int(np.argmax(r.touch.any(axis=1)))
            fig11[key] = {"t": r.t - r.t[on], "d": r.d, "phi": r.phi, "touch": r.touch}
    m = {
        "hand_learning_reaches": rec.planned,
        "hand_learning_touches": sum(int(r.touched) for r in rec.reaches),
        "memory_episodes": sum(int(r.stored) for r in rec.reaches),
    }
    return m, {"fig11": fig11}


def incorporation(rec: Swinging, delay_s: float) -> Out:
    """Whether and when the stick was incorporated (``delay_s`` after the tip hit's onset), Fig. 12."""
    judged = rec.judged
    accepted = [j for j in judged if j[1].source == "stick_tip"]
    m: dict[str, Any] = {}
    if accepted:
        onset, dec, window = accepted[0]
        m["incorporation_sim_time_s"] = round(rec.times[onset] - rec.start_s + delay_s, 3)
        m["recall_correlation"] = dec.scores.get("stick_tip")
        fig12 = window
    else:
        m["incorporation_sim_time_s"] = None
        m["recall_correlation"] = None
        fig12 = judged[0][2] if judged else {}
    m["stick_incorporated"] = bool(accepted)
    m["swing_hits_judged"] = len(judged)
    decisions = np.array(
        [
            (rec.times[o] - rec.start_s, d.source == "stick_tip", d.scores.get("stick_tip", np.nan))
            for o, d, _ in judged
        ],
        dtype=float,
    ).reshape(-1, 3)
    return m, {"fig12": fig12, "swing_decisions": decisions}


def timing_control(trials: list[DelayTrial], pokes: list[list[str | None]], decoy_min_delay_s: float) -> Out:
    """Incorporation rate by injected delay, and the decoys (late hits, shaft hits, pokes) rejected."""
    rates: list[float] = []
    decoys = rejected = shaft_hits = 0
    for trial in trials:
        for ok, at_tip in zip(trial.to_tip, trial.at_tip, strict=True):
            if trial.delay_s >= decoy_min_delay_s or not at_tip:
                decoys += 1
                rejected += int(not ok)
                shaft_hits += int(not at_tip and trial.delay_s < decoy_min_delay_s)
        rates.append(sum(int(ok) for ok in trial.to_tip) / len(trial.to_tip) if trial.to_tip else np.nan)
    pokes_felt = pokes_rejected = 0
    for sources in pokes:
        # rejected as a stick touch (a poke next to the palm may rightly be put on the hand)
        not_tip = sum(int(src != "stick_tip") for src in sources)
        decoys += len(sources)
        rejected += not_tip
        pokes_rejected += not_tip
        pokes_felt += len(sources)
    delays = np.asarray([t.delay_s for t in trials], dtype=float)
    m = {
        "decoy_pokes_felt": pokes_felt,
        "decoy_pokes_rejected": pokes_rejected,
        "incorporation_rate_by_delay": {f"{d:g}": r for d, r in zip(delays, rates, strict=True)},
        "decoy_touches": decoys,
        "decoy_shaft_hits": shaft_hits,
        "decoy_rejection_rate": rejected / decoys if decoys else None,
    }
    return m, {"delay_sweep": {"delay_s": delays, "incorporation_rate": np.array(rates)}}


def direction(swing: Swinging, trials: list[DelayTrial], crossed: CrossedTrial) -> Out:
    """The GNN in the loop: hits the recalled approach direction alone rejected, and the crossed-wire hits.

    ``direction_rejections`` counts the judged hits of the whole run (step 2, every delay, the crossed
    wires) whose stick-tip candidate passed every distance test and failed the direction test.
    """
    n = sum(int(dec.rejected_by_direction("stick_tip")) for _, dec, _ in swing.judged)
    n += sum(sum(int(b) for b in t.by_direction) for t in trials) + sum(int(b) for b in crossed.by_direction)
    judged = len(crossed.to_tip)
    m = {
        "direction_rejections": n,
        "crossed_hits_judged": judged,
        "crossed_hits_rejected_rate": sum(int(not ok) for ok in crossed.to_tip) / judged if judged else None,
        "crossed_hits_rejected_by_direction": sum(int(b) for b in crossed.by_direction),
    }
    return m, {}


def tip_precision(swing: Swinging, trials: list[DelayTrial]) -> Out:
    """Of the hits the robot took as stick-tip hits (step 2 and every delay trial), the share MuJoCo's
    contacts put at the stick's last centimetre; and whether the hit that incorporated the stick was one.
    """
    taken = [
        tip for (_, dec, _), tip in zip(swing.judged, swing.at_tip, strict=True) if dec.source == "stick_tip"
    ]
    first = taken[0] if taken else None
    for trial in trials:
        taken += [tip for ok, tip in zip(trial.to_tip, trial.at_tip, strict=True) if ok]
    m = {
        "incorporation_tip_precision": sum(taken) / len(taken) if taken else None,
        "incorporating_hit_at_tip": first,
        "tool_hits_taken": len(taken),
    }
    return m, {}


def controller(rec: ControllerLearning | None, l2: float, stick: float) -> Out:
    """The learned J_c against the true one, and Fig. 13 (learning error at 2 Hz, first episode's paths)."""
    theory = jc_theory(l2, stick)
    m: dict[str, Any] = {
        "jc_learned": rec.jc if rec is not None else None,
        "jc_relative_error": relative_error(rec.jc, theory) if rec is not None else None,
        "jc_theory": theory,
    }
    errors = rec.errors if rec is not None else []
    fig13 = {
        "error": np.concatenate(errors) if errors else np.zeros(0),
        "episode_samples": np.array([len(e) for e in errors], dtype=int),
        "hand": rec.hand if rec is not None else np.zeros((0, 2)),
        "tip": rec.tip if rec is not None else np.zeros((0, 2)),
    }
    return m, {"fig13": fig13}


def _fig15(trial: TestReach) -> dict[str, Any]:
    """The planned stick paths, the executed hand and tip paths, and where the stick touched (graded)."""
    plans = trial.decision.plans.get("stick_tip", [])
    executed = trial.record if trial.decision.chosen is not None else None
    return {
        "target": trial.target,
        "plans_xy": np.concatenate([p.predicted for p in plans] or [np.zeros((0, 2))]),
        "plan_sizes": np.array([len(p.predicted) for p in plans], int),
        "plan_feasible": np.array([p.feasible for p in plans], bool),
        "executed_tip": executed["vision"]["stick_tip"] if executed is not None else np.zeros((0, 2)),
        "executed_hand": executed["vision"]["hand"] if executed is not None else np.zeros((0, 2)),
        "contacts": trial.stick_contacts,
        "contact_at_tip": trial.contact_at_tip,
    }


MARGIN_BINS_M = (0.0, 0.005, 0.01, 0.02, np.inf)
"""Edges of the bins of distance to the nearest zone boundary for ``decision_accuracy_by_margin``, m."""


def _margin_label(lo: float, hi: float) -> str:
    return f">={100 * lo:g}cm" if not np.isfinite(hi) else f"{100 * lo:g}-{100 * hi:g}cm"


def decisions_by_margin(trials: list[TestReach]) -> Out:
    """Decision accuracy against the target's distance to the nearest zone boundary (graded).

    Returns:
        ``decision_accuracy_by_margin``: ``{bin: accuracy or None}``; ``decision_count_by_margin``:
        ``{bin: targets}``; ``decision_accuracy_beyond_1cm``: over targets >= 1 cm from a boundary.
    """
    margin = np.array([t.margin_m for t in trials], dtype=float)
    right = np.array([t.zone == t.choice for t in trials], dtype=bool)
    acc: dict[str, float | None] = {}
    count: dict[str, int] = {}
    for lo, hi in zip(MARGIN_BINS_M[:-1], MARGIN_BINS_M[1:], strict=True):
        sel = (margin >= lo) & (margin < hi)
        acc[_margin_label(lo, hi)] = float(right[sel].mean()) if sel.any() else None
        count[_margin_label(lo, hi)] = int(sel.sum())
    far = margin >= 0.01
    m = {
        "decision_accuracy_by_margin": acc,
        "decision_count_by_margin": count,
        "decision_accuracy_beyond_1cm": float(right[far].mean()) if far.any() else None,
    }
    return m, {}


def tool_reaching(trials: list[TestReach], stick_used: bool) -> Out:
    """Decision accuracy and success rates of the hand-or-stick test (Fig. 15: its first stick target)."""
    truth_a = np.array([t.zone for t in trials])
    choice_a = np.array([t.choice for t in trials])
    ok_a = np.array([t.success for t in trials])
    hand_sel = (truth_a == "hand") & (choice_a == "hand")
    stick_sel = truth_a == "stick"
    none_sel = truth_a == "none"
    m = {
        "reach_decision_accuracy": float(np.mean(truth_a == choice_a)),
        "hand_reach_success_rate": float(ok_a[hand_sel].mean()) if hand_sel.any() else None,
        "tool_reach_success_rate": (
            float(np.mean(ok_a[stick_sel] & (choice_a[stick_sel] == "stick"))) if stick_sel.any() else None
        ),
        "tip_reach_success_rate": (
            float(np.mean([t.choice == "stick" and t.tip_touched for t in trials if t.zone == "stick"]))
            if stick_sel.any()
            else None
        ),
        "unreachable_reported_rate": float(np.mean(choice_a[none_sel] == "none")) if none_sel.any() else None,
        "test_targets_unseen": sum(int(not t.seen) for t in trials),
    }
    first = next((t for t in trials if t.zone == "stick"), None) if stick_used else None
    series = {
        "fig15": _fig15(first) if first is not None else {},
        "test": {
            "targets": np.array([t.target for t in trials]).reshape(-1, 2),
            "truth": truth_a,
            "choice": choice_a,
            "success": ok_a,
            "margin_m": np.array([t.margin_m for t in trials], dtype=float),
        },
    }
    return m, series


def vision(errors_m: np.ndarray, reprojection_px: float | None = None) -> Out:
    """Mean and 95th percentile of the vision error over every recorded frame, mm; the lens
    calibration's RMS reprojection error, px (None without one, ``camera.lens_calibration``)."""
    m = {
        "vision_error_mm": float(1000 * errors_m.mean()) if len(errors_m) else None,
        "vision_error_p95_mm": float(1000 * np.percentile(errors_m, 95)) if len(errors_m) else None,
        "reprojection_error_px": reprojection_px,
    }
    return m, {}


def tracking(counts: dict[str, Any] | None, coast_s: float) -> Out:
    """What the markers' tracks did over the run (:mod:`bodyschema.perception.tracking`), per marker:
    frames it was not found in (``marker_partial_frames`` of them: a blob under
    ``tracking.partial_area`` of its usual area, partly hidden or smeared); the occlusions the track
    bridged (``marker_occlusions``: gaps between two sightings, with at least one frame missing the
    marker, no longer than ``coast_s``) and the longest of them, s; frames bridged by the prediction,
    frames reported lost (a marker absent longer: the stick put away, the target hidden),
    measurements refused by the gate, and restarts after a loss or a refused run.  None without
    tracking (``tracking.enabled``)."""
    if counts is None:
        return {"marker_unseen_frames": None}, {}
    d = {n: c.as_dict() for n, c in counts.items()}
    bridged = {n: [g for g in v["gaps_s"] if g <= coast_s + 1e-9] for n, v in d.items()}
    m: dict[str, Any] = {
        "marker_unseen_frames": {n: int(v["frames"]) - int(v["seen"]) for n, v in d.items()},
        "marker_occlusions": {n: len(g) for n, g in bridged.items()},
        "marker_occlusion_max_s": {n: max(g, default=0.0) for n, g in bridged.items()},
    }
    for key in ("partial", "coasted", "lost", "gated", "reacquired"):
        m[f"marker_{key}_frames" if key != "reacquired" else "marker_reacquisitions"] = {
            n: int(v[key]) for n, v in d.items()
        }
    return m, {}


def assemble(
    cfg: ToolUseConfig,
    hand: HandLearning,
    swing: Swinging,
    delays: list[DelayTrial],
    pokes: list[list[str | None]],
    crossed: CrossedTrial,
    learned: ControllerLearning | None,
    tests: list[TestReach],
    vision_errors_m: np.ndarray,
    reprojection_px: float | None = None,
    track_counts: dict[str, Any] | None = None,
) -> Out:
    """All metrics and series of a run, in ``metrics.json``'s order."""
    parts = [
        hand_learning(hand),
        incorporation(swing, cfg.memory.delay_s),
        timing_control(delays, pokes, cfg.protocol.decoy_min_delay_s),
        tip_precision(swing, delays),
        direction(swing, delays, crossed),
        controller(learned, cfg.arm.l2, cfg.tool.length),
        tool_reaching(tests, learned is not None),
        decisions_by_margin(tests),
        vision(vision_errors_m, reprojection_px),
        tracking(track_counts, cfg.tracking.coast_s),
    ]
    metrics: dict[str, Any] = {}
    series: dict[str, Any] = {}
    for m, s in parts:
        metrics.update(m)
        series.update(s)
    return metrics, series
