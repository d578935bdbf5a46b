"""The action-mirroring experiment's configuration: the components' own configs, nested.

Each section is the config of the component it sets, defined next to that component, extended
where the protocol adds fields of its own for that step (so every dotted key names one field with
one default):

===============  ======================================================  ===========================
section          component config (module)                               protocol's own fields
===============  ======================================================  ===========================
``camera``       ``HeadCameraConfig`` (embodiments.humanoid)              image pipeline on
``scene``        ``SceneConfig`` (embodiments.humanoid_scene)             lit, a white mug
``body``         ``BodyFilterConfig`` (perception.body_filter), eq. (6)   babbling schedule
``motion``       ``MotionConfig`` (perception.motion), eqs. (1)-(5)       --
``objects``      ``CueConfig`` (perception.objects) + ``salience``        presentations, queries
``features``     ``ObserverConfig`` (perception.action_observer)          place point
``robot``        ``SynergyTiming`` (behaviour.synergies)                  vocabulary
``demonstrator`` ``DemonstratorStyle`` (behaviour.demonstrator)           trials, side, colour
===============  ======================================================  ===========================

Pixel sizes are stated for a 320-pixel-wide image (the paper's iCub camera) and scaled to the
camera's width by :func:`at_camera_scale`, with the floors given there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from bodyschema.behaviour.demonstrator import DemonstratorStyle
from bodyschema.behaviour.synergies import ACTION_CODES, SynergyTiming
from bodyschema.config import Config, param
from bodyschema.embodiments.humanoid import HUMAN_HAND_RGBA, HeadCameraConfig, SceneConfig
from bodyschema.perception.action_observer import ObserverConfig
from bodyschema.perception.body_filter import BodyFilterConfig
from bodyschema.perception.motion import MotionConfig
from bodyschema.perception.objects import CueConfig
from bodyschema.perception.salience import SalienceConfig

__all__ = [
    "ActionMirroringConfig",
    "BodyConfig",
    "ObjectsConfig",
    "FeatureConfig",
    "RobotConfig",
    "DemonstratorConfig",
    "RobustnessConfig",
    "BabblingConfig",
    "CameraConfig",
    "LitSceneConfig",
    "CameraScaled",
    "at_camera_scale",
    "REFERENCE_WIDTH",
]

ACTIONS = tuple(ACTION_CODES)
_Unit = Annotated[float, Field(ge=0.0, le=1.0)]  # a colour channel

REFERENCE_WIDTH = 320  # image width [px] for which the pixel sizes of the configs are stated


class CameraConfig(HeadCameraConfig):
    """The head camera as the experiment uses it: frames through a real camera's image pipeline.

    The embodiment's own defaults are the plain rendering (no gain, blur or noise, for the
    Gymnasium environment and the tests); the experiment's scene is not a cartoon (issue 10): a
    webcam in a lit room, gain 1.1, a 0.6 px blur, noise of 4 grey levels.
    """

    gain: float = param(
        1.1, doc="the image pipeline's gain (HeadCameraConfig.gain); at most 3", ge=0.25, le=3.0
    )
    blur: float = param(
        0.6, unit="px", doc="the optics' Gaussian blur (HeadCameraConfig.blur); at most 3 px", ge=0.0, le=3.0
    )
    noise_std: float = param(
        4.0,
        doc="the sensor's noise [grey levels] (HeadCameraConfig.noise_std); at most 40",
        ge=0.0,
        le=40.0,
    )


class LitSceneConfig(SceneConfig):
    """The experiment's scene: lit, with shadows, and a white mug of the robot's colour in view.

    The embodiment's own default is the flat scene; ``scene.lighting=flat scene.distractor=false``
    gives the earlier protocol's cartoon back.
    """

    lighting: Literal["flat", "lit"] = param(
        "lit", doc="'lit': a directional light with shadows, a wood-grain table; 'flat': the cartoon"
    )
    distractor: bool = param(True, doc="a static white mug, the robot's colour, on the table in view")


class BodyConfig(BodyFilterConfig):
    """Body discovery by visuo-proprioceptive correlation (eq. 6): the filter and the babbling."""

    arms: Literal["left", "both"] = param(
        "both",
        doc="the arms that babble during body discovery: 'both' (default): the right arm babbles in "
        "step round its rest posture, so the correlation map (eq. 6) finds it too; 'left': only the "
        "arm that acts (the resting right arm is then found by its colour, or not at all with "
        "mask=correlated)",
    )
    mask: Literal["appearance", "correlated"] = param(
        "correlated",
        doc="how the own body is found after discovery: 'correlated' (default), only the appearance's "
        "components that moved with the joints (eq. 6), so a still white object or a white glove is "
        "not taken for the body; 'appearance', by the stored colour appearance alone (anything of "
        "the body's colour: the earlier protocol)",
    )

    babbling_moves: int = param(
        100,
        doc="random arm movements (half on the table); the paper babbles 'a few seconds'; at most 1000 "
        "(about 40 min of robot time at the default timing)",
        ge=8,
        le=1000,
    )
    move_time: float = param(
        0.6, unit="s", doc="duration of one random movement; at most 5 s", gt=0.1, le=5.0
    )
    pause_time: float = param(
        1.6,
        unit="s",
        doc="pause after each movement (the body must also be seen still; the finger wiggle needs "
        "0.45 s of it); at most 10 s",
        gt=0.1,
        le=10.0,
    )
    train_fraction: float = param(
        0.4, doc="part of the babbling at which Fig. 9's snapshot of I_v and I_vp is taken", gt=0.05, lt=1.0
    )


class ObjectsConfig(CueConfig):
    """Object discovery (pokes) and identification: the cues, the search and the salient blob."""

    presentations: int = param(2, doc="pokes per object while its cues are voted; at most 20", ge=1, le=20)
    queries: int = param(
        20, doc="test scenes with all objects for the identification rate; at most 500", ge=0, le=500
    )
    position_jitter: float = param(
        0.03,
        unit="m",
        doc="spread of object positions round the workspace centre; at most 0.08 m (beyond, objects "
        "leave the postures the robot babbled on the table)",
        ge=0,
        le=0.08,
    )
    salience: SalienceConfig = Field(default_factory=SalienceConfig)


class FeatureConfig(ObserverConfig):
    """Visual features, action observation and the vision code (Table III)."""

    place_x: float = param(
        0.0,
        doc="where the robot places, normalised image x (paper: 'quasi centre in sight'); inside the "
        "image (|x| at most the border, 0.8 for a 4:3 camera)",
        ge=-1.0,
        le=1.0,
    )
    place_y: float = param(
        0.0, doc="where the robot places, normalised image y; inside the image (0.6 for 4:3)", ge=-1.0, le=1.0
    )


class RobotConfig(SynergyTiming):
    """The robot's own actions: the synergies' timing and the vocabulary it learns."""

    trials_per_action: int = param(
        5,
        doc="self-executed actions per action stored in the mirror; at most 50 (about 15 min of robot "
        "time for three actions)",
        paper=5,
        ge=1,
        le=50,
    )
    vocabulary: Literal["manual", "babbling"] = param(
        "manual", doc="'manual': Table II's codes as in the paper; 'babbling': random codes (action babbling)"
    )
    babbling_codes: int = param(
        30, doc="random codes executed when vocabulary=babbling; at most 500", ge=1, le=500
    )


class DemonstratorConfig(DemonstratorStyle):
    """The human demonstrator: how it moves, where it stands, what it looks like."""

    trials_per_action: int = param(
        20,
        doc="demonstrations per action (paper: 5); at most 200 (about 3 h of robot time for three actions)",
        paper=5,
        ge=1,
        le=200,
    )
    kind: Literal["twin", "person"] = param(
        "person",
        doc="who demonstrates: 'person', a person with its own body (7-joint arms, five-fingered "
        "hands) and its own controller (minimum-jerk reaches by inverse kinematics, grasps by touch); "
        "'twin', the robot's own synergy controller on an arm built like the robot's (a control)",
    )
    hand: Literal["right", "left"] = param(
        "right", doc="the person's hand that acts (its own right or left; the twin has one arm, 'right')"
    )
    side: Literal["opposite", "left", "right"] = param(
        "opposite",
        doc="where the demonstrator stands: across the table, or 40 degrees towards the robot's left/right",
    )
    rgba: list[_Unit] = param(
        list(HUMAN_HAND_RGBA),
        doc="colour of the demonstrator's hand (skin by default): R, G, B[, A] in [0, 1]",
        min_length=3,
        max_length=4,
    )

    @model_validator(mode="after")
    def _twin_hand(self) -> DemonstratorConfig:
        if self.kind == "twin" and self.hand != "right":
            raise ValueError("demonstrator.hand=left needs demonstrator.kind=person: the twin has one arm")
        return self

    @field_validator("rgba")
    @classmethod
    def _rgba(cls, v: list[float]) -> list[float]:
        if len(v) not in (3, 4) or not all(0.0 <= float(x) <= 1.0 for x in v):
            raise ValueError(f"expected 3 or 4 numbers in [0, 1], e.g. [0.9, 0.68, 0.55, 1], got {v}")
        return [float(x) for x in v]


class RobustnessConfig(Config):
    """Demonstrators that differ from the default ('show how far'; beyond the paper)."""

    trials_per_action: int = param(
        3,
        doc="demonstrations per action and condition (0 skips the study); at most 100",
        ge=0,
        le=100,
    )
    speeds: list[Annotated[float, Field(gt=0, le=4)]] = param(
        [0.5, 2.0],
        doc="speed scales tried, each in (0, 4] like demonstrator.speed_scale; at most 8 ([] tries none, "
        "so the study can run one kind of condition alone)",
        max_length=8,
        allow_empty=True,
    )
    sides: list[Literal["opposite", "left", "right"]] = param(
        ["left", "right"],
        doc="sides tried (opposite, left, right); at most 3 ([] tries none)",
        max_length=3,
        allow_empty=True,
    )
    rgbas: list[Annotated[list[_Unit], Field(min_length=3, max_length=4)]] = param(
        [[0.88, 0.88, 0.9, 1.0], [0.8, 0.15, 0.15, 1.0]],
        doc="hand colours tried: the robot's own white, and a red glove like the red ball; each R, G, "
        "B[, A] in [0, 1]; at most 8 ([] tries none)",
        max_length=8,
        allow_empty=True,
    )

    hands: list[Literal["left", "right"]] = param(
        ["left"],
        doc="the person's other hands tried (demonstrator.hand's values; needs demonstrator.kind=person, "
        "ignored for the twin); at most 2 ([] tries none)",
        max_length=2,
        allow_empty=True,
    )
    twin: bool = param(
        True, doc="also mirror the robot's twin (the control; skipped when the twin is the default)"
    )


class BabblingConfig(Config):
    """Action babbling without labels (step 6, beyond the paper's manual codes).

    After the mirroring, the robot babbles random codes into a vocabulary of its own (what it saw
    and did; never a simulator judgement) and mirrors the default demonstrations through it.
    """

    actions: int = param(
        30,
        doc="babbled actions executed (0 skips the study); at most 300 (about 40 min of robot time)",
        ge=0,
        le=300,
    )
    checkpoints: int = param(
        3,
        doc="vocabulary sizes tried, evenly spaced up to all babbled actions (success against the "
        "number of babbled actions); at most 10, and at most babbling.actions",
        ge=1,
        le=10,
    )
    strategy: Literal["random", "circular"] = param(
        "random",
        doc="how the codes are drawn: 'random', each uniformly over one arm's 1-3 step codes (the paper's "
        "'generated randomly'); 'circular', a secondary circular reaction (Piaget): after the first code "
        "whose effect on its target the robot saw, each babble varies such a code by one step, or is "
        "random with probability babbling.explore (behaviour.action_babbling; on the development "
        "seeds it stored more codes but mirrored no better: 13/30 against 14/30)",
    )
    explore: float = param(
        0.3,
        doc="under strategy=circular, the probability that a babble is a fresh random code rather than "
        "a variation of one that moved its target (set a priori, not tuned: about a third of the "
        "babbles keep looking elsewhere); 0-1",
        ge=0.0,
        le=1.0,
    )

    @model_validator(mode="after")
    def _checkpoints(self) -> BabblingConfig:
        if self.actions and self.checkpoints > self.actions:
            raise ValueError(
                f"checkpoints={self.checkpoints} exceeds actions={self.actions}: "
                "each vocabulary size needs at least one more babbled action"
            )
        return self


class ActionMirroringConfig(Config):
    """The action-mirroring experiment's settings (defaults: the paper's where it gives them)."""

    actions: list[str] = param(
        list(ACTIONS), doc="actions demonstrated (Table II): a subset of hold, place, take", max_length=3
    )
    camera: CameraConfig = Field(default_factory=CameraConfig)
    scene: LitSceneConfig = Field(default_factory=LitSceneConfig)
    body: BodyConfig = Field(default_factory=BodyConfig)
    motion: MotionConfig = Field(default_factory=MotionConfig)
    objects: ObjectsConfig = Field(default_factory=ObjectsConfig)
    features: FeatureConfig = Field(default_factory=FeatureConfig)
    robot: RobotConfig = Field(default_factory=RobotConfig)
    demonstrator: DemonstratorConfig = Field(default_factory=DemonstratorConfig)
    robustness: RobustnessConfig = Field(default_factory=RobustnessConfig)
    babbling: BabblingConfig = Field(default_factory=BabblingConfig)

    @field_validator("actions")
    @classmethod
    def _actions(cls, v: list[str]) -> list[str]:
        bad = [a for a in v if a not in ACTION_CODES]
        if bad or not v:
            raise ValueError(f"unknown action(s) {bad}; expected a non-empty subset of {list(ACTION_CODES)}")
        return list(v)

    @model_validator(mode="after")
    def _place_in_view(self) -> ActionMirroringConfig:
        w, h = self.camera.width, self.camera.height
        bx, by = w / float(np.hypot(w, h)), h / float(np.hypot(w, h))
        f = self.features
        if abs(f.place_x) > bx or abs(f.place_y) > by:
            raise ValueError(
                f"features.place_x={f.place_x:g}, features.place_y={f.place_y:g}: the place point must be "
                f"inside the image (|x| <= {bx:.2f}, |y| <= {by:.2f} for camera.width x camera.height)"
            )
        return self


@dataclass(frozen=True)
class CameraScaled:
    """The components' configs with their pixel sizes scaled to the camera.

    Attributes:
        px: Camera width / :data:`REFERENCE_WIDTH`.
        motion: Motion perception (``r0``, ``sigma``, ``fill_points`` scaled).
        body_filter: The body filter (``min_area`` scaled).
        observer: Action observation (``body_dilate``, ``hand_radius``, ``target_move``,
            ``min_arm_area`` scaled).
        cues: Cues and search (``refine`` scaled).
        salience: The poked blob (every size scaled).
    """

    px: float
    motion: MotionConfig
    body_filter: BodyFilterConfig
    observer: ObserverConfig
    cues: CueConfig
    salience: SalienceConfig


def _part(cls: type[Config], section: Config, **update: Any) -> Any:
    """The ``cls`` part of a section that extends it, with ``update`` applied."""
    values = {k: getattr(section, k) for k in cls.model_fields}
    values.update(update)
    return cls.model_validate(values)


def at_camera_scale(cfg: ActionMirroringConfig) -> CameraScaled:
    """Scale every pixel size (stated for a 320-px-wide image) to ``cfg.camera.width``.

    Lengths scale with ``px`` = width / 320, areas and point counts with ``px**2``; each has a
    floor so that a small image keeps a usable size.
    """
    px = cfg.camera.width / REFERENCE_WIDTH
    m, b, f, o, s = cfg.motion, cfg.body, cfg.features, cfg.objects, cfg.objects.salience
    return CameraScaled(
        px=px,
        motion=m.model_copy(
            update={
                "r0": m.r0 * px,
                "sigma": m.sigma * px,
                "fill_points": max(30, int(m.fill_points * px * px)),
            }
        ),
        body_filter=_part(BodyFilterConfig, b, min_area=max(4, int(b.min_area * px * px))),
        observer=_part(
            ObserverConfig,
            f,
            body_dilate=max(1, int(round(f.body_dilate * px))),
            hand_radius=f.hand_radius * px,
            target_move=f.target_move * px,
            min_arm_area=max(4, int(f.min_arm_area * px * px)),
        ),
        cues=_part(CueConfig, o, refine=max(1, int(round(o.refine * px)))),
        salience=s.model_copy(
            update={
                "min_area": max(6, int(s.min_area * px * px)),
                "max_jump": s.max_jump * px,
                "min_move": s.min_move * px,
                "min_points": max(3, int(s.min_points * px * px)),
            }
        ),
    )
