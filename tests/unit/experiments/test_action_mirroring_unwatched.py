"""The robot's unwatched executions (a mirrored action, the grasp before it) render no frame.

The robot uses no frame of them (their effect is graded from the scene), so rendering them only
cost time; a run that keeps a video still renders them, and an execution whose frames
are logged (touch by frame, as the vocabulary's) renders one every frame interval.
"""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.synergies import action_code
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig
from bodyschema.experiments.action_mirroring.grading import Grader
from bodyschema.experiments.action_mirroring.protocol import execute_robot
from bodyschema.experiments.action_mirroring.session import Session
from bodyschema.experiments.registry import RunContext
from bodyschema.perception.objects import cue_channels


def _frames(video: bool, watched: bool) -> tuple[int, float]:
    s = Session(ActionMirroringConfig(), 0, RunContext(video=video))
    try:
        g = Grader(s)
        s.scene("ball", np.random.default_rng(0))
        # the ball's cues where it is seen (the identification phase's job in a run)
        ch = cue_channels(s.body.camera_frame(), s.memory.params)
        cx, cy = s.body.project(s.body.object_position("ball")[None])[0]
        ys, xs = np.mgrid[int(cy) - 2 : int(cy) + 3, int(cx) - 2 : int(cx) + 3]
        pts = np.stack([xs.ravel(), ys.ravel()], 1)
        s.memory.memorise("ball", ch.cues_at(pts)[None], (6, 6), np.random.default_rng(0))
        # no body discovery here: every arm state decodes to where the arm is (it only goes through
        # the code's phases); how far it moves does not matter to what is rendered
        s.decoder = lambda px: lambda state, coords, holding: np.asarray(coords[:2], float)  # type: ignore[method-assign]
        t0 = s.sim_time
        log: dict[str, list] | None = {"t": [], "touch": []} if watched else None
        execute_robot(s, g, action_code("hold"), "ball", None, None, log=log, grade=False)
        return s.frames, s.sim_time - t0
    finally:
        s.body.close()


@pytest.mark.parametrize(("video", "watched"), [(False, False), (True, False), (False, True)])
def test_only_watched_or_recorded_executions_render_frames(video: bool, watched: bool) -> None:
    frames, seconds = _frames(video, watched)
    assert seconds > 0.3  # the code's phases took a while
    if video or watched:
        interval = ActionMirroringConfig().camera.frame_interval
        assert frames >= int(0.9 * seconds / interval)
    else:
        assert frames == 0
