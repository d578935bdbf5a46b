"""No simulator state reaches the robot's perception or recall (issue 10).

The whole protocol runs with the grader replaced by a stub that grades nothing and with the
humanoid's ground-truth accessors made to raise, except where the demonstrator (a person who
looks at the scene) reads where the object is.  If any perception, memory or decision of the
robot read the simulator's truth, the run would fail.
"""

from __future__ import annotations

import sys
from contextlib import nullcontext
from typing import Any

import numpy as np
import pytest

from bodyschema.embodiments.humanoid import Humanoid
from bodyschema.experiments.action_mirroring import runner
from bodyschema.experiments.action_mirroring.grading import match_stream
from bodyschema.runs import build_config

TRUTH = (
    "segmentation",
    "object_position",
    "object_contacts",
    "holder",
    "project",
    "grasp_point",
    "body_position",
)
# the person sees the object; the body's own methods use its state to carry out the experimenter's
# set-up (``place_in_hand`` hands an object over: the start of a place, an experimenter's act)
BODY = "bodyschema.embodiments."
ALLOWED = {
    "object_position": ("bodyschema.behaviour.demonstrator", "bodyschema.behaviour.person", BODY),
}


class _Phase:
    def advance(self, n: int = 1) -> None:
        pass


class _Judge:
    def effect(self) -> str:
        return "none"


class _BlindGrader:
    """Grades nothing and never reads the simulator."""

    def __init__(self, session: Any) -> None:
        self.iou: list[float] = []
        self.hand_err: list[float] = []
        self.streams: dict[str, Any] = {}

    def body_iou(self, mask: np.ndarray) -> None:
        pass

    def hand_error(self, estimate: np.ndarray) -> None:
        pass

    def fig9_truth(self) -> dict[str, np.ndarray]:
        return {}

    def identification_test(self) -> dict[str, Any]:
        return {"rate": float("nan"), "errors": np.zeros(0), "queries": 0, "out_of_view_rejected": True}

    def judge(self, obj: str, actor: str, started_holding: bool | None = None) -> _Judge:
        return _Judge()

    def scene_record(self, obj: str) -> np.ndarray:
        return np.array([-0.06, 0.0])  # not read from the scene: the robot's scene is set up blind

    def track_object(self, condition: str, obj: str, t: float) -> None:
        pass

    def object_track(self, condition: str) -> dict[str, np.ndarray]:
        return {"t": np.zeros(0), "xyz": np.zeros((0, 3))}

    def match_stream(self, items: list[Any], windows: list[Any], seconds: float, condition: str) -> list[Any]:
        return match_stream(items, windows)[0]  # from the script and the robot's windows alone

    def babbled(self, label: str, effect: str) -> str:
        return label

    def recalled_name(self, label: str) -> str:
        return label


def _guard(name: str) -> Any:
    original = getattr(Humanoid, name)

    def guarded(self: Humanoid, *args: Any, **kwargs: Any) -> Any:
        caller = sys._getframe(1).f_globals.get("__name__", "")
        if not caller.startswith(ALLOWED.get(name, (BODY,))):
            raise AssertionError(f"ground truth Humanoid.{name} read by {caller}")
        return original(self, *args, **kwargs)

    return guarded


@pytest.mark.slow
def test_the_protocol_runs_blind_to_the_simulators_truth(monkeypatch):
    monkeypatch.setattr(runner, "Grader", _BlindGrader)
    for name in TRUTH:
        monkeypatch.setattr(Humanoid, name, _guard(name))
    cfg = build_config(
        "action-mirroring",
        [
            "body.babbling_moves=16",
            "objects.queries=0",
            "robot.trials_per_action=1",
            "demonstrator.trials_per_action=1",
            "babbling.actions=2",
            "babbling.checkpoints=1",
        ],
        quick=True,
    )

    class _Ctx:
        video = False

        def phase(self, name: str, total: int | None = None) -> Any:
            return nullcontext(_Phase())

        def add_frame(self, frame: np.ndarray) -> None:
            pass

    result = runner.run(cfg, 0, _Ctx())  # type: ignore[arg-type]
    m = result.metrics
    assert m["vocabulary_size"] >= 1  # the robot stored what it saw itself do
    assert m["visuomotor_samples"] >= 3
    # the stub judged no effect, so every trial is a miss: nothing graded leaked into success
    assert m["mirroring_success_rate"] == 0.0
    assert m["recognition_rate"] is not None
