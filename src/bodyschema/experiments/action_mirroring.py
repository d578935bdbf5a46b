"""Action mirroring: a humanoid discovers its arm, identifies objects and mirrors a demonstrator.

Paper: "Active perception and action mirroring of the own and the others' actions"
(``shared/papers/002_3ba0d73ae30e8ca9.txt``).  The protocol, every step from rendered frames:

1. **Body discovery** (Fig. 9): the left arm babbles (random postures, moves and pauses) while the
   demonstrator's hand moves on its own; flicker -> disks -> accumulated motion ``I_v`` -> the
   visuo-proprioceptive map ``I_vp`` (eq. 6) marks the arm; its appearance is stored, the body is
   then segmented without the motion cue, and the hand's visual location at every babbled posture
   builds the visuo-motor context.
2. **Object discovery** (Fig. 5, 10): each object is placed on the table; the robot pokes the
   salient blob it sees (reach and push, decoded through the visuo-motor context); what moves
   outside its own body is sampled, its colour/shape cue histograms are voted and the principal
   cluster memorised.  Identification (recursive binary search) is then tested on scenes with all
   objects, against the segmentation rendering.
3. **Vocabulary**: the robot executes Table II's codes (hold, place, take) on objects, observes
   itself, and stores (vision code, action code) pairs in the mirror memory -- or, with
   ``robot.vocabulary=babbling``, random codes (action babbling, which the paper names but did not
   do).
4. **Mirroring** (Table IV): the demonstrator performs hold, place and take with natural variation;
   the robot detects the action's start from ``d_e``, codes what it saw, recalls the nearest
   stored code, executes it from the same initial scene, and succeeds when its execution has the
   same effect on the object as the demonstration, judged from the scene (who holds the object,
   where it rests), not from the code.
5. **How far** (beyond the paper): the same with demonstrators slower/faster, standing elsewhere,
   and looking different.

Choices where the paper is silent (each is a config field or a named constant):

- effects judged from the scene (MuJoCo state, used only for judging and for error measurement):
  *hold* = the actor's two fingers hold the object off the table; *place* = an object that was
  held rests on the table, free of the actor; *take* = the object rests free on the table, moved at
  least ``TAKE_DISTANCE`` towards the actor's body;
- the robot's near side is the image border below the view (its own body); the other's near side
  is the border its moving arm enters from;
- with ``robot.vocabulary=babbling`` the stored pairs are named after the effect measured in the
  scene, for the confusion matrix only; what is recalled and executed is the stored code;
- the head camera renders 160x120 by default (pixel sizes are given for 320 px and scale).
"""

from __future__ import annotations

import math
import time
from collections import Counter
from typing import Any, Literal

import cv2
import numpy as np
from pydantic import Field, field_validator

from bodyschema.behaviour.demonstrator import DemonstratorStyle, demonstrator_controller
from bodyschema.behaviour.synergies import (
    ACTION_CODES,
    SynergyController,
    SynergyTiming,
    action_code,
    code_text,
    random_code,
)
from bodyschema.config import Config, param
from bodyschema.embodiments.humanoid import OBJECT_HALF_HEIGHT, OBJECTS, Humanoid
from bodyschema.errors import ConfigError
from bodyschema.experiments.registry import Comparison, ExperimentSpec, RunContext, SweepPreset, register
from bodyschema.models.mirror_memory import MirrorMemory
from bodyschema.models.visuomotor_context import VisuomotorContext
from bodyschema.perception.action_observer import ActionObserver, Observation, ObserverParams
from bodyschema.perception.body_filter import (
    BodyAppearance,
    BodyFilterParams,
    CorrelationMap,
    components,
    mask_iou,
)
from bodyschema.perception.motion import MotionImage, MotionParams, segment_motion
from bodyschema.perception.objects import CueParams, ObjectMemory, cue_channels
from bodyschema.results import RunResult
from bodyschema.rng import RngStreams

__all__ = ["ActionMirroringConfig", "run", "SPEC", "PAPER_CODES", "PAPER_SUCCESS"]

ACTIONS = tuple(ACTION_CODES)

# Table III of the paper: (initial, final) x (target-effector, target-near, target-far).
PAPER_CODES = {
    "hold": {"initial": [1, 1, 1], "final": [0, 1, 0]},
    "place": {"initial": [0, 1, 0], "final": [1, 1, 1]},
    "take": {"initial": [1, 1, 1], "final": [1, 0, 1]},
}
# Table IV: success / trials.
PAPER_SUCCESS = {"hold": 0.6, "place": 0.6, "take": 0.8}

WORKSPACE = np.array([-0.06, 0.0])  # centre of the action workspace on the table, world [m]
CONTROL_DT = 0.02  # control tick [s]
TAKE_DISTANCE = 0.04  # an object moved this far towards an agent's body was taken by it [m]


# ---------------------------------------------------------------------------------------------- config
class CameraConfig(Config):
    """The head camera."""

    width: int = param(
        160,
        unit="px",
        doc="image width (the paper's iCub cameras give 320x240; 160x120 renders 3-4x faster on a CPU "
        "and perception holds up, pixel sizes scale with the width)",
        ge=64,
        le=640,
    )
    height: int = param(120, unit="px", doc="image height", ge=48, le=480)
    fovy: float = param(
        50.0, unit="deg", doc="vertical field of view (chosen to frame the table)", gt=10, lt=120
    )
    frame_interval: float = param(
        0.1,
        unit="s",
        symbol="tau",
        doc="sampling interval of frames, eq. (1); 10 frames/s (paper silent)",
        gt=0.01,
        le=0.5,
    )


