"""The tools the planar arm's hand can hold, as MJCF bodies: a straight stick, a bent stick, a rake.

Each tool hangs on the palm (so its touch reaches the switches through the wrist spring, like the
hand's) and starts at the hand point.  Its *working end* is the point that touches on purpose: the
site ``stick_tip``, which carries the tip marker the camera tracks.  In the forearm's frame (x along
the forearm, y to its left, origin at the hand point) the working end lies at
:func:`tool_end_offset`:

===========  =========================================================  ================================
shape        body                                                       working end (along, across)
===========  =========================================================  ================================
straight     one capsule ``stick`` collinear with the forearm (paper)    ``(L, 0)``
bent         ``stick`` for the first half, ``stick_end`` for the second  ``(L/2 + L/2 cos b, L/2 sin b)``
             turned by ``b = tool_bend_deg`` (counter-clockwise)
rake         the shaft ``stick``, ``(L, 0)``, and a crossbar head        ``(L, 0)``: the head's centre
             ``rake_head`` of ``rake_width`` across it at its end
===========  =========================================================  ================================

``L`` is ``stick_length`` (``tool.length``): the length along the tool's shaft.  The straight stick
and the rake put their working end on the forearm's axis, so their ``J_c = J_h^-1 J_s`` is the
constant ``[[1, 0], [k - 1, k]]``; the bent stick's is not (its end lies off the axis), and it
changes with the elbow angle.
"""

from __future__ import annotations

import math

__all__ = ["TOOL_SHAPES", "TOOL_GEOMS", "tool_end_offset", "end_axis_turn", "tool_geoms_xml"]

TOOL_SHAPES = ("straight", "bent", "rake")
"""The tools the hand can hold (``PlanarArmConfig.tool_shape``)."""

TOOL_GEOMS: dict[str, tuple[str, ...]] = {
    "straight": ("stick",),
    "bent": ("stick", "stick_end"),
    "rake": ("stick", "rake_head"),
}
"""The colliding geoms of each tool (all removed and restored together by ``hold_stick``)."""

_STYLE = 'contype="1" conaffinity="1" rgba="0.55 0.35 0.15 1"'


def tool_end_offset(shape: str, length: float, bend_deg: float = 0.0) -> tuple[float, float]:
    """Where the tool's working end lies from the hand point, in the forearm's frame.

    Args:
        shape: ``"straight"``, ``"bent"`` or ``"rake"``.
        length: Length along the tool's shaft, m.
        bend_deg: Turn of the bent tool's second half, deg (counter-clockwise; other shapes ignore it).

    Returns:
        ``(along, across)`` the forearm, m (across: to the forearm's left).

    Raises:
        ValueError: For an unknown shape.
    """
    if shape not in TOOL_SHAPES:
        raise ValueError(f"tool shape {shape!r}: expected one of {TOOL_SHAPES}")
    if shape != "bent":
        return float(length), 0.0
    half, b = 0.5 * float(length), math.radians(bend_deg)
    return half + half * math.cos(b), half * math.sin(b)


def end_axis_turn(shape: str, length: float, bend_deg: float = 0.0) -> float:
    """Angle from the hand-to-end line to the axis of the tool's last segment, rad.

    The last segment is the part of the tool that ends at the working end (the bent stick's second
    half; the shaft otherwise): grading measures "behind the end" along it.
    """
    along, across = tool_end_offset(shape, length, bend_deg)
    last = math.radians(bend_deg) if shape == "bent" else 0.0
    return last - math.atan2(across, along)


def tool_geoms_xml(
    shape: str,
    *,
    hand_x: float,
    length: float,
    bend_deg: float,
    rake_width: float,
    radius: float,
    density: float,
    friction: float,
) -> tuple[str, float, float]:
    """The tool's geoms for the palm body of ``planar_arm.xml``, and its working end in the palm frame.

    Args:
        shape: The tool.
        hand_x: The hand point along the palm (its frame's x), m.
        length: Length along the shaft, m.
        bend_deg: The bent tool's turn, deg.
        rake_width: The rake's crossbar length, m.
        radius: Capsule radius of every part, m.
        density: kg/m^3.
        friction: Sliding friction.

    Returns:
        The MJCF lines, and the working end's ``(x, y)`` in the palm frame, m.
    """
    ex, ey = tool_end_offset(shape, length, bend_deg)
    ex += hand_x
    common = f'size="{radius}" {_STYLE} density="{density}" friction="{friction} 0.005 0.0001"'
    cap = '          <geom name="{n}" type="capsule" fromto="{a} {b} 0 {c} {d} 0" ' + common + "/>"
    if shape == "straight":
        lines = [cap.format(n="stick", a=hand_x, b=0, c=ex, d=0)]
    elif shape == "bent":
        knee = hand_x + 0.5 * length
        lines = [
            cap.format(n="stick", a=hand_x, b=0, c=knee, d=0),
            cap.format(n="stick_end", a=knee, b=0, c=ex, d=ey),
        ]
    else:
        w = 0.5 * rake_width
        lines = [
            cap.format(n="stick", a=hand_x, b=0, c=ex, d=0),
            cap.format(n="rake_head", a=ex, b=-w, c=ex, d=w),
        ]
    return "\n".join(lines), ex, ey
