"""Figures of the action-mirroring experiment, drawn from a saved run (never simulates).

- ``fig9_body_perception.png``: reference frame, accumulated motion ``I_v``, correlation map
  ``I_vp``, extracted body, and the body found by appearance alone with the tracked hand (Fig. 9);
- ``fig13_feature_profiles.png``: ``d_e``, ``d_n``, ``d_f`` of hold, place and take, robot and
  human (Fig. 13);
- ``fig14_touch_profiles.png``: the fingers' touch ``T_i`` beside ``d_e`` for the robot's own
  actions (Fig. 14);
- ``table3_visual_codes.png``: our vision codes (robot and human) beside Table III;
- ``table4_success.png``: mirroring success by action beside Table IV, and the recognition
  confusion matrix;
- ``how_far.png``: success for demonstrators that differ in speed, side and appearance (Wilson 95 %
  intervals);
- ``babbling.png``: success through a babbled vocabulary against the number of babbled actions.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from bodyschema.plots import new_figure, save_figure
from bodyschema.results import RunResult

__all__ = [
    "draw_all",
    "fig9_body_perception",
    "fig13_feature_profiles",
    "fig14_touch_profiles",
    "table3_visual_codes",
    "table4_success",
    "how_far",
    "babbling",
]

ACTIONS = ("hold", "place", "take")


def _img(ax: Any, a: np.ndarray, title: str, cmap: str | None = None) -> None:
    a = np.asarray(a)
    if a.dtype == bool:
        a = a.astype(float)
    ax.imshow(a, cmap=cmap, vmin=0 if cmap else None, vmax=(255 if a.max() > 1.5 else 1) if cmap else None)
    ax.set_title(title, fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])


def fig9_body_perception(result: RunResult, path: Path) -> Path | None:
    """Fig. 9: own-body perception by visuo-proprioceptive correlation."""
    s = result.series.get("fig9", {})
    if "final" not in s:
        return None
    fig, ax = new_figure(2, 3, size=(9.0, 5.0))
    if "reference" in s:
        _img(ax[0, 0], s["reference"], "(a) reference frame")
        _img(ax[0, 1], s["motion"], "(a) accumulated motion $I_v$", "gray")
        _img(ax[0, 2], s["correlation"], "(b) correlation map $I_{vp}$ (128 = baseline)", "gray")
        _img(ax[1, 0], s["extracted"], "(b) extracted body ($I_{vp}$ > 128 + margin)", "gray")
    _img(ax[1, 1], s["final"], "(c) body by appearance, no motion cue")
    over = np.asarray(s["final"]).astype(float) / 255.0
    mask = np.asarray(s["body_mask"], bool)
    over[mask] = 0.5 * over[mask] + 0.5 * np.array([1.0, 0.2, 0.2])
    ax[1, 1].imshow(over)
    truth = np.asarray(s["truth"], bool)
    ax[1, 1].contour(truth, levels=[0.5], colors="cyan", linewidths=0.6)
    est, true = np.asarray(s["hand_est"]), np.asarray(s["hand_true"])
    if np.all(np.isfinite(est)):
        ax[1, 1].plot(*est, "y+", ms=10, label="hand (tracked)")
    ax[1, 1].plot(*true, "cx", ms=7, label="hand (truth)")
    ax[1, 1].legend(fontsize=6, loc="lower right")
    iou = result.metrics.get("body_mask_iou")
    err = result.metrics.get("hand_tracking_error_px")
    ax[1, 2].axis("off")
    ax[1, 2].text(0.0, 0.6, f"body mask IoU: {iou:.3f}" if iou is not None else "", fontsize=9)
    ax[1, 2].text(0.0, 0.45, f"hand tracking error: {err:.1f} px" if err is not None else "", fontsize=9)
    ax[1, 2].text(0.0, 0.3, "red: body mask; cyan: segmentation\nrendering (ground truth)", fontsize=8)
    return save_figure(fig, path)


def fig13_feature_profiles(result: RunResult, path: Path) -> Path | None:
    """Fig. 13: feature profiles of the observed actions, robot (left) and human (right)."""
    rob, hum = result.series.get("profiles_robot", {}), result.series.get("profiles_human", {})
    if not rob and not hum:
        return None
    fig, ax = new_figure(3, 2, size=(8.0, 7.0))
    for j, (who, prof) in enumerate((("robot", rob), ("human", hum))):
        for i, a in enumerate(ACTIONS):
            axx = ax[i, j]
            p = prof.get(a)
            if p is not None:
                t = np.asarray(p["t"])
                axx.plot(t, p["d_e"], "r-", label="$d_e$ target-effector")
                axx.plot(t, p["d_n"], "g-", label="$d_n$ target-near")
                axx.plot(t, p["d_f"], "b-", label="$d_f$ target-far")
                axx.axhline(0.5, color="r", ls=":", lw=0.7)
                axx.axhline(0.85, color="k", ls=":", lw=0.7)
            axx.set_ylim(0, 2)
            axx.set_title(f"{a} ({who})", fontsize=9)
            if i == 2:
                axx.set_xlabel("time since the action started [s]")
            if j == 0:
                axx.set_ylabel("normalised distance")
    ax[0, 0].legend(fontsize=6)
    return save_figure(fig, path)


def fig14_touch_profiles(result: RunResult, path: Path) -> Path | None:
    """Fig. 14: touch on the two fingers during the robot's own actions, beside d_e."""
    tp = result.series.get("touch_robot", {})
    if not tp:
        return None
    fig, ax = new_figure(3, 1, size=(7.0, 6.0))
    for i, a in enumerate(ACTIONS):
        axx = ax[i, 0]
        d = tp.get(a)
        if d is None:
            continue
        t = np.asarray(d["t"])
        touch = np.asarray(d["touch"]).reshape(len(t), -1)
        for k in range(touch.shape[1]):
            axx.plot(t, touch[:, k], label=f"$T_{k + 1}$ finger {k + 1}")
        axx.set_ylabel("touch [N]")
        tw = axx.twinx()
        tw.plot(np.asarray(d["de_t"]), d["d_e"], "r--", lw=0.8, label="$d_e$")
        tw.set_ylim(0, 2)
        tw.set_ylabel("$d_e$", color="r")
        axx.set_title(a, fontsize=9)
    ax[0, 0].legend(fontsize=6, loc="upper right")
    ax[2, 0].set_xlabel("time [s]")
    return save_figure(fig, path)


