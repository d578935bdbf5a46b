"""Figures of the cutaneo-motor experiment (paper 001), drawn from a saved run.

One function per figure; each takes the loaded :class:`~bodyschema.results.RunResult`
(and an axes or figure) and never simulates.  :func:`draw_all` writes every PNG.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from bodyschema.models.feature_maps import DOFS
from bodyschema.plots import new_figure, plt, save_figure
from bodyschema.results import RunResult

__all__ = [
    "draw_all",
    "motor_maps",
    "learning_curve",
    "table1",
    "errors_vs_change",
    "servoing",
    "curvature_estimation",
    "adaptation",
    "robustness",
    "force_consistency",
    "patterns",
]

_DOF_ROWS = {"z": 2, "alpha": 0, "theta": 1}  # rows of the weight arrays (alpha, theta, z)
_COLORS = {"alpha": "tab:blue", "theta": "tab:orange", "z": "tab:green"}


def _s(result: RunResult, *keys: str) -> Any:
    node: Any = result.series
    for k in keys:
        node = node[k]
    return node


def motor_maps(result: RunResult, fig: Any) -> Any:
    """Fig. 6: motor-map weights before (left) and after (right) learning; M^z, M^alpha, M^theta."""
    axes = fig.subplots(3, 2, sharex=True)
    for col, key in enumerate(("weights_before", "weights_after")):
        w = np.asarray(_s(result, key))
        for row, dof in enumerate(("z", "alpha", "theta")):
            ax = axes[row, col]
            k = np.arange(1, w.shape[1] + 1)
            ax.vlines(k, 0, w[_DOF_ROWS[dof]], color=_COLORS[dof], lw=1.2)
            ax.axhline(0, color="k", lw=0.5)
            ax.set_ylabel({"z": "$M^z$", "alpha": r"$M^\alpha$", "theta": r"$M^\theta$"}[dof])
            if row == 0:
                ax.set_title("before training" if col == 0 else "after training")
    for ax in axes[-1]:
        ax.set_xlabel("unit k of the feature map")
    return fig


def learning_curve(result: RunResult, ax: Any, key: str = "learning_curve", title: str = "") -> Any:
    """Fig. 11: fraction of test movements not estimated correctly, against training movements."""
    lc = _s(result, key)
    it, err = np.asarray(lc["iteration"]), np.asarray(lc["errors"])
    for dof, col in (("alpha", 0), ("theta", 1), ("z", 2)):
        ax.plot(it, err[:, col], "-o", ms=3, color=_COLORS[dof], label=dof)
    ax.plot(it, err.mean(axis=1), "k--", lw=1, label="mean")
    ax.set_xlabel("learning movements")
    ax.set_ylabel("errors on the fixed test set (fraction)")
    ax.set_ylim(-0.02, 1.0)
    ax.set_title(title or "development of cutaneo-motor coordination (Fig. 11)")
    ax.legend()
    return ax


def table1(result: RunResult, ax: Any) -> Any:
    """Table I: correct / uncertain / wrong per degree of freedom, ours beside the paper's."""
    m, p = result.metrics, result.paper
    dofs = ("z", "theta", "alpha")
    rows = ("direction_correct", "direction_uncertain", "direction_wrong")
    x = np.arange(len(dofs))
    width = 0.13
    for r, key in enumerate(rows):
        ours = [100 * (m.get(key, {}) or {}).get(d, np.nan) for d in dofs]
        paper = [100 * (p.get(key, {}) or {}).get(d, np.nan) for d in dofs]
        label = key.split("_")[1]
        ax.bar(x + (2 * r - 2.5) * width, ours, width, label=f"{label} (ours)", color=f"C{r}")
        ax.bar(
            x + (2 * r - 1.5) * width,
            paper,
            width,
            label=f"{label} (paper)",
            color=f"C{r}",
            alpha=0.4,
            hatch="//",
        )
        for xi, v in zip(x + (2 * r - 2.5) * width, ours, strict=True):
            ax.text(xi, v + 1, f"{v:.1f}", ha="center", fontsize=7)
    ax.set_xticks(x, dofs)
    ax.set_ylabel("% of fresh random movements")
    ax.set_title("Table I: direction of the micro-movement")
    ax.legend(fontsize=7, ncol=3)
    return ax


