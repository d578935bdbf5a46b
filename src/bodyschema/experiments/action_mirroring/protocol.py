"""The action-mirroring protocol: one function per paper step, in the paper's order.

Each step assembles library parts (behaviour, perception, models) on the session's body; the
ground truth it needs for grading comes from :mod:`.grading`, and nothing graded is fed back.
See the package docstring for the map from paper sections to these functions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.behaviour.synergies import SynergyController, action_code, code_text, random_code
from bodyschema.behaviour.synergy_babbling import BabblingMove, CompanionBabbling, SynergyBabbling
from bodyschema.embodiments.humanoid import OBJECTS
from bodyschema.errors import ProtocolError
from bodyschema.experiments.action_mirroring.demonstrators import Demonstrator
from bodyschema.experiments.action_mirroring.grading import Grader
from bodyschema.experiments.action_mirroring.metrics import Vocabulary, profile_series
from bodyschema.experiments.action_mirroring.session import CONTROL_DT, Session
from bodyschema.models.mirror_memory import MirrorMemory
from bodyschema.perception.action_observer import ActionObserver
from bodyschema.perception.objects import cue_channels
from bodyschema.perception.own_body import hand_from_wiggle
from bodyschema.perception.salience import PokedObject, salient_blob

__all__ = [
    "discover_body",
    "discover_objects",
    "execute_robot",
    "build_vocabulary",
    "grasp_first",
    "execute_mirrored",
    "self_action",
]

LEARN_AFTER_MOVES = 4  # the appearance is learned once the correlation map has seen this many moves
WIGGLE_CORRELATION = 0.5  # long-term correlation of the body parts searched for the wiggling hand
MIN_CONTEXT = 3  # fewest (posture, hand location) samples a visuo-motor context decodes from
BODY_SETTINGS = (
    "body.babbling_moves",
    "body.pause_time",
    "body.p_u",
    "body.p_l",
    "body.v_u",
    "body.alpha",
    "body.margin",
    "motion.flicker_threshold",
)


# ---------------------------------------------------------------------------------- 1. body discovery
def discover_body(s: Session, g: Grader) -> dict[str, Any]:
    """Step 1 (Fig. 9): babble the arm, find the body by eq. (6), learn its appearance and the hand.

    The left arm babbles while the demonstrator's hand moves on its own; every frame updates the
    body filter; at each pause the finger wiggle locates the hand, and the (posture, hand location)
    pairs build the visuo-motor contexts.  Returns Fig. 9's images.
    """
    cfg, body = s.cfg, s.body
    rng = s.streams["babbling"]
    s.scene(None, rng)
    cur = body.synergy_coords("left", body.home_point("left"))
    t = s.timing
    babbling = SynergyBabbling(
        rng, cur, t.grasp_height, t.open_width, cfg.body.move_time, cfg.body.pause_time
    )
    mover = Demonstrator(cfg.demonstrator, body).mover(s.streams["independent-mover"])
    other = None
    if cfg.body.arms == "both":  # the right arm babbles in step (its own stream: the left's draws stay)
        other = CompanionBabbling(
            s.streams["babbling-right"], body.synergy_coords("right", body.home_point("right"))
        )
    n = cfg.body.babbling_moves
    n_train = max(2, int(round(cfg.body.train_fraction * n)))
    samples: list[tuple[np.ndarray, tuple[np.ndarray, np.ndarray] | None]] = []
    fig: dict[str, Any] = {}
    clock = 0.0
    with s.ctx.phase("body discovery", n) as ph:
        for i in range(n):
            move = babbling.next_move(i, cur)
            snapshot = i == n_train - 1 and "reference" not in fig
            cur, clock, snap = _babble_move(s, move, mover, clock, i >= LEARN_AFTER_MOVES, snapshot, other)
            fig.update(snap or {})
            samples.append((cur.copy(), move.wiggle_frames()))
            ph.advance()
    workspace = s.body_filter.correlation.long_term_body()
    if not s.appearance.trained:
        raise ProtocolError(
            "body discovery",
            "the correlation map marked no body, so no appearance was learned",
            BODY_SETTINGS,
        )
    _hand_locations(s, samples)
    if len(s.reach) < MIN_CONTEXT or len(s.track) < MIN_CONTEXT:
        raise ProtocolError(
            "body discovery",
            f"the finger wiggle found the hand at {len(s.reach)} table postures and {len(s.track)} postures "
            f"in all (the visuo-motor contexts need {MIN_CONTEXT})",
            BODY_SETTINGS,
        )
    # Fig. 9 (c) and the body IoU on a fresh posture, with the mover's hand in view
    final = body.camera_frame()
    mask = s.appearance.segment(final)
    g.body_iou(mask)
    fig.update(final=final, body_mask=mask, **g.fig9_truth())
    fig["hand_est"] = s.track.forward(cur) if len(s.track) >= 3 else np.full(2, np.nan)
    fig["workspace"] = workspace
    return fig


def _babble_move(
    s: Session,
    move: BabblingMove,
    mover: Any,
    clock: float,
    learn: bool,
    snapshot: bool,
    other: CompanionBabbling | None = None,
) -> tuple[np.ndarray, float, dict[str, Any] | None]:
    """One babbled move and its pause, tick by tick; the body filter sees every frame.

    With ``other``, the right arm babbles in step and ``|dq/dt|`` is taken over both arms.

    Returns:
        The arm's final synergy coordinates, the clock [s], and Fig. 9's snapshot if asked for.
    """
    body = s.body
    steps = int(round(CONTROL_DT / body.timestep))
    t, tick, cur = 0.0, 0, move.start
    snap: dict[str, Any] | None = None
    if other is not None:
        other.next_move()
    while t < move.total - 1e-9:
        t += CONTROL_DT
        clock += CONTROL_DT
        tick += 1
        cur = move.coords(t)
        body.set_arm_target("left", body.posture("left", *cur))
        mover.step(clock)
        if other is not None:
            body.set_arm_target("right", body.posture("right", *other.coords(move, t)))
        body.step(steps)
        if tick % s.frame_every:
            continue
        frame = s.frame()
        fingers = move.fingers(t, frame)
        if fingers is not None:
            body.set_fingers("left", fingers)
        joints = [body.joint_velocities("left")]
        if other is not None:
            joints.append(body.joint_velocities("right"))
        speed = float(np.linalg.norm(np.concatenate(joints)))
        seen = s.body_filter.observe(frame, speed, correlate=move.arm_only(t), learn=learn)
        if seen and snapshot and snap is None and t > move.move_time * 0.8:
            snap = {"reference": frame, **s.body_filter.snapshot()}
    s.sim_time += move.total
    return cur, clock, snap


def _hand_locations(
    s: Session, samples: list[tuple[np.ndarray, tuple[np.ndarray, np.ndarray] | None]]
) -> None:
    """The hand's location at every pause (the finger wiggle) -> the visuo-motor contexts."""
    grasp_h = s.timing.grasp_height
    for coords, frames in samples:
        if frames is None:
            continue
        before, after = frames
        own = s.body_filter.own_mask(after, WIGGLE_CORRELATION)  # parts that moved with the joints
        hp = hand_from_wiggle(
            before, after, own, s.streams["motion"], s.parts.motion, s.parts.observer.body_dilate
        )
        if hp is None:
            continue
        s.track.add(coords, hp)
        if abs(coords[2] - grasp_h) < 1e-6:
            s.reach.add(coords[:2], hp)