def table3_visual_codes(result: RunResult, path: Path) -> Path:
    """Table III: vision codes, ours (robot, human) beside the paper's."""
    ours = result.metrics.get("visual_codes") or {}
    human = result.metrics.get("visual_codes_human") or {}
    paper = (result.paper or {}).get("visual_codes") or {}
    rows = []
    for a in ACTIONS:
        for ph in ("initial", "final"):

            def fmt(d: dict, a: str = a, ph: str = ph) -> str:
                v = (d.get(a) or {}).get(ph)
                return " ".join(str(int(x)) for x in v) if v is not None else "-"

            rows.append([f"{a} ({ph})", fmt(paper), fmt(ours), fmt(human)])
    fig, ax = new_figure(1, 1, size=(7.5, 3.0))
    ax = ax[0, 0]
    ax.axis("off")
    tab = ax.table(
        cellText=rows,
        colLabels=["action (phase)", "paper (Table III)", "ours: robot", "ours: human"],
        loc="center",
        cellLoc="center",
    )
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    ax.set_title("vision code: target-effector, target-near, target-far", fontsize=9)
    return save_figure(fig, path)


def table4_success(result: RunResult, path: Path) -> Path:
    """Table IV: mirroring success by action, ours and the paper's, with the confusion matrix."""
    m = result.metrics
    by = m.get("mirroring_success_by_action") or {}
    paper = (result.paper or {}).get("mirroring_success_by_action") or {}
    fig, ax = new_figure(1, 2, size=(9.0, 3.5))
    x = np.arange(len(ACTIONS))
    ax[0, 0].bar(x - 0.2, [paper.get(a, np.nan) or 0 for a in ACTIONS], 0.4, label="paper (5 trials each)")
    ax[0, 0].bar(x + 0.2, [by.get(a) if by.get(a) is not None else 0 for a in ACTIONS], 0.4, label="ours")
    ax[0, 0].set_xticks(x, ACTIONS)
    ax[0, 0].set_ylim(0, 1.05)
    ax[0, 0].set_ylabel("mirroring success rate")
    overall = m.get("mirroring_success_rate")
    ax[0, 0].set_title(
        f"overall: ours {overall:.2f}, paper 0.67 (10/15)" if overall is not None else "", fontsize=9
    )
    ax[0, 0].legend(fontsize=7)
    conf = m.get("recognition_confusion") or {}
    mat = np.asarray(conf.get("matrix", []), float)
    if mat.size:
        ax[0, 1].imshow(mat, cmap="Blues")
        for (i, j), v in np.ndenumerate(mat):
            ax[0, 1].text(j, i, f"{int(v)}", ha="center", va="center", fontsize=8)
        ax[0, 1].set_xticks(range(len(conf["labels"])), conf["labels"])
        ax[0, 1].set_yticks(range(len(conf["rows"])), conf["rows"])
        ax[0, 1].set_xlabel("recalled")
        ax[0, 1].set_ylabel("demonstrated")
        ax[0, 1].set_title("recognition of human demonstrations", fontsize=9)
    return save_figure(fig, path)


