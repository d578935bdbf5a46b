"""Grading a stream's onsets: windows matched to the script by overlap; misses and false onsets."""

from __future__ import annotations

import numpy as np

from bodyschema.experiments.action_mirroring.grading import ScriptItem, StreamGrade, match_stream


def _item(kind: str, t0: float, t1: float) -> ScriptItem:
    return ScriptItem(kind, t0, t1, "ball", np.zeros(2), False, kind, 1.0)


def test_windows_match_by_overlap_and_the_rest_are_misses_and_false_onsets():
    """Each demonstration keeps its longest-overlapping window; a window on no demonstration is false."""
    items = [_item("hold", 2.0, 6.0), _item("place", 7.0, 11.0), _item("take", 14.0, 18.0)]
    windows = [(2.2, 6.5), (6.6, 7.4), (7.5, 11.5), (11.8, 13.5), (20.0, 21.0)]
    matched, false = match_stream(items, windows)
    assert matched == [0, 2, None]  # the take was never segmented: a miss
    assert false == 3  # a split-off sliver of the place, and two windows on nothing
    g = StreamGrade()
    g.add(len(items), matched, false, 120.0)
    m = g.metrics()
    assert m["onset_detection_rate"] == 2 / 3 and m["false_onsets_per_min"] == 1.5
    assert match_stream(items, []) == ([None, None, None], 0)