class BodyConfig(Config):
    """Body discovery by visuo-proprioceptive correlation (eq. 6)."""

    babbling_moves: int = param(
        100, doc="random arm movements (half on the table); the paper babbles 'a few seconds'", ge=8
    )
    move_time: float = param(0.6, unit="s", doc="duration of one random movement", gt=0.1)
    pause_time: float = param(
        1.6, unit="s", doc="pause after each movement (the body must also be seen still)", gt=0.1
    )
    train_fraction: float = param(
        0.4, doc="part of the babbling at which Fig. 9's snapshot of I_v and I_vp is taken", gt=0.05, lt=1.0
    )
    p_u: float = param(0.3, unit="rad/s", symbol="p_u", doc="joint speed above which the body moves", gt=0)
    p_l: float = param(0.1, unit="rad/s", symbol="p_l", doc="joint speed below which it is still", gt=0)
    v_u: float = param(20.0, symbol="v_u", doc="accumulated motion that counts as seen motion", gt=0)
    alpha: float = param(6.0, symbol="alpha", doc="gain of C(t) in eq. (6) per frame [grey levels]", gt=0)
    gamma: float = param(
        0.985, symbol="gamma", doc="decay of I_vp per frame, eq. (6) (a memory of about 5 s)", gt=0, lt=1
    )
    margin: float = param(40.0, doc="I_vp above 128 + margin marks the body [grey levels]", gt=0, lt=127)
    ratio: float = param(
        1.5, doc="a colour is the body's when this many times more frequent on it than in the scene", gt=1.0
    )


class MotionConfig(Config):
    """Motion perception, eqs. (1)-(5) (the paper gives no values)."""

    flicker_threshold: float = param(18.0, doc="grey-level difference of a bright flicker pixel", gt=0)
    n_samples: int = param(200, doc="points sampled from the flicker image per frame", ge=10)
    r0: float = param(4.0, unit="px", symbol="r_i", doc="initial disk radius, eq. (2)", gt=0)
    gamma: float = param(0.5, symbol="gamma", doc="decay of I_v per frame, eq. (4)", gt=0, lt=1)
    alpha: float = param(30.0, symbol="alpha", doc="kernel gain, eq. (4)", gt=0)
    sigma: float = param(2.5, unit="px", symbol="sigma", doc="kernel width, eq. (5)", gt=0)


class ObjectsConfig(Config):
    """Object discovery and identification."""

    presentations: int = param(2, doc="pokes per object while its cues are voted", ge=1)
    queries: int = param(20, doc="test scenes with all objects for the identification rate", ge=0)
    position_jitter: float = param(
        0.03, unit="m", doc="spread of object positions round the workspace centre", ge=0
    )
    min_score: float = param(
        0.35, doc="channel-matching score below which an object is not found", gt=0, lt=1
    )


class FeatureConfig(Config):
    """Visual features and the vision code (Table III)."""

    fraction: float = param(
        0.1, doc="initial/final part of each profile used by the code", paper=0.1, gt=0, le=0.5
    )
    effector_threshold: float = param(0.5, doc="threshold of target-effector", paper=0.5, gt=0)
    side_threshold: float = param(0.85, doc="threshold of target-near and target-far", paper=0.85, gt=0)
    side_radius: float = param(
        1.0, doc="distance of the near/far points from the image centre (corner distance 1)", gt=0
    )
    start_distance: float = param(
        0.9, symbol="d_e", doc="d_e below which an observation starts (paper: 'a threshold')", gt=0
    )
    still_time: float = param(
        0.8, unit="s", doc="stillness that ends an observation (longer than a grasp's pause)", gt=0
    )
    place_x: float = param(
        0.0, doc="where the robot places, normalised image x (paper: 'quasi centre in sight')"
    )
    place_y: float = param(0.0, doc="where the robot places, normalised image y")


class RobotConfig(Config):
    """The robot's own actions (vocabulary)."""

    trials_per_action: int = param(
        5, doc="self-executed actions per action stored in the mirror", paper=5, ge=1
    )
    vocabulary: Literal["manual", "babbling"] = param(
        "manual", doc="'manual': Table II's codes as in the paper; 'babbling': random codes (action babbling)"
    )
    babbling_codes: int = param(30, doc="random codes executed when vocabulary=babbling", ge=1)
    speed: float = param(0.25, unit="m/s", doc="grasp-point travel speed of the synergies", gt=0)


class DemonstratorConfig(Config):
    """The human demonstrator."""

    trials_per_action: int = param(20, doc="demonstrations per action (paper: 5)", paper=5, ge=1)
    speed_scale: float = param(
        1.0, doc="speed of the demonstrator relative to the robot's synergies", gt=0, le=4
    )
    side: Literal["opposite", "left", "right"] = param(
        "opposite",
        doc="where the demonstrator stands: across the table, or 40 degrees towards the robot's left/right",
    )
    rgba: list[float] = param(
        [0.9, 0.68, 0.55, 1.0], doc="colour of the demonstrator's hand (skin by default)"
    )
    speed_jitter: float = param(0.15, doc="log-normal spread of each trial's speed", ge=0)
    path_jitter: float = param(0.03, unit="m", doc="largest way-point displacement per transport", ge=0)
    start_jitter: float = param(0.02, unit="m", doc="largest displacement of the start position", ge=0)

    @field_validator("rgba")
    @classmethod
    def _rgba(cls, v: list[float]) -> list[float]:
        if len(v) not in (3, 4) or not all(0.0 <= float(x) <= 1.0 for x in v):
            raise ValueError(f"expected 3 or 4 numbers in [0, 1], e.g. [0.9, 0.68, 0.55, 1], got {v}")
        return [float(x) for x in v]


class RobustnessConfig(Config):
    """Demonstrators that differ from the default ('show how far'; beyond the paper)."""

    trials_per_action: int = param(3, doc="demonstrations per action and condition (0 skips the study)", ge=0)
    speeds: list[float] = param([0.5, 1.5, 2.0], doc="speed scales tried")
    sides: list[str] = param(["left", "right"], doc="sides tried")
    rgbas: list[list[float]] = param(
        [[0.88, 0.88, 0.9, 1.0], [0.8, 0.15, 0.15, 1.0]],
        doc="hand colours tried: the robot's own white, and a red glove like the red ball",
    )


