"""Step 4 as a continuous stream: the demonstrator's demonstrations among pauses and other movements.

The demonstrator performs a script of blocks.  Each block is one stretch of simulation without
resets, watched by one observer: a hold and a place back to back (the place starts with the object
the demonstrator grasped in the hold and puts it back where it picked it up), then a take (which
pulls it from there, near the workspace centre, towards the demonstrator, into its half of the
table), with idle pauses and movements that act on nothing (a hand passing over the table, a hand
resting and fidgeting) before the actions, and an idle pause after each action that is not
followed back to back by another.  Between blocks the experimenter sets the scene again (the
block's object near the workspace centre), as between the paper's trials: after a take the object
lies in the demonstrator's half, where a stream without a reset would leave every later
demonstration off centre or out of the robot's reach.  The robot finds onsets and ends itself
(:meth:`ActionObserver.finish_stream`); a window counts as an action when the robot saw it change
the target's place (an action is its effect on the object).  Each action window's vision code
recalls the nearest stored code, which the robot executes from the scene the demonstration started
from.  The script (what was demonstrated when) is handed to the grader only: matching windows to
demonstrations, misses and false onsets are graded there, and so is the object's track.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bodyschema.behaviour.demonstrator import DemonstratorStyle
from bodyschema.embodiments.humanoid import OBJECTS, WORKSPACE
from bodyschema.experiments.action_mirroring.config import DemonstratorConfig
from bodyschema.experiments.action_mirroring.demonstrators import Demonstrator
from bodyschema.experiments.action_mirroring.grading import Grader, ScriptItem
from bodyschema.experiments.action_mirroring.metrics import Trial
from bodyschema.experiments.action_mirroring.session import CONTROL_DT, Session
from bodyschema.perception.action_observer import ActionObserver, Observation

__all__ = ["demonstration_stream", "stream_script", "BEAT", "StreamRun", "StreamObserver"]

BEAT = 1.4  # stillness between two actions back to back [s] (features.still_time, 0.8 s, ends the first)
IDLE = (1.5, 4.0)  # range of an idle pause [s]
GESTURE_TIME = {"pass": 2.5, "fidget": 3.0}  # nominal length of a distractor movement [s]
PUT_BACK = 0.02  # a place sets the object down within this of where the hold picked it up [m]
MOVED_PX = 6.0  # the target moved this far in the image during a window: an action on it [px]


@dataclass
class StreamRun:
    """One stream: its demonstrations' trials and its length.

    Attributes:
        trials: One trial per demonstration of the script, in order.
        duration: Robot time of the stream [s].
        windows: Windows the robot segmented.
        actions_seen: Those of them it took for actions (its target moved).
    """

    trials: list[Trial]
    duration: float
    windows: int
    actions_seen: int


def stream_script(n: int, actions: list[str], rng: np.random.Generator) -> list[list[str]]:
    """The demonstrator's script: ``n`` blocks of the configured actions among pauses and gestures.

    A block is ``hold`` and ``place`` back to back, then ``take`` (those of ``actions``); before each
    action comes an idle pause, a pass or a fidget and a pause (drawn at random), so every block
    holds at least one movement that acts on nothing; after an action comes an idle pause, or
    ``"beat"``, the short stillness of back to back.

    Returns:
        One list of item kinds per block: actions, ``"idle"``, ``"pass"``, ``"fidget"``, ``"beat"``.
    """
    out: list[list[str]] = []
    for _ in range(n):
        block = [a for a in ("hold", "place", "take") if a in actions]
        gestures = list(rng.permutation(["pass", "fidget", "idle"]))
        items: list[str] = []
        for k, a in enumerate(block):
            if a == "place" and "hold" in block:
                items[-1:] = ["beat", a, "idle"]  # back to back: the beat replaces the hold's pause
                continue
            gesture = str(gestures[k % 3])
            items += ([gesture] if gesture != "idle" else []) + ["idle", a, "idle"]
        out.append(items)
    return out


def demonstration_stream(
    s: Session, g: Grader, n: int, style: DemonstratorConfig, rng: np.random.Generator, condition: str
) -> StreamRun:
    """Step 4: a stream of ``n`` blocks, segmented by the robot, each demonstration mirrored.

    ``style`` is the demonstrator (kind, hand, how it moves; the session's body must be of its
    kind); ``condition`` names it (``"default"`` or a study's condition) for the grades.
    """
    phase = "mirroring" if condition == "default" else f"how far: {condition}"
    who = Demonstrator(style, s.body)
    watch = StreamObserver(s.observer(), g, condition)
    run = StreamRun([], 0.0, 0, 0)
    with s.ctx.phase(phase, n) as ph:
        for block in stream_script(n, s.cfg.actions, rng):
            _block(s, g, block, (who, who.home(rng, style.start_jitter)), style, rng, watch, run)
            ph.advance()
    run.duration = watch.clock
    return run


def _block(
    s: Session,
    g: Grader,
    script: list[str],
    who: tuple[Demonstrator, np.ndarray],
    style: DemonstratorStyle,
    rng: np.random.Generator,
    watch: StreamObserver,
    run: StreamRun,
) -> None:
    """One block on a fresh scene: performed and watched in one stretch, segmented, then mirrored."""
    target = OBJECTS[int(rng.integers(len(OBJECTS)))]
    s.scene(target, rng)
    watch.obs.begin(target, "other")
    watch.target = target
    t0 = watch.clock
    items = _perform(s, g, script, target, who, style, rng, watch)
    seen = watch.obs.finish_stream()
    actions = [o for o in seen if o.target_changed(MOVED_PX)]  # the robot's judgement: it acted on the target
    matched = g.match_stream(items, [_span(o) for o in actions], watch.clock - t0, watch.condition)
    for item, k in zip(items, matched, strict=True):
        run.trials.append(_mirror(s, g, item, actions[k] if k is not None else None))
    run.windows += len(seen)
    run.actions_seen += len(actions)


def _span(o: Observation) -> tuple[float, float]:
    assert o.window is not None
    return float(o.t[o.window[0]]), float(o.t[o.window[1] - 1])


def _perform(
    s: Session,
    g: Grader,
    script: list[str],
    target: str,
    who: tuple[Demonstrator, np.ndarray],
    style: DemonstratorStyle,
    rng: np.random.Generator,
    watch: StreamObserver,
) -> list[ScriptItem]:
    """Run one block's script in one simulation; the observer sees every frame; the actions' items."""
    items: list[ScriptItem] = []
    state: dict[str, Any] = {"opening": None, "picked_at": None}
    for kind in script:
        item = _one_item(s, g, kind, target, who, style, rng, watch, state)
        if item is not None:
            items.append(item)
    return items


class StreamObserver:
    """Hands every frame of the stream to the observer on one clock [s]; grades the body mask now and
    then and records where the target is (the grader's track of the object)."""

    def __init__(self, obs: ActionObserver, g: Grader, condition: str) -> None:
        self.obs, self.g, self.condition, self.clock, self.k = obs, g, condition, 0.0, 0
        self.target = ""

    def hook(self, offset: float) -> Any:
        """A frame hook for :meth:`Session.simulate` whose local time starts at ``offset`` [s]."""

        def on_frame(fr: np.ndarray, t: float) -> None:
            self.obs.add(fr, offset + t)
            if self.k % 12 == 6 and self.obs.last_body is not None:
                self.g.body_iou(self.obs.last_body)
            if self.k % 5 == 0:
                self.g.track_object(self.condition, self.target, offset + t)
            self.k += 1

        return on_frame


def _one_item(
    s: Session,
    g: Grader,
    kind: str,
    target: str,
    who: tuple[Demonstrator, np.ndarray],
    style: DemonstratorStyle,
    rng: np.random.Generator,
    watch: StreamObserver,
    state: dict[str, Any],
) -> ScriptItem | None:
    """Perform one item of the script; a :class:`ScriptItem` for a demonstration, else None."""
    t0 = watch.clock
    if kind == "beat":
        watch.clock += s.simulate([], watch.hook(t0), tail=BEAT, limit=BEAT)
        return None
    if kind in GESTURE_TIME or kind == "idle":
        dur = (
            float(rng.uniform(*IDLE)) if kind == "idle" else GESTURE_TIME[kind] * float(rng.uniform(0.8, 1.2))
        )
        ctl: Any = who[0].gesture(kind, dur, style, rng, who[1])
        watch.clock += s.simulate([ctl], watch.hook(t0), tail=CONTROL_DT, limit=30.0)
        return None
    holding = state["opening"] is not None
    start = g.scene_record(target)  # the experimenter notes where the object stood
    judge = g.judge(target, "human")
    # a place puts the object back where it stood before the hold (the experimenter's note; else the centre)
    back = state["picked_at"] if state["picked_at"] is not None else WORKSPACE
    place = np.asarray(back, float)[:2] + rng.uniform(-PUT_BACK, PUT_BACK, size=2)
    ctl, speed = who[0].action(kind, target, place, style, rng, who[1], state["opening"])
    watch.clock += s.simulate([ctl], watch.hook(t0), tail=CONTROL_DT, limit=30.0)
    effect = judge.effect()
    state["opening"] = who[0].holds(ctl) if kind == "hold" else None  # what it feels, for the place
    scene = state["picked_at"] if holding and state["picked_at"] is not None else start
    state["picked_at"] = start if kind == "hold" else None
    return ScriptItem(kind, t0, watch.clock, target, np.asarray(scene)[:2].copy(), holding, effect, speed)


def _mirror(s: Session, g: Grader, item: ScriptItem, o: Observation | None) -> Trial:
    """The robot's mirroring of one demonstration from the window it segmented (None: a miss)."""
    from bodyschema.experiments.action_mirroring.protocol import execute_mirrored

    code = None if o is None or o.code is None else o.code
    rec = s.mirror.recall(None if code is None else code.ravel(), None if o is None else o.margins)
    robot_effect = "none"
    if rec is not None and code is not None:
        robot_effect = execute_mirrored(s, g, rec.code, item.target, item.scene)
    recalled = g.recalled_name(rec.label) if rec is not None else "none"
    observation = o if o is not None else _missed(s)
    return Trial(
        item.kind,
        item.target,
        item.speed,
        observation,
        recalled,
        item.effect,
        robot_effect,
        start=item.scene,
        holding=item.holding,
    )


def _missed(s: Session) -> Observation:
    """The record of a demonstration the robot did not segment."""
    e = np.zeros((0, 2))
    return Observation(None, None, "not segmented", "top", np.zeros(0), e, e, None)
