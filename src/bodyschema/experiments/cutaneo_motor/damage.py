"""Step 7 (ours, issue 11): each damage alone, re-adapted by motor maps that can rewire.

With ``adaptation.per_damage`` (default off: the paper preset keeps the old protocol), after step 5
the coordination learned in step 1 meets each damage on its own, on a fresh copy of the intact
array: ``dead_sites`` (``adaptation.dead_fraction``), ``remount_180`` and ``remount_90`` (the array
turned on the pad; at 90 degrees alpha's shift appears on the array's y and theta's on its x), and
``gain_drift`` (``adaptation.gain_drift``).  The learned pathways become
:class:`~bodyschema.models.rewiring.RewiringCoordination` (every feature map may drive every motor
unit, the same delta rule), and circular reaction runs ``adaptation.iterations`` movements.
Recorded per damage: the learning curve on a fixed damaged test set and the connectivity before
and after (which map drives which unit).
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from bodyschema.behaviour.circular_reaction import collect_movements, train_coordination
from bodyschema.behaviour.touch import Toucher
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.experiments.cutaneo_motor.records import Records
from bodyschema.experiments.registry import RunContext
from bodyschema.models.feature_maps import CutaneoMotorCoordination
from bodyschema.models.rewiring import RewiringCoordination

__all__ = ["DAMAGES", "readapt_each_damage"]

DAMAGES: tuple[str, ...] = ("dead_sites", "remount_180", "remount_90", "gain_drift")


def _damage(kind: str, cfg: Any) -> dict[str, float]:
    ad = cfg.adaptation
    return {
        "dead_sites": {"dead_fraction": ad.dead_fraction},
        "remount_180": {"mount_rotation_deg": 180.0},
        "remount_90": {"mount_rotation_deg": 90.0},
        "gain_drift": {"gain_drift": ad.gain_drift},
    }[kind]


def readapt_each_damage(
    setup: Any, ctx: RunContext, records: Records, learned: CutaneoMotorCoordination
) -> None:
    """Step 7: every damage alone on the intact array, re-adapted by rewiring maps (see the module).

    Args:
        setup: The protocol's :class:`~bodyschema.experiments.cutaneo_motor.protocol.Setup`.
        ctx: Progress and video.
        records: Where ``per_damage`` is recorded.
        learned: The coordination as step 1 left it (a copy; it is not changed).
    """
    cfg, tr, ad = setup.cfg, setup.cfg.training, setup.cfg.adaptation
    main = setup.toucher.rig
    assert records.sensor_intact is not None
    out: dict[str, Any] = {}
    for kind in DAMAGES:
        array = copy.deepcopy(records.sensor_intact)
        array.rng = setup.streams.fresh(f"sensor_{kind}")
        array.damage(**_damage(kind, cfg))
        rig = TouchRig(main.finger, array, main.ft, cfg.pose, setup.streams[f"pose_{kind}"])
        rig.time_offset = main.time_offset
        toucher = Toucher(rig)
        model = RewiringCoordination.from_pathways(learned)
        before = model.connectivity()
        with ctx.phase(f"re-adaptation, {kind}", tr.n_test + ad.iterations) as ph:
            test = collect_movements(
                toucher, setup.streams[f"test_{kind}"], tr.n_test, cfg.movement, setup.start_radii, ph.advance
            )
            curve = train_coordination(
                model,  # type: ignore[arg-type]
                toucher,
                setup.streams[f"adapt_{kind}"],
                ad.iterations,
                test,
                cfg.movement,
                setup.start_radii,
                tr.eval_every,
                ph.advance,
            )
        main.time_offset = rig.time_offset  # the robot time the damage runs took
        records.frames += int(array.frames_read)
        out[kind] = {**curve, "connectivity_before": before, "connectivity_after": model.connectivity()}
    records.per_damage = out


def readaptation_movements(
    curves: dict[str, Any], correct_before: np.ndarray, recovery_fraction: float
) -> dict[str, int | None]:
    """Movements until every degree of freedom is back to ``recovery_fraction`` of its Table I rate."""
    out: dict[str, int | None] = {}
    for kind, c in curves.items():
        ok = np.flatnonzero(np.all(1.0 - c["errors"] >= recovery_fraction * correct_before, axis=1))
        out[kind] = int(c["iteration"][ok[0]]) if ok.size else None
    return out