class ActionMirroringConfig(Config):
    """The action-mirroring experiment's settings (defaults: the paper's where it gives them)."""

    actions: list[str] = param(list(ACTIONS), doc="actions demonstrated (Table II)")
    camera: CameraConfig = Field(default_factory=CameraConfig)
    body: BodyConfig = Field(default_factory=BodyConfig)
    motion: MotionConfig = Field(default_factory=MotionConfig)
    objects: ObjectsConfig = Field(default_factory=ObjectsConfig)
    features: FeatureConfig = Field(default_factory=FeatureConfig)
    robot: RobotConfig = Field(default_factory=RobotConfig)
    demonstrator: DemonstratorConfig = Field(default_factory=DemonstratorConfig)
    robustness: RobustnessConfig = Field(default_factory=RobustnessConfig)

    @field_validator("actions")
    @classmethod
    def _actions(cls, v: list[str]) -> list[str]:
        bad = [a for a in v if a not in ACTION_CODES]
        if bad or not v:
            raise ValueError(f"unknown action(s) {bad}; expected a non-empty subset of {list(ACTION_CODES)}")
        return list(v)


# ---------------------------------------------------------------------------------------------- session
class _Session:
    """State of one run: the body, the learned perception and memories, and the bookkeeping."""

    def __init__(self, cfg: ActionMirroringConfig, seed: int, ctx: RunContext) -> None:
        self.cfg, self.ctx = cfg, ctx
        self.streams = RngStreams(seed)
        self.sim_time = 0.0
        self.frames = 0
        self.shape = (cfg.camera.height, cfg.camera.width)
        self.frame_every = max(1, int(round(cfg.camera.frame_interval / CONTROL_DT)))
        self.timing = SynergyTiming(speed=cfg.robot.speed)
        # Pixel sizes are given for a 320-pixel-wide image and scale with the camera's width.
        self.px = px = cfg.camera.width / 320.0
        self.motion_params = MotionParams(
            flicker_threshold=cfg.motion.flicker_threshold,
            n_samples=cfg.motion.n_samples,
            r0=cfg.motion.r0 * px,
            gamma=cfg.motion.gamma,
            alpha=cfg.motion.alpha,
            sigma=cfg.motion.sigma * px,
            fill_points=max(30, int(300 * px * px)),
        )
        b = cfg.body
        self.filter_params = BodyFilterParams(
            p_u=b.p_u,
            p_l=b.p_l,
            v_u=b.v_u,
            alpha=b.alpha,
            gamma=b.gamma,
            margin=b.margin,
            ratio=b.ratio,
            min_area=max(4, int(30 * px * px)),
        )
        f = cfg.features
        self.observer_params = ObserverParams(
            start_distance=f.start_distance,
            still_time=f.still_time,
            side_radius=f.side_radius,
            fraction=f.fraction,
            effector_threshold=f.effector_threshold,
            side_threshold=f.side_threshold,
            body_dilate=max(1, int(round(5 * px))),
            hand_radius=14.0 * px,
            target_move=1.0 * px,
            min_arm_area=max(4, int(20 * px * px)),
        )
        self.appearance = BodyAppearance(self.filter_params)
        self.memory = ObjectMemory(
            CueParams(min_score=cfg.objects.min_score, refine=max(1, int(round(3 * px))))
        )
        self.reach = VisuomotorContext(k=12)  # (yaw, reach) at grasp height <-> hand location
        self.track = VisuomotorContext(k=8)  # (yaw, reach, height) -> hand location
        self.mirror = MirrorMemory()
        self.iou: list[float] = []
        self.hand_err: list[float] = []
        self.body = self._make_body(cfg.demonstrator.side, cfg.demonstrator.rgba)

    def _make_body(self, side: str, rgba: list[float]) -> Humanoid:
        c = self.cfg.camera
        return Humanoid(c.width, c.height, c.fovy, side=side, human_rgba=tuple(rgba))

    # -------------------------------------------------------------- low-level loop
    def robot_controller(self) -> SynergyController:
        home = self.body.synergy_coords("left", self.body.home_point("left"))
        return SynergyController(
            self.body,
            "left",
            lambda c: self.body.posture("left", *c),
            home,
            self.timing,
            metric=np.array([0.3, 1.0, 1.0]),
        )

    def simulate(
        self, ctls: list[SynergyController], on_frame: Any = None, tail: float = 0.8, limit: float = 20.0
    ) -> float:
        """Run controllers to completion plus ``tail`` seconds; call ``on_frame(frame, t)`` per frame."""
        body = self.body
        steps = int(round(CONTROL_DT / body.timestep))
        t, tick, t_done = 0.0, 0, None
        while t < limit:
            for c in ctls:
                c.update(CONTROL_DT)
            body.step(steps)
            t += CONTROL_DT
            tick += 1
            if tick % self.frame_every == 0 and on_frame is not None:
                frame = body.camera_frame()
                self.frames += 1
                on_frame(frame, t)
                self.ctx.add_frame(frame)
            if t_done is None and all(c.done for c in ctls):
                t_done = t
            if t_done is not None and t - t_done >= tail:
                break
        self.sim_time += t
        return t

    def settle(self, seconds: float) -> None:
        self.body.step(int(round(seconds / self.body.timestep)))
        self.sim_time += seconds

    def put_in_hand(self, arm: str, obj: str) -> float:
        """Initial state 'grasp': the object placed in ``arm``'s closed hand at home; returns the opening."""
        body = self.body
        body.place_object(obj, body.grasp_point(arm))
        body.set_fingers(arm, 0.0)
        self.settle(0.3)
        return float(np.mean(body.finger_opening(arm)))

    def scene(
        self, target: str | None, rng: np.random.Generator, spread: float | None = None
    ) -> np.ndarray | None:
        """Reset: ``target`` near the workspace centre (others parked), arms home. Returns its position."""
        s = self.cfg.objects.position_jitter if spread is None else spread
        objs: dict[str, np.ndarray] = {}
        pos = None
        if target is not None:
            pos = WORKSPACE + rng.uniform(-s, s, size=2)
            objs[target] = pos
        self.body.reset(objects=objs)
        self.settle(0.1)
        return pos

    def gt_check(self, frame_mask: np.ndarray) -> None:
        """Body-mask IoU against the segmentation rendering (ground truth, measurement only)."""
        self.iou.append(mask_iou(frame_mask, self.body.segmentation() == 1))

    # -------------------------------------------------------------- 1. body discovery
    def discover_body(self) -> dict[str, Any]:
        cfg, body = self.cfg, self.body
        rng, hrng = self.streams["babbling"], self.streams["independent-mover"]
        mrng = self.streams["motion"]
        self.scene(None, rng)
        iv = MotionImage(self.shape, self.motion_params)
        vp = CorrelationMap(self.shape, self.filter_params)
        grasp_h = self.timing.grasp_height
        yaw_rng, reach_rng = (-1.0, 0.15), (0.13, 0.35)
        cur = body.synergy_coords("left", body.home_point("left"))
        home = cur.copy()
        hcur = body.home_point("human")
        n = cfg.body.babbling_moves
        n_train = max(2, int(round(cfg.body.train_fraction * n)))
        # (joint coordinates, frames before and after the finger wiggle at the end of a pause)
        samples: list[tuple[np.ndarray, np.ndarray | None, np.ndarray | None]] = []
        fig: dict[str, Any] = {}
        prev: list[np.ndarray | None] = [None]
        vpi = vp.image
        steps = int(round(CONTROL_DT / body.timestep))
        clock = 0.0
        h_from, h_to, h_t0, h_dur = hcur.copy(), hcur.copy(), 0.0, 0.5

        def mover_target() -> np.ndarray:  # the independent mover's next point, near its home
            return body.home_point("human") + np.array(
                [hrng.uniform(-0.07, 0.07), hrng.uniform(-0.05, 0.07), hrng.uniform(-0.04, 0.05)]
            )

        with self.ctx.phase("body discovery", n) as ph:
            for i in range(n):
                if i % 2 == 0:  # on the table, where targets lie
                    goal = np.array([rng.uniform(*yaw_rng), rng.uniform(*reach_rng), grasp_h])
                elif i % 4 == 1:  # raised, anywhere over the table
                    goal = np.array(
                        [rng.uniform(yaw_rng[0], 1.0), rng.uniform(0.18, 0.33), rng.uniform(0.09, 0.16)]
                    )
                else:  # raised, round the rest posture (where held objects are carried)
                    goal = home + np.array(
                        [rng.uniform(-0.25, 0.25), rng.uniform(-0.05, 0.05), rng.uniform(-0.03, 0.04)]
                    )
                t_move = cfg.body.move_time * float(rng.uniform(0.8, 1.2))
                total = t_move + cfg.body.pause_time
                start = cur.copy()
                t = 0.0
                tick = 0
                wiggle: list[np.ndarray] = []  # frames before and after the fingers close
                t_wig = t_move + 0.3  # right after the arm stops, so the after-images of both overlap
                while t < total - 1e-9:
                    t += CONTROL_DT
                    clock += CONTROL_DT
                    tick += 1
                    s = min(1.0, t / t_move)
                    cur = start + s * s * s * (10 - 15 * s + 6 * s * s) * (goal - start)
                    body.set_arm_target("left", body.posture("left", *cur))
                    if clock - h_t0 >= h_dur:  # the mover's own rhythm, independent of the arm's
                        still = hrng.random() < 0.4  # sometimes it rests
                        h_from, h_t0 = hcur.copy(), clock
                        h_to = hcur.copy() if still else mover_target()
                        h_dur = float(hrng.uniform(0.3, 0.9))
                    hs = min(1.0, (clock - h_t0) / h_dur)
                    hcur = h_from + hs * hs * (3 - 2 * hs) * (h_to - h_from)
                    body.set_arm_target("human", body.posture_at("human", hcur))
                    body.step(steps)
                    if tick % self.frame_every:
                        continue
                    frame = body.camera_frame()
                    self.frames += 1
                    self.ctx.add_frame(frame)
                    if t >= t_wig and len(wiggle) == 0:  # fingers close and open while the arm rests
                        wiggle.append(frame)
                        body.set_fingers("left", 0.0)
                    elif len(wiggle) == 1 and t >= t_wig + 0.15:
                        wiggle.append(frame)
                        body.set_fingers("left", self.timing.open_width)
                    if prev[0] is not None:
                        seg = segment_motion(frame, prev[0], mrng, self.motion_params)
                        ivi = iv.update(seg, mrng)
                        speed = float(np.linalg.norm(body.joint_velocities("left")))
                        if (
                            not t_wig - 0.01 <= t <= t_wig + 0.5
                        ):  # the arm's map pauses while the fingers move
                            vpi = vp.update(ivi, speed)
                        region = vp.body_region()
                        if speed > cfg.body.p_u and i >= 4:
                            # colours where the image changed (not the blurred motion area: still
                            # things next to the arm would pick up its motion)
                            changed = seg.flicker > self.motion_params.flicker_threshold
                            self.appearance.add(frame, region & vp.long_term_body() & changed)
                        if i == n_train - 1 and t > t_move * 0.8 and "reference" not in fig:
                            fig.update(
                                reference=frame,
                                motion=ivi.copy(),
                                correlation=vpi.copy(),
                                extracted=region.copy(),
                                other=vp.other_region().copy(),
                            )
                    prev[0] = frame
                self.sim_time += total
                if len(wiggle) == 2:
                    samples.append((cur.copy(), wiggle[0], wiggle[1]))
                else:
                    samples.append((cur.copy(), None, None))
                ph.advance()
        # The hand's visual location at every pause: where the body moved when only the fingers
        # moved (the hand synergy's own visuo-proprioceptive correlation).
        k = np.ones((2 * self.observer_params.body_dilate + 1,) * 2, np.uint8)
        workspace = vp.long_term_body()
        for coords, before, after in samples:
            if before is None or after is None:
                continue
            own = vp.own_components(self.appearance.segment(after), 0.5)  # parts that moved with the joints
            mask = cv2.dilate(own.astype(np.uint8), k) > 0
            seg = segment_motion(after, before, mrng, self.motion_params, mask=mask)
            if seg.count == 0:
                continue
            big = int(np.argmax(np.bincount(seg.labels, minlength=seg.count)))
            hp = seg.points[seg.labels == big].mean(axis=0)
            self.track.add(coords, hp)
            if abs(coords[2] - grasp_h) < 1e-6:
                self.reach.add(coords[:2], hp)
        # Fig. 9 (c) and the body IoU on a fresh posture, with the mover's hand in view
        final = body.camera_frame()
        mask = self.appearance.segment(final)
        self.gt_check(mask)
        fig.update(final=final, body_mask=mask, truth=body.segmentation() == 1)
        fig["hand_est"] = self.track.forward(cur) if len(self.track) >= 3 else np.full(2, np.nan)
        fig["hand_true"] = body.project(body.grasp_point("left"))[0]
        fig["workspace"] = workspace
        return fig

    # -------------------------------------------------------------- decoding arm target states
    def decoder(self, target_px: np.ndarray | None) -> Any:
        f = self.cfg.features
        h, w = self.shape
        half = 0.5 * math.hypot(w, h)
        to_px = lambda n: np.array([w / 2.0, h / 2.0]) + np.asarray(n) * half  # noqa: E731
        place = to_px([f.place_x, f.place_y])

        def decode(state: str, cur: np.ndarray, holding: bool) -> np.ndarray:
            if state == "TA":
                goal = place if holding or target_px is None else target_px
            elif state in ("NE", "FA"):
                # near: the arm drawn close to the body (the least babbled reach at the target's
                # heading); far: stretched out (the largest)
                at = self.reach.inverse(target_px) if target_px is not None else np.asarray(cur[:2], float)
                reaches = np.stack(self.reach.motor)[:, 1]
                r = float(reaches.min()) + 0.01 if state == "NE" else float(reaches.max()) - 0.01
                return np.array([at[0], r])
            else:
                goal = self.reach.forward(cur[:2])
            return self.reach.inverse(goal)

        return decode

    def execute_robot(
        self,
        code: Any,
        target: str,
        holding: float | None,
        observer: ActionObserver | None,
        log: dict[str, list[Any]] | None = None,
    ) -> SynergyController:
        """The robot executes ``code`` on ``target`` (observing itself when ``observer`` is given)."""
        ctl = self.robot_controller()
        if holding is not None:
            ctl.set_holding(True, holding)
        frame = self.body.camera_frame()
        det = self.memory.locate(frame, target)
        dec = self.decoder(det.position if det is not None else None)
        ctl.start(code, lambda s, c: dec(s, c, ctl.holding))
        if observer is not None:
            observer.begin(target, "self")
        k = [0]

        def on_frame(fr: np.ndarray, t: float) -> None:
            body = self.body
            pred = self.track.forward(ctl.coords)
            if observer is not None:
                observer.add(fr, t, own_hand=pred, joint_speed=_proprio_speed(body))
                est = observer._xe[-1]
                gt = body.project(body.grasp_point("left"))[0]
                if np.all(np.isfinite(est)) and 0 <= gt[0] < self.shape[1] and 0 <= gt[1] < self.shape[0]:
                    self.hand_err.append(float(np.linalg.norm(est - gt)))
                if k[0] % 10 == 5 and observer.last_body is not None:
                    self.gt_check(observer.last_body)
            if log is not None:
                log["t"].append(t)
                log["touch"].append(body.finger_touch("left").sum(axis=1))
                log["d_e"].append(np.nan)
            k[0] += 1

        self.simulate([ctl], on_frame)
        return ctl

    # -------------------------------------------------------------- 2. objects
    def discover_objects(self) -> None:
        rng = self.streams["objects"]
        mrng = self.streams["motion"]
        for name in OBJECTS:
            hists: list[np.ndarray] = []
            size = (12, 12)
            for _ in range(self.cfg.objects.presentations):
                self.scene(name, rng)
                frame = self.body.camera_frame()
                blob = self._salient_blob(frame)
                if blob is None:
                    continue
                centre, size = blob
                ctl = self.robot_controller()
                dec = self.decoder(centre)
                def take_decode(s: str, c: np.ndarray, dec: Any = dec) -> np.ndarray:
                    return np.asarray(dec(s, c, False))

                ctl.start(action_code("take"), take_decode)
                last = [centre, frame]

                def on_frame(fr: np.ndarray, t: float, last: list = last, hists: list = hists) -> None:
                    # the poked blob, followed from frame to frame; when it moves, sample its moving points
                    now = self._salient_blob(fr, near=last[0])
                    prev_frame = last[1]
                    last[1] = fr
                    if now is None or float(np.linalg.norm(now[0] - last[0])) > 25 * self.px:
                        return
                    moved = float(np.linalg.norm(now[0] - last[0])) > 1.0 * self.px
                    last[0] = now[0]
                    if not moved:
                        return
                    body_mask = cv2.dilate(
                        self.appearance.segment(fr).astype(np.uint8), np.ones((3, 3), np.uint8)
                    )
                    seg = segment_motion(fr, prev_frame, mrng, self.motion_params, mask=body_mask == 0)
                    if seg.count == 0:
                        return
                    w, h = now[1]
                    inside = (np.abs(seg.points[:, 0] - now[0][0]) <= w) & (
                        np.abs(seg.points[:, 1] - now[0][1]) <= h
                    )
                    if inside.sum() < max(3, int(8 * self.px * self.px)):
                        return
                    hists.append(cue_channels(fr, self.memory.params).cues_at(seg.points[inside]))

                self.simulate([ctl], on_frame)
            if hists:
                self.memory.memorise(name, np.stack(hists), size, rng)

    def _salient_blob(
        self, frame: np.ndarray, near: np.ndarray | None = None
    ) -> tuple[np.ndarray, tuple[int, int]] | None:
        """The coloured (non-grey) blob outside the own body nearest to the view's centre (or ``near``)."""
        ch = cue_channels(frame, self.memory.params)
        body = self.appearance.segment(frame)
        mask = (ch.colour != 0) & ~body
        best = None
        for comp in components(mask):
            if len(comp) < max(6, int(30 * self.px * self.px)):
                continue
            c = comp.mean(axis=0)
            ref = (
                np.array([self.shape[1] / 2.0, self.shape[0] / 2.0])
                if near is None
                else np.asarray(near, float)
            )
            gap = float(np.linalg.norm(ref - c))
            if best is None or gap < best[0]:
                x0, y0 = comp.min(axis=0)
                x1, y1 = comp.max(axis=0)
                best = (gap, c, (int(x1 - x0) + 3, int(y1 - y0) + 3))
        return None if best is None else (best[1], best[2])

    def identification_test(self) -> dict[str, Any]:
        rng = self.streams["identification"]
        hits, errs, n = 0, [], 0
        for _ in range(self.cfg.objects.queries):
            # all objects in the workspace, apart from each other
            pos: dict[str, np.ndarray] = {}
            while len(pos) < len(OBJECTS):
                p = WORKSPACE + rng.uniform([-0.07, -0.12], [0.07, 0.12])
                if all(np.linalg.norm(p - q) > 0.08 for q in pos.values()):
                    pos[OBJECTS[len(pos)]] = p
            self.body.reset(objects=pos)
            self.settle(0.1)
            frame = self.body.camera_frame()
            seg = self.body.segmentation()
            ch = cue_channels(frame, self.memory.params)
            for k, name in enumerate(OBJECTS):
                if name not in self.memory.templates:
                    n += 1
                    continue
                det = self.memory.locate(ch, name)
                n += 1
                gt = seg == 3 + k
                if det is None or not gt.any():
                    continue
                x, y = (int(round(v)) for v in det.position)
                ys, xs = np.nonzero(gt)
                errs.append(float(np.hypot(xs.mean() - det.position[0], ys.mean() - det.position[1])))
                win = gt[max(0, y - 1) : y + 2, max(0, x - 1) : x + 2]
                hits += bool(win.any())
        # an object out of view must not be "found"
        self.body.reset(objects={"ball": np.array([0.9, 0.9])})
        self.settle(0.05)
        out_view = (
            self.memory.locate(self.body.camera_frame(), "ball") if "ball" in self.memory.templates else None
        )
        return {
            "rate": hits / n if n else float("nan"),
            "errors": np.asarray(errs),
            "queries": n,
            "out_of_view_rejected": out_view is None,
        }

    # -------------------------------------------------------------- effects judged from the scene
    def effect(self, obj: str, actor: str, start: np.ndarray, started_holding: bool) -> str:
        body = self.body
        p = body.object_position(obj)
        holder = body.holder(obj)
        contacts = body.object_contacts(obj)
        rest_z = OBJECT_HALF_HEIGHT[obj] + 0.01
        if holder == actor and p[2] > rest_z + 0.02:
            return "hold"
        on_table = "table" in contacts and holder is None and p[2] < rest_z + 0.005
        free = not any(c.startswith(actor) for c in contacts)
        if started_holding:
            return "place" if on_table and free else "none"
        if on_table and free:
            base = body.body_position(actor)
            toward = base[:2] - start[:2]
            toward /= np.linalg.norm(toward)
            if float(np.dot(p[:2] - start[:2], toward)) > TAKE_DISTANCE:
                return "take"
        return "none"

    # -------------------------------------------------------------- 3. vocabulary
    def build_vocabulary(self) -> dict[str, Any]:
        cfg = self.cfg
        rng = self.streams["vocabulary"]
        out: dict[str, Any] = {"effects": [], "profiles": {}, "touch": {}, "codes": []}
        jobs: list[tuple[str, Any]] = []
        if cfg.robot.vocabulary == "manual":
            for a in cfg.actions:
                jobs += [(a, action_code(a))] * cfg.robot.trials_per_action
        else:
            for _ in range(cfg.robot.babbling_codes):
                jobs.append(("", random_code(rng, 3, "L")))
        with self.ctx.phase("vocabulary", len(jobs)) as ph:
            for label, code in jobs:
                target = OBJECTS[int(rng.integers(len(OBJECTS)))]
                start_holding = (
                    code[0][0] == "LA"
                    and code[0][1] == "TA"
                    and (label == "place" or (not label and rng.random() < 0.33))
                )
                pos = self.scene(target, rng)
                opening = self.put_in_hand("left", target) if start_holding else None
                start = self.body.object_position(target)
                obs = ActionObserver(
                    self.memory,
                    self.appearance,
                    self.shape,
                    self.streams["motion"],
                    self.motion_params,
                    self.observer_params,
                )
                log: dict[str, list[Any]] = {"t": [], "touch": [], "d_e": []}
                self.execute_robot(code, target, opening, obs, log)
                o = obs.finish()
                eff = self.effect(target, "left", start, start_holding)
                name = label or (eff if eff != "none" else "babble:" + code_text(code))
                if not label and not _target_moved(o):
                    ph.advance()
                    continue  # babbling: keep only codes whose effect on the object was seen
                out["effects"].append((label or name, eff))
                if o.code is not None:
                    self.mirror.store(o.code.ravel(), name, code)
                    out["codes"].append((name, o.code.ravel()))
                if label and label not in out["profiles"] and o.profile is not None:
                    out["profiles"][label] = _profile_series(o)
                    out["touch"][label] = {
                        "t": np.asarray(log["t"]),
                        "touch": np.asarray(log["touch"]),
                        "de_t": o.profile.t,
                        "d_e": o.profile.d_e,
                    }
                del pos
                ph.advance()
        return out

    # -------------------------------------------------------------- 4. mirroring
    def demonstrate(self, action: str, rng: np.random.Generator, style: DemonstratorStyle) -> dict[str, Any]:
        """One human demonstration, its observation, recall, and the robot's mirrored execution."""
        body = self.body
        target = OBJECTS[int(rng.integers(len(OBJECTS)))]
        pos = self.scene(target, rng)
        assert pos is not None
        holding = action == "place"
        opening = self.put_in_hand("human", target) if holding else None
        start = body.object_position(target)
        base, _ = body.shoulder("human")
        toward = base[:2] - WORKSPACE
        toward /= np.linalg.norm(toward)
        place = WORKSPACE + rng.uniform(-0.02, 0.02, size=2)
        ctl, speed, _ = demonstrator_controller(
            body,
            "human",
            action,
            start,
            place,
            body.home_point("human"),
            toward,
            style,
            rng,
            self.timing,
            holding_opening=opening,
        )
        obs = ActionObserver(
            self.memory,
            self.appearance,
            self.shape,
            self.streams["motion"],
            self.motion_params,
            self.observer_params,
        )
        obs.begin(target, "other")
        k = [0]

        def on_frame(fr: np.ndarray, t: float) -> None:
            obs.add(fr, t)
            if k[0] % 12 == 6 and obs.last_body is not None:
                self.gt_check(obs.last_body)
            k[0] += 1

        self.simulate([ctl], on_frame, limit=30.0)
        o = obs.finish()
        demo_effect = self.effect(target, "human", start, holding)
        rec = self.mirror.recall(None if o.code is None else o.code.ravel())
        robot_effect = "none"
        if rec is not None:
            # the same initial scene, the robot in the demonstrator's initial state
            body.reset(objects={target: pos})
            self.settle(0.1)
            r_open = self.put_in_hand("left", target) if holding else None
            r_start = body.object_position(target)
            self.execute_robot(rec.code, target, r_open, None)
            robot_effect = self.effect(target, "left", r_start, holding)
        recalled = rec.label if rec is not None else "none"
        return {
            "action": action,
            "target": target,
            "speed": speed,
            "observation": o,
            "recalled": recalled,
            "demo_effect": demo_effect,
            "robot_effect": robot_effect,
            "success": demo_effect != "none" and robot_effect == demo_effect,
        }

    def mirror_trials(
        self, n: int, style: DemonstratorStyle, rng: np.random.Generator, phase: str
    ) -> list[dict]:
        trials = []
        with self.ctx.phase(phase, n * len(self.cfg.actions)) as ph:
            for _ in range(n):
                for a in self.cfg.actions:
                    trials.append(self.demonstrate(a, rng, style))
                    ph.advance()
        return trials


