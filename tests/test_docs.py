"""The documentation site and the README, checked like code (issue 19), fast.

The full build (``make docs``: Sphinx with warnings as errors, every gallery example and
every shown command executed) runs in CI (``.ci/run``), not here.  These checks catch the
usual drift in well under the build's time:

* every gallery example compiles, draws a figure, and uses only public names of
  :mod:`lti` and :mod:`nonlinear` (their curated ``__all__``);
* the CLI reference is generated from the parser and covers every command; every command
  is shown or named on a user-guide page; every ``--option`` written anywhere in the docs
  or the README is an option of the parser;
* every page is in a toctree; the README is under 120 lines and its ``make`` targets exist
  in the Makefile, as do the docs targets, and CI builds the site;
* a constant quoted as ``:data:`NAME` = VALUE`` has that value in the code;
* the doctests of the pages run, and every gallery example runs to its end and draws a
  figure (each takes a few seconds at most: the issue's limit is 60 s).
"""

from __future__ import annotations

import ast
import doctest
import importlib
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
EXAMPLES = sorted((DOCS / "examples").glob("plot_*.py"))
PAGES = sorted(p for p in DOCS.rglob("*.rst")
               if not any(part in {"_build", "auto_examples", "generated", "examples"}
                          for part in p.relative_to(DOCS).parts)
               and p.name != "sg_execution_times.rst")
README = ROOT / "README.md"
MAKEFILE = ROOT / "Makefile"

sys.path.insert(0, str(DOCS / "_ext"))


def _namespace(name: str) -> set[str]:
    return set(importlib.import_module(name).__all__)


# ------------------------------------------------------------------------------------------
# the gallery

# the first example here, the rest (1.5-4 s each) in test-slow; make docs executes them all
@pytest.mark.parametrize("path", [p if p.name == "plot_your_own_car.py" else
                                  pytest.param(p, marks=pytest.mark.slow) for p in EXAMPLES],
                         ids=lambda p: p.name)
def test_example_runs_and_draws(path, monkeypatch):
    """Each example runs as sphinx-gallery runs it (a script, Agg backend) and leaves a
    figure with something drawn on it."""
    import runpy

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(path.parent)
    plt.close("all")
    runpy.run_path(str(path), run_name="__main__")
    figs = [plt.figure(n) for n in plt.get_fignums()]
    try:
        assert figs, f"{path.name} draws no figure"
        assert any(ax.has_data() for f in figs for ax in f.axes), f"{path.name}: empty axes"
    finally:
        plt.close("all")


def test_there_are_examples():
    assert len(EXAMPLES) >= 6, [p.name for p in EXAMPLES]


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_compiles_and_uses_only_public_names(path):
    source = path.read_text()
    tree = ast.parse(source, filename=str(path))
    compile(tree, str(path), "exec")
    doc = ast.get_docstring(tree)
    assert doc and "\n===" in doc, f"{path.name}: a docstring with a title (sphinx-gallery)"
    public = {"lti": _namespace("lti"), "nonlinear": _namespace("nonlinear")}
    allowed_imports = {"lti", "nonlinear", "numpy", "matplotlib.pyplot"}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                assert alias.name in allowed_imports, f"{path.name}: import {alias.name}"
        elif isinstance(node, ast.ImportFrom):
            assert node.module in public, f"{path.name}: from {node.module} import ..."
            for alias in node.names:
                assert alias.name in public[node.module], (
                    f"{path.name}: {node.module}.{alias.name} is not in {node.module}.__all__")
        elif (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
              and node.value.id in public):
            assert node.attr in public[node.value.id], (
                f"{path.name}: {node.value.id}.{node.attr} is not in "
                f"{node.value.id}.__all__")
    assert "plt.show()" in source or "savefig" in source, f"{path.name} draws no figure"


# ------------------------------------------------------------------------------------------
# the command line

