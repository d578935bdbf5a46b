"""Action babbling: the variations are valid codes, and the circular reaction finds effects sooner."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.action_babbling import CodeBabbler, vary
from bodyschema.behaviour.synergies import parse_code
from bodyschema.errors import InputError


def _effect(code: tuple) -> str:
    """A synthetic world: the arm must go to the target first; then a grasp holds, a slide pushes."""
    if code[0] != ("LA", "TA") or len(code) < 2:
        return "touch" if code[0] == ("LA", "TA") else "none"
    return {("LH", "GR"): "hold", ("LA", "NE"): "take", ("LA", "FA"): "take"}.get(code[1], "touch")


def test_variations_are_valid_new_codes() -> None:
    rng = np.random.default_rng(0)
    for code in [(("LA", "TA"),), (("LA", "TA"), ("LH", "GR")), (("LA", "TA"), ("LH", "GR"), ("LA", "HO"))]:
        for _ in range(200):
            v = vary(code, rng, 3, "L")
            parse_code(v)
            assert 1 <= len(v) <= 3 and v != code
            assert all(a != b for a, b in zip(v, v[1:], strict=False))
            assert all(u.startswith("L") for u, _ in v)


def _found(strategy: str, seed: int, n: int = 30) -> tuple[int, int]:
    """(babbles that moved the target, distinct effects found) in ``n`` babbles of the synthetic world."""
    b = CodeBabbler(np.random.default_rng(seed), strategy, 0.3)
    moved, kinds = 0, set()
    for _ in range(n):
        code, hold = b.next()
        e = _effect(code)
        b.saw(code, bool(hold), e != "none")
        moved += e != "none"
        kinds.add(e)
    return moved, len(kinds - {"none", "touch"})


def test_circular_reaction_finds_more_effects_than_random_babbling() -> None:
    rand = np.array([_found("random", s) for s in range(200)])
    circ = np.array([_found("circular", s) for s in range(200)])
    assert circ[:, 0].mean() > 2 * rand[:, 0].mean()  # it repeats what worked
    # both a grasp and a push found in 30 babbles: luck for random babbling, the rule for the reaction
    assert (circ[:, 1] == 2).mean() > (rand[:, 1] == 2).mean() + 0.2


def test_random_strategy_ignores_what_it_saw() -> None:
    a, b = CodeBabbler(np.random.default_rng(3), "random"), CodeBabbler(np.random.default_rng(3), "random")
    for _ in range(20):
        (ca, ha), (cb, _) = a.next(), b.next()
        a.saw(ca, False, True)
        assert ca == cb and ha is None


def test_a_variation_starts_as_its_parent_started() -> None:
    """A code found with the object in hand is varied with the object in hand (a carry -> a release)."""
    b = CodeBabbler(np.random.default_rng(1), "circular", explore=0.0)
    assert b.next()[1] is None  # nothing seen yet: a fresh code, the caller decides
    carry = (("LA", "TA"),)
    b.saw(carry, True, True)
    starts = [b.next() for _ in range(50)]
    assert all(h is True for _, h in starts)
    assert any(("LH", "RE") in c for c, _ in starts)
    b = CodeBabbler(np.random.default_rng(1), "circular", explore=0.0)
    b.saw((("LA", "TA"), ("LA", "NE")), False, True)  # a push found from the table: the start is open
    assert all(h is None for _, h in (b.next() for _ in range(20)))


def test_bad_settings_are_refused() -> None:
    with pytest.raises(InputError):
        CodeBabbler(np.random.default_rng(0), "greedy")
    with pytest.raises(InputError):
        CodeBabbler(np.random.default_rng(0), "circular", explore=1.5)
