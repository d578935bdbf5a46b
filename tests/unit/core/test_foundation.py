"""Tests of the foundation: seeding, configs, results I/O, registry, runner, CLI and report."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import numpy as np
import pytest
from pydantic import Field, ValidationError

import bodyschema
from bodyschema.cli import main
from bodyschema.config import Config, apply_overrides, describe, param
from bodyschema.errors import ConfigError, InputError, UnknownNameError
from bodyschema.experiments import registry
from bodyschema.report import build_report
from bodyschema.results import RunResult, atomic_path, load_run, save_run
from bodyschema.rng import RngStreams, stream
from bodyschema.runs import execute

SRC = Path(bodyschema.__file__).parent


# ---------------------------------------------------------------- seeding
def test_streams_are_reproducible_and_independent() -> None:
    """The same (seed, name) gives the same numbers; different names or seeds do not."""
    a = RngStreams(7)["sensor"].normal(size=8)
    b = RngStreams(7)["sensor"].normal(size=8)
    c = RngStreams(7)["body"].normal(size=8)
    d = RngStreams(8)["sensor"].normal(size=8)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c) and not np.allclose(a, d)


def test_adding_a_stream_does_not_shift_others() -> None:
    """Drawing from a new stream leaves an existing stream's sequence unchanged."""
    s1 = RngStreams(3)
    s1["extra"].normal(size=100)
    assert np.array_equal(s1["model"].normal(size=4), stream(3, "model").normal(size=4))


def test_no_global_numpy_rng_in_package() -> None:
    """No module calls the legacy global NumPy RNG (np.random.seed/rand/normal...)."""
    banned = {
        "seed",
        "rand",
        "randn",
        "randint",
        "uniform",
        "normal",
        "choice",
        "shuffle",
        "random",
    }
    for path in SRC.rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and node.attr in banned
                and isinstance(node.value, ast.Attribute)
                and node.value.attr == "random"
                and isinstance(node.value.value, ast.Name)
                and node.value.value.id in {"np", "numpy"}
            ):
                raise AssertionError(f"{path}:{node.lineno} uses np.random.{node.attr}")


# The layer rule (models/perception without the simulator, bodies without models, only _mujoco
# importing mujoco, and every other arrow) is tests/contracts/test_layers.py.


# ---------------------------------------------------------------- config
class _Tool(Config):
    length: float = param(0.12, unit="m", doc="stick length", gt=0)


class _Cfg(Config):
    tool: _Tool = Field(default_factory=_Tool)
    n: int = param(3, doc="count", ge=1, paper=3)


def test_overrides_apply_by_dotted_key_and_validate() -> None:
    """`tool.length=0.2` sets the nested field and keeps the original config unchanged."""
    base = _Cfg()
    new = apply_overrides(base, ["tool.length=0.2", "n=5"])
    assert new.tool.length == 0.2 and new.n == 5 and base.tool.length == 0.12


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("a=[rake]", ["rake"]),
        ("a=[rake, bent]", ["rake", "bent"]),
        ('a=["rake"]', ["rake"]),
        ("a=[]", []),
        ("a=[1, x]", [1, "x"]),
        ("a=[open", "[open"),
        ("a=none", None),
    ],
)
def test_set_values_parse_as_json_or_bare_lists(text: str, value: object) -> None:
    """`--set study.shapes=[rake]` means the list the shell's quoting would have given."""
    from bodyschema.config import parse_assignment

    assert parse_assignment(text) == ("a", value)


def test_an_empty_list_is_refused_unless_the_field_allows_it() -> None:
    """`study.shapes=[]` is the tool-use run without the tool study; an empty list elsewhere is not."""
    from bodyschema.experiments.tool_use.config import ToolUseConfig

    assert apply_overrides(ToolUseConfig(), ["study.shapes=[]"]).study.shapes == ()
    assert apply_overrides(ToolUseConfig(), ["study.shapes=[rake]"]).study.shapes == ("rake",)
    with pytest.raises(ConfigError, match="must not be empty"):
        apply_overrides(ToolUseConfig(), ["protocol.approach_deg=[]"])


@pytest.mark.parametrize(
    ("override", "fragment"),
    [
        ("tool.lenght=1", "did you mean 'tool.length'"),
        ("length=1", "did you mean 'tool.length'"),
        ("tool.length=-1", "tool.length=-1"),
        ("n=abc", "n=abc"),
        ("n", "expected key=value"),
    ],
)
def test_bad_overrides_give_one_line(override: str, fragment: str) -> None:
    """Unknown keys name the closest valid key; bad values name key and value; one line only."""
    with pytest.raises(ConfigError) as err:
        apply_overrides(_Cfg(), [override])
    assert fragment in str(err.value) and "\n" not in str(err.value)


