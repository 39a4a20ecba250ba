"""The report makers' prose templates (lti/app/reports/templates, filled by
lti.app.reports.markdown.Prose): every block a maker names exists, every block is named by
its maker, every placeholder is well formed, the templates ship with the package, and a
block is filled exactly as the f-string it replaced would print it."""

import ast
import fnmatch
import tomllib
from pathlib import Path

import pytest

from lti.app.reports.markdown import Prose, _Prose, md_table, template_blocks

ROOT = Path(__file__).resolve().parents[1]
REPORTS = ROOT / "lti" / "app" / "reports"
TEMPLATES = sorted((REPORTS / "templates").glob("*.md"))
#: Blocks a shared helper of nonlinear_tables reads from the Prose its caller passes.
PASSED = {"friction_lines": ("friction", "friction_note"), "geometry_lines": ("geometry",)}


def _names(node) -> tuple[set[str], set[str]]:
    """(block names, prefixes of f-string block names) that ``node`` can evaluate to."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return {node.value}, set()
    if isinstance(node, ast.IfExp):
        a, b = _names(node.body), _names(node.orelse)
        return a[0] | b[0], a[1] | b[1]
    first = node.values[0] if isinstance(node, ast.JoinedStr) else None
    if isinstance(first, ast.Constant) and isinstance(first.value, str):
        return set(), {first.value}
    raise AssertionError(f"a block name the test cannot read: {ast.unparse(node)}")


def _used(module: Path) -> tuple[str | None, set[str], set[str]]:
    """(template, block names, f-string prefixes) that ``module`` fills (None: no template)."""
    tree = ast.parse(module.read_text())
    report: str | None = None
    names: set[str] = set()
    prefixes: set[str] = set()
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        if isinstance(f, ast.Name) and f.id == "Prose":
            report = ast.literal_eval(node.args[0])
        elif (isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name)
              and f.value.id == "prose" and f.attr in ("text", "lines", "table")):
            n, p = _names(node.args[0])
            names, prefixes = names | n, prefixes | p
        name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
        if name in PASSED and any(isinstance(a, ast.Name) and a.id == "prose"
                                  for a in node.args):
            names |= set(PASSED[name])
    return report, names, prefixes


MAKERS = {m.stem: _used(m) for m in sorted(REPORTS.glob("*.py")) if _used(m)[0]}


def test_every_report_maker_with_prose_has_one_template():
    """One template per maker, named after it."""
    assert {m: r for m, (r, _, _) in MAKERS.items()} == {t.stem: t.stem for t in TEMPLATES}


@pytest.mark.parametrize("module", sorted(MAKERS))
def test_every_named_block_exists_and_every_block_is_named(module):
    report, names, prefixes = MAKERS[module]
    blocks = set(template_blocks(report))
    assert names - blocks == set(), "named by the maker, missing from the template"
    for p in prefixes:
        assert any(b.startswith(p) for b in blocks), p
    unused = {b for b in blocks - names if not any(b.startswith(p) for p in prefixes)}
    assert unused == set(), "in the template, named by no maker"


@pytest.mark.parametrize("template", TEMPLATES, ids=lambda t: t.stem)
def test_every_placeholder_is_well_formed(template):
    """No lone ``$`` (string.Template would refuse it), no placeholder without a name, and
    a ``${name:spec}``'s spec is a format spec of a number."""
    for name, text in template_blocks(template.stem).items():
        t = _Prose(text)
        assert t.is_valid(), (template.stem, name)
        for key in t.get_identifiers():
            spec = key.partition(":")[2]
            format(1.5, spec)  # raises ValueError on a malformed spec


def test_the_templates_ship_with_the_package():
    """pyproject.toml's package data holds every template (an installed wheel has them)."""
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    globs = data["tool"]["setuptools"]["package-data"]["lti"]
    for t in TEMPLATES:
        rel = t.relative_to(ROOT / "lti").as_posix()
        assert any(fnmatch.fnmatch(rel, g) for g in globs), rel


def test_a_block_is_filled_as_the_f_string_would_print_it(tmp_path, monkeypatch):
    """``$name`` is ``str(value)`` and ``${name:spec}`` is ``format(value, spec)``: the
    f-string of the same values is the reference; ``$$`` is a dollar."""
    import lti.app.reports.markdown as markdown

    (tmp_path / "templates").mkdir()
    (tmp_path / "templates" / "probe.md").write_text(
        "note\n<!-- one -->\n## $title\n\nJ = ${J:.4f} (${gain:+.1f} %), ${share:.1%}, "
        "$$5; ${n}th\n\n<!-- two -->\n| a | b |\n|---|---|\n")
    monkeypatch.setattr(markdown.resources, "files", lambda _: tmp_path)
    markdown.template_blocks.cache_clear()
    try:
        p = Prose("probe")
        J, gain, share, n = 0.945512, -21.66, 0.005, 3
        assert p.lines("one", title="Top", J=J, gain=gain, share=share, n=n) == [
            "## Top", "", f"J = {J:.4f} ({gain:+.1f} %), {share:.1%}, $5; {n}th", ""]
        assert p.table("two", [[1, "x"]]) == md_table(["a", "b"], [[1, "x"]])
        with pytest.raises(LookupError, match="placeholders"):  # a value missing
            p.text("one", title="Top", J=J, gain=gain, share=share)
        with pytest.raises(LookupError, match="placeholders"):  # a value no block uses
            p.text("two", extra=1)
    finally:
        markdown.template_blocks.cache_clear()
