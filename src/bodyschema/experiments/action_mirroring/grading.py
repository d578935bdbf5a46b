"""Every use of simulator ground truth in the action-mirroring experiment: it only grades.

The robot perceives through camera frames, its joints and its finger taxels; what it learns and
does never comes from here.  This module reads the simulator (the segmentation rendering, true
positions, MuJoCo contacts, which object is which) to grade:

- the own-body mask against the segmentation rendering (IoU) and the tracked hand against the
  projection of the true grasp point (Fig. 9);
- object identification on scenes with all objects (Fig. 10);
- the effect of an action on its object, judged from the scene (who holds the object, where it
  rests): *hold* = the actor's two fingers hold it off the table; *place* = an object that was held
  rests on the table, free of the actor; *take* = it rests free on the table, moved at least
  :data:`TAKE_DISTANCE` towards the actor's body (Table IV's success);
- in a continuous stream, which windows the robot segmented were the script's demonstrations
  (:func:`match_stream`: misses and false onsets), and where the object was (its track, a series);
- with action babbling, the name of a babbled code for the confusion matrix: the effect its
  executions had (the robot stores and recalls babbled codes under their own names).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.embodiments.humanoid import OBJECT_HALF_HEIGHT, OBJECTS, WORKSPACE, Humanoid
from bodyschema.experiments.action_mirroring.session import Session
from bodyschema.perception.body_filter import mask_iou
from bodyschema.perception.objects import cue_channels

__all__ = ["Grader", "EffectJudge", "ScriptItem", "StreamGrade", "match_stream", "TAKE_DISTANCE"]

TAKE_DISTANCE = 0.04  # an object moved this far towards an agent's body was taken by it [m]


@dataclass
class EffectJudge:
    """Judges the effect of one action on its object from the scene.

    Args:
        body: The body (ground truth: object position, holder, contacts).
        obj: The object acted on.
        actor: The arm acting (``"left"`` or ``"human"``).
        started_holding: Whether the actor held the object at the start.

    The object's position at construction is the start of the action.
    """

    body: Humanoid
    obj: str
    actor: str
    started_holding: bool
    start: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.start = self.body.object_position(self.obj)

    def effect(self) -> str:
        """``"hold"``, ``"place"``, ``"take"`` or ``"none"``, from the scene now."""
        body, obj, actor, start = self.body, self.obj, self.actor, self.start
        p = body.object_position(obj)
        holder = body.holder(obj)
        contacts = body.object_contacts(obj)
        rest_z = OBJECT_HALF_HEIGHT[obj] + 0.01
        if holder == actor and p[2] > rest_z + 0.02:
            return "hold"
        on_table = "table" in contacts and holder is None and p[2] < rest_z + 0.005
        free = not any(c.startswith(actor) for c in contacts)
        if self.started_holding:
            return "place" if on_table and free else "none"
        if on_table and free:
            base = body.body_position(actor)
            toward = base[:2] - start[:2]
            toward /= np.linalg.norm(toward)
            if float(np.dot(p[:2] - start[:2], toward)) > TAKE_DISTANCE:
                return "take"
        return "none"


@dataclass
class ScriptItem:
    """One demonstration of a stream's script (the demonstrator's plan and the scene's record).

    Attributes:
        kind: The action demonstrated.
        t0: When the demonstrator started it, stream time [s].
        t1: When it was over (the hand back at rest), stream time [s].
        target: The object acted on.
        scene: Where the object stood on the table before the action, world (2,) [m] (for a place,
            where the demonstrator had picked it up).
        holding: Whether the demonstrator held the object at the start.
        effect: The action's graded effect on the object.
        speed: The demonstrator's speed factor.
    """

    kind: str
    t0: float
    t1: float
    target: str
    scene: np.ndarray
    holding: bool
    effect: str
    speed: float


@dataclass
class StreamGrade:
    """Onsets graded over streams: demonstrations, those segmented, false onsets, robot time."""

    demonstrations: int = 0
    detected: int = 0
    false_onsets: int = 0
    minutes: float = 0.0

    def add(self, items: int, matched: list[int | None], false_onsets: int, seconds: float) -> None:
        """Add one stream's counts (``matched``: the window of each demonstration, None if missed)."""
        self.demonstrations += items
        self.detected += sum(m is not None for m in matched)
        self.false_onsets += false_onsets
        self.minutes += seconds / 60.0

    def metrics(self) -> dict[str, float | int | None]:
        """``onset_detection_rate``, ``false_onsets_per_min`` and their counts."""
        return {
            "onset_detection_rate": self.detected / self.demonstrations if self.demonstrations else None,
            "false_onsets_per_min": self.false_onsets / self.minutes if self.minutes > 0 else None,
            "demonstrations": self.demonstrations,
            "false_onsets": self.false_onsets,
            "stream_minutes": self.minutes,
        }


