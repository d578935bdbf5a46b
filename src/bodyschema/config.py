"""Typed, frozen experiment configurations with dotted overrides.

A paper's parameter table becomes one :class:`Config` subclass whose fields carry the paper's symbol
and unit beside the value, and whose defaults are the paper's values.  Where the paper is silent the
field says what we chose and why.  Sections nest (``tool.length``), and the command line addresses
any field by its dotted key::

    class ToolConfig(Config):
        length: float = param(0.12, unit="m", doc="stick length beyond the palm", gt=0)

    cfg = apply_overrides(ToolUseConfig(), ["tool.length=0.15"])

An unknown key or a bad value raises :class:`~bodyschema.errors.ConfigError` with one line naming the
key, the value, what is allowed and the closest valid key.

Rules every field obeys, whatever its own constraints: a number is finite (NaN and infinity are
refused unless the field is declared with ``allow_nonfinite=True`` and says what infinity means); a
list whose default is not empty must not be empty (unless the field is declared with
``allow_empty=True`` and says what the empty list means), and its numbers are finite too.
"""

from __future__ import annotations

import difflib
import json
import math
from collections.abc import Iterable, Mapping
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, ValidationInfo, field_validator

from bodyschema.errors import ConfigError

__all__ = [
    "Config",
    "param",
    "apply_overrides",
    "flatten",
    "describe",
    "parse_assignment",
]

C = TypeVar("C", bound="Config")


class Config(BaseModel):
    """Base of every configuration: frozen, strict about unknown keys, validated on assignment."""

    model_config = ConfigDict(frozen=True, extra="forbid", validate_default=True)

    @field_validator("*", mode="after")
    @classmethod
    def _finite_and_not_empty(cls, value: Any, info: ValidationInfo) -> Any:
        name = info.field_name or ""
        field = cls.model_fields.get(name)
        schema = field.json_schema_extra if field is not None else None
        extra = schema if isinstance(schema, dict) else {}
        if extra.get("allow_nonfinite"):
            return value
        if _is_number(value) and not math.isfinite(float(value)):
            raise ValueError("must be a finite number")
        if isinstance(value, list | tuple):
            default = field.get_default(call_default_factory=True) if field is not None else None
            if not value and isinstance(default, list | tuple) and default and not extra.get("allow_empty"):
                raise ValueError("must not be empty: give at least one value, e.g. " + _show(list(default)))
            for item in _leaves(value):
                if _is_number(item) and not math.isfinite(float(item)):
                    raise ValueError(f"every value must be a finite number, got {_show(item)}")
        return value

    def to_dict(self) -> dict[str, Any]:
        """The configuration as plain JSON-compatible data (nested dicts)."""
        return self.model_dump(mode="json")

    def replace(self: C, **changes: Any) -> C:
        """A validated copy with top-level fields replaced."""
        data = self.model_dump()
        data.update(changes)
        return _validate(type(self), data)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _leaves(value: Any) -> Iterable[Any]:
    for item in value:
        if isinstance(item, list | tuple):
            yield from _leaves(item)
        else:
            yield item


def param(
    default: Any,
    *,
    unit: str = "",
    doc: str = "",
    symbol: str | None = None,
    paper: Any = None,
    allow_nonfinite: bool = False,
    allow_empty: bool = False,
    **constraints: Any,
) -> Any:
    """Declare a config field with its unit, meaning, paper symbol and paper value.

    Args:
        default: The default value (the paper's value where the paper gives one).
        unit: SI unit or ``""`` for dimensionless.
        doc: What the parameter means; where the paper is silent, the choice and its reason.
        symbol: The paper's symbol (e.g. ``"tau'"``).
        paper: The paper's value, when it differs from ``default`` or should be shown.
        allow_nonfinite: Accept NaN and infinity (the doc must say what they mean).
        allow_empty: Accept an empty list although the default is not (the doc must say what it
            means).
        **constraints: Pydantic constraints (``gt``, ``ge``, ``lt``, ``le``, ...).

    Returns:
        A pydantic ``Field``.
    """
    extra = {"unit": unit, "symbol": symbol, "paper": paper}
    if allow_nonfinite:
        extra["allow_nonfinite"] = True
    if allow_empty:
        extra["allow_empty"] = True
    return Field(default, description=doc, json_schema_extra=extra, **constraints)


