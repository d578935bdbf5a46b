"""Action mirroring: a humanoid discovers its arm, identifies objects and mirrors a demonstrator.

Paper: "Active perception and action mirroring of the own and the others' actions"
(``shared/papers/002_3ba0d73ae30e8ca9.txt``).  Every step runs from rendered frames, joint angles
and finger taxels; the simulator's ground truth only grades (:mod:`.grading`).

Paper step -> function -> paper section
=======================================

==  =============================================  =====================================  ===================
#   step                                           function                               paper
==  =============================================  =====================================  ===================
1   body discovery: the arm babbles while the      ``protocol.discover_body``             III-B, III-C, Fig. 9
    demonstrator's hand moves on its own; motion   (``behaviour.synergy_babbling``,
    -> ``I_v`` -> ``I_vp`` marks the arm; its      ``perception.own_body.BodyFilter``)
    appearance is stored and finds the body
    without the motion cue
1b  the hand's location at each babbled posture    ``protocol._hand_locations``           IV-C ("a
    (the finger wiggle) -> the visuo-motor         (``perception.own_body.               correspondence
    context                                        hand_from_wiggle``)                    ... hand")
2   object discovery: the robot pushes the         ``protocol.discover_objects``          III-D, Fig. 5, 10
    salient blob (a take decoded through the       (``perception.salience``,
    context); the cue histograms of what moves     ``perception.objects.ObjectMemory``)
    are voted and the principal cluster stored
2b  identification by recursive binary search on   ``grading.Grader.identification_test``  III-D, Fig. 10
    scenes with all objects, against the
    segmentation rendering
3   vocabulary: the robot executes Table II's      ``protocol.build_vocabulary``,         IV-C, Fig. 7,
    codes (or random ones: action babbling),       ``protocol.execute_robot``             Table II, III
    observes itself and stores (vision code,       (``behaviour.synergies``,
    action code) pairs                             ``behaviour.target_states``)
4   mirroring: a person (or the twin) performs     ``stream.demonstration_stream``,       V-C, Table IV
    one continuous stream of demonstrations,       ``protocol.execute_mirrored``
    pauses and other movements; the robot finds    (``demonstrators``,
    onsets and ends from ``d_e`` itself, codes     ``behaviour.person``,
    each window that changed the target, recalls   ``perception.action_observer.
    the nearest stored code and executes it from   ActionObserver.finish_stream``,
    the demonstration's scene (grasping first if   ``models.mirror_memory``)
    its own stored action began in hand)
5   how far (beyond the paper): demonstrators      ``studies.how_far``                    --
    slower/faster, elsewhere, unlike; success
    with its Wilson interval and n per condition
6   babbling without labels (beyond the paper):    ``studies.babbling_study``             IV-C ("the
    random codes stored by what the robot saw      (``protocol.self_action``,             action code can
    and did; the default demonstrations mirrored   ``protocol.execute_mirrored``)         be generated
    again through the first k babbled actions                                             randomly")
==  =============================================  =====================================  ===================

Equations -> where they are implemented
=======================================

- (1) flicker image: ``perception.motion.flicker_image``; (2)-(3) disks and their merging:
  ``perception.motion.merge_disks``, ``segment_motion``; (4)-(5) accumulated motion image:
  ``perception.motion.MotionImage``.
- (6) visuo-proprioceptive correlation map: ``perception.body_filter.CorrelationMap``; the stored
  appearance: ``perception.body_filter.BodyAppearance``.
- (7)-(11) distances and speeds of the visual features: ``perception.action_features.features``;
  Table III's vision code: ``perception.action_features.vision_code``.
- (12) ``T_i``: ``perception.action_features.touch_profile`` (the grasp reflex of
  ``behaviour.synergies.SynergyController`` thresholds the same sum); (13)-(14) the hand's and
  arm's joint speeds are the body's readings (``Humanoid.finger_velocities``,
  ``joint_velocities``); their norm ``|dq/dt|`` feeds eq. (6) and the observer's activity
  (``session.Session.proprio_speed``).
- Table I-II synergy units and codes: ``behaviour.synergies``; target states decoded by the
  visuo-motor context: ``behaviour.target_states``, ``models.visuomotor_context``; Fig. 7's mirror
  (nearest vision code): ``models.mirror_memory``.

Choices where the paper is silent (each is a config field or a named constant):

- effects judged from the scene (MuJoCo state, used only for grading): see :mod:`.grading`;
- the robot's near side is the image border below the view (its own body); the other's near side
  is the border its moving arm enters from;
- with ``robot.vocabulary=babbling`` the robot stores and recalls babbled codes under their own
  names; the grader names them after the effect their executions had, for the confusion matrix;
- the head camera renders 160x120 by default (pixel sizes are given for 320 px and scale), through
  an image pipeline (gain, blur, noise), in a lit scene with shadows and a white mug of the robot's
  colour in view (``config.CameraConfig``, ``config.LitSceneConfig``);
- both arms babble, and the own body after discovery is the appearance's components that moved
  with the joints (``perception.own_body.CorrelatedBody``), not everything of the body's colour;
- the demonstrator is a person with its own body and controller (``demonstrator.kind=person``;
  ``twin`` keeps the robot's twin as a control); a stream's window is an action when it changed
  the target's place (moved it, took it into the hand or set it down), so a hand passing over the
  table or fidgeting is not one; actions back to back are separated by a 1.4 s stillness
  (``stream.BEAT``), which the end of an action (``features.still_time``, 0.8 s) needs; every
  other action is followed by an idle pause; a place puts the object back where the hold found
  it, a take pulls it from there into the demonstrator's half, and the experimenter sets the scene
  again between blocks (``stream``'s docstring says why);
- the near and far points are the border midpoints by default; ``features.sides=approach`` takes
  them from the direction the effector came from (``perception.action_features.approach_points``).

Modules: :mod:`.config` (the nested configs), :mod:`.estimate` (robot time and memory from the
settings), :mod:`.runner` (the steps in order), :mod:`.studies` (steps 5-6), :mod:`.session`
(the run's state and clock), :mod:`.protocol` (steps 1-3 and the robot's executions),
:mod:`.stream` (step 4), :mod:`.demonstrators` (twin or person), :mod:`.grading` (ground truth),
:mod:`.metrics` (the record).
"""

