"""How report makers write their files: atomically, and from a pinned BLAS.

Every file of ``reports/`` is written through :func:`lti.files.write_atomic` (a temporary
file beside it, renamed over it), so a report maker that fails or is stopped leaves the
committed file as it was, never half written; and every report maker calls
:func:`start` first, which pins the BLAS threads (:func:`lti.app.reproducible.pin_threads`)
so that two runs give the same bytes.

On another machine too (:mod:`lti.app.reproducible`): :func:`write_csv` writes every float
to :data:`~lti.app.reproducible.EXACT_DIGITS` significant digits (a caller rounds a tuned
design first, :func:`~lti.app.reproducible.printed_optimum`), and :func:`save_figure`
leaves out what a figure file would otherwise carry besides the drawing (the PNG's
``Software`` text: the matplotlib version; a PDF's or SVG's dates and creator).
"""

from __future__ import annotations

import argparse
import csv
import io
import numbers
from pathlib import Path

from lti.files import write_atomic

from ..reproducible import EXACT_DIGITS, significant

__all__ = ["start", "maker_args", "write_report", "save_figure", "write_csv", "FIGURE_METADATA"]

#: ``savefig(metadata=...)`` per format: no version, creator or date in a figure file.
FIGURE_METADATA = {"png": {"Software": None},
                   "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
                   "svg": {"Creator": None, "Date": None}}


def start() -> None:
    """First call of a report maker's ``main()``: one BLAS thread (reproducible bytes)."""
    from ..reproducible import pin_threads  # lazy: ctypes lookups only for a report run

    pin_threads()


def maker_args(doc: str, argv=None, *options, out_help: str | None = None):
    """(arguments, output folder) of a report maker's command line, after :func:`start`:
    ``--out`` (the folder, made here; default ``reports``) and ``options``, each a pair
    (flag, :meth:`argparse.ArgumentParser.add_argument` keywords)."""
    start()
    p = argparse.ArgumentParser(description=doc)
    p.add_argument("--out", default="reports", help=out_help)
    for flag, kw in options:
        p.add_argument(flag, **kw)
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    return args, out


def write_report(path: str | Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    write_atomic(path, lambda fh: fh.write(text.encode("utf-8")))


def save_figure(fig, path: str | Path, **kwargs) -> None:
    """``fig.savefig`` into ``path`` atomically (the format from the suffix), without the
    format's version, creator and date texts (:data:`FIGURE_METADATA`)."""
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    if fmt in FIGURE_METADATA:
        kwargs = {**kwargs, "metadata": {**FIGURE_METADATA[fmt], **kwargs.get("metadata", {})}}
    write_atomic(path, lambda fh: fig.savefig(fh, format=fmt, **kwargs))


def _cell(c, digits: int):
    """A float (Python or numpy) rounded to ``digits`` significant digits; the rest as is."""
    if isinstance(c, numbers.Real) and not isinstance(c, numbers.Integral):
        return significant(c, digits)
    return c


def write_csv(path: str | Path, header, rows, digits: int = EXACT_DIGITS) -> None:
    """Write ``rows`` under ``header`` as CSV to ``path`` atomically, every float rounded to
    ``digits`` significant digits (:func:`lti.app.reproducible.significant`; integers,
    booleans and text as they are)."""
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows([_cell(c, digits) for c in row] for row in rows)
    write_report(path, buf.getvalue())
