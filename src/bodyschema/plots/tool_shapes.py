"""Figures of the tools of other shapes (beyond the paper), one per tool, drawn from a saved run.

:func:`tool_figure` reads ``series["tool_<shape>"]`` (:mod:`bodyschema.experiments.tool_use.study`):
left, the tool's first test reach: the simulated paths of its working end (rejected ones dashed),
the executed end and hand, the target's rim and MuJoCo's contacts at the end (green) or further
back (red); right, ``J_c``'s relative error against MuJoCo's ``J_h^-1 J_s`` at postures over the
tool's zone, against the elbow angle (the only angle ``J_c`` depends on), for the ``J_c`` the robot
reaches with and for the paper's constant perceptron.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from bodyschema.plots import plt, save_figure
from bodyschema.results import RunResult

__all__ = ["reach_paths", "tool_figure", "draw_tools"]

TARGETS = {"straight": 0.03, "bent": 0.05, "rake": 0.05}
"""The J_c error each tool must stay within (issue's targets), for the dotted line."""


def reach_paths(s: dict[str, Any], ax: Axes, radius: float, tool: str = "stick") -> Axes:
    """A reach's simulated paths of the tool's end, the executed end and hand, the target's rim and
    MuJoCo's contacts (series of :func:`~bodyschema.experiments.tool_use.metrics._fig15`'s form)."""
    xy, sizes, feas = np.asarray(s["plans_xy"]), np.asarray(s["plan_sizes"]), np.asarray(s["plan_feasible"])
    start = 0
    for n, ok in zip(sizes, feas, strict=True):
        seg = xy[start : start + n]
        start += n
        ax.plot(
            1000 * seg[:, 0],
            1000 * seg[:, 1],
            "-" if ok else "--",
            color="tab:green" if ok else "tab:red",
            lw=1.2,
            label="simulated: executable" if ok else "simulated: rejected",
        )
    ex = np.asarray(s["executed_tip"])
    if len(ex):
        ax.plot(1000 * ex[:, 0], 1000 * ex[:, 1], color="k", lw=2, label=f"executed: {tool} end (seen)")
        hd = np.asarray(s["executed_hand"])
        ax.plot(1000 * hd[:, 0], 1000 * hd[:, 1], color="0.5", lw=1.5, label="executed: hand (seen)")
    tg = np.asarray(s["target"])
    ring = np.linspace(0, 2 * np.pi, 73)
    ax.plot(
        1000 * (tg[0] + radius * np.cos(ring)),
        1000 * (tg[1] + radius * np.sin(ring)),
        color="tab:blue",
        lw=1,
        label="target (its rim)",
    )
    contacts = np.asarray(s.get("contacts", np.zeros((0, 2)))).reshape(-1, 2)
    at_tip = np.asarray(s.get("contact_at_tip", np.zeros(0)), bool)
    for sel, colour, what in ((at_tip, "tab:green", "tip"), (~at_tip, "tab:red", "shaft")):
        if sel.any():
            c = 1000 * contacts[sel]
            ax.plot(c[:, 0], c[:, 1], "x", color=colour, ms=6, label=f"{tool} contact on its {what} (MuJoCo)")
    ax.plot(0, 0, "k+", ms=10)
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles, strict=True))
    ax.legend(uniq.values(), uniq.keys(), fontsize=7)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    return ax


def _value(result: RunResult, key: str, shape: str) -> Any:
    return (result.metrics.get(f"{key}_by_tool") or {}).get(shape)


def _jc_panel(s: dict[str, Any], ax: Any, shape: str) -> None:
    if "jc_error" not in s:
        ax.text(0.5, 0.5, "no J_c learned (tool not incorporated)", ha="center", transform=ax.transAxes)
        return
    elbow = np.degrees(np.asarray(s["jc_thetas"])[:, 1])
    ax.semilogy(
        elbow,
        100 * np.asarray(s["jc_error_constant"]),
        "o",
        ms=3,
        color="tab:red",
        alpha=0.6,
        label="constant J_c (the paper's perceptron)",
    )
    ax.semilogy(
        elbow,
        100 * np.asarray(s["jc_error"]),
        "o",
        ms=3,
        color="tab:green",
        alpha=0.8,
        label="J_c the robot reaches with" + (" (posture-dependent)" if shape != "straight" else ""),
    )
    ax.axhline(100 * TARGETS.get(shape, 0.05), ls=":", color="k", lw=1, label="target (mean)")
    ax.set_xlabel("elbow angle theta2 [deg]")
    ax.set_ylabel("J_c relative error vs MuJoCo [%]")
    ax.legend(fontsize=7)


def tool_figure(result: RunResult, shape: str, fig: Figure) -> Figure:
    """One tool: its reach (left) and ``J_c``'s error over postures (right); see the module docstring."""
    s: dict[str, Any] = result.series.get(f"tool_{shape}", {})
    left, right = fig.subplots(1, 2)
    radius = float(result.config.get("arm", {}).get("target_radius", 0.018))
    if s.get("plans_xy") is not None and len(np.asarray(s["plans_xy"])):
        reach_paths(s, left, radius, tool=shape)
    else:
        left.text(0.5, 0.5, "no reach planned (tool not incorporated)", ha="center", transform=left.transAxes)
    _jc_panel(s, right, shape)
    err, reach = _value(result, "jc_relative_error", shape), _value(result, "tip_reach_success_rate", shape)
    inc = _value(result, "incorporation_sim_time_s", shape)
    parts = [
        f"{shape} tool: incorporated after {inc:.1f} s"
        if inc is not None
        else f"{shape} tool: not incorporated"
    ]
    if err is not None:
        parts.append(f"J_c error {100 * err:.1f} % (mean over postures)")
    if reach is not None:
        parts.append(f"reaches touching with the end {100 * reach:.0f} %")
    fig.suptitle("; ".join(parts), fontsize=9)
    return fig


def draw_tools(result: RunResult, folder: Path) -> list[Path]:
    """One figure per tool of the run (``tool_<shape>.png``); returns their paths."""
    out = []
    for shape in result.metrics.get("tools_studied") or []:
        fig = plt.figure(figsize=(11, 4.5), constrained_layout=True)
        out.append(save_figure(tool_figure(result, shape, fig), folder / f"tool_{shape}.png"))
    return out
