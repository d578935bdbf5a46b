"""Beyond the paper: tools of other shapes (a bent stick, a rake), studied in the run of the paper's stick.

After the paper's protocol (steps 1-4 with ``tool.shape``, the headline) the robot is handed each
shape of ``study.shapes`` in turn: the same body with that tool in the hand (a new MuJoCo model, the
same calibrated camera), and the same bare-hand memory of step 1.  For each tool:

* incorporation by the paper's mechanism, the timing of sight and touch (step 2,
  :func:`~.protocol.swing_stick`): a hit at the tool's working end must be rationalized;
* the same swing with touch ``study.delays_s`` late (each >= 0.5 s) must not incorporate it
  (:func:`~.controls.delay_touch`);
* ``J_c`` learned by joint babbling (step 3, :func:`~.protocol.learn_controller`): as a function of
  posture (:mod:`bodyschema.models.posture_jacobian`) unless the tool is straight, the constant
  perceptron learning beside it from the same pairs (its failure on a bent tool is measured);
* reaching ``study.n_test_targets`` targets drawn uniformly where only that tool reaches (step 4,
  :func:`~.protocol._test_reach`), graded by MuJoCo's contacts at the working end.

``J_c``'s error is measured over ``study.eval_postures`` postures whose working end lies uniformly
over the tool's zone, against MuJoCo's ``J_h^-1 J_s`` (``mj_jacSite``, :func:`~.grading.jc_truth`).
:func:`tool_metrics` reports every tool, the headline's included, as ``<metric>_by_tool``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from bodyschema.behaviour import effectors
from bodyschema.config import apply_overrides
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.experiments import registry
from bodyschema.experiments.tool_use import metrics
from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.experiments.tool_use.controls import delay_touch
from bodyschema.experiments.tool_use.grading import Witness, draw_tool_targets, jc_truth
from bodyschema.experiments.tool_use.records import ControllerLearning, DelayTrial, Swinging, TestReach
from bodyschema.experiments.tool_use.rig import Rig
from bodyschema.models.visuotactile_memory import VisuotactileMemory
from bodyschema.rng import RngStreams

__all__ = ["Steps", "JcEval", "ToolStudy", "evaluate_jc", "study_tools", "tool_metrics", "merge"]


@dataclass(frozen=True)
class Steps:
    """The protocol's steps the study repeats with each tool (:mod:`.protocol` hands them over, so
    that it can run the study without the two modules importing each other)."""

    arm_config: Callable[[ToolUseConfig], Any]
    workspace: Callable[[ToolUseConfig], Any]
    swing_stick: Callable[..., Swinging]
    learn_controller: Callable[..., ControllerLearning]
    test_reach: Callable[..., TestReach]


@dataclass
class JcEval:
    """``J_c`` against MuJoCo's at postures over the tool's zone (*graded*).

    Attributes:
        thetas: The postures, shape (N, 2), rad.
        truth: MuJoCo's ``J_h^-1 J_s`` there, shape (N, 2, 2).
        error: Relative Frobenius error of the ``J_c`` the robot reaches with, shape (N,).
        error_constant: The same for the constant perceptron's ``J_c``, shape (N,).
    """

    thetas: np.ndarray
    truth: np.ndarray
    error: np.ndarray
    error_constant: np.ndarray


@dataclass
class ToolStudy:
    """One tool's records: the swing, the late-touch swings, the learned J_c, the reaches, the J_c check."""

    shape: str
    swing: Swinging
    late: list[DelayTrial]
    learned: ControllerLearning | None
    tests: list[TestReach]
    jc: JcEval | None
    robot_time_s: float


def _rel(jc: np.ndarray, truth: np.ndarray) -> np.ndarray:
    return np.linalg.norm(jc - truth, axis=(-2, -1)) / np.linalg.norm(truth, axis=(-2, -1))


def evaluate_jc(
    arm: Witness, cfg: ToolUseConfig, learned: ControllerLearning, rng: np.random.Generator, n: int
) -> JcEval:
    """Grade a learned ``J_c`` against MuJoCo's over ``n`` postures of the tool's zone."""
    thetas, truth = jc_truth(arm, cfg, rng, n)
    const = np.broadcast_to(learned.jc, truth.shape)
    used = learned.model.jc(thetas) if learned.model is not None else const
    return JcEval(thetas, truth, _rel(used, truth), _rel(const, truth))


