"""Tests of the person demonstrator's controller: reach models, reaches, grasps by touch, gestures."""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest

from bodyschema.behaviour.person import PersonStyle, person_controller, person_gesture
from bodyschema.behaviour.person_phases import Move, PersonController
from bodyschema.behaviour.person_reach import (
    endpoint_scatter,
    fitts_duration,
    min_jerk,
    min_jerk_via,
    person_ik,
)
from bodyschema.embodiments.humanoid import WORKSPACE, HeadCameraConfig, Humanoid
from bodyschema.errors import UnknownNameError

DT = 0.02  # the session's control tick [s]
START = WORKSPACE + np.array([0.01, -0.02])


@pytest.fixture(scope="module")
def body():
    b = Humanoid(HeadCameraConfig(width=64, height=48), demonstrator="person")
    yield b
    b.close()


class _NoPoses:
    """The body with every pose-setting call made to raise (after the scene's reset)."""

    def __init__(self, body: Humanoid, monkeypatch: pytest.MonkeyPatch) -> None:
        def refuse(*_a, **_k):
            raise AssertionError("the person set a pose")

        for name in ("reset", "place_object", "place_in_hand"):
            monkeypatch.setattr(body, name, refuse)


def _scene(body: Humanoid, obj: str = "ball", at: np.ndarray = START) -> None:
    body.reset(objects={obj: at})
    body.step(50)


def _run(body: Humanoid, ctl, limit: float = 12.0, watch=None) -> float:
    t = 0.0
    while t < limit and not ctl.done:
        ctl.update(DT)
        body.step(int(round(DT / body.timestep)))
        t += DT
        if watch is not None:
            watch(t)
    body.step(300)
    return t


# ---------------------------------------------------------------------------------- reach models
def test_min_jerk_via_a_point_on_the_line_is_the_straight_min_jerk_path():
    """Through its own midpoint, the via-point solution is the one-segment minimum-jerk path."""
    p0, p1 = np.array([0.0, 0.0, 0.0]), np.array([0.3, -0.1, 0.05])
    s = np.linspace(0, 1, 101)
    path, tv = min_jerk_via(p0, 0.5 * (p0 + p1), p1, s)
    assert tv == pytest.approx(0.5)
    np.testing.assert_allclose(path, min_jerk(p0, p1, s), atol=1e-9)


def test_min_jerk_via_passes_the_via_point_at_rest_at_both_ends_with_one_speed_peak():
    """A gently curved path meets its via point, starts and ends at rest, its speed bell-shaped.

    (A path bent much further, e.g. a 0.08 m rise over 0.3 m, gets two speed peaks, as Flash and
    Hogan's via-point movements do.)
    """
    p0, pv, p1 = np.zeros(3), np.array([0.15, 0.02, 0.04]), np.array([0.3, 0.0, 0.0])
    s = np.linspace(0, 1, 401)
    path, tv = min_jerk_via(p0, pv, p1, s)
    assert np.min(np.linalg.norm(path - pv, axis=1)) < 1e-3
    speed = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert speed[0] < 0.02 * speed.max() and speed[-1] < 0.02 * speed.max()
    peak = int(np.argmax(speed))
    assert 0.3 < peak / len(speed) < 0.7
    assert np.all(np.diff(speed[: peak - 2]) > 0) and np.all(np.diff(speed[peak + 2 :]) < 0)


def test_fitts_and_schmidt():
    """Duration grows with log distance (Fitts); end scatter grows with mean speed D/T (Schmidt)."""
    d = np.array([0.05, 0.1, 0.2, 0.4])
    t = np.array([fitts_duration(x) for x in d])
    assert np.all(np.diff(t) > 0) and np.all(np.diff(np.diff(t)) < 0.1)
    assert endpoint_scatter(0.3, fitts_duration(0.3), 0.004) == pytest.approx(0.004)
    assert endpoint_scatter(0.3, fitts_duration(0.3) / 2, 0.004) == pytest.approx(0.008)