def _proprio_speed(body: Humanoid) -> float:
    """``|dq/dt|`` of the left arm and hand [rad/s]; finger slides count as turns of a 0.1 m lever."""
    return float(np.linalg.norm(np.r_[body.joint_velocities("left"), body.finger_velocities("left") / 0.1]))


def _target_moved(o: Observation, min_px: float = 6.0) -> bool:
    """Whether the observed target moved in the image during the action (a seen effect)."""
    if o.code is None or o.window is None:
        return False
    xt = o.target_px[o.window[0] : o.window[1]]
    xt = xt[np.all(np.isfinite(xt), axis=1)]
    return len(xt) > 1 and float(np.max(np.linalg.norm(xt - xt[0], axis=1))) > min_px


def _profile_series(o: Observation) -> dict[str, np.ndarray]:
    p = o.profile
    assert p is not None
    return {"t": p.t - p.t[0], "d_e": p.d_e, "d_n": p.d_n, "d_f": p.d_f, "v_t": p.v_t, "v_e": p.v_e}


def _style(d: DemonstratorConfig, speed: float | None = None) -> DemonstratorStyle:
    return DemonstratorStyle(
        speed_scale=d.speed_scale if speed is None else speed,
        speed_jitter=d.speed_jitter,
        path_jitter=d.path_jitter,
        start_jitter=d.start_jitter,
    )


