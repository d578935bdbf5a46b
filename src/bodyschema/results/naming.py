"""How configurations are named on disk: ``key=value`` folder names and ``--set`` strings.

A parameter combination's folder name joins ``key=value`` pairs with commas.  Values are written as
JSON scalars (``0.1``, ``true``, ``left`` for strings); any character other than letters, digits and
``. _ + -`` is percent-encoded (``/`` becomes ``%2F``), so every name is a single safe path component.
Sweeps and single runs name their folders the same way.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

from bodyschema.config import parse_assignment

__all__ = ["value_text", "override_text", "cell_label", "config_label", "same_value"]

_SAFE = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._+-")


def _encode(text: str) -> str:
    return "".join(c if c in _SAFE else "".join(f"%{b:02X}" for b in c.encode()) for c in text)


def value_text(value: Any) -> str:
    """A config value as written in folder names and tables (``0.1``, ``true``, ``left``)."""
    return value if isinstance(value, str) else json.dumps(value)


def override_text(key: str, value: Any) -> str:
    """The ``--set`` string that gives ``key`` exactly ``value`` (strings unquoted when safe)."""
    if isinstance(value, str) and parse_assignment(f"{key}={value}")[1] == value:
        return f"{key}={value}"
    return f"{key}={json.dumps(value)}"


def cell_label(params: Sequence[tuple[str, Any]]) -> str:
    """The folder name of a parameter combination: ``key1=v1,key2=v2`` (``""`` if none)."""
    return ",".join(f"{_encode(k)}={_encode(value_text(v))}" for k, v in params)


def same_value(a: Any, b: Any) -> bool:
    """Whether two config values are the same (NaN equals NaN; ``1`` is not ``1.0`` or ``True``)."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def config_label(pairs: Sequence[tuple[str, Any]], base: Mapping[str, Any], quick: bool = False) -> str:
    """The folder name of a configuration: the settings that differ from ``base``, by key.

    Args:
        pairs: ``(dotted key, value)`` as the config holds them; a later pair of a key wins.
        base: The values the settings are compared with (the defaults, or the quick preset's).
        quick: Whether the quick preset applies; the name then starts with ``quick``.

    Returns:
        ``""`` for the defaults, ``"tool.length=0.2"``, ``"quick"``, ``"quick,tool.length=0.2"``...
        The same settings give the same name whatever the order they were given in.
    """
    given = dict(pairs)
    differ = sorted((k, v) for k, v in given.items() if not (k in base and same_value(base[k], v)))
    parts = (["quick"] if quick else []) + ([cell_label(differ)] if differ else [])
    return ",".join(parts)