def _validate(cls: type[C], data: Mapping[str, Any]) -> C:
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(p) for p in err["loc"])
        given = err.get("input")
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            raise ConfigError(_unknown_key_message(cls, key)) from None
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        if isinstance(given, Mapping):  # a check across fields of a section: name the section only
            where = key or "config"
            raise ConfigError(f"{where}: {_lower(msg)}") from None
        raise ConfigError(f"{key}={_show(given)}: {_lower(msg)}") from None


def _lower(msg: str) -> str:
    return msg[:1].lower() + msg[1:] if msg else msg


def _show(value: Any) -> str:
    if isinstance(value, str):
        return value
    try:
        return json.dumps(value)
    except TypeError:
        return repr(value)


def flatten(cfg: Config | Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten a config (or its dict) to ``{"section.key": value}``."""
    data = cfg.to_dict() if isinstance(cfg, Config) else dict(cfg)
    out: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def _field_keys(cls: type[BaseModel], prefix: str = "") -> list[str]:
    keys: list[str] = []
    for name, field in cls.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            keys.extend(_field_keys(ann, f"{prefix}{name}."))
        else:
            keys.append(f"{prefix}{name}")
    return keys


def _unknown_key_message(cls: type[BaseModel], key: str) -> str:
    keys = _field_keys(cls)
    close = difflib.get_close_matches(key, keys, n=1, cutoff=0.4)
    if not close:  # try matching the last component alone
        last = key.rsplit(".", 1)[-1]
        close = [k for k in keys if k.rsplit(".", 1)[-1] == last][:1]
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"unknown config key {key!r}{hint} (see `bodyschema list` for all keys)"


def _scalar(raw: str) -> Any:
    """A JSON value, else true/false/none/null, else the string itself."""
    try:
        return json.loads(raw)
    except json.JSONDecodeError:
        return {"true": True, "false": False, "none": None, "null": None}.get(raw.lower(), raw)


def parse_assignment(text: str) -> tuple[str, Any]:
    """Split ``"a.b=value"`` and parse the value as JSON when it is JSON, else keep the string.

    A bracketed list that is not JSON, such as ``[rake, bent]`` (what a shell leaves of
    ``'["rake", "bent"]'`` without its quotes), is a list of such values.
    """
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected key=value, e.g. --set tool.length=0.15")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ConfigError(f"--set {text!r}: the key before '=' is empty")
    raw = raw.strip()
    value = _scalar(raw)
    if isinstance(value, str) and raw.startswith("[") and raw.endswith("]"):
        inner = raw[1:-1].strip()
        value = [_scalar(item.strip()) for item in inner.split(",")] if inner else []
    return key, value


def apply_overrides(cfg: C, overrides: Iterable[str] | Mapping[str, Any]) -> C:
    """Return a validated copy of ``cfg`` with dotted-key overrides applied.

    Args:
        cfg: The base configuration.
        overrides: ``["a.b=1", ...]`` strings (as from ``--set``) or a ``{"a.b": 1}`` mapping.

    Returns:
        A new configuration of the same type.

    Raises:
        ConfigError: For an unknown key (with the closest valid key) or an invalid value.
    """
    pairs = (
        list(overrides.items())
        if isinstance(overrides, Mapping)
        else [parse_assignment(s) for s in overrides]
    )
    data = cfg.model_dump()
    valid = set(_field_keys(type(cfg)))
    for key, value in pairs:
        if key not in valid:
            raise ConfigError(_unknown_key_message(type(cfg), key))
        node = data
        parts = key.split(".")
        for p in parts[:-1]:
            node = node[p]
        node[parts[-1]] = value
    return _validate(type(cfg), data)


def describe(cls: type[BaseModel], prefix: str = "") -> list[dict[str, Any]]:
    """Rows ``{key, default, unit, symbol, paper, doc}`` for every field of a config class."""
    rows: list[dict[str, Any]] = []
    for name, field in cls.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            rows.extend(describe(ann, f"{prefix}{name}."))
            continue
        extra = field.json_schema_extra if isinstance(field.json_schema_extra, dict) else {}
        default = field.get_default(call_default_factory=True)
        rows.append(
            {
                "key": f"{prefix}{name}",
                "default": default,
                "unit": extra.get("unit", ""),
                "symbol": extra.get("symbol"),
                "paper": extra.get("paper"),
                "doc": field.description or "",
            }
        )
    return rows