# ---------------------------------------------------------------------------------- reaching
@pytest.mark.parametrize("hand", ["right", "left"])
def test_reach_ends_within_a_centimetre_with_a_bell_shaped_speed(body, hand, monkeypatch):
    """Without scatter the grasp point ends within 1 cm of the goal; its speed rises then falls once."""
    _scene(body)
    _NoPoses(body, monkeypatch)
    style = PersonStyle(aim_jitter=0.0, path_jitter=0.0, speed_jitter=0.0)
    ik = person_ik(body.person.kinematic_xml())
    ctl = PersonController(body.person, hand, ik, style, 1.0, np.random.default_rng(0))
    goal = np.array([0.0, 0.15 if hand == "left" else -0.15, 0.12])
    ctl.phases = deque([Move(lambda _: goal)])
    pts = [body.person.grasp_point(hand)]
    _run(body, ctl, watch=lambda t: pts.append(body.person.grasp_point(hand)))
    assert np.linalg.norm(body.person.grasp_point(hand) - goal) < 0.01
    speed = np.convolve(np.linalg.norm(np.diff(np.array(pts), axis=0), axis=1), np.ones(3) / 3, "same")
    peak = int(np.argmax(speed))
    assert speed[peak] > 10 * max(speed[1], speed[-2])
    rising, falling = np.diff(speed[1 : peak + 1]), np.diff(speed[peak:-1])
    assert np.mean(rising > -1e-4) > 0.9 and np.mean(falling < 1e-4) > 0.9


# ---------------------------------------------------------------------------------- actions
@pytest.mark.parametrize(("hand", "obj"), [("right", "ball"), ("left", "box"), ("right", "bottle")])
def test_hold_grasps_and_lifts_through_contacts_alone(body, hand, obj, monkeypatch):
    """A hold closes the fingers on the object until the pads press and lifts it, no pose ever set."""
    _scene(body, obj)
    _NoPoses(body, monkeypatch)
    z0 = body.object_position(obj)[2]
    ctl, speed, _ = person_controller(
        body, hand, "hold", obj, WORKSPACE, WORKSPACE, PersonStyle(), np.random.default_rng(1)
    )
    _run(body, ctl)
    assert ctl.done and ctl.holding and speed > 0
    assert body.holder(obj) == "human"
    assert body.object_position(obj)[2] > z0 + 0.08
    pads = body.person.pad_forces(hand)
    assert pads[0] > 0.4 and pads[1:].max() > 0.4


def test_pick_then_place_moves_the_object_to_the_place_point_and_lets_go(body, monkeypatch):
    """Picked up and placed in the same simulation, the object rests free on the table at the point."""
    _scene(body, "box")
    _NoPoses(body, monkeypatch)
    rng = np.random.default_rng(2)
    pick, _, home = person_controller(body, "right", "pick", "box", WORKSPACE, WORKSPACE, PersonStyle(), rng)
    _run(body, pick)
    assert pick.holding and body.holder("box") == "human"
    assert np.linalg.norm(body.object_position("box")[:2] - home[:2]) < 0.05
    point = WORKSPACE + np.array([0.0, 0.05])
    place, _, _ = person_controller(body, "right", "place", "box", point, WORKSPACE, PersonStyle(), rng)
    assert place.holding  # it starts from what its pads feel
    _run(body, place)
    p = body.object_position("box")
    assert not place.holding and body.holder("box") is None
    assert body.object_contacts("box") == {"table"}
    assert np.linalg.norm(p[:2] - point) < 0.03


@pytest.mark.parametrize("hand", ["right", "left"])
def test_take_pulls_the_object_towards_the_person(body, hand, monkeypatch):
    """A take leaves the object free on the table, at least 0.1 m nearer the person."""
    _scene(body, "ball")
    _NoPoses(body, monkeypatch)
    p0 = body.object_position("ball")
    ctl, _, _ = person_controller(
        body, hand, "take", "ball", WORKSPACE, WORKSPACE, PersonStyle(), np.random.default_rng(3)
    )
    _run(body, ctl)
    toward = body.person.base[:2] - p0[:2]
    toward /= np.linalg.norm(toward)
    p = body.object_position("ball")
    assert np.dot(p[:2] - p0[:2], toward) > 0.1
    assert body.object_contacts("ball") == {"table"}