def decision_threshold(result: RunResult, fig: Any) -> Any:
    """Table I's trade-off: correct against wrong over all changes as the output threshold tau varies.

    Reads ``table1`` ``outputs`` and ``teacher`` (the maps as learned; no new movement).  The run's
    tau is marked; the paper's (wrong, correct) point lies above the curve where no threshold of
    these maps reaches both of its rates.
    """
    t1 = _s(result, "table1")
    u, s = np.asarray(t1["outputs"]), np.asarray(t1["teacher"])
    taus = np.linspace(0.02, 0.95, 48)
    tau = (result.config.get("maps", {}) or {}).get("tau", 0.5)
    axes = fig.subplots(1, 3)
    for ax, (k, dof) in zip(axes, enumerate(DOFS), strict=True):
        d = np.where(np.abs(u[:, k, None]) > taus, np.sign(u[:, k, None]), 0.0)
        correct = np.mean(d == s[:, k, None], axis=0)
        wrong = np.mean((d != 0) & (d != s[:, k, None]), axis=0)
        ax.plot(wrong, correct, "-", color=_COLORS[dof], label="tau from 0.02 to 0.95")
        i = int(np.argmin(np.abs(taus - tau)))
        ax.plot(wrong[i], correct[i], "o", color=_COLORS[dof], label=f"this run (tau {tau:g})")
        pc = (result.paper.get("direction_correct") or {}).get(dof)
        pw = (result.paper.get("direction_wrong") or {}).get(dof)
        if pc is not None and pw is not None:
            ax.plot(pw, pc, "k*", ms=9, label="paper")
        ax.set_xlabel("wrong, all changes")
        ax.set_title(dof, fontsize=9)
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel("correct, all changes")
    fig.suptitle("Table I against the decision threshold: what lowering tau buys and costs")
    return fig


def errors_vs_change(result: RunResult, fig: Any) -> Any:
    """Fig. 13: correct, undetermined and wrong answers against the size of the feature change, from 0.

    Reads ``table1``: ``estimate``, ``teacher`` and the change's size without the sensor's noise
    (``noise_free_change``, with ``noise_floor``; the sensed ``change`` for older runs).  Each panel
    shows the fraction of each answer per bin of the change's size (bins of equal counts, from zero)
    and, dashed, twice the noise floor (the resolvable limit).
    """
    t = _s(result, "table1")
    est, te = np.asarray(t["estimate"]), np.asarray(t["teacher"])
    ch = np.asarray(t["noise_free_change"] if "noise_free_change" in t else t["change"])
    floor = np.asarray(t["noise_floor"]) if "noise_floor" in t else None
    axes = fig.subplots(1, 3)
    names = (("alpha", 0, "|x^c| (mm)", 1e3), ("theta", 1, "|y^c| (mm)", 1e3), ("z", 2, "|p|", 1.0))
    for ax, (dof, col, lab, scale) in zip(axes, names, strict=True):
        mag = np.abs(ch[:, col]) * scale
        ok = np.isfinite(mag)
        edges = np.unique(np.quantile(mag[ok], np.linspace(0, 1, 13)))
        edges[0] = 0.0
        idx = np.clip(np.searchsorted(edges, mag[ok], side="right") - 1, 0, len(edges) - 2)
        mid = 0.5 * (edges[:-1] + edges[1:])
        groups = {
            "correct": est[ok, col] == te[ok, col],
            "undetermined": est[ok, col] == 0,
            "wrong": (est[ok, col] != 0) & (est[ok, col] != te[ok, col]),
        }
        for (name, sel), color in zip(groups.items(), ("tab:green", "tab:gray", "tab:red"), strict=True):
            rate = [np.mean(sel[idx == k]) if np.any(idx == k) else np.nan for k in range(len(mid))]
            ax.plot(mid, rate, "o-", color=color, ms=3, label=f"{name} ({int(sel.sum())})")
        if floor is not None:
            ax.axvline(2 * floor[col] * scale, color="k", ls="--", lw=0.8, label="2 x noise floor")
        ax.set_xlim(left=0)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel(lab)
        ax.set_title(f"{dof}")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("fraction of movements in the bin")
    fig.suptitle("answers against the size of the feature change, from zero (Fig. 13)")
    return fig