def _tool_reaches(
    steps: Steps,
    rig: Rig,
    learned: ControllerLearning | None,
    rng: np.random.Generator,
    n: int,
    ctx: registry.RunContext,
) -> list[TestReach]:
    """Reach ``n`` targets only the tool reaches (hand or tool or none decided by internal simulation)."""
    cfg = rig.cfg
    targets, margins = draw_tool_targets(cfg, rig.limits, rng, n)
    stick = None
    if learned is not None:
        jc = learned.model.jc if learned.model is not None else learned.jc
        stick = effectors.tool_effector(cfg.arm.l1, cfg.arm.l2, jc)
    out = []
    with ctx.phase(f"study {cfg.tool.shape}: reaching", total=len(targets)) as ph:
        for target, margin in zip(targets, margins, strict=True):
            out.append(steps.test_reach(rig, target, "stick", stick))
            out[-1].margin_m = float(margin)
            ph.advance()
    return out


def _study_one(
    steps: Steps,
    shape: str,
    cfg: ToolUseConfig,
    mem: VisuotactileMemory,
    track: Callable[[Any], Any],
    streams: RngStreams,
    ctx: registry.RunContext,
) -> ToolStudy:
    """Steps 2, 2b (late touch only), 3 and 4 with the tool ``shape`` in the hand."""
    st = cfg.study
    scfg = apply_overrides(
        cfg,
        {
            "tool.shape": shape,
            "protocol.delay_sweep_s": list(st.delays_s),
            "protocol.hits_per_delay": st.hits_per_delay,
            "protocol.jacobian_episodes": st.jacobian_episodes,
            "protocol.babble_centre_deg": list(st.babble_centre_deg),
        },
    )
    sub = streams.child(f"tool-{shape}")
    with PlanarArm(steps.arm_config(scfg), lens=cfg.camera, rng=sub["camera"]) as body:
        arm = Witness(body)
        rig = Rig(arm, track(arm), scfg, steps.workspace(scfg), None)
        swing = steps.swing_stick(rig, mem, sub["swing"], ctx)
        late = delay_touch(rig, mem, swing, sub, ctx)
        learned = steps.learn_controller(rig, sub["babbling"], ctx) if swing.incorporated else None
        tests = _tool_reaches(steps, rig, learned, sub["targets"], st.n_test_targets, ctx)
        jc = evaluate_jc(arm, scfg, learned, sub["jc-eval"], st.eval_postures) if learned else None
        robot_s = float(arm.time)
    return ToolStudy(shape, swing, late, learned, tests, jc, robot_s)


def study_tools(
    steps: Steps,
    cfg: ToolUseConfig,
    mem: VisuotactileMemory,
    track: Callable[[Any], Any],
    streams: RngStreams,
    ctx: registry.RunContext,
) -> list[ToolStudy]:
    """Study every shape of ``study.shapes`` other than ``tool.shape`` (see the module docstring).

    Args:
        steps: The protocol's steps.
        cfg: The run's configuration.
        mem: The bare-hand memory of step 1.
        track: Makes the marker tracker for a body (the calibrated camera, tracked on that body's clock).
        streams: The run's streams (each tool draws from its own child ``tool-<shape>``).
        ctx: The run context.
    """
    shapes = [s for s in cfg.study.shapes if s != cfg.tool.shape]
    return [_study_one(steps, s, cfg, mem, track, streams, ctx) for s in shapes]


def _late(trials: list[DelayTrial], min_delay_s: float) -> tuple[int, int]:
    """Hits judged with touch at least ``min_delay_s`` late, and how many were taken as tool hits."""
    late = [t for t in trials if t.delay_s >= min_delay_s]
    return sum(len(t.to_tip) for t in late), sum(sum(int(ok) for ok in t.to_tip) for t in late)


def _entry(s: ToolStudy, cfg: ToolUseConfig) -> dict[str, Any]:
    """One tool's numbers (every ``*_by_tool`` metric's value for it)."""
    inc = metrics.incorporation(s.swing, cfg.memory.delay_s)[0]
    prec = metrics.tip_precision(s.swing, s.late)[0]
    judged, taken = _late(s.late, cfg.protocol.decoy_min_delay_s)
    stick = [t for t in s.tests if t.zone == "stick"]
    return {
        "stick_incorporated": inc["stick_incorporated"],
        "incorporation_sim_time_s": inc["incorporation_sim_time_s"],
        "incorporation_tip_precision": prec["incorporation_tip_precision"],
        "late_touch_hits_judged": judged,
        "late_touch_incorporated": taken,
        "jc_relative_error": float(s.jc.error.mean()) if s.jc is not None else None,
        "jc_relative_error_p95": float(np.percentile(s.jc.error, 95)) if s.jc is not None else None,
        "jc_constant_relative_error": float(s.jc.error_constant.mean()) if s.jc is not None else None,
        "tip_reach_success_rate": (
            float(np.mean([t.choice == "stick" and t.tip_touched for t in stick])) if stick else None
        ),
        "tool_test_targets": len(stick),
    }