# ---------------------------------------------------------------------------------- 2. objects
def discover_objects(s: Session) -> None:
    """Step 2 (Fig. 5, 10): push each object seen as the salient blob; memorise its voted cues."""
    rng = s.streams["objects"]
    with s.ctx.phase("objects", len(OBJECTS)) as ph:
        for name in OBJECTS:
            hists: list[np.ndarray] = []
            size = (12, 12)
            for _ in range(s.cfg.objects.presentations):
                s.scene(name, rng)
                frame = s.body.camera_frame()
                ch = cue_channels(frame, s.memory.params)
                blob = salient_blob(ch, s.appearance.segment(frame), s.parts.salience.min_area)
                if blob is None:
                    continue
                centre, size = blob
                _poke(s, centre, frame, hists)
            if hists:
                s.memory.memorise(name, np.stack(hists), size, rng)
            ph.advance()


def _poke(s: Session, centre: np.ndarray, frame: np.ndarray, hists: list[np.ndarray]) -> None:
    """Push the blob seen at ``centre`` (a take decoded on it); vote the cues of what moves."""
    ctl = s.robot_controller()
    dec = s.decoder(centre)
    ctl.start(action_code("take"), lambda state, c: np.asarray(dec(state, c, False)))
    p = s.parts
    poked = PokedObject(
        centre, frame, s.appearance, s.memory.params, p.motion, p.salience, s.streams["motion"]
    )

    def on_frame(fr: np.ndarray, t: float) -> None:
        h = poked.add(fr)
        if h is not None:
            hists.append(h)

    s.simulate([ctl], on_frame)


