"""What an action-mirroring run needs, from its settings: robot time and peak memory.

Robot time is the sum of the protocol's steps (see :mod:`.protocol`):

- body discovery: ``body.babbling_moves`` moves of at most ``1.2 body.move_time`` (the moves'
  random factor is U(0.8, 1.2)) each followed by ``body.pause_time``;
- object discovery: ``objects.presentations`` pokes of each of the three objects, one take each;
- identification: ``objects.queries`` scenes of 0.1 s settling;
- the vocabulary: ``robot.trials_per_action`` self-executed actions per action (or
  ``robot.babbling_codes`` babbled codes);
- mirroring and the study of conditions: per demonstration, the demonstrator's action (slower by
  ``1 / demonstrator.speed_scale``) and the robot's mirrored execution, and per block the robot's
  grasp before a mirrored place; a block's stream (three demonstrations with their pauses and
  gestures, measured 26-29 s of robot time with the person) fits in its three actions' allowance;
- the babbling study: ``babbling.actions`` babbled actions, then at most one execution per default
  demonstration and vocabulary size (``babbling.checkpoints``; executions are reused when the same
  code is recalled again).

An action's time is :data:`SELF_ACTION_S` (a take, hold or place of the robot, 0.8 s tail
included) scaled by how much slower than the default synergies move (``robot.speed``), capped by
the protocol's clip limits (20 s for the robot, 30 s for a demonstration).  Measured on seed 0 at
the default timing: a self action 7.05 s on average (7.9 s at most), a demonstration with the
robot's execution 13.8 s (15.0 s at most), a poke 7.7 s, a babbled move 2.21 s.  With the
person's stream of blocks (seed 1, commit 16643cb, without the babbling study) the estimate is
1.17-1.21x the measured total: quick 312 s estimated vs 265.5 s run, quick with 6 blocks 578 s vs
477.9 s.  The full preset was measured only before the stream (twin clips, fewer conditions, no
grasp before a mirrored place: 2080 s run, 2784 s then estimated); the study's bound (an
execution per demonstration and size) is loose: with it that full run took 2936 s (seed 100).

Memory: the body (MuJoCo model and data, the EGL renderer and its buffers: 97 MB measured at
160x120, 12 MB more at 640x480), the perception maps (about forty float64 images: motion image,
correlation map, flicker, masks), and, as an upper bound, every frame the robot takes kept as RGB
for ``--video`` (the estimate cannot tell whether the video is asked for; without it, frames are
not kept).  Measured peak RSS: quick 274 MB with 202 MB of it the interpreter and libraries.
"""

from __future__ import annotations

from bodyschema.embodiments.humanoid import OBJECTS
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig
from bodyschema.experiments.registry import Estimate

__all__ = ["estimate", "SELF_ACTION_S", "POKE_S", "BODY_BYTES"]

SELF_ACTION_S = 9.0  # robot time of one self-executed action at the default timing, upper-ish [s]
POKE_S = 9.0  # robot time of one poke (a take) in object discovery, upper-ish [s]
SETUP_S = 0.5  # scene reset and settling before an action, and handing an object over [s]
ROBOT_LIMIT_S = 20.8  # a robot clip's limit plus its tail [s]
DEMO_LIMIT_S = 30.8  # a demonstration clip's limit plus its tail [s]
BODY_BYTES = 160e6  # the humanoid, its renderer and buffers, with room [bytes]
MAPS_PER_PIXEL = 40 * 8  # perception maps: about forty float64 images [bytes / px]
DEFAULT_SPEED = 0.25  # the synergies' default speed, robot.speed [m/s]


def _conditions(cfg: ActionMirroringConfig) -> list[float]:
    """The demonstrator speed of every condition of the study (one entry per condition): speeds,
    sides, appearances and, with the person, its other hand and the twin (``studies._conditions``)."""
    r, d = cfg.robustness, cfg.demonstrator
    n = len(r.sides) + len(r.rgbas)
    if d.kind == "person":
        n += sum(h != d.hand for h in r.hands) + int(r.twin)
    return [*r.speeds, *([d.speed_scale] * n)]


def estimate(cfg: ActionMirroringConfig) -> Estimate:
    """Robot time and peak memory of a run with ``cfg``.

    Measured against seed 1 (the stream of blocks): quick 265.5 s of robot time run, 312 s
    estimated; before the stream, seed 0's full run took 2080 s (20133 frames); memory estimated
    0.33 GB (quick) and 1.77 GB (full, then), almost all of it the frames a ``--video`` run keeps
    (1.16 GB for that full run's 20133 frames).
    """
    b, o, r, d = cfg.body, cfg.objects, cfg.robot, cfg.demonstrator
    slow = max(1.0, DEFAULT_SPEED / r.speed)
    robot_action = min(ROBOT_LIMIT_S, SELF_ACTION_S * slow) + SETUP_S
    n_actions = len(cfg.actions)
    babble = b.babbling_moves * (1.2 * b.move_time + b.pause_time)
    pokes = len(OBJECTS) * o.presentations * (min(ROBOT_LIMIT_S, POKE_S * slow) + SETUP_S)
    ident = 0.1 * o.queries + 0.05
    jobs = r.trials_per_action * n_actions if r.vocabulary == "manual" else r.babbling_codes
    vocab = jobs * robot_action

    grasps = int("place" in cfg.actions)  # a mirrored place may first grasp (one robot action)

    def demos(n: int, speed: float) -> float:
        demo = min(DEMO_LIMIT_S, SELF_ACTION_S * slow / speed) + SETUP_S
        return n * (n_actions * (demo + robot_action) + grasps * robot_action)

    mirroring = demos(d.trials_per_action, d.speed_scale)
    study = sum(demos(cfg.robustness.trials_per_action, v) for v in _conditions(cfg))
    bb = cfg.babbling
    babbled = bb.actions * robot_action
    if bb.actions:  # at most one execution per demonstration and vocabulary size
        babbled += d.trials_per_action * n_actions * bb.checkpoints * robot_action
    robot_time = babble + pokes + ident + vocab + mirroring + study + babbled
    pixels = cfg.camera.width * cfg.camera.height
    frames = robot_time / cfg.camera.frame_interval
    memory = BODY_BYTES + pixels * MAPS_PER_PIXEL + frames * pixels * 3
    drivers = (
        "demonstrator.trials_per_action",
        "robustness.trials_per_action",
        "body.babbling_moves",
        "camera.width",
        "camera.frame_interval",
    )
    return Estimate(robot_time_s=robot_time, memory_bytes=memory, drivers=drivers)
