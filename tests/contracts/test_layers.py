"""The layer rule: imports run one way, bottom to top, with no circle.

Every module of the package is read with ``ast`` (imports inside functions included, so an import
moved into a function to dodge a circle is still seen) and each ``bodyschema`` import is checked
against the order of ``shared/DESIGN.md``::

    errors, _version -> rng, _mujoco -> config -> results -> sensors, perception, models
    -> embodiments -> behaviour -> experiments, envs -> plots -> runs -> report -> sweeps -> cli

A module may import its own layer or a lower one. ``models/`` and ``perception/`` take arrays, so they
never import the simulator (``bodyschema._mujoco`` or ``mujoco``), and only ``_mujoco`` imports
``mujoco``; a body (``embodiments/``) imports no perception and no model. The checker itself is
tested on synthetic sources, so it is known to fail when it should.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import bodyschema

SRC = Path(bodyschema.__file__).parent

# rank of each top-level part of the package (its first dotted component below bodyschema)
RANKS: dict[str, int] = {
    "errors": 0,
    "_version": 0,
    "rng": 1,
    "_mujoco": 1,
    "config": 2,
    "results": 3,
    "sensors": 4,
    "perception": 4,
    "models": 4,
    "embodiments": 5,
    "behaviour": 6,
    "experiments": 7,
    "envs": 7,
    "plots": 8,
    "runs": 9,
    "report": 10,
    "sweeps": 11,
    "cli": 12,
    "__main__": 12,
    "": 12,  # the package root (bodyschema/__init__.py): the public API over everything
}
NO_SIMULATOR = {"models", "perception"}
# A body moves when commanded and returns raw readings; it knows nothing of perception or learning.
NOT_FOR_BODIES = {"perception", "models"}


def part_of(module: str) -> str:
    """The layer part of a dotted module name (``bodyschema.models.x`` -> ``models``)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(source: str, module: str, is_package: bool) -> list[tuple[str, int]]:
    """``(imported bodyschema module, line)`` of every import in ``source``, at any depth."""
    out: list[tuple[str, int]] = []
    package = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            ours = [a.name for a in node.names if a.name.split(".")[0] in ("bodyschema", "mujoco")]
            out += [(name, node.lineno) for name in ours]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] not in ("bodyschema", "mujoco"):
                continue
            # `from pkg import x`: x may be a module of pkg (then the edge goes to it) or a name
            # defined in pkg (then to pkg): :func:`resolve` decides against the package's modules.
            out += [(f"{target}.{a.name}", node.lineno) for a in node.names]
    return out


def resolve(target: str, modules: set[str] | dict[str, object]) -> str:
    """The module an import of ``target`` loads: itself, or its package when it names an object."""
    while target not in modules and "." in target:
        target = target.rpartition(".")[0]
    return target


def violations(module: str, imported: list[tuple[str, int]]) -> list[str]:
    """The import rule's complaints about ``module`` importing ``imported``."""
    src_part = part_of(module)
    bad: list[str] = []
    for target, line in imported:
        if target.split(".")[0] == "mujoco":
            if module != "bodyschema._mujoco":
                bad.append(f"{module}:{line} imports mujoco (only bodyschema._mujoco may)")
            continue
        dst_part = part_of(target)
        if dst_part not in RANKS:
            bad.append(f"{module}:{line} imports {target}, which belongs to no layer")
            continue
        if src_part in NO_SIMULATOR and dst_part == "_mujoco":
            bad.append(f"{module}:{line} imports the simulator ({target}); {src_part}/ takes arrays")
        if src_part == "embodiments" and dst_part in NOT_FOR_BODIES:
            bad.append(f"{module}:{line} imports {target}: a body knows nothing of {dst_part}")
        if RANKS[dst_part] > RANKS[src_part]:
            bad.append(f"{module}:{line} imports {target}: {dst_part} is above {src_part or 'the root'}")
    return bad


def package_graph() -> dict[str, list[tuple[str, int]]]:
    graph: dict[str, list[tuple[str, int]]] = {}
    for path in sorted(SRC.rglob("*.py")):
        name = module_name(path)
        graph[name] = imports_of(path.read_text(encoding="utf-8"), name, path.name == "__init__.py")
    return graph


