"""Formatting of metric values for tables (terminal, Markdown, HTML)."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["fmt", "status_text"]


def fmt(value: Any) -> str:
    """A compact human-readable rendering of a metric value."""
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        if value == 0:
            return "0"
        if abs(value) >= 1e4 or abs(value) < 1e-3:
            return f"{value:.3g}"
        return f"{value:.4g}" if abs(value) < 100 else f"{value:.1f}"
    if isinstance(value, list | tuple):
        if len(value) > 6 and not any(isinstance(v, list | tuple) for v in value):
            return "[" + ", ".join(fmt(v) for v in value[:6]) + ", …]"
        return "[" + ", ".join(fmt(v) for v in value) + "]"
    if isinstance(value, dict):
        return ", ".join(f"{k}: {fmt(v)}" for k, v in value.items())
    return str(value)


def status_text(ok: bool | None) -> str:
    """``"pass"``, ``"FAIL"`` or ``""`` for a comparison's target check."""
    return "" if ok is None else ("pass" if ok else "FAIL")