def servoing(result: RunResult, fig: Any) -> Any:
    """Fig. 14: distance to the target during servoing and linking; success rates."""
    sv = _s(result, "servo")
    ax1, ax2, ax3 = fig.subplots(1, 3)
    for trace in np.asarray(sv["distances"]):
        ax1.plot(trace, color="tab:blue", alpha=0.3, lw=0.8)
    for trace in np.asarray(sv["link_distances"]):
        ax2.plot(trace, color="tab:purple", alpha=0.3, lw=0.8)
    for trace in np.asarray(sv.get("decoy_distances", np.zeros((0, 0)))):
        ax2.plot(trace, color="tab:red", alpha=0.25, lw=0.6)
    ax2.set_yscale("log")
    servo_cfg = result.config.get("servo", {}) or {}
    panels = (
        (ax1, "servo to the nearest prototype", servo_cfg.get("distance_threshold")),
        (ax2, "linking: same curvature (purple), 3+ classes away (red)", servo_cfg.get("link_threshold")),
    )
    for ax, title, thr in panels:
        if thr is not None:
            ax.axhline(thr, color="k", ls="--", lw=0.8, label="threshold")
        ax.set_xlabel("accepted move")
        ax.set_ylabel("pattern distance (full scale)")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    rows = [
        ("classified\nat start", "success_before", "tab:gray"),
        ("after tactile\nservo", "success_tactile_only", "tab:cyan"),
        ("after servo\nrounds, 13 N", "success", "tab:blue"),
        ("prototype at\nstart right", "prototype_class_right", "tab:olive"),
        ("servo\nconverged", "converged", "tab:green"),
        ("linking", "link_success", "tab:purple"),
    ]
    rows = [r for r in rows if r[1] in sv]
    vals = [float(np.mean(sv[key])) for _, key, _ in rows]
    labels = [lab for lab, _, _ in rows]
    ax3.bar(range(len(vals)), vals, color=[c for _, _, c in rows])
    for i, v in enumerate(vals):
        ax3.text(i, v + 0.01, f"{v:.2f}", ha="center", fontsize=7)
    ax3.axhline(0.74, color="tab:blue", ls=":", lw=1, label="paper servo 74 %")
    ax3.axhline(0.96, color="tab:purple", ls=":", lw=1, label="paper linking 96 %")
    ax3.set_xticks(range(len(vals)), labels, fontsize=6, rotation=25)
    ax3.set_ylim(0, 1.05)
    ax3.legend(fontsize=7)
    fig.suptitle("tactile servoing through the learned coordination (Fig. 14)")
    return fig


def curvature_estimation(result: RunResult, fig: Any) -> Any:
    """Fig. 15: rotation along theta against radius (filled: shift reached; empty: force threshold)."""
    e = _s(result, "estimation")
    ax1, ax2 = fig.subplots(1, 2)
    r = np.asarray(e["radius"]) * 100  # cm as the paper
    rot, force_stop = np.asarray(e["rotation_deg"]), np.asarray(e["by_force"]).astype(bool)
    ax1.plot(r[~force_stop], rot[~force_stop], "o", color="tab:blue", label="target shift reached")
    ax1.plot(r[force_stop], rot[force_stop], "o", mfc="none", color="tab:red", label="force threshold")
    if "high_force_rotation_deg" in e:
        rh, roth = np.asarray(e["high_force_radius"]) * 100, np.asarray(e["high_force_rotation_deg"])
        fs = np.asarray(e["high_force_by_force"]).astype(bool)
        ax1.plot(rh, roth, "-", color="tab:gray", lw=0.8)
        ax1.plot(rh[~fs], roth[~fs], "s", color="tab:gray", label="from 18 N, shift reached")
        ax1.plot(rh[fs], roth[fs], "s", mfc="none", color="tab:red", label="from 18 N, force threshold")
    ax1.set_xlabel("surface curvature radius (cm)")
    ax1.set_ylabel("rotation along theta (deg)")
    ax1.legend(fontsize=8)
    ax1.set_title("rotation until the y shift (Fig. 15)", fontsize=9)
    truth, est = np.asarray(e["truth"]) * 1e3, np.asarray(e["estimate"]) * 1e3
    ax2.plot(truth, est, "o", color="tab:green")
    lim = [min(truth.min(), 8), max(truth.max(), 32)]
    ax2.plot(lim, lim, "k--", lw=0.8)
    ax2.set_xlabel("true radius (mm)")
    ax2.set_ylabel("estimated radius (mm)")
    ax2.set_title(
        f"estimate error {result.metrics.get('curvature_estimate_error_mm', float('nan')):.2f} mm", fontsize=9
    )
    return fig


