"""The state of one action-mirroring run and the loop that advances it.

:class:`Session` holds the body, the robot's learned perception and memories (body filter and
appearance, object memory, visuo-motor contexts, mirror memory) and the bookkeeping (robot time,
frames).  Its methods are the experimenter's and the clock's, not the robot's decisions: set up a
scene, hand an object to an arm, run controllers tick by tick and hand every camera frame on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from bodyschema.behaviour.synergies import SynergyController
from bodyschema.behaviour.target_states import TargetStateDecoder
from bodyschema.embodiments.humanoid import WORKSPACE, Humanoid
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig, at_camera_scale
from bodyschema.experiments.registry import RunContext
from bodyschema.models.mirror_memory import MirrorMemory
from bodyschema.models.visuomotor_context import VisuomotorContext
from bodyschema.perception.action_features import to_pixels
from bodyschema.perception.action_observer import ActionObserver
from bodyschema.perception.body_filter import BodySegmenter
from bodyschema.perception.objects import ObjectMemory
from bodyschema.perception.own_body import BodyFilter, CorrelatedBody
from bodyschema.rng import RngStreams

__all__ = ["Session", "CONTROL_DT", "ROBOT_ARM_METRIC"]

CONTROL_DT = 0.02  # control tick [s]
ROBOT_ARM_METRIC = np.array(
    [0.3, 1.0, 1.0]
)  # travel per unit of (yaw, reach, height): a radian of yaw moves the hand ~0.3 m
REACH_NEIGHBOURS = 12  # neighbours of the (yaw, reach) <-> hand-location context's local fits
TRACK_NEIGHBOURS = 8  # neighbours of the (yaw, reach, height) -> hand-location context's

FrameHook = Callable[[np.ndarray, float], None]


class Session:
    """One run: the body, what the robot has learned, and the clock.

    Args:
        cfg: The experiment's configuration.
        seed: The run's seed (split into named streams).
        ctx: The run context (progress, video frames).

    Attributes:
        parts: The components' configs scaled to the camera.
        body_filter: Motion image, correlation map and body appearance.
        memory: The object memory.
        reach: (yaw, reach) at grasp height <-> hand location [px] (decodes target states).
        track: (yaw, reach, height) -> hand location [px] (predicts the own hand).
        mirror: The visuo-motor mirror.
        sim_time: Robot time simulated so far [s].
        frames: Frames the robot took while acting or babbling.
    """

    def __init__(self, cfg: ActionMirroringConfig, seed: int, ctx: RunContext) -> None:
        self.cfg, self.ctx = cfg, ctx
        self.streams = RngStreams(seed)
        self.sim_time = 0.0
        self.frames = 0
        self.shape = (cfg.camera.height, cfg.camera.width)
        self.frame_every = max(1, int(round(cfg.camera.frame_interval / CONTROL_DT)))
        self.timing = cfg.robot
        self.parts = at_camera_scale(cfg)
        self.body_filter = BodyFilter(
            self.shape, self.parts.motion, self.parts.body_filter, self.streams["motion"]
        )
        self.appearance: BodySegmenter = self.body_filter.appearance
        if cfg.body.mask == "correlated":
            self.appearance = CorrelatedBody(self.body_filter.appearance, self.body_filter.correlation)
        self.memory = ObjectMemory(self.parts.cues)
        self.reach = VisuomotorContext(k=REACH_NEIGHBOURS)
        self.track = VisuomotorContext(k=TRACK_NEIGHBOURS)
        self.mirror = MirrorMemory()
        self.body = self.make_body(cfg.demonstrator.side, cfg.demonstrator.rgba)

    def make_body(self, side: str, rgba: Sequence[float], kind: str | None = None) -> Humanoid:
        """A fresh humanoid with the demonstrator ``kind`` (the configured one by default) at ``side``
        with hand colour ``rgba``."""
        return Humanoid(
            self.cfg.camera,
            side=side,
            human_rgba=tuple(rgba),
            scene=self.cfg.scene,
            rng=self.streams["camera-noise"],
            demonstrator=kind or self.cfg.demonstrator.kind,
        )

    def replace_body(self, side: str, rgba: Sequence[float], kind: str | None = None) -> None:
        """Close the body and make a new one (another demonstrator)."""
        self.body.close()
        self.body = self.make_body(side, rgba, kind)

    # ------------------------------------------------------------------ the clock
    def frame(self) -> np.ndarray:
        """A camera frame the robot takes (counted, and kept for the video)."""
        frame = self.body.camera_frame()
        self.frames += 1
        self.ctx.add_frame(frame)
        return frame

    def simulate(
        self,
        ctls: list[SynergyController],
        on_frame: FrameHook | None = None,
        tail: float = 0.8,
        limit: float = 20.0,
    ) -> float:
        """Run controllers to completion plus ``tail`` seconds; ``on_frame(frame, t)`` per frame.

        Returns:
            The robot time simulated [s] (at most ``limit``).
        """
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
                on_frame(self.frame(), t)
            if t_done is None and all(c.done for c in ctls):
                t_done = t
            if t_done is not None and t - t_done >= tail:
                break
        self.sim_time += t
        return t

    def settle(self, seconds: float) -> None:
        """Let the physics run ``seconds`` with the commands unchanged."""
        self.body.step(int(round(seconds / self.body.timestep)))
        self.sim_time += seconds

    # ------------------------------------------------------------------ the experimenter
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

    # ------------------------------------------------------------------ the robot's parts
    def robot_controller(self) -> SynergyController:
        """The synergy controller of the robot's left arm and hand, at home."""
        body = self.body
        home = body.synergy_coords("left", body.home_point("left"))
        return SynergyController(
            body,
            "left",
            lambda c: body.posture("left", *c),
            home,
            self.timing,
            metric=ROBOT_ARM_METRIC.copy(),
        )

    def decoder(self, target_px: np.ndarray | None) -> TargetStateDecoder:
        """Target states decoded through the reach context, for a target seen at ``target_px``."""
        f = self.cfg.features
        place = to_pixels(np.array([f.place_x, f.place_y]), self.shape)
        return TargetStateDecoder(self.reach, target_px, place)

    def observer(self, rng: np.random.Generator | None = None) -> ActionObserver:
        """A fresh observer of one action (object memory, body appearance, motion stream ``rng``)."""
        return ActionObserver(
            self.memory,
            self.appearance,
            self.shape,
            self.streams["motion"] if rng is None else rng,
            self.parts.motion,
            self.parts.observer,
        )

    def proprio_speed(self) -> float:
        """``|dq/dt|`` of the left arm and hand [rad/s]; finger slides count as turns of a 0.1 m lever."""
        body = self.body
        return float(
            np.linalg.norm(np.r_[body.joint_velocities("left"), body.finger_velocities("left") / 0.1])
        )