def how_far(result: RunResult, path: Path) -> Path | None:
    """Success against demonstrator speed, side and appearance."""
    r = result.series.get("robustness", {})
    if not r or "rate" not in r or len(np.atleast_1d(r["rate"])) == 0:
        return None
    kinds = [str(k) for k in np.atleast_1d(r["kind"])]
    names = [str(n) for n in np.atleast_1d(r["name"])]
    rates = np.atleast_1d(np.asarray(r["rate"], float))
    base = result.metrics.get("mirroring_success_rate")
    fig, ax = new_figure(1, 1, size=(8.0, 3.5))
    ax = ax[0, 0]
    colours = {"speed": "tab:blue", "side": "tab:orange", "appearance": "tab:green"}
    ax.bar(range(len(rates)), rates, color=[colours.get(k, "grey") for k in kinds])
    by = result.metrics.get("mirroring_success_by_condition") or {}
    cis = [by.get(f"{k} {n}", {}).get("ci") for k, n in zip(kinds, names, strict=True)]
    if all(c is not None for c in cis) and cis:  # Wilson 95 % intervals
        lo = np.array([r - c[0] for r, c in zip(rates, cis, strict=True)])
        hi = np.array([c[1] - r for r, c in zip(rates, cis, strict=True)])
        ax.errorbar(range(len(rates)), rates, yerr=[lo, hi], fmt="none", ecolor="k", lw=0.8, capsize=2)
    ax.set_xticks(range(len(rates)), [f"{k}\n{n}" for k, n in zip(kinds, names, strict=True)], fontsize=7)
    if base is not None:
        ax.axhline(base, color="k", ls="--", lw=0.8, label=f"default demonstrator ({base:.2f})")
        ax.legend(fontsize=7)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("mirroring success rate")
    ax.set_title("how far: demonstrators unlike the default", fontsize=9)
    return save_figure(fig, path)


def babbling(result: RunResult, path: Path) -> Path | None:
    """Mirroring success through a babbled vocabulary against the number of babbled actions."""
    by = result.metrics.get("babbling_success_by_actions") or {}
    if not by:
        return None
    sizes = sorted(by, key=int)
    k = np.array([int(s) for s in sizes])
    rates = np.array([by[s]["rate"] if by[s]["rate"] is not None else np.nan for s in sizes], float)
    cis = [by[s]["ci"] or [np.nan, np.nan] for s in sizes]
    fig, ax = new_figure(1, 1, size=(5.0, 3.5))
    ax = ax[0, 0]
    lo = rates - np.array([c[0] for c in cis], float)
    hi = np.array([c[1] for c in cis], float) - rates
    ax.errorbar(k, rates, yerr=[lo, hi], marker="o", capsize=3, label="babbled vocabulary (Wilson 95 %)")
    base = result.metrics.get("mirroring_success_rate")
    if base is not None:
        ax.axhline(base, color="k", ls="--", lw=0.8, label=f"Table II's codes ({base:.2f})")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("babbled actions")
    ax.set_ylabel("mirroring success rate")
    ax.set_title("action babbling without labels", fontsize=9)
    ax.legend(fontsize=7)
    return save_figure(fig, path)


def draw_all(result: RunResult, folder: Path) -> list[Path]:
    """Every figure of the experiment into ``folder``; returns the written paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = [
        fig9_body_perception(result, folder / "fig9_body_perception.png"),
        fig13_feature_profiles(result, folder / "fig13_feature_profiles.png"),
        fig14_touch_profiles(result, folder / "fig14_touch_profiles.png"),
        table3_visual_codes(result, folder / "table3_visual_codes.png"),
        table4_success(result, folder / "table4_success.png"),
        how_far(result, folder / "how_far.png"),
        babbling(result, folder / "babbling.png"),
    ]
    return [p for p in out if p is not None]
