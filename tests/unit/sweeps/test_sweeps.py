"""Tests of sweeps: grid, validation, resume, failure isolation, statistics, backends, kill and rerun."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

import sweep_slow
from bodyschema.cli import main
from bodyschema.errors import ConfigError, InputError, UnknownNameError
from bodyschema.experiments import registry
from bodyschema.report import build_report
from bodyschema.results.naming import cell_label
from bodyschema.results.sweep import Cell
from bodyschema.sweeps import (
    Preset,
    all_presets,
    get_preset,
    mean_ci,
    parse_seeds,
    pending_cells,
    plan_sweep,
    run_sweep,
)

TESTS = Path(__file__).resolve().parents[2]  # tests/ (where sweep_slow.py lives)
sweep_slow.install()


def _csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _leftovers(root: Path) -> list[Path]:
    """Hidden staging folders and temporary files below ``root``."""
    return [p for p in root.rglob("*") if p.name.endswith(".partial") or p.name.endswith(".tmp")]


# ---------------------------------------------------------------- grid
def test_grid_is_the_product_of_values_times_seeds(tmp_path: Path) -> None:
    """Two varied keys x seeds give every combination once, last key fastest, seeds innermost."""
    plan = plan_sweep("synthetic", ["noise.mu=0,1", "steps=5,6,7"], "0:3", quick=True, out=tmp_path)
    assert len(plan.cells) == 2 * 3 * 3
    assert len(set(plan.cells)) == len(plan.cells)
    first = plan.cells[:4]
    assert [c.seed for c in first] == [0, 1, 2, 0]
    assert first[0].params == (("noise.mu", 0.0), ("steps", 5))
    assert first[3].params == (("noise.mu", 0.0), ("steps", 6))
    assert isinstance(first[0].params[0][1], float)  # stored as the config holds it
    # Folders name the settings that differ from the base (here the quick preset, steps=5), by key:
    # as a single run of the same settings names its folder.
    assert plan.cells[0].folder(tmp_path) == tmp_path / "synthetic" / "quick,noise.mu=0.0" / "seed-0"
    assert plan.cells[3].folder(tmp_path) == tmp_path / "synthetic" / "quick,noise.mu=0.0,steps=6" / "seed-0"
    assert plan.overrides(plan.cells[0]) == ["noise.mu=0.0", "steps=5"]
    seeds_only = plan_sweep("synthetic", [], 3, out=tmp_path)
    assert [c.folder(tmp_path) for c in seeds_only.cells] == [
        tmp_path / "synthetic" / f"seed-{s}" for s in range(3)
    ]


def test_folder_names_are_one_safe_component() -> None:
    """A value with '/', spaces or commas is percent-encoded into a single path component."""
    label = cell_label([("a.b", "x/y z"), ("c", 0.5), ("d", True)])
    assert label == "a.b=x%2Fy%20z,c=0.5,d=true"
    assert "/" not in label and Cell("e", (("a", "1,2"),), 0).label == "a=1%2C2"


@pytest.mark.parametrize(
    "text, seeds", [("0:4", (0, 1, 2, 3)), ("3", (0, 1, 2)), ("2,5,9", (2, 5, 9)), ("4:6", (4, 5))]
)
def test_parse_seeds(text: str, seeds: tuple[int, ...]) -> None:
    """--seeds takes A:B (half-open), a count, or a list."""
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["5:5", "a:b", "-1:2", "1,1"])
def test_bad_seeds_are_input_errors(text: str) -> None:
    """An empty, malformed, negative or repeated seed list is refused with one line."""
    with pytest.raises(InputError):
        parse_seeds(text)


def test_vary_is_validated_before_anything_runs(tmp_path: Path) -> None:
    """Unknown keys (with did-you-mean), bad values and repeated values are refused up front."""
    with pytest.raises(ConfigError, match="did you mean 'noise.noise_std'"):
        plan_sweep("synthetic", ["noise.noise_sd=1,2"], out=tmp_path)
    with pytest.raises(ConfigError, match="noise.noise_std"):
        plan_sweep("synthetic", ["noise.noise_std=0.1,-1"], out=tmp_path)
    with pytest.raises(InputError, match="repeated"):
        plan_sweep("synthetic", ["noise.mu=1,1.0"], out=tmp_path)
    with pytest.raises(InputError, match="both --set and --vary"):
        plan_sweep("synthetic", ["steps=1,2"], sets=["steps=3"], out=tmp_path)
    assert not any(tmp_path.iterdir())


def test_cli_unknown_key_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`sweep` with an unknown --vary key exits 2 with one line naming the closest key, writing nothing."""
    out = tmp_path / "sw"
    code = main(["sweep", "synthetic", "--vary", "noise.noise_sd=1,2", "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "noise.noise_sd" in err and "did you mean 'noise.noise_std'" in err
    assert not out.exists()


def test_ray_missing_says_how_to_install(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without Ray importable, --backend ray exits 2 with one line naming the pip extra."""
    monkeypatch.setitem(sys.modules, "ray", None)
    code = main(["sweep", "synthetic", "--seeds", "1", "--backend", "ray", "--out", str(tmp_path / "s")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "pip install 'bodyschema[ray]'" in err


# ---------------------------------------------------------------- statistics
def test_mean_ci_matches_student_t_and_covers_at_95_percent() -> None:
    """The half-width is t_{0.975,n-1} sd/sqrt(n); over 4000 samples of n=8 it covers the mean ~95%."""
    rng = np.random.default_rng(12345)
    x = rng.normal(2.0, 0.7, size=8)
    st = mean_ci(x.tolist())
    assert st is not None and st.n == 8
    assert st.mean == pytest.approx(x.mean(), abs=1e-12)
    assert st.sd == pytest.approx(x.std(ddof=1), abs=1e-12)
    assert st.half_width == pytest.approx(stats.t.ppf(0.975, 7) * x.std(ddof=1) / math.sqrt(8), rel=1e-12)
    covered = 0
    for sample in rng.normal(2.0, 0.7, size=(4000, 8)):
        s = mean_ci(sample.tolist())
        covered += s.low <= 2.0 <= s.high
    assert 0.935 <= covered / 4000 <= 0.965
    one = mean_ci([3.0])
    assert one is not None and one.n == 1 and math.isnan(one.half_width)
    assert mean_ci([]) is None


@pytest.fixture(scope="module")
def ci_sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """20 seeds of the synthetic experiment (value = 1 + sd N(0,1)) at two noise levels sd."""
    out = tmp_path_factory.mktemp("ci")
    plan = plan_sweep("synthetic", ["noise.noise_std=0.5,0.25"], "0:20", quick=True, out=out)
    outcome = run_sweep(plan, workers=2, progress=False)
    assert not outcome.failures and len(outcome.ran) == 40
    return out


def test_aggregate_ci_is_right_on_known_variance(ci_sweep: Path) -> None:
    """aggregate.csv's mean/sd/CI equal an independent computation from summary.csv and cover mu=1."""
    summary = _csv(ci_sweep / "summary.csv")
    agg = {(r["noise.noise_std"], r["metric"]): r for r in _csv(ci_sweep / "aggregate.csv")}
    for sd_true in ("0.5", "0.25"):
        values = np.array([float(r["metrics.value"]) for r in summary if r["noise.noise_std"] == sd_true])
        assert len(values) == 20
        row = agg[(sd_true, "value")]
        n, mean, sd = int(row["n"]), float(row["mean"]), float(row["sd"])
        half = stats.t.ppf(0.975, n - 1) * values.std(ddof=1) / math.sqrt(n)
        assert n == 20
        assert mean == pytest.approx(values.mean(), rel=1e-12)
        assert sd == pytest.approx(values.std(ddof=1), rel=1e-12)
        assert float(row["ci_half_width"]) == pytest.approx(half, rel=1e-12)
        assert float(row["ci_low"]) == pytest.approx(mean - half, rel=1e-12)
        assert float(row["ci_low"]) <= 1.0 <= float(row["ci_high"])
        # the sample sd is near the known one (chi-square 99.9% band for n=20)
        lo, hi = (stats.chi2.ppf(q, n - 1) / (n - 1) for q in (0.0005, 0.9995))
        assert math.sqrt(lo) * float(sd_true) <= sd <= math.sqrt(hi) * float(sd_true)
    assert (ci_sweep / "figures" / "synthetic-noise.noise_std.png").stat().st_size > 1000


def test_report_on_sweep_shows_ci_beside_paper(ci_sweep: Path) -> None:
    """`bodyschema report` on a sweep folder shows mean [95% CI] per value beside the paper's value."""
    assert main(["report", str(ci_sweep)]) == 0
    md = (ci_sweep / "report.md").read_text()
    html = (ci_sweep / "report.html").read_text()
    assert "### noise.noise_std = 0.5" in md and "### noise.noise_std = 0.25" in md
    agg = {(r["noise.noise_std"], r["metric"]): r for r in _csv(ci_sweep / "aggregate.csv")}
    row = agg[("0.5", "value")]
    from bodyschema.report.format import fmt

    lo, hi = fmt(float(row["ci_low"])), fmt(float(row["ci_high"]))
    expected = f"{fmt(float(row['mean']))} [{lo}, {hi}] 95% CI, n=20"
    line = next(ln for ln in md.splitlines() if ln.startswith("| the value | ") and expected in ln)
    assert "| 1 |" in line  # the paper's value beside ours
    # the overview: one row per value, the paper's value in the column header
    assert "| noise.noise_std | seeds | the value (paper: 1) |" in md
    assert f"| 0.5 | 20/20 | {fmt(float(row['mean']))} [{lo}, {hi}] |" in md
    assert "figures/synthetic-noise.noise_std.png" in md and "data:image/png;base64," in html


def test_two_sweeps_of_one_experiment_share_a_folder(tmp_path: Path) -> None:
    """Sweeps over different keys of one experiment keep their own manifests, rows and report sections."""
    for vary in ("noise.mu=0,1", "steps=5,6"):
        run_sweep(plan_sweep("synthetic", [vary], "0:1", quick=True, out=tmp_path), workers=1, progress=False)
    assert {p.name for p in (tmp_path / "synthetic").glob("sweep*.json")} == {
        "sweep-noise.mu.json", "sweep-steps.json"
    }
    cells = {r["cell"] for r in _csv(tmp_path / "summary.csv")}
    assert cells == {"noise.mu=0.0", "noise.mu=1.0", "steps=5", "steps=6"}
    md = build_report(tmp_path)[0].read_text()
    assert "### noise.mu = 1.0" in md and "### steps = 6" in md
    assert md.count("## synthetic") == 2


# ---------------------------------------------------------------- resume and failures
def test_resume_recomputes_only_missing_or_partial_cells(tmp_path: Path) -> None:
    """A rerun skips complete cells (untouched), redoes a deleted one and a half-written one."""
    plan = plan_sweep("synthetic", ["noise.mu=0,1"], "0:3", quick=True, out=tmp_path)
    first = run_sweep(plan, workers=2, progress=False)
    assert len(first.ran) == 6 and not first.skipped
    before = {c: c.folder(tmp_path).joinpath("metrics.json").stat().st_mtime_ns for c in plan.cells}
    deleted, partial = plan.cells[1], plan.cells[4]
    import shutil

    shutil.rmtree(deleted.folder(tmp_path))
    (partial.folder(tmp_path) / "metrics.json").unlink()  # as if killed before metrics.json
    stage = partial.folder(tmp_path).parent / f".{partial.folder(tmp_path).name}.partial"
    stage.mkdir()
    (stage / "series.h5").write_bytes(b"half")
    summary_before = (tmp_path / "summary.csv").read_bytes()
    second = run_sweep(plan, workers=2, progress=False)
    assert set(second.ran) == {deleted, partial}
    assert set(second.skipped) == set(plan.cells) - {deleted, partial}
    for c in second.skipped:
        assert c.folder(tmp_path).joinpath("metrics.json").stat().st_mtime_ns == before[c]
    assert (tmp_path / "summary.csv").read_bytes() == summary_before  # same seeds, same numbers
    assert not _leftovers(tmp_path)
    assert pending_cells(plan) == []


def test_failing_cells_are_isolated_and_listed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Cells with fail=true fail, the others complete, and the failures are listed with their error."""
    code = main(["sweep", "synthetic", "--vary", "fail=false,true", "--seeds", "0:2", "--quick",
                 "--workers", "2", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 1
    rows = _csv(tmp_path / "summary.csv")
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "failed"]
    assert all("RuntimeError: synthetic failure requested by config" in r["error"] for r in rows[2:])
    assert "2 cell(s) failed" in out and out.count("RuntimeError: synthetic failure") == 2
    ok = tmp_path / "synthetic" / "quick"  # fail=false is the default: the quick run's own folder
    assert all((ok / f"seed-{s}" / "metrics.json").is_file() for s in (0, 1))
    assert not (tmp_path / "synthetic" / "quick,fail=true").exists() or not any(
        (tmp_path / "synthetic" / "quick,fail=true").rglob("metrics.json")
    )
    manifest = json.loads((tmp_path / "synthetic" / "sweep-fail.json").read_text())
    assert len(manifest["failures"]) == 2 and "Traceback" in manifest["failures"][0]["traceback"]
    assert not _leftovers(tmp_path)


def test_cells_are_ordinary_runs(tmp_path: Path) -> None:
    """A cell folder holds what `run` writes, and its metrics equal a plain run with the same --set."""
    from bodyschema.runs import execute

    plan = plan_sweep("synthetic", ["noise.mu=2.5"], "4", quick=True, out=tmp_path / "sw")
    run_sweep(plan, workers=1, progress=False)
    cell = plan.cells[3]
    folder = cell.folder(tmp_path / "sw")
    assert {p.name for p in folder.iterdir()} == {"metrics.json", "series.h5", "figures"}
    assert (folder / "figures" / "series.png").is_file()
    _, plain = execute("synthetic", 3, ["noise.mu=2.5"], quick=True, out=tmp_path / "run")
    a = json.loads((folder / "metrics.json").read_text())
    b = json.loads((plain / "metrics.json").read_text())
    assert a["metrics"] == b["metrics"] and a["config"] == b["config"] and a["command"] == b["command"]


def test_reproduce_with_seeds_reports_cis(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`reproduce --seeds 3` runs each experiment over seeds 0..2 and reports means with 95% CIs."""
    monkeypatch.setattr(registry, "names", lambda: ["synthetic"])
    assert main(["reproduce", "--seeds", "3", "--quick", "--workers", "2", "--out", str(tmp_path)]) == 0
    assert all((tmp_path / "synthetic" / "quick" / f"seed-{s}" / "metrics.json").is_file() for s in range(3))
    md = (tmp_path / "report.md").read_text()
    assert "95% CI, n=3" in md and "Sweep: seeds only" in md


# ---------------------------------------------------------------- backends
def test_local_and_ray_give_identical_summary(tmp_path: Path) -> None:
    """A 2-parameter x 3-seed sweep gives byte-identical summary.csv and aggregate.csv on both backends."""
    pytest.importorskip("ray")
    vary = ["noise.mu=0,1", "noise.noise_std=0.1,0.3"]
    local = plan_sweep("synthetic", vary, "0:3", quick=True, out=tmp_path / "local")
    ray = plan_sweep("synthetic", vary, "0:3", quick=True, out=tmp_path / "ray")
    a = run_sweep(local, backend="local", workers=2, progress=False)
    b = run_sweep(ray, backend="ray", workers=2, progress=False)
    assert len(a.ran) == len(b.ran) == 12 and not a.failures and not b.failures
    for table in ("summary.csv", "aggregate.csv"):
        assert (tmp_path / "local" / table).read_bytes() == (tmp_path / "ray" / table).read_bytes()
    assert len(_csv(tmp_path / "ray" / "summary.csv")) == 12


@pytest.mark.slow
def test_real_experiment_same_on_local_and_ray(tmp_path: Path) -> None:
    """A quick paper experiment swept on local and on Ray gives the same summary, bit for bit."""
    pytest.importorskip("ray")
    real = [n for n in ("tool-use", "cutaneo-motor", "action-mirroring") if n in registry.names()]
    if not real:
        pytest.skip("no paper experiment is registered yet")
    name = real[0]
    tables = {}
    for backend in ("local", "ray"):
        plan = plan_sweep(name, [], "0:1", quick=True, out=tmp_path / backend)
        outcome = run_sweep(plan, backend=backend, workers=1, progress=False)
        assert len(outcome.ran) + len(outcome.failures) == 1
        tables[backend] = (tmp_path / backend / "summary.csv").read_bytes()
        metrics = tmp_path / backend / name / "seed-0" / "metrics.json"
        if metrics.is_file():
            assert {"metrics.json", "series.h5", "figures"} <= {p.name for p in metrics.parent.iterdir()}
    assert tables["local"] == tables["ray"]


def test_killed_worker_cell_is_redone(tmp_path: Path) -> None:
    """SIGKILL a pool worker mid-cell: the pool is restarted, the cell redone, the sweep completes."""
    import multiprocessing
    import threading

    out = tmp_path / "sw"
    killed: list[int] = []

    def kill_one_worker() -> None:
        deadline = time.monotonic() + 30
        while not list(out.rglob("metrics.json")) and time.monotonic() < deadline:
            time.sleep(0.02)
        workers = multiprocessing.active_children()
        if workers:
            killed.append(workers[0].pid)
            os.kill(workers[0].pid, signal.SIGKILL)

    plan = plan_sweep(sweep_slow.NAME, ["scale=1,2"], "0:3", sets=["sleep_s=0.5"], out=out)
    killer = threading.Thread(target=kill_one_worker, daemon=True)
    killer.start()
    outcome = run_sweep(plan, workers=2, progress=False)
    killer.join(timeout=5)
    assert killed, "no worker was killed"
    assert len(outcome.ran) == 6 and not outcome.failures
    assert [r["status"] for r in _csv(out / "summary.csv")] == ["ok"] * 6
    assert not _leftovers(out)


# ---------------------------------------------------------------- interrupted drivers
def _start_driver(tmp_path: Path, out: Path, workers: int, sleep_s: float = 0.4) -> subprocess.Popen[str]:
    """Start `bodyschema sweep` of the slow experiment (2 values x 4 seeds) in its own session."""
    argv = ["sweep", sweep_slow.NAME, "--vary", "scale=1,2", "--seeds", "0:4", "--set", f"sleep_s={sleep_s}",
            "--workers", str(workers), "--out", str(out)]
    script = tmp_path / "driver.py"
    script.write_text(
        "import sys\n"
        f"sys.path.insert(0, {str(TESTS)!r})\n"
        "import sweep_slow\nsweep_slow.install()\n"
        "from bodyschema.cli import main\n"
        f"if __name__ == '__main__':\n    sys.exit(main({argv!r}))\n"
    )
    # the driver starts with Ctrl-C's default action, as from a terminal: a test worker may have
    # inherited SIGINT ignored (then a child keeps ignoring it and the test cannot interrupt it)
    return subprocess.Popen([sys.executable, str(script)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _complete_cells(out: Path) -> list[Path]:
    """metrics.json of cells in place (not those still in a hidden staging folder).

    os.walk, not Path.rglob: the driver renames and removes staging folders while we look, and
    rglob raises FileNotFoundError on a folder that vanished under it; os.walk skips it.
    """
    found = []
    for folder, subfolders, files in os.walk(out):
        subfolders[:] = [d for d in subfolders if not d.startswith(".")]
        if "metrics.json" in files:
            found.append(Path(folder) / "metrics.json")
    return found


def _wait_for_cells(proc: subprocess.Popen[str], out: Path, n: int) -> None:
    deadline = time.monotonic() + 40
    while len(_complete_cells(out)) < n:
        assert proc.poll() is None, "the sweep ended before it could be interrupted"
        assert time.monotonic() < deadline, "the sweep made no progress"
        time.sleep(0.05)


def _group_alive(pgid: int) -> bool:
    """Whether a running (not zombie) process of process group ``pgid`` is left (Linux /proc)."""
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:  # the process ended while we looked
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            return True
    return False


def _wait_for_group_to_end(pgid: int, limit_s: float = 15.0) -> None:
    """Wait until no process of the driver's session is left (its workers stopped), at most limit_s."""
    deadline = time.monotonic() + limit_s
    while _group_alive(pgid):
        assert time.monotonic() < deadline, "the driver's workers kept running after it was killed"
        time.sleep(0.05)


def test_ctrl_c_keeps_complete_cells_and_leaves_no_partial_files(tmp_path: Path) -> None:
    """Ctrl-C (SIGINT to the terminal's process group) exits 130, keeps finished cells, no half files."""
    out = tmp_path / "sw"
    # cells of 2 s: margin for the interrupt to land mid-sweep when the suite's load delays this poll
    proc = _start_driver(tmp_path, out, workers=2, sleep_s=2.0)
    try:
        _wait_for_cells(proc, out, 2)
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130 and "interrupted" in err
    assert not _leftovers(out)
    rows = _csv(out / "summary.csv")
    done = {(r["cell"], r["seed"]) for r in rows if r["status"] == "ok"}
    assert 2 <= len(done) < 8
    assert json.loads((out / sweep_slow.NAME / "sweep-scale.json").read_text())["state"] == "interrupted"


def test_killed_driver_then_rerun_completes_without_redoing(tmp_path: Path) -> None:
    """SIGKILL the driver mid-sweep: finished cells stay, workers stop, the rerun only does the rest."""
    out = tmp_path / "sw"
    proc = _start_driver(tmp_path, out, workers=1)
    try:
        _wait_for_cells(proc, out, 2)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    _wait_for_group_to_end(proc.pid)  # the orphaned worker notices its driver is gone and stops
    done = {p.parent: p.stat().st_mtime_ns for p in out.rglob("metrics.json")}
    time.sleep(0.8)
    assert {p.parent: p.stat().st_mtime_ns for p in out.rglob("metrics.json")} == done, "a worker kept going"
    assert 2 <= len(done) < 8
    plan = plan_sweep(sweep_slow.NAME, ["scale=1,2"], "0:4", sets=["sleep_s=0.4"], out=out)
    outcome = run_sweep(plan, workers=2, progress=False)
    assert {c.folder(out) for c in outcome.skipped} == set(done)
    assert len(outcome.ran) == 8 - len(done) and not outcome.failures
    assert {p.parent: p.stat().st_mtime_ns for p in out.rglob("metrics.json") if p.parent in done} == done
    assert [r["status"] for r in _csv(out / "summary.csv")] == ["ok"] * 8
    assert not _leftovers(out)


# ---------------------------------------------------------------- presets
@pytest.mark.parametrize("preset", all_presets(), ids=lambda p: f"{p.experiment}-{p.name}")
def test_paper_presets_validate_against_their_experiment(preset: Preset, tmp_path: Path) -> None:
    """Each paper preset names keys and values its experiment's config accepts."""
    if preset.experiment not in registry.names():
        pytest.skip(f"{preset.experiment} is not registered")
    plan = plan_sweep(preset.experiment, list(preset.vary), "0:2", quick=True, out=tmp_path)
    assert len(plan.cells) == 2 * len(plan.vary[0][1])


def test_unknown_preset_suggests_the_closest() -> None:
    """A misspelt preset name is refused with the closest one and the experiment's list."""
    with pytest.raises(UnknownNameError, match="did you mean 'delay'"):
        get_preset("tool-use", "dealy")
