"""Every use of the simulator's ground truth in the tool-use experiment, in one place.

The robot knows only what its camera, palm switches and joint commands tell it.  What the simulator
knows besides (where the markers truly are, which geom pressed the target, which zone a target lies
in, what J_c a collinear stick truly has) is used here, and only here, for two things:

* **grading**: the vision error of every recorded frame (:class:`Witness`), whether a reach
  touched the target with the effector it chose (:func:`touched_with`, :func:`reach_succeeded`),
  whether a stick hit was at the tip or on the shaft (:func:`tip_hit`), the true J_c
  (:func:`jc_theory`), the vision survey of the calibrated workspace (:func:`vision_error_survey`);
* **the experimenter's set-up**: which zone each test target lies in, so the test has known
  answers (:func:`draw_test_targets`), and where the stick is when the experimenter pushes the target
  into its shaft (:func:`stick_pose`).

Nothing returned here reaches the robot's perception, memory or controller: the protocol passes the
robot only camera frames, switch states and its own commands.

:class:`Witness` is how the notes are taken without the behaviours knowing: the protocol hands the
behaviours the witness in place of the body; it forwards everything to the body and, after every
``move``, notes the true marker positions and the geom pressing the target.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bodyschema.behaviour.calibration import calibration_grid
from bodyschema.behaviour.paths import arm_clearance, start_posture
from bodyschema.behaviour.workspace import (
    Zones,
    boundary_distance,
    sample_targets,
    sample_uniform,
)
from bodyschema.embodiments.planar_arm_tools import end_axis_turn, tool_end_offset
from bodyschema.experiments.tool_use.config import ToolUseConfig
from bodyschema.models import kinematics

__all__ = [
    "Truth",
    "Witness",
    "touched_with",
    "tip_steps",
    "tip_hit",
    "stick_contacts",
    "reach_succeeded",
    "draw_test_targets",
    "stick_pose",
    "jc_theory",
    "vision_error_survey",
    "tool_geometry",
    "tool_posture",
    "tool_zone",
    "draw_tool_targets",
    "jc_truth",
]

MARKERS = ("hand", "stick_tip", "target")
"""The tracked markers whose true positions are noted."""

STICK_GEOMS = ("stick", "stick_end", "rake_head", "tip_marker")
"""The geoms of the held tool (its shaft, the bent tool's second half, the rake's head, the end's marker)."""


@dataclass(frozen=True)
class Truth:
    """The simulator's notes on one record, step by step (aligned with the record's ``t``).

    Attributes:
        t: Robot time at the end of each step, shape (T,), s.
        positions: ``{"hand", "stick_tip", "target"}`` -> true positions, shape (T, 2), m.
        contact_geom: The arm geom pressing the target hardest in each step, shape (T,) ('' if none).
        stick_contact: Where the stick pressed the target hardest in each step (MuJoCo's contact
            point), shape (T, 2), m; NaN in steps without a stick contact.
        end_turn_rad: Angle from the hand-to-end line to the axis of the tool's last segment, rad
            (0 for the straight stick and the rake; ``planar_arm_tools.end_axis_turn``).
    """

    t: np.ndarray
    positions: dict[str, np.ndarray]
    contact_geom: np.ndarray
    stick_contact: np.ndarray
    end_turn_rad: float = 0.0


class Witness:
    """A transparent stand-in for the body that notes the simulator's truth after every move.

    Args:
        body: The :class:`~bodyschema.embodiments.planar_arm.PlanarArm`.

    Every attribute and method is the body's, except :meth:`move` (the body's, then a note) and
    :meth:`grade`, which aligns a behaviour's record with the notes and keeps its vision errors.
    """

    def __init__(self, body: Any) -> None:
        self._body = body
        self._t: list[float] = []
        self._pos: dict[str, list[np.ndarray]] = {n: [] for n in MARKERS}
        self._geom: list[str] = []
        self._stick: list[np.ndarray] = []
        self._errors: list[np.ndarray] = []

    def move(self, command_angles: Any, duration_s: float) -> None:
        """The body's ``move``, then a note of the true positions and the geom pressing the target."""
        self._body.move(command_angles, duration_s)
        self._t.append(self._body.time)
        truth = self._body.true_positions()
        for n in MARKERS:
            self._pos[n].append(truth[n])
        events = self._body.contact_events
        self._geom.append(max(events, key=lambda e: e.peak_normal_n).geom if events else "")
        stick = [e for e in events if e.geom in STICK_GEOMS]
        at = max(stick, key=lambda e: e.peak_normal_n).position if stick else np.full(2, np.nan)
        self._stick.append(np.asarray(at, dtype=float)[:2])

    def __getattr__(self, name: str) -> Any:
        return getattr(self._body, name)

    def grade(self, record: dict[str, Any]) -> Truth:
        """The truth of a record just made (its steps are the last moves), and its vision errors kept.

        Args:
            record: A record of :func:`~bodyschema.behaviour.recording.run_commands`, made by the
                latest moves of this witness.

        Returns:
            The truth of the record's steps.

        Raises:
            AssertionError: If the record's times are not those of the latest moves (a record graded
                late: a bug of the protocol, not of a setting).
        """
        n = len(record["t"])
        lo = len(self._t) - n
        if lo < 0 or self._t[lo:] != [float(t) for t in record["t"]]:
            raise AssertionError("a record was graded after further moves; grade each record as it is made")
        truth = Truth(
            t=np.asarray(self._t[lo:], dtype=float),
            positions={k: np.asarray(v[lo:], dtype=float).reshape(-1, 2) for k, v in self._pos.items()},
            contact_geom=np.asarray(self._geom[lo:], dtype=str),
            stick_contact=np.asarray(self._stick[lo:], dtype=float).reshape(-1, 2),
            end_turn_rad=_end_turn(getattr(self._body, "config", None)),
        )
        for name, seen in record["vision"].items():
            e = np.linalg.norm(seen - truth.positions[name], axis=1)
            self._errors.append(e[np.isfinite(e)])
        return truth

    def vision_errors(self) -> np.ndarray:
        """Distance of every seen marker from its true position, in the order recorded, shape (N,), m."""
        return np.concatenate(self._errors) if self._errors else np.zeros(0)


def _end_turn(arm_cfg: Any) -> float:
    """The body's tool's :func:`~bodyschema.embodiments.planar_arm_tools.end_axis_turn`, rad (0 for a
    body without a tool config: the straight stick)."""
    if arm_cfg is None:
        return 0.0
    return end_axis_turn(arm_cfg.tool_shape, arm_cfg.stick_length, arm_cfg.tool_bend_deg)


def touched_with(record: dict[str, Any], truth: Truth, geom: str) -> bool:
    """Whether a reach's switches closed and ``geom`` (``"fingertip"``; ``"stick"``: any part of the
    tool, :data:`STICK_GEOMS`) touched the target."""
    names = set(STICK_GEOMS) if geom == "stick" else {geom}
    return bool(record["touch_index"] >= 0 and names & set(truth.contact_geom.tolist()))


def tip_steps(truth: Truth, tol_m: float) -> np.ndarray:
    """The steps in which the stick touched the target with its tip: its last ``tol_m`` (not its shaft).

    A stick contact is at the tip when MuJoCo's contact point lies no more than ``tol_m`` behind the
    stick's end point, measured along the tool's last segment (the straight stick and the rake: from
    the hand point to the end; the bent stick: its second half); the rounded end cap beyond the end
    point counts as tip, and so does the rake's whole head (it lies across the shaft at its end).

    Args:
        truth: A record's truth.
        tol_m: Length of the stick's end that counts as its tip, m.

    Returns:
        Boolean, shape (T,).
    """
    tip, hand = truth.positions["stick_tip"], truth.positions["hand"]
    c, s = np.cos(truth.end_turn_rad), np.sin(truth.end_turn_rad)
    axis = (tip - hand) @ np.array([[c, s], [-s, c]])  # turned by end_turn_rad onto the last segment
    axis = axis / np.maximum(np.linalg.norm(axis, axis=1, keepdims=True), 1e-9)
    behind = np.einsum("ij,ij->i", tip - truth.stick_contact, axis)  # NaN without a stick contact
    with np.errstate(invalid="ignore"):
        return np.asarray(behind <= tol_m, dtype=bool)


def tip_hit(truth: Truth, onset: int, tol_m: float, window: int = 3) -> bool:
    """Whether the physical contact behind a felt hit was at the stick's tip (its last ``tol_m``).

    Args:
        truth: The swing's truth.
        onset: Step of the physical contact (the felt onset less any injected delay).
        tol_m: Length of the stick's end that counts as its tip, m (:func:`tip_steps`).
        window: Steps before the onset searched for the contact.
    """
    lo, hi = max(0, onset - window), min(len(truth.t), onset + 1)
    return bool(np.any(tip_steps(truth, tol_m)[lo:hi]))


def stick_contacts(record: dict[str, Any], truth: Truth, tol_m: float) -> tuple[bool, np.ndarray, np.ndarray]:
    """A stick reach's contacts: whether its switches closed with the tip touching, and where it touched.

    Args:
        record: The executed reach's record.
        truth: Its truth.
        tol_m: Length of the stick's end that counts as its tip, m (:func:`tip_steps`).

    Returns:
        Whether the switches closed and the tip touched the target; the stick's contact points,
        shape (N, 2), m; whether each was at the tip, shape (N,).
    """
    at_tip = tip_steps(truth, tol_m)
    touching = np.all(np.isfinite(truth.stick_contact), axis=1)
    tip_touched = bool(record["touch_index"] >= 0 and at_tip.any())
    return tip_touched, truth.stick_contact[touching], at_tip[touching]


def reach_succeeded(choice: str, zone: str, record: dict[str, Any] | None, truth: Truth | None) -> bool:
    """A test reach's grade: the chosen effector touched the target, or "none" was right.

    Args:
        choice: The robot's choice, ``"hand"``, ``"stick"`` or ``"none"``.
        zone: The target's true zone.
        record: The executed reach's record (``None`` if nothing was executed).
        truth: Its truth (``None`` likewise).
    """
    if record is None or truth is None:
        return choice == "none" and zone == "none"
    return touched_with(record, truth, "fingertip" if choice == "hand" else "stick")


def draw_test_targets(
    z: Zones, cfg: ToolUseConfig, limits: np.ndarray, rng: np.random.Generator
) -> tuple[np.ndarray, list[str], np.ndarray]:
    """The experimenter's test targets, each one's true zone and its distance to the nearest zone boundary.

    ``protocol.test_targets="uniform"``: uniform over the table the camera sees
    (``protocol.test_view_lo``/``hi``), near the boundaries too, where the target does not overlap
    the robot at rest (:func:`_clear_of_rest_pose`).  ``"zones"``: cycling through the zones hand,
    stick, stick, none with 2 cm margins (:func:`~bodyschema.behaviour.workspace.sample_targets`,
    the protocol before issue 12).

    Returns:
        Target centres, shape (N, 2), m; each one's zone (:func:`reach_zone`, the kinematic truth);
        each one's distance to the nearest point of another zone, shape (N,), m (searched to 5 cm).
    """
    pr = cfg.protocol
    lo_xy, hi_xy = np.array(pr.test_view_lo), np.array(pr.test_view_hi)

    def _truth(xy: np.ndarray) -> str:
        if np.any(xy < lo_xy) or np.any(xy > hi_xy):
            return "out of view"
        return tool_zone(xy, cfg, limits)

    if pr.test_targets == "zones":
        targets, names = sample_targets(z, pr.n_test_targets, rng, truth=_truth)
    else:
        targets = sample_uniform(
            pr.n_test_targets, lo_xy, hi_xy, rng, keep=lambda p: _clear_of_rest_pose(p, cfg)
        )
        names = [_truth(p) for p in targets]
    margins = np.array([boundary_distance(p, _truth) for p in targets], dtype=float)
    return targets, names, margins


def _clear_of_rest_pose(xy: np.ndarray, cfg: ToolUseConfig, gap_m: float = 0.015) -> bool:
    """Whether a target at ``xy`` stays ``gap_m`` (a link's half-width and some air) off the arm and the
    stick in the rest posture, where every test reach starts."""
    reach, turn = tool_geometry(cfg)
    theta = np.radians(cfg.arm.initial_angles_deg) + np.array([0.0, turn])  # the forearm to the tool's end
    clearance = arm_clearance(theta, cfg.arm.l1, reach, xy)
    head = 0.5 * cfg.tool.rake_width if cfg.tool.shape == "rake" else 0.0
    return bool(clearance > cfg.arm.target_radius + gap_m + head)


def tool_geometry(cfg: ToolUseConfig) -> tuple[float, float]:
    """The experimenter's geometry of the held tool: its working end from the elbow as a point at
    ``reach`` m on a line turned ``turn`` rad from the forearm (0 for the straight stick and the rake).

    Returns:
        ``(reach, turn)``: m, rad.
    """
    along, across = tool_end_offset(cfg.tool.shape, cfg.tool.length, cfg.tool.bend_deg)
    return float(np.hypot(cfg.arm.l2 + along, across)), float(np.arctan2(across, cfg.arm.l2 + along))


def tool_posture(xy: Any, cfg: ToolUseConfig, limits: np.ndarray) -> np.ndarray | None:
    """Joint angles putting the tool's working end at ``xy`` within the joint limits, or ``None``."""
    reach, turn = tool_geometry(cfg)
    shifted = np.asarray(limits, dtype=float) + np.array([[0.0, 0.0], [turn, turn]])
    th = start_posture(cfg.arm.l1, reach, xy, shifted)
    return None if th is None else th - np.array([0.0, turn])


def tool_zone(xy: Any, cfg: ToolUseConfig, limits: np.ndarray) -> str:
    """The kinematic truth of a target centre: ``"hand"`` if the hand point can be put on it within
    the joint limits, else ``"stick"`` if the tool's working end can, else ``"none"``."""
    if start_posture(cfg.arm.l1, cfg.arm.l2, xy, limits) is not None:
        return "hand"
    return "stick" if tool_posture(xy, cfg, limits) is not None else "none"


def draw_tool_targets(
    cfg: ToolUseConfig, limits: np.ndarray, rng: np.random.Generator, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """The experimenter's targets for a studied tool: uniform over the table the camera sees where only
    that tool reaches (:func:`tool_zone` is ``"stick"``), near the edges of its reach too.

    Returns:
        Target centres, shape (n, 2), m; each one's distance to the nearest zone boundary, shape (n,), m.
    """
    lo, hi = np.array(cfg.protocol.test_view_lo), np.array(cfg.protocol.test_view_hi)

    def keep(p: np.ndarray) -> bool:
        return tool_zone(p, cfg, limits) == "stick" and _clear_of_rest_pose(p, cfg)

    targets = sample_uniform(n, lo, hi, rng, keep=keep)
    margins = np.array([boundary_distance(p, lambda q: tool_zone(q, cfg, limits)) for p in targets])
    return targets, margins


def jc_truth(arm: Any, cfg: ToolUseConfig, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo's ``J_c = J_h^-1 J_s`` (``mj_jacSite`` of the hand and the tool's end) at ``n`` postures
    whose working end lies uniformly over the tool's zone (the postures babbling and reaching use).

    Returns:
        The postures, shape (n, 2), rad; ``J_c`` at each, shape (n, 2, 2).
    """
    lim = np.asarray(arm.joint_limits)
    lo, hi = np.array(cfg.protocol.test_view_lo), np.array(cfg.protocol.test_view_hi)
    ends = sample_uniform(n, lo, hi, rng, keep=lambda p: tool_zone(p, cfg, lim) == "stick")
    thetas = np.array([tool_posture(p, cfg, lim) for p in ends])
    jh, js = arm.true_jacobians(thetas)
    return thetas, np.linalg.solve(jh, js)


def stick_pose(arm: Any) -> tuple[np.ndarray, np.ndarray]:
    """Where the experimenter sees the stick: its tip and the hand point (its other end), each (2,), m."""
    truth = arm.true_positions()
    return truth["stick_tip"], truth["hand"]


def jc_theory(l2: float, stick: float) -> np.ndarray:
    """The true J_c of a collinear stick, [[1, 0], [k - 1, k]] with k = (l2 + stick) / l2 (shape (2, 2))."""
    return kinematics.theoretical_jc(l2, stick)


def vision_error_survey(
    arm: Any, tracker: Any, rng: np.random.Generator, n: int = 40
) -> dict[str, np.ndarray]:
    """Vision error of each marker over random postures and target positions in the workspace.

    The arm is reset to postures drawn uniformly within the joint limits (stick held) and the target
    to positions drawn within the stick's reach; a sample is kept when all three markers lie in the
    calibrated workspace (the :func:`~bodyschema.behaviour.calibration.calibration_grid` rectangle)
    and the target does not overlap the hand or the tip (a pose only penetration could produce).
    Each kept frame's marker positions are compared with MuJoCo's ground truth. The arm is left
    reset to its rest posture afterwards.

    Args:
        arm: The :class:`~bodyschema.embodiments.planar_arm.PlanarArm`.
        tracker: A :class:`~bodyschema.perception.markers.MarkerTracker`.
        rng: Draws the postures and targets.
        n: Number of frames.

    Returns:
        ``{"hand", "stick_tip", "target"}`` -> errors, shape (n,), m (NaN where a marker was not
        seen, e.g. covered by the target).
    """
    lim = arm.joint_limits
    had = arm.has_stick
    cfg = arm.config
    reach = cfg.l1 + cfg.l2 + cfg.stick_length
    grid = calibration_grid(2)
    lo, hi = grid.min(axis=0), grid.max(axis=0)
    clear = cfg.target_radius + cfg.hand_radius + 0.005
    out: dict[str, list[float]] = {"hand": [], "stick_tip": [], "target": []}
    while len(out["hand"]) < int(n):
        theta = rng.uniform(lim[:, 0], lim[:, 1])
        r = rng.uniform(0.2, 1.0) * reach
        a = rng.uniform(0.0, np.pi)
        target = np.array([r * np.cos(a), r * np.sin(a)])
        arm.reset(theta, stick=True, target_xy=target)
        truth = arm.true_positions()
        pts = np.stack([truth["hand"], truth["stick_tip"], target])
        if np.any(pts < lo) or np.any(pts > hi):
            continue  # outside the calibrated workspace
        if min(np.linalg.norm(pts[:2] - target, axis=1)) < clear:
            continue  # a marker pressed into the target (only reachable by penetration)
        seen = tracker.positions(arm.camera_frame())
        for k in out:
            out[k].append(float(np.linalg.norm(seen[k] - truth[k])))
    arm.reset(stick=had)
    return {k: np.asarray(v) for k, v in out.items()}