def _commands():
    from cli_reference import command_parsers

    from lti.app.cli.parser import build_parser
    return command_parsers(build_parser())[1]


def test_cli_reference_is_generated_from_the_parser():
    text = (DOCS / "cli.rst").read_text()
    assert ".. halfcar-cli-reference::" in text
    commands = _commands()
    assert {"check", "optimize", "catalogue", "pareto", "simulate", "event"} <= set(commands)
    for name, (help_text, parser) in commands.items():
        assert help_text, f"halfcar {name} has no one-line help for the reference"
        assert parser.prog.endswith(name)


def _all_text() -> str:
    return "\n".join(p.read_text() for p in PAGES)


def test_every_command_is_on_a_guide_page():
    text = _all_text()
    for name in _commands():
        assert re.search(rf"(halfcar|\.\. halfcar::) {re.escape(name)}\b", text), (
            f"halfcar {name} is on no page of docs/ (add it to the user guide)")


#: Options of other programs that the pages show (dask, pip, sphinx).
FOREIGN_OPTIONS = {"--nworkers", "--nthreads", "--tls-ca-file", "--tls-cert", "--tls-key",
                   "--protocol", "--help", "--version", "--debug"}


def test_every_option_written_in_the_docs_exists():
    options = set(FOREIGN_OPTIONS)
    for _, (_, parser) in _commands().items():
        for action in parser._actions:
            options.update(action.option_strings)
    text = _all_text() + README.read_text()
    for path in EXAMPLES:
        text += path.read_text()
    written = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text))
    unknown = sorted(written - options)
    assert not unknown, f"options written in the docs that no command has: {unknown}"


# ------------------------------------------------------------------------------------------
# the pages

def _toctree_entries(path: Path) -> set[str]:
    entries, inside = set(), False
    for line in path.read_text().splitlines():
        if line.startswith(".. toctree::"):
            inside = True
            continue
        if inside:
            if line and not line.startswith(" "):
                inside = False
            elif line.strip() and not line.strip().startswith(":"):
                entries.add(line.strip())
    return entries


def test_every_page_is_in_a_toctree():
    referenced = {"index"}
    for page in PAGES:
        base = page.parent.relative_to(DOCS)
        for entry in _toctree_entries(page):
            referenced.add(str(base / entry) if str(base) != "." else entry)
    for page in PAGES:
        name = str(page.relative_to(DOCS).with_suffix(""))
        assert name in referenced, f"docs/{name}.rst is in no toctree"
    assert "auto_examples/index" in referenced and "api/index" in referenced


GUIDE = ["networks", "vehicles", "roads", "exact_rms", "comfort", "fitness", "constraints",
         "profiles", "events", "fluid_inerter", "catalogue", "dask"]


def test_the_user_guide_has_its_pages():
    entries = _toctree_entries(DOCS / "guide" / "index.rst")
    assert set(GUIDE) <= entries, set(GUIDE) - entries


def test_quoted_constants_have_their_values():
    found = 0
    for page in PAGES:
        for name, value in re.findall(r":data:`([\w.]+)` = ([0-9][0-9_.e+-]*)",
                                      page.read_text()):
            module, _, attr = name.rpartition(".")
            actual = getattr(importlib.import_module(module), attr)
            assert float(value.replace("_", "")) == actual, (
                f"{page.name}: {name} = {value}, the code has {actual}")
            found += 1
    assert found >= 3


@pytest.mark.parametrize("page", [p for p in PAGES if ">>> " in p.read_text()],
                         ids=lambda p: str(p.relative_to(DOCS)))
