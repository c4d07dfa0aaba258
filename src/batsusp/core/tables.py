"""The tables the library hands the command line: one :class:`Table` type, three renderings.

Every command that prints a table gets it from a library function as :class:`Table` objects
and prints :func:`render` of them in the format asked (``--format table|csv|json``):

- ``table``: aligned columns, a header line of names and, where a column has one, a line of
  units in brackets; the title above, the notes below;
- ``csv``: the rows with every field (keys with units in their names); several tables one after
  the other, each after a ``# name`` line and a blank line between;
- ``json``: the rows as a list of records; several tables as ``{name: records}``.

A row may hold more fields than the text view shows (``columns``): csv and json give them all.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field

FORMATS = ("table", "csv", "json")


@dataclass
class Column:
    """One column of the text view: the row field ``key``, its header and unit, and how a value
    is written (a format spec such as ``".3f"``, or a function of the value)."""

    key: str
    header: str | None = None
    unit: str = ""
    fmt: str | Callable = ""
    align: str = ">"

    def cell(self, value) -> str:
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return "—"
        if callable(self.fmt):
            return self.fmt(value)
        if isinstance(value, (list, tuple)):
            return ", ".join(map(str, value))
        return format(value, self.fmt) if self.fmt else str(value)


@dataclass
class Table:
    """Rows (dicts keyed by column names with units) with a text view.

    Parameters
    ----------
    name : str
        The table's key in JSON and its ``# name`` line in CSV when several are printed.
    rows : list of dict
        The records; csv and json write every field of them.
    columns : list of Column
        The text view: which fields, in which order, written how (default: every field).
    title : str
        A line above the text view.
    notes : list of str
        Lines below the text view (footnotes, rejections).
    """

    name: str
    rows: list
    columns: list = field(default_factory=list)
    title: str = ""
    notes: list = field(default_factory=list)

    @property
    def keys(self) -> list[str]:
        """Every field of the rows, in first-seen order."""
        out = {c.key: None for c in self.columns}
        for r in self.rows:
            out.update(dict.fromkeys(r))
        return list(out)

    def text(self) -> str:
        cols = self.columns or [Column(k, align="<" if self.rows and isinstance(self.rows[0].get(k), str) else ">")
                                for k in self.keys]
        heads = [c.header if c.header is not None else c.key for c in cols]
        units = [f"[{c.unit}]" if c.unit else "" for c in cols]
        cells = [[c.cell(r.get(c.key)) for c in cols] for r in self.rows]
        widths = [max([len(h), len(u)] + [len(row[i]) for row in cells]) for i, (h, u) in enumerate(zip(heads, units))]

        def line(values):
            parts = [f"{v:{c.align}{w}}" for v, c, w in zip(values, cols, widths)]
            return "  ".join(parts).rstrip()

        lines = [self.title] if self.title else []
        lines.append(line(heads))
        if any(units):
            lines.append(line(units))
        lines += [line(row) for row in cells]
        lines += self.notes
        return "\n".join(lines)

    def records(self) -> list[dict]:
        return [plain(r) for r in self.rows]

    def csv(self) -> str:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=self.keys, lineterminator="\n")
        w.writeheader()
        for r in self.records():
            w.writerow({k: " ".join(map(str, v)) if isinstance(v, list) else v for k, v in r.items()})
        return buf.getvalue()


def plain(value):
    """``value`` with numpy scalars and arrays, tuples and NaN turned into plain YAML-safe types
    (NaN → None).

    Examples
    --------
    >>> import numpy as np
    >>> plain({"a": np.float64(0.5), "b": np.array([1, 2]), "c": float("nan"), "d": (np.int64(3),)})
    {'a': 0.5, 'b': [1, 2], 'c': None, 'd': [3]}
    """
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy arrays and scalars
        return plain(value.tolist())
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def render(tables, fmt: str = "table") -> str:
    """One table or several in the format ``fmt`` (``table``, ``csv`` or ``json``).

    Examples
    --------
    >>> t = Table("modes", [{"mode": 1, "f_hz": 12.345}], [Column("mode"), Column("f_hz", "f", "Hz", ".2f")])
    >>> print(render(t))
    mode      f
           [Hz]
       1  12.35
    >>> render(t, "json")
    '[\\n {\\n  "mode": 1,\\n  "f_hz": 12.345\\n }\\n]'
    >>> print(render(t, "csv"), end="")
    mode,f_hz
    1,12.345
    """
    if fmt not in FORMATS:
        from .errors import BatsuspError

        raise BatsuspError(f"--format: {fmt!r}; allowed: {', '.join(FORMATS)}")
    many = isinstance(tables, (list, tuple))
    tables = list(tables) if many else [tables]
    if fmt == "json":
        data = {t.name: t.records() for t in tables} if many else tables[0].records()
        return json.dumps(data, indent=1, allow_nan=False, default=str)
    if fmt == "csv":
        if not many:
            return tables[0].csv()
        return "\n".join(f"# {t.name}\n{t.csv()}" for t in tables)
    return "\n\n".join(t.text() for t in tables if t.rows or t.notes or t.title)
