"""Step 7 (ours): each damage alone, re-adapted by motor maps that can rewire.

With ``adaptation.per_damage`` (on by default), after step 5 the coordination learned in step 1
meets each damage on its own, on a fresh copy of the intact array: ``dead_sites``
(``damage.dead_fraction``), ``remount_180`` and ``remount_90`` (the array turned on the pad; at 90
degrees alpha's shift appears on the array's y and theta's on its x), and ``gain_drift``
(``damage.gain_drift``).  The learned pathways become
:class:`~bodyschema.models.rewiring.RewiringCoordination` (every feature map may drive every motor
unit, the same delta rule at a rate raised by the maps' own running error,
``adaptation.plasticity_gain``), and circular reaction runs ``adaptation.iterations`` movements on
the damaged array.

The learning curve is measured on Table I's own movements: their recorded penetration fields sensed
again through the damaged array, and, for the rate to recover to, through a copy of the intact
array (both static re-readings, so the two rates differ only by the damage and the weights).  A
paired comparison on 1000 movements: a 300-movement test set of other movements, as step 5 uses,
puts about 0.015 of sampling noise on each rate, as much as the margin of the recovery criterion.
Recorded per damage: that curve, the rate before, and the connectivity before and after (which map
drives which unit).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import numpy as np

from bodyschema.behaviour.circular_reaction import train_coordination
from bodyschema.behaviour.touch import Toucher
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.experiments.cutaneo_motor.records import Records
from bodyschema.experiments.registry import RunContext
from bodyschema.models.feature_maps import CutaneoMotorCoordination
from bodyschema.models.rewiring import RewiringCoordination
from bodyschema.perception.tactile_features import feature_change
from bodyschema.sensors.tactile_array import TactileArray

__all__ = ["DAMAGES", "readapt_each_damage", "readaptation_movements", "resense_still", "resensed_changes"]

DAMAGES: tuple[str, ...] = ("dead_sites", "remount_180", "remount_90", "gain_drift")


def _damage(kind: str, cfg: Any) -> dict[str, float]:
    dm = cfg.damage
    return {
        "dead_sites": {"dead_fraction": dm.dead_fraction},
        "remount_180": {"mount_rotation_deg": 180.0},
        "remount_90": {"mount_rotation_deg": 90.0},
        "gain_drift": {"gain_drift": dm.gain_drift},
    }[kind]


def resense_still(array: TactileArray, fields: np.ndarray, frames: int) -> np.ndarray:
    """Still presses sensed again: the mean of ``frames`` frames of each recorded field, (B, 16, 16)."""
    return np.array([array.still_pattern(f, frames) for f in fields])


def resensed_changes(
    array: TactileArray,
    features: Any,
    before: np.ndarray,
    after: np.ndarray,
    read: Callable[[np.ndarray], np.ndarray] | None = None,
    frames: int = 1,
) -> np.ndarray:
    """Recorded movements sensed again through ``array``: eq. (2) per movement, shape (B, 3).

    Args:
        array: The array that reads the recorded fields (static re-readings: no creep).
        features: The robot's eq. (1) (:class:`~bodyschema.perception.tactile_features.ArrayFeatures`).
        before: Penetration fields before each movement, shape (B, nv, nu), m.
        after: Penetration fields after, same shape.
        read: How a field becomes a frame (default: the mean of ``frames`` frames, as the walks
            read each touch; ``array.expected_frame``: without the noise).
        frames: Frames averaged into each reading (``movement.frames_per_reading``) when ``read``
            is not given.

    Returns:
        Changes (dx m, dy m, dp) in DOFS order; NaN rows where a frame has no contact.
    """
    if read is not None:
        frame = read
    elif frames > 1:
        frame = lambda field: array.still_pattern(field, frames)  # noqa: E731
    else:
        frame = array.frame
    out = np.full((len(before), 3), np.nan)
    for n, (fb, fa) in enumerate(zip(before, after, strict=True)):
        c = feature_change(features(frame(fb)), features(frame(fa)))
        if c is not None:
            out[n] = c.as_array()
    return out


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
    assert records.sensor_intact is not None and records.table1_fields is not None
    intact = copy.deepcopy(records.sensor_intact)
    intact.rng = setup.streams.fresh("sensor_resensed")
    n = cfg.movement.frames_per_reading
    base = resensed_changes(intact, setup.toucher.features, *records.table1_fields, frames=n)
    out: dict[str, Any] = {}
    for kind in DAMAGES:
        array = copy.deepcopy(records.sensor_intact)
        array.rng = setup.streams.fresh(f"sensor_{kind}")
        array.damage(**_damage(kind, cfg))
        test = _paired_test(array, setup.toucher.features, records, base, n)
        rig = TouchRig(main.finger, array, main.ft, cfg.pose, setup.streams[f"pose_{kind}"])
        rig.time_offset = main.time_offset
        model = RewiringCoordination.from_pathways(learned, ad.plasticity_gain)
        before = model.connectivity()
        correct_before = learned.score(test["intact"], test["teacher"])["correct"]
        with ctx.phase(f"re-adaptation, {kind}", ad.iterations) as ph:
            curve = train_coordination(
                model,  # type: ignore[arg-type]
                Toucher(rig),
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
        out[kind] = {
            **curve,
            "correct_before": correct_before,
            "connectivity_before": before,
            "connectivity_after": model.connectivity(),
        }
    records.frames += int(intact.frames_read)
    records.per_damage = out


def _paired_test(
    array: TactileArray, features: Any, records: Records, base: np.ndarray, frames: int
) -> dict[str, np.ndarray]:
    """Table I's movements through ``array`` and through the intact array, where both have contact."""
    assert records.table1_fields is not None
    damaged = resensed_changes(array, features, *records.table1_fields, frames=frames)
    ok = np.all(np.isfinite(damaged), axis=1) & np.all(np.isfinite(base), axis=1)
    return {"change": damaged[ok], "teacher": records.table1["teacher"][ok], "intact": base[ok]}


def readaptation_movements(curves: dict[str, Any], recovery_fraction: float) -> dict[str, int | None]:
    """Movements until every degree of freedom is back to ``recovery_fraction`` of its rate before
    the damage (each curve's ``correct_before``, on the same movements); None: not within the run."""
    out: dict[str, int | None] = {}
    for kind, c in curves.items():
        ok = np.flatnonzero(np.all(1.0 - c["errors"] >= recovery_fraction * c["correct_before"], axis=1))
        out[kind] = int(c["iteration"][ok[0]]) if ok.size else None
    return out
