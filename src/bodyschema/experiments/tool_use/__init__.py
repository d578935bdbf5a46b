"""The tool-use experiment: a planar arm incorporates a stick into its body schema by timing.

Paper: "Adaptive body schema for robotic tool-use" (``shared/papers/000_38a265f1fcd792c2.txt``).
The package is a thin assembler of library parts: :mod:`.config` nests the components' configs,
:mod:`.protocol` has one function per paper step (driving the robot through :class:`.rig.Rig`),
:mod:`.grading` holds every use of the simulator's ground truth, :mod:`.metrics` turns the steps'
records (:mod:`.records`) into metrics and series, and the figures are drawn from a saved run by
:mod:`bodyschema.plots.tool_use`.

Paper step -> function -> section
---------------------------------

0. Camera calibration, once, before the experiments: the lens's intrinsics and distortion by
   OpenCV's checkerboard procedure, then the camera-to-body homography on undistorted pixels:
   ``protocol.calibrate`` (``behaviour.calibration``, ``perception.lens_calibration``; sec. 4.1).
1. Temporal integration: bare-hand Bezier reaches from phi = 60, 90, 240, 270 deg, each simulated
   first; the memory learns d[t], phi[t] and switches A, B with vision delayed 1.5 s:
   ``protocol.learn_bare_hand``, one reach ``protocol._hand_reach`` (sec. 5, first experiment;
   Fig. 11).
2. Stick swinging and rationalization: a hit's touch recalls the visual pattern, and a consistent
   stick-tip pattern incorporates the stick: ``protocol.swing_stick``, each hit judged online by
   ``behaviour.hit_judge.HitJudge`` (sec. 5, second experiment; Fig. 12).
2b. Timing control (ours, for the paper's "timing is crucial"): the swing with touch delayed 0-2 s
    behind vision, touches no tracked point caused, and hits with the palm's switch wires crossed
    (right timing, wrong side: only the GNN's recalled direction rejects them); all must be
    rejected: ``controls.delay_touch``, ``controls.poke_decoys``, ``controls.cross_wires`` (sec. 5,
    second experiment: "the visual patterns d[t] and phi[t] are extracted from the NNN through the
    GNN").
3. Controller learning: joint babbling, 50 episodes of 25 s, the perceptron learns J_c^-1 from a
   sample every 500 ms: ``protocol.learn_controller`` (sec. 4.3 and 5, third experiment;
   Figs. 13-14).
4. Reaching with hand or stick: simulate both, take the hand if it can, the stick if only it can,
   else report the target unreachable; execute and grade by the touch:
   ``protocol.reach_hand_or_stick``, one target ``protocol._test_reach`` (sec. 5, fourth
   experiment; Fig. 15).

5. Tools of other shapes (ours, beyond the paper): each shape of ``study.shapes`` (a bent stick, a
   rake) handed to the robot in turn, incorporated by the same timing (step 2), not incorporated
   with touch >= 0.5 s late (2b), its J_c learned as a function of posture (step 3,
   ``models.posture_jacobian``) and used to reach targets only it reaches (step 4); every tool's
   numbers as ``<metric>_by_tool``: :mod:`.study` (tools: ``embodiments.planar_arm_tools``).

:func:`~.protocol.run` executes them in this order (2b right after 2, with the same swing set-up,
before 3; 5 last, on a body per tool) on one arm that is never reset.
``timing.visuotactile_delay_s`` applies the delay to step 2 itself: with a delay the stick must not
be incorporated, and then no J_c is learned and the stick is not used in step 4.

Equation -> where it is implemented
-----------------------------------

* (1)-(2) GNN activation and "augmented Hebbian" learning: ``models.gating_network``.
* (3) integrated touch p[t]: ``models.visuotactile_memory.integrate_touch``.
* (4)-(6) NNN dynamics and the nonmonotone output f, Table 1: ``models.nonmonotone_network``.
* (7) NNN learning (an error-correcting form by default, the printed Hebbian rule as
  ``memory.nnn.rule=hebbian``; both measured in its docstring): ``models.nonmonotone_network``.
* Recall of vision from touch, and rationalization ("the recalled patterns were time-correlated
  with the visual patterns"; the recalled d[t] and the GNN's recalled phi both checked):
  ``models.visuotactile_memory``, ``models.rationalization``.
* (8)-(9) planar kinematics, J_h: ``models.kinematics``; the controller's fast copy
  ``behaviour.effectors.hand_effector``.
* (10)-(12) J_s = J_h J_c: ``models.kinematics.tool_jacobian``, ``behaviour.effectors.tool_effector``.
* (13)-(16) J_c = Theta' Theta^+ and the perceptron that learns J_c^-1: ``models.jacobian_learner``;
  for a tool whose end is off the forearm's axis, J_c(theta) = J_0 + J_h^-1 sum_k phi_k(theta) C_k
  (eq. 14's J_0 and a radial-basis network, ours): ``models.posture_jacobian``; its theory from
  MuJoCo's ``mj_jacSite`` of the hand and the tool's end: ``grading.jc_truth``.
* Bezier paths, internal simulation, the hand-or-stick decision: ``behaviour.paths``,
  ``behaviour.reaching``; joint babbling and stick swinging: ``behaviour.babbling``.
* d[t] and phi[t] from the camera (Fig. 6): ``perception.approach``, ``perception.markers``.
"""

