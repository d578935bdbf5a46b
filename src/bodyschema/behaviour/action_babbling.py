"""Action babbling over sequential codes: at random, or as a circular reaction on seen effects (ours).

The paper: "The action code can be generated randomly in the manner of action babbling" (sec. IV;
its experiments gave the codes by hand).  Drawn uniformly (:func:`~.synergies.random_code`), one
side's codes of 1-3 steps number 186, and a code does something to an object only if its arm goes
to the object before anything else can act on it: about one draw in six.  So a vocabulary of 30
random babbles holds a handful of codes that did something, and whether it holds a grasp or a push
at all is luck.

What we add (``babbling.strategy=circular``): Piaget's *secondary circular reaction*, the infant's
repeating, with variations, of an action that produced an interesting effect on the world.  After
each babbled action the robot is told only what it perceived itself: whether it saw its target
move.  A code that moved the target becomes a *parent*; each later babble is, with probability
``explore``, a fresh random code, and otherwise one variation of a parent (one step replaced, one
inserted or one deleted; :func:`vary`), the parent drawn with weight ``1 / (1 + children)`` so that
every effective code gets varied in turn.  A variation of a parent that began with the object in the
hand (the robot's fingers felt it there) begins in hand too, so a carry, once found, is varied into
a release: a place; any other babble's start is the caller's (a grasp first a third of the time
for a code that starts at the target).  Nothing here sees a label, a simulator judgement or
which effect the code had: only "the target moved".

Measured (action-mirroring, development seeds 0-4, ``--quick --set demonstrator.trials_per_action=2
--set babbling.actions=30 --set babbling.checkpoints=3``, 6 demonstrations a seed): the circular
reaction stores two to three times more codes (7-18 against 2-6) but mirrors 13/30 against 14/30
for random babbling.  It repeats what it found first, mostly pushes and carries, and what limits the
babbled vocabulary is not how many codes act on the object but which: a grasp from the table is
rarely among them, and a carry is coded as the robot's own place (see the README).  So ``random``,
the paper's, stays the default.
"""

from __future__ import annotations

import numpy as np

from bodyschema.behaviour.synergies import ARM_STATES, HAND_STATES, Code, random_code
from bodyschema.errors import InputError

__all__ = ["vary", "CodeBabbler", "STRATEGIES"]

STRATEGIES: tuple[str, ...] = ("random", "circular")


def _steps(side: str) -> list[tuple[str, str]]:
    return [(side + "A", s) for s in ARM_STATES] + [(side + "H", s) for s in HAND_STATES]


def _valid(code: list[tuple[str, str]]) -> bool:
    return bool(code) and all(a != b for a, b in zip(code, code[1:], strict=False))


def vary(code: Code, rng: np.random.Generator, max_len: int = 3, side: str = "L") -> Code:
    """One variation of ``code``: a step replaced, a step inserted or a step deleted (a new code).

    The result has 1..``max_len`` steps of ``side``'s arm and hand, never the same step twice in a
    row, and differs from ``code``.

    Raises:
        InputError: If ``max_len`` < 1.
    """
    if max_len < 1:
        raise InputError(f"max_len={max_len}: a code has at least one step")
    choices = _steps(side)
    base = list(code)
    for _ in range(1000):
        ops = ["replace"]
        ops += ["insert"] if len(base) < max_len else []
        ops += ["delete"] if len(base) > 1 else []
        op = ops[int(rng.integers(len(ops)))]
        new = list(base)
        if op == "replace":
            new[int(rng.integers(len(new)))] = choices[int(rng.integers(len(choices)))]
        elif op == "insert":
            new.insert(int(rng.integers(len(new) + 1)), choices[int(rng.integers(len(choices)))])
        else:
            del new[int(rng.integers(len(new)))]
        if _valid(new) and new != base and len(new) <= max_len:
            return tuple(new)
    return random_code(rng, max_len, side)  # no variation found (a code longer than max_len)


class CodeBabbler:
    """The next code to babble, and the start it repeats, given what the robot saw its babbles do.

    A parent is a code together with its start: whether the robot's fingers felt the object in
    its hand when the code began.  A variation of a parent that began in hand begins in hand too
    (the circular reaction repeats the situation as well as the act); any other code leaves the
    start to the caller (``None``).

    Args:
        rng: Draws the codes.
        strategy: ``"random"`` (every code drawn uniformly, the paper's words) or ``"circular"``
            (vary the codes that moved the target; see the module docstring).
        explore: Under ``"circular"``, the probability of a fresh random code once a parent exists.
        max_len: Longest code, steps.
        side: The arm and hand babbled (``"L"`` or ``"R"``).

    Raises:
        InputError: For an unknown strategy or ``explore`` outside [0, 1].
    """

    def __init__(
        self,
        rng: np.random.Generator,
        strategy: str = "circular",
        explore: float = 0.3,
        max_len: int = 3,
        side: str = "L",
    ) -> None:
        if strategy not in STRATEGIES:
            raise InputError(f"babbling strategy {strategy!r}: expected one of {STRATEGIES}")
        if not 0.0 <= explore <= 1.0:
            raise InputError(f"babbling explore={explore}: expected a probability in [0, 1]")
        self.rng, self.strategy, self.explore = rng, strategy, float(explore)
        self.max_len, self.side = int(max_len), side
        self.parents: list[tuple[Code, bool]] = []
        self.children: dict[tuple[Code, bool], int] = {}

    def next(self) -> tuple[Code, bool | None]:
        """The code to babble next and its start (object in hand or not; ``None``: the caller's choice)."""
        if self.strategy == "random" or not self.parents or self.rng.random() < self.explore:
            return random_code(self.rng, self.max_len, self.side), None
        w = np.array([1.0 / (1.0 + self.children[p]) for p in self.parents])
        parent = self.parents[int(self.rng.choice(len(self.parents), p=w / w.sum()))]
        self.children[parent] += 1
        return vary(parent[0], self.rng, self.max_len, self.side), (True if parent[1] else None)

    def saw(self, code: Code, in_hand: bool, target_moved: bool) -> None:
        """Tell the babbler whether the robot saw its target move when it executed ``code``.

        ``in_hand``: whether its fingers felt the object when the code began.
        """
        key = (tuple(code), bool(in_hand))
        if target_moved and key not in self.children:
            self.parents.append(key)
            self.children[key] = 0
