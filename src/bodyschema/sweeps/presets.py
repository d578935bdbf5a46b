"""Named sweeps the papers call for: ``bodyschema sweep EXPERIMENT --preset NAME``.

Each preset is a list of ``--vary`` strings; it is validated against the experiment's config like
any ``--vary`` (so a preset naming a key the experiment does not have fails before anything runs).

| experiment | preset | varies | the question |
|---|---|---|---|
| tool-use | ``delay`` | ``timing.visuotactile_delay_s`` | incorporation when sight and touch disagree |
| tool-use | ``length`` | ``tool.length`` | is a longer stick incorporated as well? |
| cutaneo-motor | ``noise`` | ``sensor.noise_std`` | Table I (correct/wrong/uncertain) vs noise |
| cutaneo-motor | ``dead`` | ``sensor.dead_taxel_fraction`` | Table I against the fraction of dead taxels |
| action-mirroring | ``speed`` | ``demonstrator.speed_scale`` | mirroring success vs demonstrator speed |
| action-mirroring | ``side`` | ``demonstrator.side`` | success with the left or right arm |
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from bodyschema.errors import UnknownNameError

__all__ = ["Preset", "PRESETS", "get_preset", "preset_names"]


@dataclass(frozen=True)
class Preset:
    """A named sweep of one experiment.

    Attributes:
        experiment: Registered experiment name.
        name: Preset name.
        vary: ``--vary`` strings.
        doc: What the sweep asks.
    """

    experiment: str
    name: str
    vary: tuple[str, ...]
    doc: str


PRESETS: tuple[Preset, ...] = (
    Preset(
        "tool-use", "delay", ("timing.visuotactile_delay_s=0.0,0.1,0.25,0.5,1.0",),
        "incorporation rate against the delay between seen and felt contact (s)",
    ),
    Preset(
        "tool-use", "length", ("tool.length=0.05,0.1,0.15,0.2,0.25",),
        "incorporation rate and J_c error against stick length (m)",
    ),
    Preset(
        "cutaneo-motor", "noise", ("sensor.noise_std=0.0,0.01,0.02,0.05,0.1",),
        "Table I rates against taxel noise (standard deviation)",
    ),
    Preset(
        "cutaneo-motor", "dead", ("sensor.dead_taxel_fraction=0.0,0.05,0.1,0.2,0.4",),
        "Table I rates against the fraction of dead taxels",
    ),
    Preset(
        "action-mirroring", "speed", ("demonstrator.speed_scale=0.5,0.75,1.0,1.5,2.0",),
        "mirroring success against the demonstrator's speed (x nominal)",
    ),
    Preset(
        "action-mirroring", "side", ("demonstrator.side=left,right",),
        "mirroring success with the demonstrator's left or right arm",
    ),
)


def preset_names(experiment: str) -> list[str]:
    """Names of the presets of ``experiment``."""
    return [p.name for p in PRESETS if p.experiment == experiment]


def get_preset(experiment: str, name: str) -> Preset:
    """The preset ``name`` of ``experiment``.

    Raises:
        UnknownNameError: With the closest preset name and the list of this experiment's presets.
    """
    for p in PRESETS:
        if p.experiment == experiment and p.name == name:
            return p
    names = preset_names(experiment)
    close = difflib.get_close_matches(name, names, n=1, cutoff=0.3)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    known = ", ".join(names) or "none"
    raise UnknownNameError(f"unknown preset {name!r} for {experiment}{hint} (its presets: {known})")
