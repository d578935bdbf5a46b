"""How configurations are named on disk: ``key=value`` folder names and ``--set`` strings.

A parameter combination's folder name joins ``key=value`` pairs with commas.  Values are written as
JSON scalars (``0.1``, ``true``, ``left`` for strings); any character other than letters, digits and
``. _ + -`` is percent-encoded (``/`` becomes ``%2F``), so every name is a single safe path component.
Sweeps and single runs name their folders the same way.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from bodyschema.config import parse_assignment

__all__ = ["value_text", "override_text", "cell_label"]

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
