"""Nothing a user ran is lost, and every result says where it came from (run folders, provenance)."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bodyschema import results as results_mod
from bodyschema.cli import main
from bodyschema.report import build_report
from bodyschema.report.runs import list_runs
from bodyschema.results.store import folder_lock, lock_path
from bodyschema.runs import execute, plan_run

TESTS = Path(__file__).resolve().parents[2]


def _doc(folder: Path) -> dict:
    return json.loads((folder / "metrics.json").read_text())


def _one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("bodyschema: error:"), err
    assert "Traceback" not in err
    return err


def test_a_second_setting_does_not_overwrite_the_first(tmp_path: Path) -> None:
    """The issue's scenario: a default quick run, then one with --set; both runs' files survive."""
    assert main(["run", "synthetic", "--quick", "--out", str(tmp_path)]) == 0
    assert main(["run", "synthetic", "--quick", "--out", str(tmp_path), "--set", "noise.mu=2.5"]) == 0
    first = tmp_path / "synthetic" / "quick" / "seed-0"
    second = tmp_path / "synthetic" / "quick,noise.mu=2.5" / "seed-0"
    for folder in (first, second):
        assert {"metrics.json", "series.h5", "figures"} <= {p.name for p in folder.iterdir()}
    assert _doc(first)["config"]["noise"]["mu"] == 1.0 and _doc(second)["config"]["noise"]["mu"] == 2.5


def test_the_folder_names_only_settings_that_differ_from_the_defaults(tmp_path: Path) -> None:
    """A --set equal to the default lands in the default folder; the order of --set does not matter."""
    default = plan_run("synthetic", 0, [], out=tmp_path).folder
    assert default == tmp_path / "synthetic" / "seed-0"
    assert plan_run("synthetic", 0, ["noise.mu=1.0"], out=tmp_path).folder == default
    ab = plan_run("synthetic", 0, ["steps=7", "noise.mu=2"], out=tmp_path).folder
    ba = plan_run("synthetic", 0, ["noise.mu=2", "steps=7"], out=tmp_path).folder
    assert ab == ba == tmp_path / "synthetic" / "noise.mu=2.0,steps=7" / "seed-0"


def test_rerunning_a_complete_run_skips_it_and_overwrite_reruns(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["run", "synthetic", "--quick", "--out", str(tmp_path)]
    assert main(argv) == 0
    folder = tmp_path / "synthetic" / "quick" / "seed-0"
    before = (folder / "metrics.json").stat().st_mtime_ns
    capsys.readouterr()
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "already complete" in out and str(folder) in out.replace("\n", "")
    assert (folder / "metrics.json").stat().st_mtime_ns == before
    time.sleep(0.01)
    assert main([*argv, "--overwrite"]) == 0
    assert (folder / "metrics.json").stat().st_mtime_ns != before
    assert [p.name for p in folder.parent.iterdir()] == ["seed-0"]  # replaced, nothing beside it


def test_a_run_of_other_code_is_moved_aside_not_deleted(tmp_path: Path) -> None:
    _, folder = execute("synthetic", 0, quick=True, out=tmp_path)
    doc = _doc(folder)
    doc["fingerprint"] = "0123456789abcdef"  # as if made by other code
    (folder / "metrics.json").write_text(json.dumps(doc))
    assert plan_run("synthetic", 0, quick=True, out=tmp_path).state == "stale"
    execute("synthetic", 0, quick=True, out=tmp_path)
    aside = folder.with_name("seed-0.stale-0123456789abcdef")
    assert _doc(aside)["fingerprint"] == "0123456789abcdef" and (aside / "series.h5").is_file()
    assert _doc(folder)["fingerprint"] != "0123456789abcdef"
    assert {r.status for r in list_runs(tmp_path)} == {"complete", "stale"}
    runs = [r for r in build_report(tmp_path)[0].read_text().splitlines() if r.startswith("- `")]
    assert len(runs) == 1  # the report takes the current run only


def test_provenance_is_present_and_stable_for_the_same_tree(tmp_path: Path) -> None:
    a, _ = execute("synthetic", 0, out=tmp_path / "a")
    b, _ = execute("synthetic", 0, out=tmp_path / "b")
    pa, pb = a.provenance, b.provenance
    for key in ("source", "versions", "platform", "cpu_count", "command", "started"):
        assert key in pa
    assert pa["source"] == pb["source"] and pa["versions"] == pb["versions"]
    assert len(pa["source"]["sha256"]) == 64 and pa["versions"]["mujoco"]
    assert a.fingerprint == b.fingerprint and len(a.fingerprint) == 16
    assert a.metrics == b.metrics
    c, _ = execute("synthetic", 0, ["noise.mu=3"], out=tmp_path / "c")
    assert c.fingerprint != a.fingerprint  # another config, another fingerprint
    saved = results_mod.load_run(tmp_path / "a" / "synthetic" / "seed-0")
    assert saved.provenance["source"] == pa["source"] and saved.fingerprint == a.fingerprint


def test_full_disk_while_writing_the_series_is_one_line_and_leaves_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", "synthetic", "--quick", "--out", str(tmp_path)]) == 0  # an earlier run
    kept = tmp_path / "synthetic" / "quick" / "seed-0"
    kept_bytes = (kept / "metrics.json").read_bytes()

    def full(*args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(results_mod, "_write_group", full)
    capsys.readouterr()
    assert main(["run", "synthetic", "--quick", "--out", str(tmp_path), "--set", "steps=9"]) == 2
    assert "the disk is full" in _one_line_error(capsys)
    new = tmp_path / "synthetic" / "quick,steps=9"
    assert not any(new.rglob("*")) if new.exists() else True  # no run, no staging folder, no temp file
    assert (kept / "metrics.json").read_bytes() == kept_bytes


def test_a_file_where_the_folder_should_be_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "out"
    blocker.write_text("not a folder")
    assert main(["run", "synthetic", "--quick", "--out", str(blocker)]) == 2
    assert "a file stands where a folder should be" in _one_line_error(capsys)
    assert blocker.read_text() == "not a folder"


def test_no_permission_is_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def denied(self: Path, *args: object, **kwargs: object) -> None:
        raise PermissionError(errno.EACCES, "Permission denied", str(self))

    monkeypatch.setattr(Path, "mkdir", denied)
    assert main(["run", "synthetic", "--quick", "--out", str(tmp_path / "x")]) == 2
    assert "permission denied" in _one_line_error(capsys)


def test_a_second_writer_of_the_same_run_refuses(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A live process holding the run's lock makes a second writer refuse with one line."""
    folder = plan_run("synthetic", 0, quick=True, out=tmp_path).folder
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, time\nfrom bodyschema.results.store import folder_lock\n"
         f"with folder_lock({str(folder)!r}):\n    print('locked', flush=True)\n    time.sleep(30)\n"],
        stdout=subprocess.PIPE, text=True,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "locked"
        assert main(["run", "synthetic", "--quick", "--out", str(tmp_path)]) == 2
        err = _one_line_error(capsys)
        assert f"process {holder.pid}" in err and "writing this run" in err
        assert not folder.exists()
    finally:
        holder.kill()
        holder.wait()
    # the holder died: its lock is released, the run goes ahead
    assert main(["run", "synthetic", "--quick", "--out", str(tmp_path)]) == 0
    assert (folder / "metrics.json").is_file() and not lock_path(folder).exists()