def adaptation(result: RunResult, ax: Any) -> Any:
    """Learning curve after the sensor is damaged (dead sites, rotated mounting, gain drift)."""
    learning_curve(result, ax, key="adaptation", title="re-adaptation after sensor damage")
    n = result.metrics.get("readaptation_iterations")
    if n is not None:
        ax.axvline(n, color="k", ls=":", lw=1)
        ax.text(n, 0.9, f" recovered after {n}", fontsize=8)
    return ax


def robustness(result: RunResult, fig: Any) -> Any:
    """Table I (intact coordination) and curvature classification against sensor noise and dead sites."""
    rb = _s(result, "robustness")
    rows = np.asarray(rb["rows"])
    axes = fig.subplots(1, 2, sharey=True)
    for ax, kind, lab in ((axes[0], 0, "noise s.d. (full scale)"), (axes[1], 1, "dead-site fraction")):
        sel = rows[:, 0] == kind
        lev = rows[sel, 1]
        for dof, col in (("alpha", 2), ("theta", 3), ("z", 4)):
            ax.plot(lev, rows[sel, col], "-o", color=_COLORS[dof], label=f"correct {dof}")
        ax.plot(lev, rows[sel, 8], "-s", color="k", label="curvature accuracy (intact network)")
        if rows.shape[1] > 9:
            ax.plot(lev, rows[sel, 9], "--s", color="gray", label="curvature accuracy (network adapted)")
        ax.axhline(0.95, color="gray", ls=":", lw=0.8)
        ax.set_xlabel(lab)
    axes[0].set_ylabel("fraction")
    axes[0].legend(fontsize=7)
    fig.suptitle("how far the figures hold up on a worse sensor")
    return fig


def force_consistency(result: RunResult, ax: Any) -> Any:
    """Elastic-foundation pressure integral against the wrist force/torque sensor, every frame."""
    f = _s(result, "force")
    ft, ef = np.asarray(f["force_ft"]), np.asarray(f["force_ef"])
    ax.plot(ft, ef, ".", ms=2, alpha=0.4)
    lim = [0, max(ft.max(), ef.max()) * 1.05]
    ax.plot(lim, lim, "k--", lw=0.8)
    ax.set_xlabel("force/torque sensor normal force (N)")
    ax.set_ylabel("pressure integral over the pad (N)")
    med = 100 * result.metrics.get("force_consistency_error", float("nan"))
    p90 = 100 * result.metrics.get("force_consistency_error_p90", float("nan"))
    ax.set_title(f"discrepancy: median {med:.2f} %, 90th percentile {p90:.2f} %")
    return ax


def patterns(result: RunResult, fig: Any) -> Any:
    """One standard-condition pattern per curvature class (the classifier's inputs)."""
    ex = np.asarray(_s(result, "curvature", "example_patterns"))
    n = len(ex)
    axes = fig.subplots(1, n)
    edges = np.linspace(10, 30, n + 1)
    for k, ax in enumerate(np.atleast_1d(axes)):
        ax.imshow(ex[k].T, origin="lower", cmap="magma", vmin=0, vmax=max(ex.max(), 1e-6))
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{edges[k]:.0f}-{edges[k + 1]:.0f}", fontsize=7)
    fig.suptitle("tactile patterns at the standard conditions (radius class, mm)")
    return fig


