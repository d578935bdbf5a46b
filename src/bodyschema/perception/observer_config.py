"""Parameters of action observation and of the vision code (section IV-A, Table III).

:class:`ObserverConfig` is the one place the observer's settings and their defaults live;
:mod:`bodyschema.perception.action_observer` uses it (and exports it under the same name).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from bodyschema.config import Config, param

__all__ = ["ObserverConfig"]

# a ratio of a darkened to an unshadowed intensity: between 0 and 1
_Ratio = Annotated[float, Field(gt=0, lt=1)]


class ObserverConfig(Config):
    """Parameters of action observation and of the vision code (section IV-A, Table III).

    Pixel sizes (``body_dilate``, ``hand_radius``, ``target_move``, ``min_arm_area``) are in the
    pixels of the frames given; the action-mirroring experiment states them for a 320-pixel-wide
    image and scales them to its camera.
    """

    fraction: float = param(
        0.1, doc="initial/final part of each profile used by the vision code", paper=0.1, gt=0, le=0.5
    )
    effector_threshold: float = param(
        0.5,
        doc="threshold of target-effector (normalised distance; at most 2, the image's diameter)",
        paper=0.5,
        gt=0,
        le=2.0,
    )
    side_threshold: float = param(
        0.85,
        doc="threshold of target-near and target-far (normalised distance; at most 2, as above)",
        paper=0.85,
        gt=0,
        le=2.0,
    )
    effector_scale: Literal["fixed", "reach"] = param(
        "reach",
        doc="the target-effector threshold: 'fixed', effector_threshold itself (the paper's 0.5); "
        "'reach', effector_threshold times how far the effector came from in the window (the 90th "
        "percentile of d_e, clipped to [0.4, 1]; the paper: 'the threshold can be determined "
        "automatically'), so an agent whose hand rests nearer the target codes like the robot",
    )
    side_radius: float = param(
        1.0,
        doc="distance of the near/far points from the image centre (corner distance 1); at most 2 "
        "(beyond, every target is far from both)",
        gt=0,
        le=2.0,
    )
    start_distance: float = param(
        0.9,
        symbol="d_e",
        doc="d_e below which an observation starts (paper: 'a threshold'); at most 2 (normalised)",
        gt=0,
        le=2.0,
    )
    still_time: float = param(
        0.8,
        unit="s",
        doc="stillness that ends an observation (longer than a grasp's pause); at most 10 s, half the "
        "longest clip the protocol records (20 s)",
        gt=0,
        le=10.0,
    )
    sides: Literal["border", "approach", "entry"] = param(
        "entry",
        doc="where the near and far points come from: 'border', the midpoint of the border the agent "
        "is at (the robot: own_side; the other: the border its arm's pixels cover most) and its "
        "opposite; 'approach', the direction the effector approached the target from (the paper: "
        "'dynamically adapted with respect to the direction of approach of the effector'), falling "
        "back to 'border' when the effector was never seen away from the target; 'entry' (the "
        "robot: own_side as with 'border'), for the other the direction from the image centre to "
        "where its arm enters the image (the centroid of its moving arm's pixels within 4 px of the "
        "border, action_features.entry_points), falling back to 'border' when the arm never touched "
        "it. Measured on the development streams (seeds 0-4): a person standing at the table's left "
        "corner is seen entering over the top and the left border alike (179 against 175 border "
        "pixels on seed 0), 'border' took the left midpoint, and its takes, pulled mostly up the "
        "image towards the person, kept final target-near 1 (coded 111|111)",
    )
    own_side: Literal["left", "right", "top", "bottom"] = param(
        "bottom", doc="the image border the robot's own body is at (its body is below the view)"
    )
    body_dilate: int = param(
        5,
        unit="px",
        doc="dilation of the own-body mask before it hides motion; at most 40 px (a hand's width at 320 px)",
        ge=1,
        le=40,
    )
    hand_radius: float = param(
        14.0,
        unit="px",
        doc="radius round the expected own-hand location refined on the body mask; at most 160 px",
        gt=0,
        le=160.0,
    )
    target_move: float = param(
        2.0,
        unit="px",
        doc="target displacement per frame that counts as activity; at most 100 px.  Above what a "
        "still target's centroid jitters with the camera noise (a rim pixel flipping): at most "
        "0.89 px a frame at 160x120, measured on the lit stream's recorded frames of development "
        "seeds 0-4 (2147 frames of still targets without a hand in view, 30 blocks); the former "
        "1 px at 320 (0.5 at 160) was exceeded in up to 58 % of a block's still frames, which kept "
        "a place's window open through the take after it",
        gt=0,
        le=100.0,
    )
    motion_level: float = param(
        20.0,
        doc="accumulated motion I_v that makes a pixel part of the other's moving arm; at most 1000 "
        "(as the body filter's v_u)",
        gt=0,
        le=1000.0,
    )
    min_arm_area: int = param(
        20,
        unit="px",
        doc="smallest moving area counted as the other's arm; at most a 640x480 image",
        ge=1,
        le=307200,
    )
    effector_motion: Literal["flicker", "foreground"] = param(
        "foreground",
        doc="which moving pixels place the other's hand on its arm: 'flicker', every bright pixel of "
        "the flicker image (eq. 1), which also covers the place the hand has just left and the "
        "table where its shadow falls or has just been; 'foreground', those left after dropping, "
        "against a background model (a running average updated where nothing flickers, "
        "background_rate), the pixels the current frame shows nearer the background than the "
        "previous frame did (the hand has just left them) and the pixels that are the background "
        "darkened without a change of chromaticity (shadow suppression in background subtraction: "
        "Cucchiara et al. 2003, 'Detecting moving objects, ghosts, and shadows in video streams', "
        "IEEE TPAMI 25(10); OpenCV's MOG2 detectShadows); the hand not seen in a frame that "
        "leaves fewer than body_filter.MIN_MOVING of them on the arm",
    )
    effector_blob: Literal["all", "largest"] = param(
        "largest",
        doc="which of the moving foreground pixels on the other's arm place its hand "
        "(effector_motion=foreground): 'all', every one, so a few left in the arm's shadow far down "
        "the table (too dark for the shadow test) become the arm's distal end; 'largest', the "
        "largest 8-connected group of them (grown by a pixel first, the motion points being "
        "sampled): the hand and the sleeve moving with it, not stray pixels (measured on the dev "
        "streams: a reach seen at the object from its first frame on, 50 px ahead of the hand)",
    )
    stream_activity: Literal["anywhere", "at_target"] = param(
        "at_target",
        doc="what keeps a window of a stream open (finish_stream): 'anywhere', motion anywhere in "
        "view outside the own body, so a hand fidgeting on a free spot of the table, or the other "
        "hand moving, keeps the last action's window from ending; 'at_target', motion while the "
        "effector is within start_distance of the target (d_e as filled over a still spell), or "
        "the target itself moving: an action ends when it has been still where it acts",
    )
    hidden_target: Literal["stays", "in_hand"] = param(
        "in_hand",
        doc="where a target hidden from view is while the other acts: 'stays', where it was last "
        "seen (a person who lifts the object towards itself in a hold is then seen with its hand "
        "away from the object: final target-effector 1); 'in_hand', at the effector while it stays "
        "hidden, when it vanished with the effector within hand_radius of it then or a frame later "
        "(taken into the hand, it goes where the hand goes)",
    )
    background_rate: float = param(
        0.03,
        doc="per-frame weight of the current frame in the background model where nothing flickers "
        "(effector_motion=foreground): a time constant of 3.3 s at 10 frames/s, so an arm that lay "
        "still for 1.6 s is less than 40 % absorbed when it leaves, and the hand's rest place, left "
        "for 2.5 s, is more than half table when the hand returns (measured: a reach, grasp and "
        "withdrawal of the person take 2.5-5 s)",
        gt=0,
        lt=1,
    )
    shadow_ratio: tuple[_Ratio, _Ratio] = param(
        (0.2, 0.74),
        doc="range of current / background intensity (red and green channels, 3x3 means) of a "
        "shadow (effector_motion=foreground). Measured in the lit scene (seed 5, 60 frames of the "
        "person's arm moving at random, pixels the MuJoCo segmentation labels table): the 5-95 % "
        "range of the ratio in the arm's shadow is 0.44-0.79 (red) and 0.45-0.81 (green), "
        "the median 0.53-0.57; the person's skin is brighter than the table (ratio above 1)",
    )
    shadow_chroma: float = param(
        0.2,
        doc="largest difference of the red and green log ratios (current over background) of a "
        "shadow: a shadow darkens every channel alike. With shadow_ratio, 82 % of the shadow's "
        "pixels are dropped in the measurement above and none of the person's skin (of its dark "
        "grey sleeve, 54 % of the pixels that differ from the table)",
        gt=0,
        le=2.0,
    )

    @model_validator(mode="after")
    def _shadow_range(self) -> ObserverConfig:
        lo, hi = self.shadow_ratio
        if not 0.0 < lo < hi < 1.0:
            raise ValueError(
                f"shadow_ratio={self.shadow_ratio}: expected 0 < low < high < 1 (a shadow darkens)"
            )
        return self
