"""The stream's script: blocks of hold, place back to back and take, among pauses and gestures."""

from __future__ import annotations

import numpy as np

from bodyschema.experiments.action_mirroring.stream import stream_script

ACTIONS = ("hold", "place", "take")


def test_blocks_hold_the_actions_in_order_each_ended_by_a_pause_or_a_beat():
    """Each block is hold, beat, place, take; every action is followed by an idle pause or the beat."""
    blocks = stream_script(20, list(ACTIONS), np.random.default_rng(3))
    assert len(blocks) == 20
    for block in blocks:
        assert [k for k in block if k in ACTIONS] == list(ACTIONS)
        h = block.index("hold")
        assert block[h + 1 : h + 3] == ["beat", "place"]  # back to back
        for i, k in enumerate(block):
            if k in ACTIONS:
                assert block[i + 1] in ("idle", "beat")  # no gesture straight after an action
        assert block[-1] == "idle"
        assert {"pass", "fidget"} & set(block)  # at least one movement that acts on nothing


def test_a_script_without_hold_has_no_beat():
    """Without a hold the place is not back to back: it comes after its own pause."""
    for block in stream_script(10, ["place", "take"], np.random.default_rng(0)):
        assert "beat" not in block
        assert block[block.index("place") - 1] == "idle"
