"""Tests of the palm switches (threshold, hysteresis, debounce) and of the visuo-tactile delay line."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.errors import ConfigError, InputError
from bodyschema.sensors.delay import TouchDelay
from bodyschema.sensors.touch import TouchSwitches


def test_touch_switch_threshold_hysteresis_debounce():
    """Switches close above the threshold, open below the release force, and debounce."""
    sw = TouchSwitches(0.2, release_fraction=0.5, debounce=2)
    assert sw.update([0.3, 0.0]).tolist() == [False, False]  # one sample is not enough
    assert sw.update([0.3, 0.0]).tolist() == [True, False]
    assert sw.update([0.15, 0.0]).tolist() == [True, False]  # above release (0.1)
    sw.update([0.05, 0.0])
    assert sw.update([0.05, 0.0]).tolist() == [False, False]
    with pytest.raises(ConfigError):
        TouchSwitches(0.0)
    with pytest.raises(InputError):
        sw.update([np.nan, 0.0])


class _FakeBody:
    def __init__(self) -> None:
        self.k = 0
        self.time = 0.0

    def move(self, *args: object) -> None:
        self.k += 1
        self.time += 0.05

    def palm_switches(self) -> np.ndarray:
        return np.array([self.k == 3, False])


def test_touch_delay_line_shifts_by_whole_periods():
    """TouchDelay reports the switches exactly round(delay / dt) control periods late; other
    readings pass through on time."""
    body = TouchDelay(_FakeBody(), 0.1, 0.05)
    seen, times = [], []
    for _ in range(7):
        body.move(np.zeros(2), 0.05)
        seen.append(bool(body.palm_switches()[0]))
        times.append(body.time)
    assert seen.index(True) == 2 + 2 and sum(seen) == 1
    assert np.allclose(times, 0.05 * np.arange(1, 8))


def test_zero_delay_is_transparent_and_bad_delays_are_refused():
    """A zero delay passes the switches through; a negative or NaN delay is a ConfigError."""
    body = TouchDelay(_FakeBody(), 0.0, 0.05)
    seen = []
    for _ in range(5):
        body.move(np.zeros(2), 0.05)
        seen.append(bool(body.palm_switches()[0]))
    assert seen.index(True) == 2
    for bad in (-0.1, float("nan")):
        with pytest.raises(ConfigError):
            TouchDelay(_FakeBody(), bad, 0.05)


def test_crossed_wires_swap_the_switches_and_keep_the_timing():
    """With the wires crossed, switch A's closure is reported on B, at the same (delayed) time."""
    body = TouchDelay(_FakeBody(), 0.05, 0.05, crossed=True)
    seen = []
    for _ in range(6):
        body.move(np.zeros(2), 0.05)
        seen.append(body.palm_switches().tolist())
    assert seen.index([False, True]) == 3 and [True, False] not in seen