def _summarise(trials: list[dict], actions: list[str]) -> dict[str, Any]:
    by = {a: [t for t in trials if t["action"] == a] for a in actions}
    rate = {a: (float(np.mean([t["success"] for t in v])) if v else None) for a, v in by.items()}
    conf = {a: dict(Counter(t["recalled"] for t in v)) for a, v in by.items()}
    labels = [*actions, "none"]
    matrix = [[conf[a].get(b, 0) for b in labels] for a in actions]
    return {
        "success_rate": float(np.mean([t["success"] for t in trials])) if trials else None,
        "by_action": rate,
        "confusion": {"labels": labels, "rows": list(actions), "matrix": matrix},
        "recognition_rate": float(np.mean([t["recalled"] == t["action"] for t in trials]))
        if trials
        else None,
        "demo_effect_rate": float(np.mean([t["demo_effect"] == t["action"] for t in trials]))
        if trials
        else None,
        "not_recognised": int(sum(t["recalled"] == "none" for t in trials)),
    }


def _modal_codes(pairs: list[tuple[str, np.ndarray]]) -> dict[str, dict[str, list[int]]]:
    out = {}
    for label in dict.fromkeys(p[0] for p in pairs):
        rows = [tuple(int(x) for x in c) for name, c in pairs if name == label]
        best = Counter(rows).most_common(1)[0][0]
        out[label] = {"initial": list(best[:3]), "final": list(best[3:])}
    return out


