"""The visuo-motor mirror (Fig. 7): a memory of (vision code, action code) pairs.

Pairs are stored from the robot's *own* executed actions: the robot observes what its action did
to the object (the vision code) and links it to the code it executed.  A demonstrated action is
recognised by the stored vision code nearest in Euclidean distance to the observed one, and the
action code coupled with it is recalled for execution.  When several stored codes are equally
near and the observation says how clearly it saw each bit (its margins), the stored code whose
differing bits the observation saw least clearly wins: the tie is broken by what was perceived.
Without margins, or when that still ties, the action most often stored at that distance wins
(ties broken by storage order).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.errors import InputError

__all__ = ["MirrorMemory", "Recall"]


@dataclass(frozen=True)
class Recall:
    """A recalled action.

    Attributes:
        label: Name of the recalled action (as stored).
        code: Its sequential action code.
        distance: Euclidean distance between the observed and the stored vision code.
    """

    label: str
    code: Any
    distance: float


@dataclass
class MirrorMemory:
    """Stored (vision code, action code) pairs and nearest-code recall.

    Args:
        max_distance: Observations farther than this from every stored code are not recognised.
    """

    max_distance: float = float("inf")
    codes: list[np.ndarray] = field(default_factory=list)
    actions: list[tuple[str, Any]] = field(default_factory=list)

    def store(self, vision_code: np.ndarray, label: str, action_code: Any) -> None:
        """Store one pair from a self-executed action."""
        v = np.asarray(vision_code, float).ravel()
        if self.codes and v.shape != self.codes[0].shape:
            raise InputError(
                f"vision code of {v.size} values: expected {self.codes[0].size}, like those stored"
            )
        self.codes.append(v)
        self.actions.append((str(label), action_code))

    def __len__(self) -> int:
        return len(self.codes)

    def recall(self, vision_code: np.ndarray | None, margins: np.ndarray | None = None) -> Recall | None:
        """The action coupled with the nearest stored vision code, or None (not recognised).

        ``margins`` (same size as the code, optional): how clearly each observed bit was seen
        (positive for a 1, negative for a 0, near 0 for a bit barely decided).  Among equally near
        stored codes, the one whose disagreeing bits have the smallest summed ``|margin|`` wins.
        ``None`` as input (nothing was observed) gives None; so does an empty memory.
        """
        if vision_code is None or not self.codes:
            return None
        v = np.asarray(vision_code, float).ravel()
        if v.shape != self.codes[0].shape:
            raise InputError(f"vision code of {v.size} values: expected {self.codes[0].size}")
        d = np.linalg.norm(np.stack(self.codes) - v, axis=1)
        best = float(d.min())
        if best > self.max_distance:
            return None
        near = [i for i in range(len(d)) if d[i] <= best + 1e-9]
        if margins is not None and len(near) > 1:
            near = _least_contradicted(near, np.stack(self.codes), v, np.asarray(margins, float).ravel())
        votes = Counter(self.actions[i][0] for i in near)
        top = max(votes.values())
        for i in near:
            if votes[self.actions[i][0]] == top:
                return Recall(self.actions[i][0], self.actions[i][1], best)
        return None  # unreachable

    def table(self) -> dict[str, np.ndarray]:
        """The modal stored vision code of every action label."""
        out: dict[str, np.ndarray] = {}
        for label in dict.fromkeys(a[0] for a in self.actions):
            rows = [
                tuple(c.astype(int)) for c, a in zip(self.codes, self.actions, strict=True) if a[0] == label
            ]
            out[label] = np.array(Counter(rows).most_common(1)[0][0])
        return out


def _least_contradicted(near: list[int], codes: np.ndarray, v: np.ndarray, margins: np.ndarray) -> list[int]:
    """Those of the stored codes ``near`` whose bits differing from ``v`` have the least summed |margin|."""
    if margins.shape != v.shape:
        raise InputError(f"margins of {margins.size} values: expected {v.size}, like the code")
    m = np.abs(np.nan_to_num(margins, nan=0.0))  # a bit not measured was seen with no clarity
    cost = [float(np.sum(m * (np.abs(codes[i] - v) > 0.5))) for i in near]
    low = min(cost)
    return [i for i, c in zip(near, cost, strict=True) if c <= low + 1e-9]