HIT_COLUMNS = ("delay_s", "taken", "at_tip", "r", "lag_s", "contact_m", "recalled_contact_m", "phi_error_deg")
"""Columns of a tool's ``judged_hits`` series: the touch's injected delay (0 for the step-2 swing), s;
taken as a tool hit; graded at the tip; the stick tip's rationalization: Pearson r, best lag (s), seen
distance at touch and recalled contact distance (m), approach-direction error (deg).  ``judged_reasons``
holds each verdict in ASCII."""


def judged_hits(s: ToolStudy) -> tuple[np.ndarray, np.ndarray]:
    """Every judged hit of a tool (its swing, then its late-touch swings): shape (N, 8) by
    :data:`HIT_COLUMNS`, and each hit's rationalization verdict for the stick tip, shape (N,)."""
    rows: list[tuple[float, bool, bool, Any]] = [
        (0.0, dec.source == "stick_tip", tip, dec.details.get("stick_tip"))
        for (_, dec, _), tip in zip(s.swing.judged, s.swing.at_tip, strict=True)
    ]
    for t in s.late:
        details = t.details or [None] * len(t.to_tip)
        rows += list(zip([t.delay_s] * len(t.to_tip), t.to_tip, t.at_tip, details, strict=True))
    nan = float("nan")
    out = np.array(
        [
            (d, ok, tip)
            + (
                (c.score, c.lag_s, c.contact_distance_m, c.recalled_contact_m, c.phi_error_deg)
                if c
                else (nan,) * 5
            )
            for d, ok, tip, c in rows
        ],
        dtype=float,
    ).reshape(-1, len(HIT_COLUMNS))
    return out, np.array([_ascii(c.reason) if c else "" for *_, c in rows], dtype=str)


def _ascii(text: str) -> str:
    """``text`` as the series file stores strings (ASCII: "±" becomes "+-")."""
    return text.replace("±", "+-").encode("ascii", "replace").decode("ascii")


def _series(s: ToolStudy) -> dict[str, Any]:
    """One tool's figure data: its first reach (planned and executed end paths) and J_c over postures."""
    first = next((t for t in s.tests if t.decision.chosen is not None), s.tests[0] if s.tests else None)
    out = metrics._fig15(first) if first is not None else {}
    if s.jc is not None:
        out.update(jc_thetas=s.jc.thetas, jc_error=s.jc.error, jc_error_constant=s.jc.error_constant)
    out.update(
        test_targets=np.array([t.target for t in s.tests]).reshape(-1, 2),
        test_zone=np.array([t.zone for t in s.tests]),
        test_choice=np.array([t.choice for t in s.tests]),
        test_touched=np.array([t.success for t in s.tests], bool),
        test_tip_touched=np.array([t.tip_touched for t in s.tests], bool),
        test_margin_m=np.array([t.margin_m for t in s.tests], float),
    )
    out["judged_hits"], out["judged_reasons"] = judged_hits(s)
    return out


def tool_metrics(main: ToolStudy, studies: list[ToolStudy], cfg: ToolUseConfig) -> metrics.Out:
    """Every tool's metrics as ``<metric>_by_tool = {shape: value}`` (the headline tool first), and
    each tool's figure data as series ``tool_<shape>``."""
    tools = [main, *studies]
    entries = {s.shape: _entry(s, cfg) for s in tools}
    keys = next(iter(entries.values())).keys()
    m = {f"{k}_by_tool": {shape: e[k] for shape, e in entries.items()} for k in keys}
    m["tools_studied"] = [s.shape for s in tools]
    return m, {f"tool_{s.shape}": _series(s) for s in tools}


def merge(
    m: dict[str, Any], series: dict[str, Any], main: ToolStudy, studies: list[ToolStudy], cfg: ToolUseConfig
) -> float:
    """Add every tool's metrics and series to the run's (in place); return the studied tools' robot time, s.

    For a headline tool other than the straight stick, ``jc_relative_error`` is its error over postures
    (its J_c has no constant theory, ``jc_theory`` is None).
    """
    tm, ts = tool_metrics(main, studies, cfg)
    m.update(tm)
    series.update(ts)
    if cfg.tool.shape != "straight":
        m["jc_relative_error"] = tm["jc_relative_error_by_tool"][cfg.tool.shape]
        m["jc_theory"] = None
    return float(sum(s.robot_time_s for s in studies))