def test_a_lock_file_left_by_a_dead_process_is_taken_over(tmp_path: Path) -> None:
    folder = plan_run("synthetic", 0, out=tmp_path).folder
    lock_path(folder).parent.mkdir(parents=True)
    lock_path(folder).write_text("process 999999")  # left behind, held by nobody
    with folder_lock(folder):
        assert lock_path(folder).read_text() == f"process {os.getpid()}"
    _, done = execute("synthetic", 0, out=tmp_path)
    assert done == folder and (folder / "metrics.json").is_file()


def test_runs_lists_each_run_with_its_state(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    execute("synthetic", 0, quick=True, out=tmp_path)
    execute("synthetic", 1, ["noise.mu=2"], quick=True, out=tmp_path)
    partial = tmp_path / "synthetic" / "quick" / ".seed-5.partial"
    partial.mkdir()
    assert main(["sweep", "synthetic", "--vary", "fail=true", "--seeds", "3:4", "--quick",
                 "--workers", "1", "--out", str(tmp_path)]) == 1
    rows = {(r.settings, r.seed): r for r in list_runs(tmp_path)}
    assert rows[("quick", 0)].status == "complete" and rows[("quick", 0)].fingerprint
    assert rows[("quick,noise.mu=2.0", 1)].status == "complete"
    assert rows[("quick", 5)].status == "partial"
    assert rows[("quick,fail=true", 3)].status == "failed"
    assert "synthetic failure" in rows[("quick,fail=true", 3)].error
    capsys.readouterr()
    assert main(["runs", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "complete" in out and "partial" in out and "failed" in out


def test_report_says_when_runs_of_different_fingerprints_are_side_by_side(tmp_path: Path) -> None:
    _, f0 = execute("synthetic", 0, out=tmp_path)
    _, f1 = execute("synthetic", 1, out=tmp_path)
    assert "different fingerprints" not in build_report(tmp_path)[0].read_text()
    doc = _doc(f1)
    doc["fingerprint"] = "feedfacefeedface"
    (f1 / "metrics.json").write_text(json.dumps(doc))
    md = build_report(tmp_path)[0].read_text()
    assert "2 different fingerprints" in md and "feedfacefeedface (seed 1)" in md