def test_page_doctests(page):
    result = doctest.testfile(str(page), module_relative=False, verbose=False,
                              optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{page.name}: {result.failed} doctest(s) failed"


# ------------------------------------------------------------------------------------------
# the README and the Makefile

def _make_targets() -> set[str]:
    return set(re.findall(r"^([\w-]+):", MAKEFILE.read_text(), flags=re.M))


def test_readme_is_short_and_its_make_targets_exist():
    text = README.read_text()
    assert len(text.splitlines()) < 120
    targets = _make_targets()
    named = set(re.findall(r"make ([a-z][\w-]*)", text))
    assert {"tables", "test", "docs"} <= named
    assert named <= targets, f"README names make targets the Makefile lacks: {named - targets}"
    for command in ("halfcar check", "halfcar optimize", "halfcar catalogue"):
        assert f"$ {command} " in text, f"the README shows no `{command}` example"
    assert "docs/_build/html/index.html" in text


def test_docs_targets_and_ci():
    targets = _make_targets()
    assert {"docs", "docs-linkcheck", "docs-screenshots"} <= targets
    named = set(re.findall(r"``make ([a-z][\w-]*)", _all_text()))
    assert named <= targets, f"the docs name make targets the Makefile lacks: {named - targets}"
    ci = (ROOT / ".ci" / "run").read_text()
    assert "make docs\n" in ci and "make docs-linkcheck" in ci


# ------------------------------------------------------------------------------------------
# the API reference

def test_api_reference_documents_every_public_name_once(tmp_path):
    import apigen

    pages = apigen.write_pages(tmp_path)
    text = {name: (tmp_path / f"{name}.rst").read_text() for name in pages}
    entries = re.compile(r"^\.\. auto(function|class|data):: ([\w.]+)$", re.M)
    documented = [m.group(2) for t in text.values() for m in entries.finditer(t)]
    assert len(documented) == len(set(documented)), "an object documented twice"
    documented_names = {d.rpartition(".")[2] for d in documented}
    for package in apigen.PACKAGES:
        for name in _namespace(package):
            assert name in documented_names, f"{package}.{name} has no entry in the reference"
    for modname in pages:
        module = importlib.import_module(modname)
        for name in getattr(module, "__all__", ()):
            assert f"{modname}.{name}" in text[modname], (
                f"{modname}.{name} is not on its module's page")


def test_gallery_reading_order_lists_every_example():
    import gallery_order

    assert sorted(gallery_order.ORDER) == sorted(p.name for p in EXAMPLES)


def test_every_report_is_on_the_reports_page():
    text = (DOCS / "reports.rst").read_text()
    for report in sorted((ROOT / "reports").glob("*.md")):
        assert f".. literalinclude:: ../reports/{report.name}" in text, (
            f"reports/{report.name} is not on docs/reports.rst")


def test_the_code_layout_page_names_every_module():
    # issue 24: the page named neither _lazy.py, matrix_exponential.py, assessment.py,
    # _validate.py, fluid_assessment.py, fluid_tuning.py, sim_check.py nor device_geometry.py
    text = (DOCS / "guide" / "code_layout.rst").read_text()
    modules = [p.relative_to(ROOT).as_posix() for pkg in ("lti", "nonlinear")
               for p in sorted((ROOT / pkg).rglob("*.py")) if p.name != "__main__.py"]
    assert len(modules) > 90
    missing = [m for m in modules if f"``{m}``" not in text]
    assert not missing, f"docs/guide/code_layout.rst does not name {missing}"


# ------------------------------------------------------------------------------------------
# cross-references

def test_no_cross_reference_is_broken_across_lines():
    # Sphinx reads ":func:`lti.tracks.<newline> road_parts`" as a target with a space in it,
    # which only the nitpicky link check (make docs-linkcheck, CI) reports, 50 s later.
    role = re.compile(r":(?:py:)?(?:func|class|meth|attr|data|mod|exc|obj):`[^`\n]*\n")
    sources = [p for pkg in ("lti", "nonlinear") for p in (ROOT / pkg).rglob("*.py")]
    broken = [f"{p.relative_to(ROOT)}:{p.read_text()[:m.start()].count(chr(10)) + 1}"
              for p in sources + PAGES for m in role.finditer(p.read_text())]
    assert not broken, f"a cross-reference broken across lines at {broken}"
