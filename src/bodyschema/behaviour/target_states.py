"""The target states of an arm synergy, decoded through the visuo-motor context (section IV-C).

"The target state of the arm synergy is dynamically decoded based on the visuomotor context": a
code names a state (``TA`` target, ``NE`` near, ``FA`` far, ``HO`` home), and where that state is
depends on what the robot sees.  :class:`TargetStateDecoder` turns a state into the arm's synergy
coordinates (yaw, reach) at the table from seen locations only:

- ``TA``: the posture whose hand appears at the target (or, holding an object, at the place point);
- ``NE`` / ``FA``: at the target's heading, the arm drawn in to the least babbled reach (near the
  body) or stretched out to the largest (far);
- anything else: the posture whose hand appears where the current posture's hand appears.

The context maps (yaw, reach) at grasp height to the hand's image location
(:class:`~bodyschema.models.visuomotor_context.VisuomotorContext`).
"""

from __future__ import annotations

import numpy as np

from bodyschema.models.visuomotor_context import VisuomotorContext

__all__ = ["TargetStateDecoder"]


class TargetStateDecoder:
    """Decodes arm target states into synergy coordinates (yaw, reach).

    Args:
        context: The visuo-motor context, (yaw, reach) at grasp height <-> hand location [px].
        target_px: Where the target is seen (x, y) [px], or None when it was not found.
        place_px: Where a held object is set down (x, y) [px].
        margin: How far inside the babbled reach range ``NE`` and ``FA`` stay [m].

    A call raises :class:`~bodyschema.errors.InputError` (from the context) while the context holds
    fewer than three samples.
    """

    def __init__(
        self,
        context: VisuomotorContext,
        target_px: np.ndarray | None,
        place_px: np.ndarray,
        margin: float = 0.01,
    ) -> None:
        self.context = context
        self.target_px = None if target_px is None else np.asarray(target_px, float)
        self.place_px = np.asarray(place_px, float)
        self.margin = float(margin)

    def __call__(self, state: str, coords: np.ndarray, holding: bool) -> np.ndarray:
        """Synergy coordinates (yaw, reach) of arm state ``state``.

        Args:
            state: ``"TA"``, ``"NE"``, ``"FA"`` (or another arm state: stay where the hand is seen).
            coords: The arm's current synergy coordinates (yaw, reach, height).
            holding: Whether the hand holds an object (``TA`` then means the place point).
        """
        ctx = self.context
        if state == "TA":
            goal = self.place_px if holding or self.target_px is None else self.target_px
        elif state in ("NE", "FA"):
            at = ctx.inverse(self.target_px) if self.target_px is not None else np.asarray(coords[:2], float)
            reaches = np.stack(ctx.motor)[:, 1]
            if state == "NE":
                r = float(reaches.min()) + self.margin
            else:
                r = float(reaches.max()) - self.margin
            return np.array([at[0], r])
        else:
            goal = ctx.forward(coords[:2])
        return ctx.inverse(goal)
