"""Formatting helpers shared by the report makers (markdown tables, numbers, prose).

A report's prose lives in its template, ``templates/<report>.md`` beside this module (package
data): blocks, each opened by a line ``<!-- name -->`` and running to the next one, whose
``$name`` and ``${name:spec}`` placeholders :class:`Prose` fills (``format(value, spec)``), so
that a maker keeps the computation and the tables' rows, and the sentences are in one file.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from importlib import resources
from string import Template

__all__ = ["md_table", "md_rows", "fmt", "pct", "code", "Prose", "template_blocks"]


def md_table(header, rows) -> list[str]:
    """Markdown table lines from a header and rows of cells."""
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header), *md_rows(rows)]


def md_rows(rows) -> list[str]:
    """Markdown table rows of cells (under a header written elsewhere: a template's)."""
    return ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]


def fmt(x: float, nd: int = 4) -> str:
    """A number for a table: 1 decimal from 100 up, ``nd`` decimals down to 1e-3, else sci."""
    if abs(x) >= 100:
        return f"{x:.1f}"
    return f"{x:.{nd}f}" if abs(x) >= 1e-3 else f"{x:.3e}"


def pct(a, b):
    """Relative difference ``a/b - 1`` in percent."""
    return 100.0 * (a / b - 1.0)


def code(expression: str) -> str:
    """A network expression as inline code that survives a markdown table."""
    return "`" + expression.replace("|", "\\|") + "`"


class _Prose(Template):
    """``$name``, or ``${name:spec}``: the value as ``format(value, spec)``."""

    braceidpattern = r"[_a-z][_a-z0-9]*(?::[^{}]*)?"


class _Formatted(dict):
    def __getitem__(self, key: str) -> str:
        name, _, spec = key.partition(":")
        return format(super().__getitem__(name), spec)


@functools.cache
def template_blocks(report: str) -> dict[str, str]:
    """The blocks of ``templates/<report>.md``: name -> text (each line ending in a newline;
    what comes before the first block is the file's own note)."""
    path = resources.files(__package__) / "templates" / f"{report}.md"
    parts = re.split(r"^<!-- (\w+) -->\n", path.read_text(encoding="utf-8"), flags=re.M)
    return dict(zip(parts[1::2], parts[2::2]))


@dataclass(frozen=True)
class Prose:
    """The template ``templates/<report>.md`` of a report maker (see the module's note)."""

    report: str

    def text(self, block: str, **values) -> str:
        """Block ``block`` with its placeholders filled from ``values`` (without its last
        newline); every placeholder must be given, and every value used."""
        text = _Prose(template_blocks(self.report)[block])
        names = {key.partition(":")[0] for key in text.get_identifiers()}
        if names != set(values):
            raise LookupError(f"{self.report}.md, block {block}: placeholders "
                             f"{sorted(names)}, values {sorted(values)}")
        return text.substitute(_Formatted(values))[:-1]

    def lines(self, block: str, **values) -> list[str]:
        """The lines of :meth:`text` (for a report maker's list of markdown lines)."""
        return self.text(block, **values).split("\n")

    def table(self, block: str, rows, **values) -> list[str]:
        """The lines of :meth:`text`, which end in a table's header, and the table's
        ``rows`` (of cells) under it."""
        return self.lines(block, **values) + md_rows(rows)