@pytest.mark.parametrize(
    ("hand", "kind"), [("right", "pass"), ("left", "pass"), ("right", "fidget"), ("left", "idle")]
)
def test_gestures_touch_no_object(body, hand, kind, monkeypatch):
    """A pass, a fidget or idling never touches an object and moves none; only a pass crosses the table.

    (A pass comes within 0.15 m of the workspace centre; a fidget or idling stays 0.2 m from it,
    out of the 0.1 m round it where the objects stand.)"""
    body.reset(
        objects={"ball": START, "box": WORKSPACE + np.array([0.0, 0.1]), "bottle": WORKSPACE - [0.0, 0.1]}
    )
    body.step(50)
    _NoPoses(body, monkeypatch)
    before = {o: body.object_position(o) for o in ("ball", "box", "bottle")}
    touched: list[str] = []

    def watch(_t: float) -> None:
        touched.extend(c for o in before for c in body.object_contacts(o) if c.startswith("human"))

    def centre() -> float:
        return float(np.linalg.norm(body.person.grasp_point(hand)[:2] - WORKSPACE))

    ctl = person_gesture(body, hand, kind, 3.0, WORKSPACE, PersonStyle(), np.random.default_rng(4))
    near = [centre()]
    _run(body, ctl, watch=lambda t: (watch(t), near.append(centre())))
    assert not touched
    for o, p in before.items():
        assert np.linalg.norm(body.object_position(o) - p) < 1e-3
    assert (min(near) < 0.15) if kind == "pass" else (min(near) > 0.2)


def test_bad_names_are_refused(body):
    """An unknown action, gesture, hand or object is one clear error."""
    rng = np.random.default_rng(0)
    with pytest.raises(UnknownNameError, match="action 'push'"):
        person_controller(body, "right", "push", "ball", WORKSPACE, WORKSPACE, PersonStyle(), rng)
    with pytest.raises(UnknownNameError, match="hand 'middle'"):
        person_gesture(body, "middle", "pass", 1.0, WORKSPACE, PersonStyle(), rng)
    with pytest.raises(UnknownNameError, match="gesture 'wave'"):
        person_gesture(body, "left", "wave", 1.0, WORKSPACE, PersonStyle(), rng)
    with pytest.raises(UnknownNameError, match="object 'cup'"):
        person_controller(body, "right", "hold", "cup", WORKSPACE, WORKSPACE, PersonStyle(), rng)


def test_a_place_with_an_empty_hand_moves_nothing(body, monkeypatch):
    """A place by a hand that holds nothing goes down at the place point and leaves the object be."""
    _scene(body, "box")
    _NoPoses(body, monkeypatch)
    p0 = body.object_position("box")
    point = WORKSPACE + np.array([0.0, 0.1])
    ctl, _, _ = person_controller(
        body, "right", "place", "box", point, WORKSPACE, PersonStyle(), np.random.default_rng(5)
    )
    assert not ctl.holding
    near = [1.0]
    _run(
        body,
        ctl,
        watch=lambda t: near.append(float(np.linalg.norm(body.person.grasp_point("right")[:2] - point))),
    )
    assert ctl.done and min(near) < 0.03
    assert np.linalg.norm(body.object_position("box") - p0) < 0.005


@pytest.mark.parametrize(("side", "hand"), [("left", "right"), ("right", "left")])
def test_a_fidget_beside_the_robot_keeps_off_its_arm(side, hand, monkeypatch):
    """Standing at the robot's side, the near hand rests and fidgets without touching the robot."""
    b = Humanoid(HeadCameraConfig(width=64, height=48), side=side, demonstrator="person")
    try:
        _scene(b)
        _NoPoses(b, monkeypatch)
        robot = {g for g in range(b.model.ngeom) if b._geom_label[g] == 1}
        hits = [0]

        def watch(_t: float) -> None:
            for c in b.data.contact[: b.data.ncon]:
                if {b._geom_label[c.geom1], b._geom_label[c.geom2]} == {1, 2}:
                    hits[0] += c.geom1 in robot or c.geom2 in robot

        ctl = person_gesture(b, hand, "fidget", 3.0, WORKSPACE, PersonStyle(), np.random.default_rng(6))
        _run(b, ctl, watch=watch)
        assert ctl.done and hits[0] == 0
    finally:
        b.close()


def test_a_bottle_held_round_its_middle_is_set_down_standing_at_least_half_the_time(body, monkeypatch):
    """Hold then put back, ten times: the bottle stands (its centre above its radius) in at least half."""
    rng = np.random.default_rng(0)
    standing = 0
    for _ in range(10):
        at = WORKSPACE + rng.uniform(-0.03, 0.03, size=2)
        _scene(body, "bottle", at)
        hold, _, _ = person_controller(body, "right", "hold", "bottle", at, WORKSPACE, PersonStyle(), rng)
        _run(body, hold)
        back = at + rng.uniform(-0.02, 0.02, size=2)
        place, _, _ = person_controller(body, "right", "place", "bottle", back, WORKSPACE, PersonStyle(), rng)
        _run(body, place)
        standing += int(body.object_position("bottle")[2] > 0.03)  # lying, its centre is 0.02 up
    assert standing >= 5, standing  # held 0.025 m below its top: 3 of these 10
