"""Every setting of every built-in experiment is checked before anything runs (issue: finite, bounded,
consistent, affordable).

- Every numeric field has a lower and an upper bound, every list a maximum length and bounded numbers;
  a key added later is covered without anyone remembering to.
- Hostile values for every key (NaN, infinity, huge and negative numbers, empty and huge lists, wrong
  types, unknown choices, empty strings) are either refused with a ``ConfigError`` naming the key, or
  accepted with a finite estimate of robot time and memory.
- A property-based test (hypothesis) draws keys and values and starts the quick run in a fresh process:
  it must exit 2 with one line naming the key, or run (for a few seconds, or to the end) without a
  traceback.
"""

from __future__ import annotations

import math
import subprocess
import sys
import tempfile
import typing
from typing import Any

import annotated_types as at
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel

from bodyschema.config import describe
from bodyschema.errors import ConfigError, ProtocolError, ResourceError
from bodyschema.experiments import registry
from bodyschema.runs import check_resources, plan_run

BUILTIN = sorted(n for n in registry.names() if registry.get(n).run.__module__.startswith("bodyschema."))
HOSTILE = ["nan", "inf", "-inf", "-1e9", "1e12", "[]", "[1e12]", "notalist", "no-such-choice", '""']


def _bounds(metadata: list[Any]) -> tuple[bool, bool]:
    low = any(isinstance(m, at.Ge | at.Gt) for m in metadata)
    high = any(isinstance(m, at.Le | at.Lt) for m in metadata)
    return low, high


def _numeric(tp: Any) -> bool:
    return tp in (int, float)


def unbounded_fields(cls: type[BaseModel], prefix: str = "") -> list[str]:
    """Dotted keys of numeric fields (or list elements) without both bounds, and unbounded lists."""
    bad: list[str] = []
    for name, field in cls.model_fields.items():
        key, ann = f"{prefix}{name}", field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            bad += unbounded_fields(ann, key + ".")
            continue
        origin = typing.get_origin(ann)
        if _numeric(ann):
            if _bounds(field.metadata) != (True, True):
                bad.append(f"{key} (a number needs ge/gt and le/lt)")
        elif origin in (list, tuple):
            if origin is list and not any(isinstance(m, at.MaxLen) for m in field.metadata):
                bad.append(f"{key} (a list needs max_length)")
            for arg in typing.get_args(ann):
                base, meta = arg, []
                if typing.get_origin(arg) is typing.Annotated:
                    base, *meta = typing.get_args(arg)
                    meta = [x for m in meta for x in (m.metadata if hasattr(m, "metadata") else [m])]
                if _numeric(base) and _bounds(meta) != (True, True):
                    bad.append(f"{key} (its numbers need ge/gt and le/lt)")
    return bad


@pytest.mark.parametrize("name", BUILTIN)
def test_every_number_and_list_is_bounded(name: str) -> None:
    bad = unbounded_fields(registry.get(name).config_cls)
    assert not bad, f"{name}: settings without bounds:\n" + "\n".join(bad)


def test_the_bound_check_can_fail() -> None:
    from bodyschema.config import Config, param

    class Loose(Config):
        a: float = param(1.0, ge=0)
        b: list[float] = param([1.0])
        c: int = param(2, ge=0, le=5)

    bad = unbounded_fields(Loose)
    assert any(b.startswith("a ") for b in bad) and any(b.startswith("b ") for b in bad)
    assert not any(b.startswith("c ") for b in bad)


def _keys(name: str) -> list[str]:
    return [row["key"] for row in describe(registry.get(name).config_cls)]


@pytest.mark.parametrize("name", BUILTIN)
def test_hostile_values_are_refused_or_affordable(name: str) -> None:
    """Every key x every hostile value: a ConfigError that names the key, or a finite estimate."""
    spec = registry.get(name)
    problems = []
    for key in _keys(name):
        for value in HOSTILE:
            try:
                plan = plan_run(name, 0, [f"{key}={value}"], quick=True, out="/nonexistent")
            except (ConfigError, ResourceError) as exc:
                if key not in str(exc) and not isinstance(exc, ResourceError):
                    problems.append(f"{key}={value}: the message does not name the key: {exc}")
                continue
            if spec.estimate is not None:
                est = plan.estimate
                assert est is not None
                if not (math.isfinite(est.robot_time_s) and math.isfinite(est.memory_bytes)):
                    problems.append(f"{key}={value}: accepted with a non-finite estimate {est}")
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("name", BUILTIN)
def test_every_experiment_estimates_its_cost(name: str) -> None:
    spec = registry.get(name)
    assert spec.estimate is not None, f"{name} gives no estimate of robot time and memory"
    quick = plan_run(name, 0, quick=True, out="/nonexistent").estimate
    full = plan_run(name, 0, out="/nonexistent").estimate
    assert quick is not None and full is not None
    assert 0 < quick.robot_time_s < full.robot_time_s and 0 < quick.memory_bytes <= full.memory_bytes


def test_a_run_that_does_not_fit_is_refused_in_one_line() -> None:
    est = registry.Estimate(robot_time_s=10.0, memory_bytes=64 * 2**30, drivers=("protocol.hold_s",))
    with pytest.raises(ResourceError, match=r"need about 64 GiB .* 24 GiB available; lower protocol.hold_s"):
        check_resources("tool-use", est, available=24 * 2**30)
    check_resources("tool-use", registry.Estimate(1.0, 2**20), available=24 * 2**30)


def test_protocol_error_names_the_step_and_the_settings() -> None:
    err = ProtocolError("hand learning", "no bare-hand reach touched the target", ("protocol.approach_deg",))
    assert str(err) == (
        "hand learning: no bare-hand reach touched the target (settings that feed it: protocol.approach_deg)"
    )


def _values() -> st.SearchStrategy[str]:
    numbers = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**13, 10**13)
    ).map(repr)
    lists = st.lists(st.floats(allow_nan=False, allow_infinity=False, width=32), max_size=3).map(repr)
    return st.one_of(numbers, lists, st.sampled_from(HOSTILE + ["true", "0", "1", "2", "0.5"]))


KEYS = [(name, key) for name in BUILTIN for key in _keys(name)]
START_S = 6.0


@settings(max_examples=12, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(which=st.sampled_from(KEYS), value=_values())
def test_any_value_is_refused_in_one_line_or_starts_cleanly(which: tuple[str, str], value: str) -> None:
    name, key = which
    with tempfile.TemporaryDirectory() as out:
        argv = [sys.executable, "-m", "bodyschema", "run", name, "--quick", "--set", f"{key}={value}",
                "--out", out]
        _probe(argv)


def _probe(argv: list[str]) -> None:
    try:
        done = subprocess.run(argv, capture_output=True, text=True, timeout=START_S)
    except subprocess.TimeoutExpired as exc:
        err = exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or "")
        assert "Traceback" not in err, err[-2000:]
        return  # still running after a few seconds: it started cleanly
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    if done.returncode == 2:
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("bodyschema: error:"), done.stderr
    else:
        assert done.returncode == 0, done.stderr[-2000:]


def test_the_probe_fails_on_a_traceback_and_on_two_lines() -> None:
    with pytest.raises(AssertionError):
        _probe([sys.executable, "-c", "raise RuntimeError('a bug')"])
    with pytest.raises(AssertionError):
        _probe([sys.executable, "-c", "import sys; print('a\\nb', file=sys.stderr); sys.exit(2)"])
    _probe([sys.executable, "-c", "import sys; print('bodyschema: error: x', file=sys.stderr); sys.exit(2)"])