from __future__ import annotations

from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig
from bodyschema.experiments.action_mirroring.estimate import estimate
from bodyschema.experiments.action_mirroring.runner import run
from bodyschema.experiments.registry import Comparison, ExperimentSpec, SweepPreset, register

__all__ = ["ActionMirroringConfig", "run", "SPEC", "PAPER_CODES", "PAPER_SUCCESS"]

# Table III of the paper: (initial, final) x (target-effector, target-near, target-far).
PAPER_CODES = {
    "hold": {"initial": [1, 1, 1], "final": [0, 1, 0]},
    "place": {"initial": [0, 1, 0], "final": [1, 1, 1]},
    "take": {"initial": [1, 1, 1], "final": [1, 0, 1]},
}
# Table IV: success / trials.
PAPER_SUCCESS = {"hold": 0.6, "place": 0.6, "take": 0.8}

SPEC = register(
    ExperimentSpec(
        name="action-mirroring",
        title="Active perception and action mirroring of the own and the others' actions",
        paper_file="002_3ba0d73ae30e8ca9.txt",
        summary=(
            "A two-arm humanoid finds its own arm by visuo-proprioceptive correlation, memorises objects it "
            "moved, codes its own hold/place/take actions by their visual effect on the object, and "
            "mirrors a human demonstrator's actions by recalling the nearest stored vision code; success "
            "is judged from the scene."
        ),
        config_cls=ActionMirroringConfig,
        run=run,
        estimate=estimate,
        figures="bodyschema.plots.action_mirroring",
        sweep_presets=(
            SweepPreset(
                "speed",
                ("demonstrator.speed_scale=0.5,0.75,1.0,1.5,2.0",),
                "mirroring success against the demonstrator's speed (x nominal)",
            ),
            SweepPreset(
                "side",
                ("demonstrator.side=left,right",),
                "mirroring success with the demonstrator's left or right arm",
            ),
        ),
        comparisons=(
            Comparison(
                "mirroring_success_rate",
                "mirroring success, the person's stream",
                paper=10 / 15,
                target=(">=", 0.9),
            ),
            Comparison("mirroring_success_by_action.hold", "hold", paper=0.6),
            Comparison("mirroring_success_by_action.place", "place", paper=0.6),
            Comparison("mirroring_success_by_action.take", "take", paper=0.8),
            Comparison("body_mask_iou", "own-body mask IoU vs segmentation", target=(">=", 0.8)),
            Comparison("onset_detection_rate", "demonstrations segmented in the stream", target=(">=", 0.95)),
            Comparison("false_onsets_per_min", "false onsets", unit="1/min", target=("<=", 0.5)),
            Comparison("object_identification_rate", "object identification rate", target=(">=", 0.95)),
            Comparison(
                "babbling_mirroring_success_rate",
                "mirroring success through babbled codes",
                target=(">=", 0.7),
            ),
            Comparison("hand_tracking_error_px", "hand tracking error", unit="px"),
        ),
        paper={
            "mirroring_success_rate": 10 / 15,
            "mirroring_success_by_action": PAPER_SUCCESS,
            "visual_codes": PAPER_CODES,
        },
        quick={
            "body.babbling_moves": 40,
            "objects.presentations": 1,
            "objects.queries": 4,
            "robot.trials_per_action": 2,
            "demonstrator.trials_per_action": 2,
            "robustness.trials_per_action": 0,
            "babbling.actions": 4,
            "babbling.checkpoints": 2,
        },
    )
)
