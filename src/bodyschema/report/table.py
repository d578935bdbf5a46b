"""One table model, rendered to Markdown, HTML and the terminal.

Every table the package shows (the ours-versus-paper table of a run, of seeds, of a sweep's
combinations, a sweep's overview, the list of runs) is a :class:`Table`; its three renderings are
:meth:`Table.markdown`, :meth:`Table.html` and :meth:`Table.rich`. A cell may carry a status
(``"pass"``, ``"FAIL"``) that the HTML and terminal renderings colour.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rich.table import Table as RichTable

from bodyschema.report.format import fmt, status_text

__all__ = ["Cell", "Table", "comparison_table", "ours_text", "figure_html"]

_RICH_STYLE = {"pass": "green", "FAIL": "bold red"}


@dataclass(frozen=True)
class Cell:
    """A table cell: its text and, for a target check, its status (``"pass"``, ``"FAIL"``, ``""``)."""

    text: str
    status: str = ""


def _cell(value: str | Cell) -> Cell:
    return value if isinstance(value, Cell) else Cell(str(value))


@dataclass
class Table:
    """A header and rows of cells, with an optional title.

    Attributes:
        header: Column names.
        rows: One list of cells (or plain strings) per row, as long as ``header``.
        title: Shown above the table in the terminal (Markdown and HTML leave headings to the page).
    """

    header: list[str]
    rows: list[list[str | Cell]] = field(default_factory=list)
    title: str = ""

    def add(self, *cells: str | Cell) -> None:
        """Append a row."""
        self.rows.append(list(cells))

    def markdown(self) -> str:
        """GitHub-flavoured Markdown (``|`` in cells escaped)."""

        def esc(text: str) -> str:
            return text.replace("|", "\\|")

        lines = ["| " + " | ".join(esc(h) for h in self.header) + " |", "|" + "---|" * len(self.header)]
        lines += ["| " + " | ".join(esc(_cell(c).text) for c in row) + " |" for row in self.rows]
        return "\n".join(lines)

    def html(self) -> str:
        """An HTML ``<table>``; status cells get the class of their status."""
        e = html.escape
        out = ["<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in self.header) + "</tr>"]
        for row in self.rows:
            cells = []
            for c in map(_cell, row):
                cls = f" class='{e(c.status)}'" if c.status else ""
                cells.append(f"<td{cls}>{e(c.text)}</td>")
            out.append("<tr>" + "".join(cells) + "</tr>")
        out.append("</table>")
        return "".join(out)

    def rich(self) -> RichTable:
        """A :class:`rich.table.Table` for the terminal (cells are not read as markup)."""
        t = RichTable(title=self.title or None, show_lines=False)
        for h in self.header:
            t.add_column(h)
        for row in self.rows:
            cells = []
            for c in map(_cell, row):
                style = _RICH_STYLE.get(c.status, "")
                cells.append(c.text.replace("[", "\\[") if not style else f"[{style}]{c.text}[/]")
            t.add_row(*cells)
        return t


def ours_text(row: Mapping[str, Any]) -> str:
    """The "ours" cell of a comparison row: value, unit, then its interval or spread if any."""
    text = fmt(row["ours"]) + (f" {row['unit']}" if row.get("unit") and row["ours"] is not None else "")
    if row.get("ci"):
        return f"{text} {row['ci']}"
    return f"{text} ({row['spread']})" if row.get("spread") else text


def comparison_table(
    rows: Sequence[Mapping[str, Any]],
    title: str = "",
    ours: Callable[[Mapping[str, Any]], str] = ours_text,
) -> Table:
    """The ours-versus-paper table from comparison rows (:func:`bodyschema.report.build.comparison_rows`)."""
    t = Table(["quantity", "ours", "paper", "target", ""], title=title)
    for r in rows:
        st = status_text(r["status"])
        t.add(str(r["label"]), ours(r), fmt(r["paper"]), str(r["target"]), Cell(st, st))
    return t


def figure_html(path: str | Path, caption: str) -> str:
    """A ``<figure>`` with the PNG at ``path`` embedded (base64), so the page stands alone."""
    e = html.escape
    path = Path(path)
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (
        f"<figure><img alt='{e(path.stem)}' src='data:image/png;base64,{data}'>"
        f"<figcaption>{e(caption)}</figcaption></figure>"
    )
