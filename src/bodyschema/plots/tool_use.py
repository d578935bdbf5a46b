"""Figures of the tool-use paper, drawn from a saved run (never simulated here).

One function per figure, ``(result, ax or fig) -> ax or fig``:

* :func:`fig11_visuotactile_patterns` -- Fig. 11: d[t], phi[t] and switches A, B of the bare-hand
  reaches, aligned at the contact.
* :func:`fig12_recall` -- Fig. 12: the visual pattern recalled from the tactile pattern of the stick
  hit, beside the distance the camera saw.
* :func:`fig13_jacobian` -- Fig. 13: hand and stick-tip trajectories during babbling (left) and the
  perceptron's learning error at 2 Hz (right).
* :func:`fig15_tool_reaching` -- Fig. 15: the simulated stick reaches (rejected ones end early) and
  the executed one.
* :func:`timing_control` -- incorporation rate against the injected visuo-tactile delay.
* :func:`decisions_by_margin` -- the hand / stick / none decisions over the table, and their accuracy
  against the distance to the nearest zone boundary.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from bodyschema.plots import new_figure, plt, save_figure
from bodyschema.plots.tool_shapes import draw_tools, reach_paths
from bodyschema.results import RunResult

__all__ = [
    "fig11_visuotactile_patterns",
    "fig12_recall",
    "fig13_jacobian",
    "fig15_tool_reaching",
    "timing_control",
    "decisions_by_margin",
    "draw_all",
]


def fig11_visuotactile_patterns(result: RunResult, fig: Figure) -> Figure:
    """Fig. 11: one column per approach direction; rows d, phi, switch A, switch B.

    Reads ``series["fig11"]``: per direction ``phi<deg>``, the first bare-hand reach that touched,
    its time axis shifted so that the contact is at 0 ms (the paper's alignment).
    """
    pats: dict[str, Any] = result.series.get("fig11", {})
    keys = sorted(pats, key=lambda k: int(k[3:]))
    if not keys:
        fig.text(0.5, 0.5, "no bare-hand reach touched the target", ha="center")
        return fig
    axes = fig.subplots(4, len(keys), sharex=True, squeeze=False)
    for j, key in enumerate(keys):
        p = pats[key]
        t = np.asarray(p["t"]) * 1000.0
        axes[0, j].plot(t, 1000 * np.asarray(p["d"]), color="k")
        axes[1, j].plot(t, np.degrees(np.asarray(p["phi"])), color="k")
        axes[2, j].step(t, np.asarray(p["touch"])[:, 0], color="tab:red", where="post")
        axes[3, j].step(t, np.asarray(p["touch"])[:, 1], color="tab:blue", where="post")
        axes[0, j].set_title(f"phi[t_c] = {key[3:]} deg", fontsize=9)
        axes[3, j].set_xlabel("time from contact [ms]")
    for i, lab in enumerate(("d [mm]", "phi [deg]", "switch A", "switch B")):
        axes[i, 0].set_ylabel(lab)
    fig.suptitle("Fig. 11: visuo-tactile patterns of bare-hand reaches")
    return fig


def fig12_recall(result: RunResult, fig: Figure) -> Figure:
    """Fig. 12: recalled distance and direction from the stick hit's touch, beside the seen ones.

    Reads ``series["fig12"]``: the window shown to the memory for the hit that incorporated the
    stick (or the first judged hit): seen tip and hand distances, the recalled distance (NNN) and
    direction (GNN), and the switches, whose integral p[t] (eq. 3) is the bottom row.
    """
    w: dict[str, Any] = result.series.get("fig12", {})
    if not w:
        fig.text(0.5, 0.5, "no stick hit was recorded", ha="center")
        return fig
    axes = fig.subplots(3, 1, sharex=True, squeeze=False)[:, 0]
    t = np.asarray(w["t"]) * 1000.0
    axes[0].plot(t, 1000 * np.asarray(w["d_tip"]), color="k", label="seen: tip-target")
    axes[0].plot(t, 1000 * np.asarray(w["d_hand"]), color="0.6", label="seen: hand-target")
    if "d_recalled" in w:
        axes[0].plot(t, 1000 * np.asarray(w["d_recalled"]), color="tab:orange", lw=2, label="recalled (NNN)")
    axes[0].set_ylabel("d [mm]")
    axes[0].legend(fontsize=7)
    axes[1].plot(t, np.degrees(np.asarray(w["phi_tip"])), color="k", label="seen: tip")
    if "phi_recalled" in w:
        axes[1].plot(
            t, np.degrees(np.asarray(w["phi_recalled"])), color="tab:orange", lw=2, label="recalled (GNN)"
        )
    axes[1].set_ylabel("phi [deg]")
    axes[1].legend(fontsize=7)
    touch = np.asarray(w["touch"])
    dt = float(np.median(np.diff(w["t"]))) if len(t) > 1 else 0.05
    axes[2].plot(t, np.cumsum(touch[:, 0]) * dt, color="tab:red", label="p: integrated A")
    axes[2].plot(t, np.cumsum(touch[:, 1]) * dt, color="tab:blue", label="p: integrated B")
    axes[2].set_ylabel("p [s]")
    axes[2].set_xlabel("time from touch onset [ms]")
    axes[2].legend(fontsize=7)
    r = result.metrics.get("recall_correlation")
    fig.suptitle("Fig. 12: visual pattern recalled from touch" + (f" (r = {r:.2f})" if r is not None else ""))
    return fig


def fig13_jacobian(result: RunResult, fig: Figure) -> Figure:
    """Fig. 13: babbling trajectories (left) and learning error (right).

    Reads ``series["fig13"]``: the seen hand and stick-tip paths of the first babbling episode at
    2 Hz, and the perceptron's relative error of every pair, in learning order.
    """
    s: dict[str, Any] = result.series.get("fig13", {})
    ax_l, ax_r = fig.subplots(1, 2, squeeze=False)[0]
    hand, tip = np.asarray(s.get("hand", np.zeros((0, 2)))), np.asarray(s.get("tip", np.zeros((0, 2))))
    if len(hand):
        ax_l.plot(1000 * hand[:, 0], 1000 * hand[:, 1], ".-", ms=2, lw=0.6, label="hand")
        ax_l.plot(1000 * tip[:, 0], 1000 * tip[:, 1], ".-", ms=2, lw=0.6, label="stick tip")
        ax_l.legend(fontsize=7)
    ax_l.set_aspect("equal")
    ax_l.set_xlabel("x [mm]")
    ax_l.set_ylabel("y [mm]")
    ax_l.set_title("trajectories (first episode)", fontsize=9)
    err = np.asarray(s.get("error", np.zeros(0)))
    if len(err):
        ax_r.plot(np.arange(len(err)) / 2.0, err, lw=0.7, color="k")
        ax_r.set_yscale("log")
    ax_r.set_xlabel("learning time [s] (samples at 2 Hz)")
    ax_r.set_ylabel("relative error |dtheta - W x| / |dtheta|")
    rel = result.metrics.get("jc_relative_error")
    ax_r.set_title(
        "learning error" + (f"; final J_c error {100 * rel:.1f}%" if rel is not None else ""), fontsize=9
    )
    fig.suptitle("Fig. 13: learning the stick's Jacobian map J_c")
    return fig


def fig15_tool_reaching(result: RunResult, ax: Axes) -> Axes:
    """Fig. 15: simulated stick paths (rejected ones end early) and the executed reach.

    Reads ``series["fig15"]``: the first test target only the stick reaches, every approach the
    robot simulated for the stick (dashed red where internal simulation rejected it), the seen
    tip and hand of the reach it executed, the target's rim (the tip marker stops a target radius
    plus a stick radius from the target's centre when it touches), and MuJoCo's stick contact
    points, green on the stick's last centimetre (``protocol.tip_contact_tol_m``), red on its shaft.
    """
    s: dict[str, Any] = result.series.get("fig15", {})
    if not s:
        ax.text(0.5, 0.5, "no stick reach (stick not incorporated)", ha="center", transform=ax.transAxes)
        return ax
    reach_paths(s, ax, float(result.config.get("arm", {}).get("target_radius", 0.018)))
    test = result.series.get("test", {})
    if len(test):
        acc = result.metrics.get("reach_decision_accuracy")
        ax.set_title(
            f"Fig. 15: reaching a target the hand cannot reach (decisions {100 * acc:.0f}% right)"
            if acc is not None
            else "Fig. 15",
            fontsize=9,
        )
    return ax


def timing_control(result: RunResult, ax: Axes) -> Axes:
    """Incorporation rate of stick hits against the injected visuo-tactile delay.

    Reads ``series["delay_sweep"]``: for each delay of touch behind vision, the share of judged hits
    the memory attributed to the stick tip (the paper's "timing is crucial": it falls to 0 from
    0.5 s).
    """
    s: dict[str, Any] = result.series.get("delay_sweep", {})
    if not s:
        return ax
    d, r = np.asarray(s["delay_s"]), np.asarray(s["incorporation_rate"])
    ax.plot(d, r, "o-", color="k")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("touch delayed behind vision [s]")
    ax.set_ylabel("hits attributed to the stick tip")
    ax.set_title("Timing is crucial: incorporation rate against visuo-tactile delay", fontsize=9)
    ax.grid(alpha=0.3)
    return ax


ZONE_COLOURS = {"hand": "tab:blue", "stick": "tab:orange", "none": "0.6"}


def decisions_by_margin(result: RunResult, fig: Figure) -> Figure:
    """The hand / stick / none decision over the whole table, and its accuracy against the boundary distance.

    Reads ``series["test"]`` (targets, true zone, choice, distance to the nearest zone boundary) and
    ``metrics["decision_accuracy_by_margin"]`` / ``["decision_count_by_margin"]``.  Left: each test
    target coloured by its true zone, a red ring where the robot decided wrongly.  Right: accuracy
    per bin of distance to the nearest boundary, with the number of targets in each bin.
    """
    test: dict[str, Any] = result.series.get("test", {})
    ax_map, ax_bar = fig.subplots(1, 2)
    if not len(test) or not len(np.asarray(test.get("targets", []))):
        ax_map.text(0.5, 0.5, "no test targets", ha="center", transform=ax_map.transAxes)
        return fig
    xy = 1000 * np.asarray(test["targets"]).reshape(-1, 2)
    truth, choice = np.asarray(test["truth"]).astype(str), np.asarray(test["choice"]).astype(str)
    for zone, colour in ZONE_COLOURS.items():
        sel = truth == zone
        if sel.any():
            ax_map.plot(xy[sel, 0], xy[sel, 1], "o", color=colour, ms=5, label=f"true zone: {zone}")
    wrong = truth != choice
    if wrong.any():
        ax_map.plot(
            xy[wrong, 0], xy[wrong, 1], "o", ms=11, mfc="none", mec="tab:red", label="decided wrongly"
        )
    ax_map.plot(0, 0, "k+", ms=10)
    ax_map.set_aspect("equal")
    ax_map.set_xlabel("x [mm]")
    ax_map.set_ylabel("y [mm]")
    ax_map.legend(fontsize=7)
    ax_map.set_title("test targets over the table", fontsize=9)
    acc = result.metrics.get("decision_accuracy_by_margin") or {}
    count = result.metrics.get("decision_count_by_margin") or {}
    labels = list(acc)
    vals = [np.nan if acc[k] is None else float(acc[k]) for k in labels]
    ax_bar.bar(range(len(labels)), vals, color="0.4")
    for i, k in enumerate(labels):
        ax_bar.text(i, 0.5, f"n={count.get(k, 0)}", ha="center", fontsize=8, color="w")
    ax_bar.set_xticks(range(len(labels)), labels, fontsize=8)
    ax_bar.set_ylim(0, 1.05)
    ax_bar.axhline(0.98, color="tab:green", lw=1, ls="--", label="target beyond 1 cm: 0.98")
    ax_bar.set_xlabel("distance of the target to the nearest zone boundary")
    ax_bar.set_ylabel("decision accuracy")
    ax_bar.legend(fontsize=7, loc="lower right")
    ax_bar.set_title("decision accuracy by margin", fontsize=9)
    return fig


def draw_all(result: RunResult, folder: Path) -> list[Path]:
    """Every figure of the experiment as PNGs in ``folder``; returns their paths."""
    out = []
    fig = plt.figure(figsize=(10, 6), constrained_layout=True)
    out.append(
        save_figure(fig11_visuotactile_patterns(result, fig), folder / "fig11_visuotactile_patterns.png")
    )
    fig = plt.figure(figsize=(6, 6), constrained_layout=True)
    out.append(save_figure(fig12_recall(result, fig), folder / "fig12_recall.png"))
    fig = plt.figure(figsize=(10, 4), constrained_layout=True)
    out.append(save_figure(fig13_jacobian(result, fig), folder / "fig13_jacobian.png"))
    fig, ax = new_figure(size=(6, 6))
    fig15_tool_reaching(result, ax[0, 0])
    out.append(save_figure(fig, folder / "fig15_tool_reaching.png"))
    fig, ax = new_figure(size=(6, 4))
    timing_control(result, ax[0, 0])
    out.append(save_figure(fig, folder / "timing_control.png"))
    fig = plt.figure(figsize=(10, 4.5), constrained_layout=True)
    out.append(save_figure(decisions_by_margin(result, fig), folder / "decisions_by_margin.png"))
    return out + draw_tools(result, folder)