def test_config_is_frozen_and_described() -> None:
    """Configs cannot be mutated in place; describe() lists every leaf with unit and paper value."""
    cfg = _Cfg()
    with pytest.raises(ValidationError):
        cfg.n = 4  # type: ignore[misc]
    rows = {r["key"]: r for r in describe(_Cfg)}
    assert rows["tool.length"]["unit"] == "m" and rows["n"]["paper"] == 3


# ---------------------------------------------------------------- results
def test_results_roundtrip(tmp_path: Path) -> None:
    """save_run then load_run returns the same metrics and nested series."""
    r = RunResult(
        "x",
        1,
        {"a": 1},
        {"m": np.float64(0.5), "flag": np.bool_(True)},
        series={"s": np.arange(5.0), "g": {"t": np.ones((2, 3))}, "names": np.array(["a", "b"])},
        sim_time_s=2.0,
        wall_time_s=1.0,
    )
    save_run(r, tmp_path / "run")
    back = load_run(tmp_path / "run")
    assert back.metrics == {"m": 0.5, "flag": True}
    assert np.array_equal(back.series["g"]["t"], np.ones((2, 3)))
    assert list(back.series["names"]) == ["a", "b"]
    doc = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert set(doc) >= {
        "experiment",
        "seed",
        "package_version",
        "config",
        "metrics",
        "paper",
        "sim_time_s",
        "wall_time_s",
    }


def test_atomic_write_leaves_old_file_on_failure(tmp_path: Path) -> None:
    """An exception while writing leaves the previous file intact and no temporary file."""
    target = tmp_path / "f.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_load_run_rejects_non_run(tmp_path: Path) -> None:
    """A folder without metrics.json, or with broken JSON, is an InputError."""
    with pytest.raises(InputError):
        load_run(tmp_path)
    (tmp_path / "metrics.json").write_text("{not json")
    with pytest.raises(InputError):
        load_run(tmp_path)


# ---------------------------------------------------------------- registry and runner
def test_registry_did_you_mean() -> None:
    """A misspelt experiment name names the closest registered one."""
    with pytest.raises(UnknownNameError, match="did you mean 'synthetic'"):
        registry.get("synthetc")


def test_same_seed_same_metrics(tmp_path: Path) -> None:
    """Two runs with the same seed and config give identical metrics; another seed differs."""
    r1, _ = execute("synthetic", 4, out=tmp_path / "a", figures=False)
    r2, _ = execute("synthetic", 4, out=tmp_path / "b", figures=False)
    r3, _ = execute("synthetic", 5, out=tmp_path / "c", figures=False)
    assert r1.metrics == r2.metrics and r1.metrics != r3.metrics


def test_run_writes_contract_files(tmp_path: Path) -> None:
    """`run` writes metrics.json, series.h5 and figures/*.png; --video writes video.mp4."""
    code = main(
        [
            "run",
            "synthetic",
            "--seed",
            "2",
            "--out",
            str(tmp_path),
            "--quick",
            "--video",
            "--set",
            "noise.mu=3",
        ]
    )
    assert code == 0
    d = tmp_path / "synthetic" / "quick,noise.mu=3.0" / "seed-2"  # the settings name the folder
    doc = json.loads((d / "metrics.json").read_text())
    assert doc["config"]["steps"] == 5 and doc["config"]["noise"]["mu"] == 3
    assert doc["paper"]["value"] == 1.0 and "--quick" in doc["command"]
    assert (d / "series.h5").is_file() and (d / "figures" / "series.png").is_file()
    assert (d / "video.mp4").stat().st_size > 0


@pytest.mark.parametrize(
    "argv",
    [
        ["run", "synthetic", "--set", "noise.sd=1"],
        ["run", "synthetic", "--set", "noise.noise_std=-1"],
        ["run", "nonexistent"],
        ["report", "/definitely/not/here"],
        ["run", "synthetic", "--seed", "-3"],
        ["frobnicate"],
    ],
)
def test_cli_bad_input_exits_2_with_one_line(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bad CLI input: exit code 2, one line on stderr, no traceback, nothing written."""
    try:
        code = main([*argv, "--out", str(tmp_path)] if argv[0] == "run" else argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code  # type: ignore[assignment]
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert not any(tmp_path.iterdir())


def test_report_embeds_figures_and_paper_values(tmp_path: Path) -> None:
    """The report shows ours beside the paper's, the command, and embeds figures in the HTML."""
    for seed in (0, 1, 2):
        execute("synthetic", seed, out=tmp_path)
    md, html = build_report(tmp_path)
    text = md.read_text()
    assert "the value" in text and "bodyschema run synthetic --seed 1" in text
    assert "n=3" in text  # aggregated over three seeds
    assert "data:image/png;base64," in html.read_text()


def test_report_on_empty_folder_is_input_error(tmp_path: Path) -> None:
    """A folder with no finished run is a clear InputError."""
    with pytest.raises(InputError, match="no finished runs"):
        build_report(tmp_path)
