"""The visuo-motor mirror (Fig. 7): a memory of (vision code, action code) pairs.

Pairs are stored from the robot's *own* executed actions: the robot observes what its action did
to the object (the vision code) and links it to the code it executed.  A demonstrated action is
recognised by the stored vision code nearest in Euclidean distance to the observed one, and the
action code coupled with it is recalled for execution.  When several stored codes are equally
near, the action most often stored at that distance wins (ties broken by storage order).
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

    def recall(self, vision_code: np.ndarray | None) -> Recall | None:
        """The action coupled with the nearest stored vision code, or None (not recognised).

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