# ---------------------------------------------------------------------------------------------- run
def run(cfg: ActionMirroringConfig, seed: int, ctx: RunContext) -> RunResult:
    """Execute the protocol; see the module docstring."""
    t0 = time.perf_counter()
    s = _Session(cfg, seed, ctx)
    try:
        fig9 = s.discover_body()
        with ctx.phase("objects", len(OBJECTS)):
            s.discover_objects()
        ident = s.identification_test()
        if len(s.memory.templates) < len(OBJECTS):
            missing = sorted(set(OBJECTS) - set(s.memory.templates))
            raise ConfigError(f"objects {missing} were never seen moving; raise objects.presentations")
        vocab = s.build_vocabulary()
        rng = s.streams["demonstrations"]
        trials = s.mirror_trials(
            cfg.demonstrator.trials_per_action, _style(cfg.demonstrator), rng, "mirroring"
        )
        summary = _summarise(trials, cfg.actions)
        robust = _robustness(s, cfg)
    finally:
        s.body.close()
    wall = time.perf_counter() - t0
    human_codes = _modal_codes(
        [(t["action"], t["observation"].code.ravel()) for t in trials if t["observation"].code is not None]
    )
    robot_codes = _modal_codes(vocab["codes"])
    metrics: dict[str, Any] = {
        "mirroring_success_rate": summary["success_rate"],
        "mirroring_success_by_action": summary["by_action"],
        "recognition_confusion": summary["confusion"],
        "recognition_rate": summary["recognition_rate"],
        "demonstration_effect_rate": summary["demo_effect_rate"],
        "not_recognised": summary["not_recognised"],
        "body_mask_iou": float(np.mean(s.iou)) if s.iou else None,
        "hand_tracking_error_px": float(np.mean(s.hand_err)) if s.hand_err else None,
        "hand_tracking_error_median_px": float(np.median(s.hand_err)) if s.hand_err else None,
        "object_identification_rate": ident["rate"],
        "object_localisation_error_px": float(np.mean(ident["errors"])) if len(ident["errors"]) else None,
        "object_out_of_view_rejected": ident["out_of_view_rejected"],
        "visual_codes": robot_codes,
        "visual_codes_human": human_codes,
        "self_action_success_rate": float(np.mean([e[1] == e[0] for e in vocab["effects"]]))
        if vocab["effects"]
        else None,
        "vocabulary_size": len(s.mirror),
        "visuomotor_samples": len(s.reach),
        "frames_rendered": s.frames,
        "robustness": robust["summary"],
    }
    series: dict[str, Any] = {
        "fig9": {k: np.asarray(v) for k, v in fig9.items()},
        "profiles_robot": vocab["profiles"],
        "touch_robot": vocab["touch"],
        "profiles_human": {},
        "trials": {
            "action": np.array([t["action"] for t in trials]),
            "recalled": np.array([t["recalled"] for t in trials]),
            "success": np.array([t["success"] for t in trials]),
            "speed": np.array([t["speed"] for t in trials]),
            "codes": np.array(
                [
                    t["observation"].code.ravel() if t["observation"].code is not None else np.full(6, -1)
                    for t in trials
                ]
            ),
        },
        "robustness": robust["series"],
        "identification_errors_px": ident["errors"],
    }
    for t in trials:
        if t["action"] not in series["profiles_human"] and t["observation"].profile is not None:
            series["profiles_human"][t["action"]] = _profile_series(t["observation"])
    return RunResult(
        experiment="action-mirroring",
        seed=seed,
        config={},
        metrics=metrics,
        series=series,
        sim_time_s=s.sim_time,
        timings={"wall_s": wall, "speedup": s.sim_time / wall if wall > 0 else None},
    )