# ---------------------------------------------------------------------------------- the robot acts
def execute_robot(
    s: Session,
    g: Grader,
    code: Any,
    target: str,
    holding: float | None,
    observer: ActionObserver | None,
    log: dict[str, list[Any]] | None = None,
    grade: bool = True,
) -> SynergyController:
    """The robot executes ``code`` on ``target`` (observing itself when ``observer`` is given).

    The target is located in the first frame; arm states are decoded through the visuo-motor
    context; the own hand is predicted by the context and refined on the body mask.  With
    ``grade`` the observed hand and body mask are graded (the default metrics' samples).
    """
    ctl = s.robot_controller()
    if holding is not None:
        ctl.set_holding(True, holding)
    det = s.memory.locate(s.body.camera_frame(), target)
    dec = s.decoder(det.position if det is not None else None)
    ctl.start(code, lambda state, c: dec(state, c, ctl.holding))
    if observer is not None:
        observer.begin(target, "self")
    k = [0]

    def on_frame(fr: np.ndarray, t: float) -> None:
        if observer is not None:
            observer.add(fr, t, own_hand=s.track.forward(ctl.coords), joint_speed=s.proprio_speed())
            if grade:
                g.hand_error(observer.last_effector)
            if grade and k[0] % 10 == 5 and observer.last_body is not None:
                g.body_iou(observer.last_body)
        if log is not None:
            log["t"].append(t)
            log["touch"].append(s.body.finger_touch("left").sum(axis=1))
        k[0] += 1

    # unwatched (a mirrored action or the grasp before it, graded by the scene only): the robot
    # uses no frame of it, so none is rendered unless the run keeps a video
    watched = observer is not None or log is not None or s.ctx.video
    s.simulate([ctl], on_frame if watched else None)
    return ctl


# ---------------------------------------------------------------------------------- 3. vocabulary
def build_vocabulary(s: Session, g: Grader) -> Vocabulary:
    """Step 3 (section IV-C, Fig. 7): execute codes, observe them, store (vision code, action code)."""
    cfg = s.cfg
    rng = s.streams["vocabulary"]
    out = Vocabulary()
    jobs: list[tuple[str, Any]] = []
    if cfg.robot.vocabulary == "manual":
        for a in cfg.actions:
            jobs += [(a, action_code(a))] * cfg.robot.trials_per_action
    else:
        for _ in range(cfg.robot.babbling_codes):
            jobs.append(("", random_code(rng, 3, "L")))
    with s.ctx.phase("vocabulary", len(jobs)) as ph:
        for label, code in jobs:
            self_action(s, g, label, code, rng, out)
            ph.advance()
    if len(s.mirror) == 0:
        raise ProtocolError(
            "vocabulary",
            "no self-executed action gave a vision code: the mirror has nothing to recall",
            (
                "robot.trials_per_action",
                "robot.babbling_codes",
                "features.start_distance",
                "features.still_time",
                "features.effector_threshold",
            ),
        )
    return out


