"""The house stays readable: no source file over 500 lines, no function over 80.

A function's length runs from its ``def`` (decorators excluded) to its last line, docstring included.
"""

from __future__ import annotations

import ast
from pathlib import Path

import bodyschema

SRC = Path(bodyschema.__file__).parent
MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 80


def long_functions(source: str, limit: int = MAX_FUNCTION_LINES) -> list[tuple[str, int, int]]:
    """``(name, first line, length)`` of every function in ``source`` longer than ``limit`` lines."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            length = (node.end_lineno or node.lineno) - node.lineno + 1
            if length > limit:
                out.append((node.name, node.lineno, length))
    return out


def test_no_source_file_over_500_lines() -> None:
    long = [
        f"{p.relative_to(SRC)}: {n} lines"
        for p in sorted(SRC.rglob("*.py"))
        if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_FILE_LINES
    ]
    assert not long, "files over 500 lines:\n" + "\n".join(long)


def test_no_function_over_80_lines() -> None:
    long = [
        f"{p.relative_to(SRC)}:{line} {name}: {n} lines"
        for p in sorted(SRC.rglob("*.py"))
        for name, line, n in long_functions(p.read_text(encoding="utf-8"))
    ]
    assert not long, "functions over 80 lines:\n" + "\n".join(long)


def test_the_length_check_can_fail() -> None:
    body = "\n".join(f"    x{i} = {i}" for i in range(85))
    assert long_functions(f"def f():\n{body}\n") == [("f", 1, 86)]
    assert long_functions("def g():\n    return 1\n") == []
