"""Named sweeps the papers call for: ``bodyschema sweep EXPERIMENT --preset NAME``.

Each experiment's spec lists its presets (``ExperimentSpec.sweep_presets``); this module only looks
them up. A preset is a list of ``--vary`` strings, validated against the experiment's config like any
``--vary`` (so a preset naming a key the experiment does not have fails before anything runs).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from bodyschema.errors import UnknownNameError
from bodyschema.experiments import registry

__all__ = ["Preset", "all_presets", "get_preset", "preset_names"]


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


def _of(experiment: str) -> list[Preset]:
    spec = registry.get(experiment)
    return [Preset(spec.name, p.name, tuple(p.vary), p.doc) for p in spec.sweep_presets]


def all_presets() -> list[Preset]:
    """Every preset of every registered experiment."""
    return [p for name in registry.names() for p in _of(name)]


def preset_names(experiment: str) -> list[str]:
    """Names of the presets of ``experiment``."""
    return [p.name for p in _of(experiment)]


def get_preset(experiment: str, name: str) -> Preset:
    """The preset ``name`` of ``experiment``.

    Raises:
        UnknownNameError: With the closest preset name and the list of this experiment's presets.
    """
    presets = _of(experiment)
    for p in presets:
        if p.name == name:
            return p
    names = [p.name for p in presets]
    close = difflib.get_close_matches(name, names, n=1, cutoff=0.3)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    known = ", ".join(names) or "none"
    raise UnknownNameError(f"unknown preset {name!r} for {experiment}{hint} (its presets: {known})")
