"""Step 4 as a continuous stream: the demonstrator's demonstrations among pauses and other movements.

The demonstrator performs, in one simulation without resets, a script of blocks: each block is a
hold and a place back to back (the place starts with the object the demonstrator grasped in the
hold and sets it down :data:`PLACE_BACK` towards the robot), then a take (which pulls it back
towards the demonstrator, so the next block starts near the workspace centre), with idle pauses
and movements that act on nothing (a hand passing over the table, a hand resting and fidgeting)
before and between them.  The robot watches the whole stream with one
observer and finds onsets and ends itself (:meth:`ActionObserver.finish_stream`); a window counts
as an action when the robot saw it change the target's place (an action is its effect on the object).
Each action window's vision code recalls the nearest stored code, which the robot executes from
the scene the demonstration started from.  The script (what was demonstrated when) is handed to
the grader only: matching windows to demonstrations, misses and false onsets are graded there.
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

__all__ = ["demonstration_stream", "stream_script", "BEAT", "StreamRun"]

BEAT = 1.4  # stillness between two actions back to back [s] (features.still_time, 0.8 s, ends the first)
IDLE = (1.5, 4.0)  # range of an idle pause [s]
GESTURE_TIME = {"pass": 2.5, "fidget": 3.0}  # nominal length of a distractor movement [s]
PLACE_BACK = 0.10  # the demonstrator sets a held object down this far towards the robot [m]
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


def stream_script(n: int, actions: list[str], rng: np.random.Generator) -> list[str]:
    """The demonstrator's script: ``n`` blocks of the configured actions among pauses and gestures.

    A block is ``hold`` and ``place`` back to back, then ``take`` (those of ``actions``); before each
    action comes an idle pause, a pass or a fidget (drawn at random), so every block holds at
    least one movement that acts on nothing; ``"beat"`` marks the short stillness of back to back.

    Returns:
        Item kinds: actions, ``"idle"``, ``"pass"``, ``"fidget"`` and ``"beat"``.
    """
    out: list[str] = []
    for _ in range(n):
        block = [a for a in ("hold", "place", "take") if a in actions]
        gestures = list(rng.permutation(["pass", "fidget", "idle"]))
        for k, a in enumerate(block):
            if a == "place" and "hold" in block:
                out += ["beat", a]
                continue
            out += [str(gestures[k % 3]), "idle", a] if gestures[k % 3] != "idle" else ["idle", a]
    out.append("idle")
    return out


def demonstration_stream(
    s: Session, g: Grader, n: int, style: DemonstratorConfig, rng: np.random.Generator, condition: str
) -> StreamRun:
    """Step 4: a stream of ``n`` blocks, segmented by the robot, each demonstration mirrored.

    ``style`` is the demonstrator (kind, hand, how it moves; the session's body must be of its
    kind); ``condition`` names it (``"default"`` or a study's condition) for the grades.
    """
    phase = "mirroring" if condition == "default" else f"how far: {condition}"
    target = OBJECTS[int(rng.integers(len(OBJECTS)))]
    s.scene(target, rng)
    who = Demonstrator(style, s.body)
    home = who.home(rng, style.start_jitter)
    script = stream_script(n, s.cfg.actions, rng)
    obs = s.observer()
    obs.begin(target, "other")
    watch = StreamObserver(obs, g)
    items = _perform(s, g, script, target, (who, home), style, rng, watch, phase)
    seen = obs.finish_stream()
    actions = [o for o in seen if o.target_changed(MOVED_PX)]  # the robot's judgement: it acted on the target
    matched = g.match_stream(items, [_span(o) for o in actions], watch.clock, condition)
    trials = []
    with s.ctx.phase(phase + ": mirroring", len(items)) as ph:
        for item, k in zip(items, matched, strict=True):
            trials.append(_mirror(s, g, item, actions[k] if k is not None else None))
            ph.advance()
    return StreamRun(trials, watch.clock, len(seen), len(actions))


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
    phase: str,
) -> list[ScriptItem]:
    """Run the script in one simulation; the observer sees every frame; the actions' items."""
    items: list[ScriptItem] = []
    state: dict[str, Any] = {"opening": None, "picked_at": None}
    with s.ctx.phase(phase, len(script)) as ph:
        for kind in script:
            item = _one_item(s, g, kind, target, who, style, rng, watch, state)
            if item is not None:
                items.append(item)
            ph.advance()
    return items


class StreamObserver:
    """Hands every frame of the stream to the observer on one clock [s]; grades the body mask now and then."""

    def __init__(self, obs: ActionObserver, g: Grader) -> None:
        self.obs, self.g, self.clock, self.k = obs, g, 0.0, 0

    def hook(self, offset: float) -> Any:
        """A frame hook for :meth:`Session.simulate` whose local time starts at ``offset`` [s]."""

        def on_frame(fr: np.ndarray, t: float) -> None:
            self.obs.add(fr, offset + t)
            if self.k % 12 == 6 and self.obs.last_body is not None:
                self.g.body_iou(self.obs.last_body)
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
    body = s.body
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
    base = np.asarray(body.shoulder("human")[0], float)[:2]  # the demonstrator knows where it stands
    toward_self = (base - WORKSPACE) / np.linalg.norm(base - WORKSPACE)
    place = WORKSPACE - PLACE_BACK * toward_self + rng.uniform(-0.02, 0.02, size=2)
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
    rec = s.mirror.recall(None if code is None else code.ravel())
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
