"""The grader's effects, judged from the scene of a real humanoid: hold, place, take, none."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.embodiments.humanoid import WORKSPACE, Humanoid
from bodyschema.experiments.action_mirroring.grading import TAKE_DISTANCE, EffectJudge, Grader


@pytest.fixture(scope="module")
def body():
    with Humanoid() as b:
        yield b


def _settle(body: Humanoid, seconds: float = 0.4) -> None:
    body.step(body.steps_for(seconds))


def test_untouched_object_has_no_effect(body):
    """An object left where it was: no effect for either agent."""
    body.reset(objects={"ball": WORKSPACE})
    judges = [EffectJudge(body, "ball", a, False) for a in ("left", "human")]
    _settle(body)
    assert [j.effect() for j in judges] == ["none", "none"]


def test_object_held_off_the_table_is_held(body):
    """The object between the actor's closed fingers, off the table: hold (for that actor only)."""
    body.reset(objects={"box": WORKSPACE})
    judge, other = EffectJudge(body, "box", "left", False), EffectJudge(body, "box", "human", False)
    body.place_in_hand("box", "left")
    _settle(body)
    assert body.holder("box") == "left"
    assert judge.effect() == "hold" and other.effect() == "none"


def test_released_object_on_the_table_is_placed(body):
    """An object that started in the hand and rests on the table, free of the hand: place."""
    body.reset()
    body.place_in_hand("bottle", "left")
    _settle(body)
    judge = EffectJudge(body, "bottle", "left", True)
    assert judge.effect() == "hold"  # not let go: still a hold
    body.place_object("bottle", np.array([*WORKSPACE, 0.0405]))
    body.set_fingers("left", 0.05)
    _settle(body)
    assert judge.effect() == "place"


def test_object_moved_towards_the_actor_is_taken(body):
    """Moved more than TAKE_DISTANCE towards the robot: a take by the robot, not by the demonstrator."""
    body.reset(objects={"ball": WORKSPACE})
    robot, human = EffectJudge(body, "ball", "left", False), EffectJudge(body, "ball", "human", False)
    body.place_object("ball", np.array([WORKSPACE[0] - 2 * TAKE_DISTANCE, WORKSPACE[1], 0.0255]))
    _settle(body)
    assert robot.effect() == "take" and human.effect() == "none"


def test_babbled_codes_are_graded_by_their_effect_without_renaming_them():
    """The robot keeps its own name for a babbled code; the grader names it after its usual effect."""
    g = Grader(None)  # type: ignore[arg-type]  # naming needs no session
    assert g.babbled("babble:{{LA,TA},{LA,NE}}", "take") == "take"
    assert g.babbled("babble:{{LA,TA},{LA,NE}}", "none") == "babble:{{LA,TA},{LA,NE}}"
    g.babbled("babble:{{LA,TA},{LA,NE}}", "take")
    assert g.recalled_name("babble:{{LA,TA},{LA,NE}}") == "take"
    g.babbled("babble:{{LA,HO}}", "none")
    assert g.recalled_name("babble:{{LA,HO}}") == "babble:{{LA,HO}}"
    assert g.recalled_name("hold") == "hold"  # a taught action keeps the teacher's name