def match_stream(items: list[ScriptItem], windows: list[tuple[float, float]]) -> tuple[list[int | None], int]:
    """Match the robot's action windows to the script's demonstrations by their overlap in time.

    Each window goes to the demonstration it overlaps longest; a demonstration keeps the window
    that overlaps it longest (others given to it are false onsets, as are windows that overlap no
    demonstration).

    Args:
        items: The script's demonstrations.
        windows: ``(start, end)`` stream times [s] of the windows the robot took for actions.

    Returns:
        ``(window index per demonstration or None (a miss), false onsets)``.
    """
    best: dict[int, tuple[float, int]] = {}
    false = 0
    for j, (a, b) in enumerate(windows):
        lap = [min(b, it.t1) - max(a, it.t0) for it in items]
        i = int(np.argmax(lap)) if lap else -1
        if i < 0 or lap[i] <= 0:
            false += 1
            continue
        if i in best:
            false += 1
            if lap[i] <= best[i][0]:
                continue
        best[i] = (lap[i], j)
    return [best[i][1] if i in best else None for i in range(len(items))], false


class Grader:
    """Grades a session's perception and actions against the simulator's ground truth.

    Args:
        session: The run (its current body is graded).

    Attributes:
        iou: Own-body mask IoUs against the segmentation rendering.
        hand_err: Own-hand tracking errors [px] while the true hand is in view.
    """

    def __init__(self, session: Session) -> None:
        self.s = session
        self.iou: list[float] = []
        self.hand_err: list[float] = []
        self._babbled: dict[str, Counter[str]] = {}
        self.streams: dict[str, StreamGrade] = {}
        self.tracks: dict[str, list[tuple[float, float, float, float]]] = {}

    # ------------------------------------------------------------------ perception
    def body_iou(self, mask: np.ndarray) -> None:
        """Record the IoU of an own-body mask with the robot's pixels in the segmentation rendering."""
        self.iou.append(mask_iou(mask, self.s.body.segmentation() == 1))

    def hand_error(self, estimate: np.ndarray) -> None:
        """Record the distance [px] of a hand estimate from the true grasp point's projection (if in view)."""
        body = self.s.body
        h, w = self.s.shape
        gt = body.project(body.grasp_point("left"))[0]
        if np.all(np.isfinite(estimate)) and 0 <= gt[0] < w and 0 <= gt[1] < h:
            self.hand_err.append(float(np.linalg.norm(estimate - gt)))

    def fig9_truth(self) -> dict[str, np.ndarray]:
        """Ground truth drawn in Fig. 9c: the robot's pixels and its hand's true image location."""
        body = self.s.body
        return {
            "truth": body.segmentation() == 1,
            "hand_true": body.project(body.grasp_point("left"))[0],
        }

    def identification_test(self) -> dict[str, Any]:
        """Object identification on scenes with every object, against the segmentation (Fig. 10).

        An identification is a hit when the located point lies within one pixel of the object's
        pixels; the localisation error is the distance to their centroid.  Finally a ball outside
        the view must not be found.
        """
        s = self.s
        rng = s.streams["identification"]
        hits, errs, n = 0, [], 0
        for _ in range(s.cfg.objects.queries):
            pos: dict[str, np.ndarray] = {}  # all objects in the workspace, apart from each other
            while len(pos) < len(OBJECTS):
                p = WORKSPACE + rng.uniform([-0.07, -0.12], [0.07, 0.12])
                if all(np.linalg.norm(p - q) > 0.08 for q in pos.values()):
                    pos[OBJECTS[len(pos)]] = p
            s.body.reset(objects=pos)
            s.settle(0.1)
            frame = s.body.camera_frame()
            seg = s.body.segmentation()
            ch = cue_channels(frame, s.memory.params)
            for k, name in enumerate(OBJECTS):
                n += 1
                if name not in s.memory.templates:
                    continue
                det = s.memory.locate(ch, name)
                gt = seg == 3 + k
                if det is None or not gt.any():
                    continue
                x, y = (int(round(v)) for v in det.position)
                ys, xs = np.nonzero(gt)
                errs.append(float(np.hypot(xs.mean() - det.position[0], ys.mean() - det.position[1])))
                hits += bool(gt[max(0, y - 1) : y + 2, max(0, x - 1) : x + 2].any())
        s.body.reset(objects={"ball": np.array([0.9, 0.9])})  # out of view
        s.settle(0.05)
        out_view = s.memory.locate(s.body.camera_frame(), "ball") if "ball" in s.memory.templates else None
        return {
            "rate": hits / n if n else float("nan"),
            "errors": np.asarray(errs),
            "queries": n,
            "out_of_view_rejected": out_view is None,
        }

    # ------------------------------------------------------------------ streams
    def scene_record(self, obj: str) -> np.ndarray:
        """Where ``obj`` stands now, world (2,) [m]: the experimenter's note of a demonstration's
        initial scene, to set the robot's execution up in it (never shown to the robot)."""
        return self.s.body.object_position(obj)[:2].copy()

    def track_object(self, condition: str, obj: str, t: float) -> None:
        """Record where ``obj`` is at stream time ``t`` [s] under ``condition`` (the object's track)."""
        x, y, z = (float(v) for v in self.s.body.object_position(obj)[:3])
        self.tracks.setdefault(condition, []).append((float(t), x, y, z))

    def object_track(self, condition: str) -> dict[str, np.ndarray]:
        """The recorded track of ``condition``'s stream: ``t`` (n,) [s] and ``xyz`` (n, 3) world [m]."""
        rows = np.asarray(self.tracks.get(condition, []), float).reshape(-1, 4)
        return {"t": rows[:, 0], "xyz": rows[:, 1:]}

    def match_stream(
        self, items: list[ScriptItem], windows: list[tuple[float, float]], seconds: float, condition: str
    ) -> list[int | None]:
        """Grade one stream's onsets under ``condition`` (see :func:`match_stream`); the matches."""
        matched, false = match_stream(items, windows)
        self.streams.setdefault(condition, StreamGrade()).add(len(items), matched, false, seconds)
        return matched

    # ------------------------------------------------------------------ actions
    def judge(self, obj: str, actor: str, started_holding: bool | None = None) -> EffectJudge:
        """Start judging an action of ``actor`` on ``obj`` (the object's position now is its start).

        ``started_holding`` None: from the scene, whether ``actor`` holds ``obj`` now.
        """
        if started_holding is None:
            started_holding = self.s.body.holder(obj) == actor
        return EffectJudge(self.s.body, obj, actor, started_holding)

    def babbled(self, label: str, effect: str) -> str:
        """Record the effect of one execution of a babbled code; the name it is graded under.

        The name is the effect, or the code's own label when the execution had none.
        """
        self._babbled.setdefault(label, Counter())[effect] += 1
        return effect if effect != "none" else label

    def recalled_name(self, label: str) -> str:
        """The name a recalled label is graded under: a babbled code's most frequent effect."""
        effects = self._babbled.get(label)
        if not effects:
            return label
        effect = effects.most_common(1)[0][0]
        return effect if effect != "none" else label