def cycles(graph: dict[str, list[tuple[str, int]]]) -> list[list[str]]:
    """Import circles between modules (an edge to a package counts as one to its ``__init__``)."""
    resolved = {m: {resolve(t, graph) for t, _ in deps} for m, deps in graph.items()}
    edges = {m: sorted(t for t in ts if t in graph and t != m) for m, ts in resolved.items()}
    found: list[list[str]] = []
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in edges[m]:
            if state.get(t) == 1:
                found.append(stack[stack.index(t):] + [t])
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in edges:
        if m not in state:
            visit(m)
    return found


def _is_parent_package(a: str, b: str) -> bool:
    return b.startswith(a + ".") or a.startswith(b + ".")


def test_every_import_runs_down_the_layers() -> None:
    bad = [v for m, deps in package_graph().items() for v in violations(m, deps)]
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def test_no_import_circle() -> None:
    # A package's __init__ importing its own submodules (and they it) is how Python packages are
    # built; a circle between any other modules is a defect.
    circles = [
        c for c in cycles(package_graph())
        if not all(_is_parent_package(a, b) for a, b in zip(c, c[1:], strict=False))
    ]
    assert not circles, "import circles:\n" + "\n".join(" -> ".join(c) for c in circles)


# ---------------------------------------------------------------- the checker can fail
@pytest.mark.parametrize(
    ("module", "source", "fragment"),
    [
        ("bodyschema.models.x", "from bodyschema.embodiments.planar_arm import PlanarArm\n", "above models"),
        ("bodyschema.models.x", "def f():\n    from bodyschema.behaviour import reaching\n", "above models"),
        ("bodyschema.perception.x", "from bodyschema._mujoco import mujoco\n", "the simulator"),
        ("bodyschema.embodiments.x", "import mujoco\n", "only bodyschema._mujoco"),
        ("bodyschema.sweeps.x", "from bodyschema.cli import main\n", "above sweeps"),
        ("bodyschema.report.x", "from bodyschema import sweeps\n", "above report"),
        ("bodyschema.embodiments.x", "from bodyschema.nowhere import y\n", "no layer"),
        ("bodyschema.embodiments.x", "from bodyschema.perception.markers import M\n", "knows nothing"),
        ("bodyschema.plots.x", "from ..experiments import registry\nfrom ..runs import run\n", "above plots"),
    ],
)
def test_checker_flags_a_wrong_way_import(module: str, source: str, fragment: str) -> None:
    found = violations(module, imports_of(source, module, is_package=False))
    assert any(fragment in v for v in found), found


def test_checker_allows_downward_imports() -> None:
    source = "from bodyschema.models import kinematics\nfrom bodyschema.errors import ConfigError\n"
    assert violations("bodyschema.behaviour.x", imports_of(source, "bodyschema.behaviour.x", False)) == []


def test_cycle_finder_finds_a_circle() -> None:
    graph = {"a": [("b", 1)], "b": [("c", 1)], "c": [("a", 1)], "d": [("a", 1)]}
    assert any(set(c) == {"a", "b", "c"} for c in cycles(graph))
    assert cycles({"a": [("b", 1)], "b": []}) == []
    # `from p import thing` inside p.m, where thing is defined in p's __init__ that imports p.m
    source = "from bodyschema.x.p import thing\n"
    graph = {
        "bodyschema.x.p": [("bodyschema.x.p.m", 1)],
        "bodyschema.x.p.m": imports_of(source, "bodyschema.x.p.m", is_package=False),
    }
    assert cycles(graph)
    # `from p import m` where m is a module of p is an edge to the module, not a circle
    graph["bodyschema.x.p.m"] = []
    graph["bodyschema.x.p.n"] = imports_of("from bodyschema.x.p import m\n", "bodyschema.x.p.n", False)
    graph["bodyschema.x.p"] = [("bodyschema.x.p.n", 1)]
    assert cycles(graph) == []
