"""The catalogue ranking as markdown: pruning counts, the ranked networks, the paper's
layouts' places (``halfcar catalogue --out`` and ``make catalogue``)."""

from __future__ import annotations

from lti.presets import LAYOUTS

from .markdown import code, fmt, md_table

__all__ = ["ranking_lines"]


def ranking_lines(result, *, top: int | None = None, title: str = "") -> list[str]:
    """Markdown of a :class:`lti.search.CatalogueResult`: the pruning counts (of a
    catalogue), the ranking (``top`` rows, default all) and where the paper's layouts
    rank."""
    from lti.search import PAPER_LAYOUTS  # lazy: the command line's parser imports this module

    lines = [f"# {title}" if title else "# Catalogue search", ""]
    if result.counts is not None:
        lines += ["## Pruning counts", ""]
        lines += md_table(["step", "networks left"], [[k, v] for k, v in result.counts.items()])
        lines.append("")
    rows = result.rows if top is None else result.rows[:top]
    lines += [f"## Ranking ({len(rows)} of {len(result.rows)})", ""]
    lines += md_table(["rank", "network", "J", "restarts", "spread", "front", "rear"],
                      [[i, code(r.network), fmt(r.J), len(r.restarts),
                        f"{r.spread:.1e}" + ("" if r.confirmed else " (unconfirmed)"),
                        _values(r.front), _values(r.rear)]
                       for i, r in enumerate(rows, start=1)])
    lines += ["", "## The paper's layouts", ""]
    body = []
    for name in PAPER_LAYOUTS:
        net = LAYOUTS[name].network
        row, rank = result.find(net), result.rank(net)
        body.append([name, code(net.expression), "-" if rank is None else rank,
                     "-" if row is None else fmt(row.J)])
    lines += md_table(["layout", "network", "rank", "J"], body)
    return lines + [""]


def _values(v: dict) -> str:
    return ", ".join(f"{k}={x:.5g}" for k, x in v.items())