def self_action(
    s: Session,
    g: Grader,
    label: str,
    code: Any,
    rng: np.random.Generator,
    out: Vocabulary,
    mirror: MirrorMemory | None = None,
    motion_rng: np.random.Generator | None = None,
    grade: bool = True,
    hold_first: bool | None = None,
) -> None:
    """One self-executed action, observed by the robot itself; ``label`` is "" for a babbled code.

    The pair is stored in ``mirror`` (the session's by default); ``motion_rng`` samples the
    observer's motion points (the session's motion stream by default); ``grade=False`` keeps
    its hand and body-mask grades out of the default metrics (the babbling study's actions).
    ``hold_first`` (babbling): whether the robot grasps the object before the code; ``None``
    decides as for a fresh babble (a code that starts at the target, a third of the time).
    """
    mirror = s.mirror if mirror is None else mirror
    target = OBJECTS[int(rng.integers(len(OBJECTS)))]
    if hold_first is not None and not label:
        start_holding = bool(hold_first)
    else:
        start_holding = (
            code[0][0] == "LA"
            and code[0][1] == "TA"
            and (label == "place" or (not label and rng.random() < 0.33))
        )
    s.scene(target, rng)
    opening = grasp_first(s, g, target) if start_holding else None
    judge = g.judge(target, "left")
    obs = s.observer(motion_rng)
    log: dict[str, list[Any]] = {"t": [], "touch": []}
    execute_robot(s, g, code, target, opening, obs, log, grade)
    o = obs.finish()
    effect = judge.effect()
    if label:
        name = graded = label
    elif o.target_moved():  # babbling: keep only codes whose effect on the object was seen
        name = "babble:" + code_text(code)
        graded = g.babbled(name, effect)
    else:
        return
    out.effects.append((graded, effect))
    if o.code is not None:
        mirror.store(o.code.ravel(), name, (code, opening is not None))  # and whether it felt it held
        out.codes.append((graded, o.code.ravel()))
    if label and label not in out.profiles and o.profile is not None:
        out.profiles[label] = profile_series(o)
        out.touch[label] = {
            "t": np.asarray(log["t"]),
            "touch": np.asarray(log["touch"]),
            "de_t": o.profile.t,
            "d_e": o.profile.d_e,
        }


# ---------------------------------------------------------------------------------- 4. mirroring
def grasp_first(s: Session, g: Grader, target: str) -> float | None:
    """The robot grasps ``target`` itself (its own hold code, unobserved); the felt opening, or None.

    Whether it holds is what its fingers feel (the taxels of the left hand), not the scene.
    """
    execute_robot(s, g, action_code("hold"), target, None, None, grade=False)
    if float(np.sum(s.body.finger_touch("left"))) <= 0.0:
        return None
    return float(np.mean(s.body.finger_opening("left")))


def execute_mirrored(s: Session, g: Grader, recalled: Any, target: str, pos: np.ndarray | None) -> str:
    """The robot executes a recalled action from a demonstration's initial scene; its graded effect.

    ``recalled`` is a stored pair's action: ``(action code, in hand)``, where ``in hand`` is
    whether the robot's fingers felt the object when its own execution of that code began.  The
    scene is the demonstration's (``target`` at ``pos`` on the table, the robot at home); when the
    recalled action began in hand, the robot first grasps the object itself and starts holding it
    if its fingers feel it.  The initial state thus comes from the recall of the observed vision
    code and the robot's own touch, never from a label.
    """
    code, in_hand = recalled
    s.body.reset(objects={target: pos} if pos is not None else {})
    s.settle(0.1)
    r_open = grasp_first(s, g, target) if in_hand else None
    r_judge = g.judge(target, "left")
    execute_robot(s, g, code, target, r_open, None)
    return r_judge.effect()
