"""Step 2b of the tool-use protocol (ours, for the paper's "timing is crucial"): touches the memory must
not attribute to the stick's tip.

Each control repeats step 2's swing set-up (:func:`~.protocol.swing_stick`) with one thing wrong:

* :func:`delay_touch`: touch arrives late behind vision (the paper's claim: timing is crucial);
* :func:`poke_decoys`: the experimenter pushes the target into the still stick's shaft (touch that no
  tracked point caused);
* :func:`cross_wires`: the palm's two switch wires crossed, so the timing and the distance profile
  are right but the touch comes from the wrong side of the palm: only the GNN's recalled approach
  direction can reject it (issue 12: the GNN in the loop).
"""

from __future__ import annotations

import numpy as np

from bodyschema.behaviour import poking
from bodyschema.behaviour.hit_judge import HitJudge
from bodyschema.experiments import registry
from bodyschema.experiments.tool_use.grading import stick_pose, tip_hit
from bodyschema.experiments.tool_use.records import CrossedTrial, DelayTrial, Swinging
from bodyschema.experiments.tool_use.rig import Rig
from bodyschema.models.visuotactile_memory import VisuotactileMemory
from bodyschema.rng import RngStreams

__all__ = ["delay_touch", "poke_decoys", "cross_wires"]


def delay_touch(
    rig: Rig, mem: VisuotactileMemory, setup: Swinging, streams: RngStreams, ctx: registry.RunContext
) -> list[DelayTrial]:
    """Repeat the swing with touch delayed behind vision by each ``protocol.delay_sweep_s``.

    Hits delayed by ``protocol.decoy_min_delay_s`` or more, and hits on the stick's shaft, are
    decoys the memory must reject (:mod:`.metrics` counts them); whether a hit was at the tip is
    graded from the simulator's contacts at the physical onset (the felt onset less the delay).

    Args:
        rig: The robot.
        mem: The memory learned in step 1.
        setup: Step 2's swing set-up (the same target and centre).
        streams: The run's streams (a fresh ``delay-<k>`` stream for each delay).
        ctx: The run context.

    Returns:
        One trial per delay.
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    delays = np.asarray(pr.delay_sweep_s, dtype=float)
    trials = []
    with ctx.phase("5 timing control (delays)", total=len(delays)) as ph:
        for k, delay in enumerate(delays):
            judge = HitJudge(
                mem,
                rig.dt,
                pr.window_before_s,
                cfg.memory.delay_s,
                max_judged=pr.hits_per_delay,
                tip_bar=rig.tip_bar(),
            )
            rng = streams.fresh(f"delay-{k}")
            rec, _, lag = rig.swing(
                setup.target, setup.centre, float(delay), rng, judge, pr.delay_swing_max_s
            )
            truth = rig.grade(rec)
            trials.append(
                DelayTrial(
                    delay_s=float(delay),
                    to_tip=[dec.source == "stick_tip" for _, dec, _ in judge.decisions],
                    at_tip=[tip_hit(truth, on - lag, pr.tip_contact_tol_m) for on, _, _ in judge.decisions],
                    by_direction=[dec.rejected_by_direction("stick_tip") for _, dec, _ in judge.decisions],
                    details=[dec.details.get("stick_tip") for _, dec, _ in judge.decisions],
                )
            )
            ph.advance()
    return trials


def poke_decoys(
    rig: Rig,
    mem: VisuotactileMemory,
    setup: Swinging,
    rng: np.random.Generator,
    ctx: registry.RunContext,
) -> list[list[str | None]]:
    """The experimenter pushes the target into the still stick's shaft: touch no tracked point caused.

    The switches close, but neither the hand nor the tip approached anything, so the memory must
    not attribute the touch to the stick's tip.

    Args:
        rig: The robot.
        mem: The memory learned in step 1.
        setup: Step 2's swing set-up (the arm holds still at its centre).
        rng: Draws where and from which side each push comes.
        ctx: The run context.

    Returns:
        For each poke, the sources the memory gave the touches it felt (none must be the tip).
        (Whether the direction alone rejected a poke is not kept: a poke's distance profile already
        fails the distance tests.)
    """
    cfg, pr = rig.cfg, rig.cfg.protocol
    contact = cfg.arm.target_radius + cfg.arm.stick_radius
    sources = []
    with ctx.phase("5 timing control (pokes)", total=pr.poke_decoys) as ph:
        for _ in range(pr.poke_decoys):
            rig.arm.hide_target()
            rig.place(setup.centre)
            tip, hand = stick_pose(rig.arm)  # the experimenter sees where the stick is
            path = poking.poke_path(
                tip, hand, rng, cfg.poke, stick_length=cfg.tool.length, contact_m=contact, control_dt=rig.dt
            )
            judge = HitJudge(
                mem, rig.dt, pr.window_before_s, cfg.memory.delay_s, max_judged=1, tip_bar=rig.tip_bar()
            )
            rec = poking.push_target(
                rig.arm,
                path,
                tracker=rig.tracker,
                control_dt=rig.dt,
                hold_after_s=cfg.memory.delay_s + cfg.poke.settle_s,
                on_step=judge,
                frame_sink=rig.sink,
            )
            rig.grade(rec)
            sources.append([dec.source for _, dec, _ in judge.decisions])
            ph.advance()
    return sources


def cross_wires(
    rig: Rig, mem: VisuotactileMemory, setup: Swinging, rng: np.random.Generator, ctx: registry.RunContext
) -> CrossedTrial:
    """The swing again with the palm's switch wires crossed (A reads B): right timing, wrong side.

    The distance profile of such a hit is the stick tip's own, so tests 1-3 of rationalization accept
    it; the GNN recalls the approach direction of the other switch, and test 4 must reject it.

    Args:
        rig: The robot.
        mem: The memory learned in step 1.
        setup: Step 2's swing set-up.
        rng: Draws the swings.
        ctx: The run context.

    Returns:
        Each judged hit's decision and whether the direction alone rejected it.
    """
    pr = rig.cfg.protocol
    judge = HitJudge(
        mem,
        rig.dt,
        pr.window_before_s,
        rig.cfg.memory.delay_s,
        max_judged=pr.crossed_hits,
        tip_bar=rig.tip_bar(),
    )
    with ctx.phase("5 timing control (crossed switches)", total=1) as ph:
        if pr.crossed_hits > 0:
            rec, _, _ = rig.swing(
                setup.target, setup.centre, 0.0, rng, judge, pr.delay_swing_max_s, crossed=True
            )
            rig.grade(rec)
        ph.advance()
    decisions = [dec for _, dec, _ in judge.decisions]
    return CrossedTrial(
        to_tip=[dec.source == "stick_tip" for dec in decisions],
        by_direction=[dec.rejected_by_direction("stick_tip") for dec in decisions],
    )