def _robustness(s: _Session, cfg: ActionMirroringConfig) -> dict[str, Any]:
    r = cfg.robustness
    d = cfg.demonstrator
    out: dict[str, Any] = {"summary": {}, "series": {}}
    if r.trials_per_action == 0:
        return out
    conds: list[tuple[str, str, float, str, list[float]]] = []
    for v in r.speeds:
        conds.append(("speed", f"{v:g}", float(v), d.side, d.rgba))
    for side in r.sides:
        conds.append(("side", side, d.speed_scale, side, d.rgba))
    for k, rgba in enumerate(r.rgbas):
        conds.append(
            (
                "appearance",
                ["white (robot-like)", "red glove"][k] if k < 2 else str(rgba),
                d.speed_scale,
                d.side,
                list(rgba),
            )
        )
    rng = s.streams["robustness"]
    kinds, names, rates = [], [], []
    for kind, name, speed, side, rgba in conds:
        if (side, tuple(rgba)) != (s.body.side, tuple(d.rgba)) or kind != "speed":
            s.body.close()
            s.body = s._make_body(side, rgba)
        trials = s.mirror_trials(r.trials_per_action, _style(d, speed), rng, f"how far: {kind} {name}")
        rate = float(np.mean([t["success"] for t in trials]))
        out["summary"].setdefault(kind, {})[name] = rate
        kinds.append(kind)
        names.append(name)
        rates.append(rate)
    s.body.close()
    s.body = s._make_body(d.side, d.rgba)
    out["series"] = {"kind": np.array(kinds), "name": np.array(names), "rate": np.array(rates)}
    return out


# ---------------------------------------------------------------------------------------------- figures

SPEC = register(
    ExperimentSpec(
        name="action-mirroring",
        title="Active perception and action mirroring of the own and the others' actions",
        paper_file="002_3ba0d73ae30e8ca9.txt",
        summary=(
            "A two-arm humanoid finds its own arm by visuo-proprioceptive correlation, memorises objects it "
            "moved, codes its own hold/place/take actions by their visual effect on the object, and "
            "mirrors a "
            "human demonstrator's actions by recalling the nearest stored vision code; success is judged "
            "from the scene."
        ),
        config_cls=ActionMirroringConfig,
        run=run,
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
                "mirroring success, human demonstrations",
                paper=10 / 15,
                target=(">=", 0.95),
            ),
            Comparison("mirroring_success_by_action.hold", "hold", paper=0.6),
            Comparison("mirroring_success_by_action.place", "place", paper=0.6),
            Comparison("mirroring_success_by_action.take", "take", paper=0.8),
            Comparison("body_mask_iou", "own-body mask IoU vs segmentation", target=(">=", 0.8)),
            Comparison("object_identification_rate", "object identification rate", target=(">=", 0.95)),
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
        },
    )
)
