"""Action codes, the mirror memory and the visuo-motor context (no simulator)."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.synergies import (
    ACTION_CODES,
    action_code,
    code_text,
    decode_code,
    encode_code,
    parse_code,
    random_code,
)
from bodyschema.errors import InputError, UnknownNameError
from bodyschema.models.mirror_memory import MirrorMemory
from bodyschema.models.visuomotor_context import VisuomotorContext


def test_table_ii_codes():
    """Table II's codes, with the place code ending {LA,HO} (the printed {LH,HO} is not a valid state)."""
    assert code_text(action_code("hold")) == "{{LA,TA},{LH,GR},{LA,HO}}"
    assert code_text(action_code("place")) == "{{LA,TA},{LH,RE},{LA,HO}}"
    assert code_text(action_code("take")) == "{{LA,TA},{LA,NE}}"
    with pytest.raises(InputError):
        parse_code([("LH", "HO")])
    with pytest.raises(UnknownNameError):
        action_code("juggle")


def test_binary_codes_round_trip():
    """A code is a couple of one-hot vectors (unit, state) per step and decodes back to itself."""
    for code in ACTION_CODES.values():
        bits = encode_code(code)
        assert bits.shape == (len(code), 10) and np.all(bits.sum(axis=1) == 2)
        assert decode_code(bits) == code


def test_random_codes_are_valid():
    """Action babbling draws valid codes of one side's arm and hand."""
    rng = np.random.default_rng(0)
    for _ in range(50):
        c = random_code(rng, 3, "L")
        assert 1 <= len(c) <= 3 and parse_code(c) == c and all(u in ("LA", "LH") for u, _ in c)


def test_nearest_code_recall():
    """A demonstration recalls the action stored with the nearest vision code; nothing observed gives None."""
    mem = MirrorMemory()
    codes = {"hold": [1, 1, 1, 0, 1, 1], "place": [0, 1, 1, 1, 1, 1], "take": [1, 1, 1, 1, 0, 1]}
    for name, c in codes.items():
        mem.store(np.array(c), name, action_code(name))
    for name, c in codes.items():
        assert mem.recall(np.array(c)).label == name
    noisy = np.array(codes["take"])
    noisy[2] = 0  # one bit off
    assert mem.recall(noisy).label == "take"
    assert mem.recall(None) is None
    assert MirrorMemory().recall(np.zeros(6)) is None
    with pytest.raises(InputError):
        mem.recall(np.zeros(4))


def test_visuomotor_context_inverts_a_smooth_map():
    """Local linear regression recovers postures from visual locations of a smooth (here affine) map."""
    rng = np.random.default_rng(0)
    a = np.array([[120.0, 20.0], [-10.0, 90.0]])
    ctx = VisuomotorContext(k=8)
    for _ in range(60):
        m = rng.uniform(-1, 1, 2)
        ctx.add(m, a @ m + (160, 120))
    m = np.array([0.3, -0.4])
    np.testing.assert_allclose(ctx.inverse(a @ m + (160, 120)), m, atol=1e-6)
    np.testing.assert_allclose(ctx.forward(m), a @ m + (160, 120), atol=1e-6)
    far = ctx.forward(np.array([50.0, 50.0]))  # no wild extrapolation far outside the babbled range
    assert np.all(np.abs(far - (160, 120)) < 400)


def test_a_tie_is_broken_by_the_bit_seen_least_clearly():
    """Of equally near stored codes, the one contradicting only the observation's faintest bit wins."""
    mem = MirrorMemory()
    codes = {"hold": [1, 1, 1, 0, 1, 1], "place": [0, 1, 1, 1, 1, 1], "take": [1, 1, 1, 1, 0, 1]}
    for name, c in codes.items():
        mem.store(np.array(c), name, action_code(name))
    seen = np.array([1, 1, 1, 1, 1, 1])  # one bit from each: a three-way tie
    assert mem.recall(seen).label == "hold"  # without margins: storage order
    margins = np.array([0.05, 0.3, 0.3, 0.9, 0.4, 0.3])  # the initial d_e bit barely decided
    assert mem.recall(seen, margins).label == "place"
    margins[[0, 4]] = 0.9, 0.05  # now the final d_n bit is the faint one
    assert mem.recall(seen, margins).label == "take"
    margins[4] = np.nan  # a bit not measured counts as not seen clearly
    assert mem.recall(seen, margins).label == "take"
    assert mem.recall(np.array(codes["hold"]), margins).label == "hold"  # no tie: margins unused
    with pytest.raises(InputError):
        mem.recall(seen, np.zeros(4))