from __future__ import annotations

from bodyschema.experiments import registry
from bodyschema.experiments.tool_use.config import NAME, ToolUseConfig
from bodyschema.experiments.tool_use.estimate import estimate
from bodyschema.experiments.tool_use.protocol import run

__all__ = ["SPEC", "ToolUseConfig", "run"]

SPEC = registry.register(
    registry.ExperimentSpec(
        name=NAME,
        title="Adaptive body schema for robotic tool-use",
        paper_file="000_38a265f1fcd792c2.txt",
        summary=(
            "A planar arm with a camera and two palm switches learns the timing of sight and touch "
            "with its bare hand, detects from that timing that a held stick touched the target, "
            "learns the stick's Jacobian map J_c by joint babbling, and then reaches targets with "
            "the hand or the stick as internal simulation says; touch whose timing disagrees with "
            "vision must not extend the body schema."
        ),
        config_cls=ToolUseConfig,
        run=run,
        figures="bodyschema.plots.tool_use",
        estimate=estimate,
        sweep_presets=(
            registry.SweepPreset(
                "delay",
                ("timing.visuotactile_delay_s=0.0,0.1,0.25,0.5,1.0",),
                "incorporation rate against the delay between seen and felt contact (s)",
            ),
            registry.SweepPreset(
                "length",
                ("tool.length=0.05,0.1,0.15,0.2,0.25",),
                "incorporation rate and J_c error against stick length (m)",
            ),
        ),
        comparisons=(
            registry.Comparison("stick_incorporated", "stick incorporated into the body schema", paper=True),
            registry.Comparison(
                "incorporation_sim_time_s",
                "robot time to incorporate the stick",
                paper="< 60",
                target=("<=", 60.0),
                unit="s",
            ),
            registry.Comparison("recall_correlation", "recalled vs seen tip distance (Pearson r)"),
            registry.Comparison(
                "jc_relative_error",
                "J_c relative error (learned vs theory)",
                paper="agrees with theory",
                target=("<=", 0.03),
            ),
            registry.Comparison("jc_learned", "J_c learned"),
            registry.Comparison("jc_theory", "J_c theory [[1,0],[k-1,k]]"),
            registry.Comparison("hand_reach_success_rate", "hand reaches that touch", target=(">=", 0.95)),
            registry.Comparison(
                "tool_reach_success_rate",
                "stick reaches to hand-unreachable targets",
                paper="succeeded (Fig. 15)",
                target=(">=", 0.95),
            ),
            registry.Comparison(
                "tip_reach_success_rate",
                "stick reaches that touch with the tip's last cm (MuJoCo contacts)",
                target=(">=", 0.95),
            ),
            registry.Comparison(
                "incorporation_tip_precision",
                "hits taken as tool hits that were tip hits (MuJoCo contacts)",
                target=(">=", 0.95),
            ),
            registry.Comparison(
                "reach_decision_accuracy",
                "hand / stick / none decision accuracy",
                paper="judged correctly",
                target=(">=", 0.98),
            ),
            registry.Comparison(
                "decoy_rejection_rate",
                "touches with wrong timing rejected",
                paper="timing is crucial",
                target=(">=", 0.95),
            ),
            registry.Comparison("vision_error_mm", "vision error (mean)", target=("<=", 3.0), unit="mm"),
        ),
        paper={
            "stick_incorporated": True,
            "incorporation_sim_time_s": "< 60",
            "jacobian_episodes": 50,
        },
        quick={
            "protocol.hand_targets": 2,
            "protocol.jacobian_episodes": 8,
            "jacobian.eta": 0.1,
            "protocol.n_test_targets": 8,
            "protocol.delay_sweep_s": [0.0, 1.0],
            "protocol.hits_per_delay": 2,
            "protocol.delay_swing_max_s": 30.0,
            "protocol.swing_max_s": 60.0,
            "study.jacobian_episodes": 8,
            "study.n_test_targets": 4,
            "study.delays_s": [0.5],
            "study.hits_per_delay": 1,
            "study.eval_postures": 100,
        },
    )
)