def rewiring(result: RunResult, fig: Any) -> Any:
    """Learned connectivity before and after each damage (step 7, ``adaptation.per_damage``).

    Reads ``per_damage/<damage>/connectivity_before`` and ``connectivity_after`` (3 x 3: rows the
    motor units alpha, theta, z; columns the feature maps F^x, F^y, F^p).
    """
    per = _s(result, "per_damage")
    kinds = list(per)
    axes = fig.subplots(2, len(kinds), squeeze=False)
    vmax = max(float(np.max(per[k][w])) for k in kinds for w in ("connectivity_before", "connectivity_after"))
    for col, kind in enumerate(kinds):
        for row, which in enumerate(("connectivity_before", "connectivity_after")):
            ax = axes[row, col]
            ax.imshow(np.asarray(per[kind][which]), cmap="viridis", vmin=0, vmax=vmax)
            ax.set_xticks(range(3), ["F^x", "F^y", "F^p"], fontsize=7)
            ax.set_yticks(range(3), ["alpha", "theta", "z"], fontsize=7)
            ax.set_title(f"{kind}, {'before' if row == 0 else 'after'}", fontsize=8)
    fig.suptitle("which feature map drives which motor unit (rewiring maps)")
    return fig


def readaptation(result: RunResult, ax: Any) -> Any:
    """Step 7: each damage alone, the worst degree of freedom's correct rate over its rate before."""
    per = _s(result, "per_damage")
    moves = result.metrics.get("readaptation_movements") or {}
    for kind in per:
        c = per[kind]
        rel = np.min((1.0 - np.asarray(c["errors"])) / np.asarray(c["correct_before"]), axis=1)
        n = moves.get(kind)
        label = f"{kind.replace('_', ' ')}: {'not within the run' if n is None else f'{n} movements'}"
        ax.plot(np.asarray(c["iteration"]), rel, "-", lw=1.2, label=label)
    frac = (result.config.get("adaptation", {}) or {}).get("recovery_fraction", 0.95)
    ax.axhline(frac, color="k", ls="--", lw=0.8)
    ax.axvline(2000, color="gray", ls=":", lw=0.8)
    ax.set_xlabel("movements after the damage")
    ax.set_ylabel("worst DoF: correct / correct before")
    ax.set_ylim(0, 1.08)
    ax.set_title("re-adaptation, each damage alone (rewiring maps)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    return ax


def draw_all(result: RunResult, folder: Path) -> list[Path]:
    """Write every figure of the run into ``folder``; returns the PNG paths."""
    folder.mkdir(parents=True, exist_ok=True)
    out: list[Path] = []

    def fig_of(size: tuple[float, float]) -> Any:
        return plt.figure(figsize=size, constrained_layout=True)

    for name, fn, size in (
        ("fig06_motor_maps.png", motor_maps, (9, 6)),
        ("fig13_errors_vs_change.png", errors_vs_change, (11, 3.6)),
        ("table1_threshold.png", decision_threshold, (11, 3.6)),
        ("fig14_servoing.png", servoing, (12, 3.8)),
        ("fig15_curvature_estimation.png", curvature_estimation, (9, 3.8)),
        ("robustness.png", robustness, (9, 3.8)),
        ("patterns.png", patterns, (12, 1.9)),
    ):
        fig = fig_of(size)
        fn(result, fig)
        out.append(save_figure(fig, folder / name))
    if "per_damage" in result.series:
        fig = fig_of((10, 4.5))
        rewiring(result, fig)
        out.append(save_figure(fig, folder / "rewiring_connectivity.png"))
        fig = fig_of((6, 4))
        readaptation(result, fig.add_subplot())
        out.append(save_figure(fig, folder / "readaptation_per_damage.png"))
    for name, draw_on_axes, size in (
        ("fig11_learning_curve.png", learning_curve, (6, 4)),
        ("table1.png", table1, (7, 4)),
        ("adaptation.png", adaptation, (6, 4)),
        ("force_consistency.png", force_consistency, (5, 4.5)),
    ):
        fig, axes = new_figure(size=size)
        draw_on_axes(result, axes[0, 0])
        out.append(save_figure(fig, folder / name))
    return out
