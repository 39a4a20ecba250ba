"""The architecture, enforced: layers point one way, no import cycles, no hidden lazy imports.

Layers: the linear core (``lti`` without ``lti.app``) <- the nonlinear core (``nonlinear``)
<- the application (``lti.app``).  This test walks the source ASTs, so it sees every
import, also those inside functions.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("lti", "nonlinear")
LAYER_NAMES = {0: "linear core", 1: "nonlinear core", 2: "application"}
#: third-party packages only the application may import
APP_ONLY = ("matplotlib", "argparse")


def layer(module: str) -> int:
    if module == "lti.app" or module.startswith("lti.app."):
        return 2
    return 1 if module.split(".")[0] == "nonlinear" else 0


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def sources():
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            yield module_name(path), path


def imports(path: Path, module: str):
    """(imported module, line, inside a function, inside try/except ImportError) tuples."""
    tree = ast.parse(path.read_text())
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = []

    def visit(node, in_func, in_try):
        for child in ast.iter_child_nodes(node):
            f = in_func or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            t = in_try
            if isinstance(child, ast.Try) and any(
                    "ImportError" in ast.unparse(h.type or ast.Name("BaseException"))
                    or h.type is None for h in child.handlers):
                t = True
            if isinstance(child, ast.Import):
                found.extend((a.name, child.lineno, f, t) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")
                    base = base[: len(base) - child.level + 1]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module
                found.append((target, child.lineno, f, t))
                for a in child.names:  # `from . import report_nonlinear` names a module
                    found.append((f"{target}.{a.name}", child.lineno, f, t))
            visit(child, f, t)

    visit(tree, False, False)
    return found


def ours(name: str) -> bool:
    return name.split(".")[0] in PACKAGES


MODULES = dict(sources())


def ancestors(mod: str) -> set[str]:
    """The packages that hold ``mod`` (Python imports them before ``mod`` itself)."""
    parts = mod.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts))}


def graph():
    """Import edges between our modules.  ``from . import x`` inside package ``p`` names
    ``p`` too, but ``p`` is already being imported when its submodule runs, so an edge to
    one's own ancestor package is no cycle and is left out."""
    g = {}
    for mod, path in MODULES.items():
        g[mod] = {name for name, *_ in imports(path, mod)
                  if name in MODULES and name != mod and name not in ancestors(mod)}
    return g


def test_the_three_layers_exist():
    layers = {layer(m) for m in MODULES}
    assert layers == {0, 1, 2}
    assert "lti.app.cli" in MODULES and "nonlinear.simulator" in MODULES


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_imports_point_down(mod):
    for name, line, _, _ in imports(MODULES[mod], mod):
        if ours(name):
            assert layer(name) <= layer(mod), (
                f"{mod}:{line} ({LAYER_NAMES[layer(mod)]}) imports {name} "
                f"({LAYER_NAMES[layer(name)]})")
        elif name.split(".")[0] in APP_ONLY:
            assert layer(mod) == 2, f"{mod}:{line} imports {name}: only the application may"


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_no_import_error_guard_around_our_modules(mod):
    for name, line, _, in_try in imports(MODULES[mod], mod):
        assert not (ours(name) and in_try), f"{mod}:{line}: `except ImportError` around {name}"


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_lazy_imports_state_their_reason(mod):
    path = MODULES[mod]
    lines = path.read_text().splitlines()
    for name, line, in_func, _ in imports(path, mod):
        if in_func:
            here, above = lines[line - 1], lines[line - 2] if line > 1 else ""
            assert "# lazy:" in here or "# lazy:" in above, (
                f"{mod}:{line} imports {name} inside a function without a '# lazy: reason'")


def test_no_import_cycles():
    g = graph()
    state, stack = {}, []

    def dfs(u):
        state[u] = 1
        stack.append(u)
        for v in sorted(g[u]):
            if state.get(v) == 1:
                cycle = stack[stack.index(v):] + [v]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if v not in state:
                dfs(v)
        stack.pop()
        state[u] = 2

    for m in sorted(g):
        if m not in state:
            dfs(m)


def test_the_checker_sees_backward_and_lazy_imports(tmp_path):
    """The walk itself is tested on a planted bad module (so a green run means something)."""
    bad = tmp_path / "lti" / "bad.py"
    bad.parent.mkdir()
    bad.write_text("def f():\n    try:\n        from nonlinear import model\n"
                   "    except ImportError:\n        pass\n")
    found = imports(bad, "lti.bad")
    assert ("nonlinear", 3, True, True) in found
    assert ("nonlinear.model", 3, True, True) in found
    rel = tmp_path / "lti" / "app" / "x.py"
    rel.parent.mkdir()
    rel.write_text("from ..norm import rms\nfrom . import cli\n")
    names = {n for n, *_ in imports(rel, "lti.app.x")}
    assert {"lti.norm", "lti.app.cli"} <= names


#: An option of the command line inside a string (``--speeds``), not a numpydoc rule.
CLI_OPTION = re.compile(r"(?<![-\w])--[a-z]")
#: A string that is one option token and nothing else: an argument of a command line that a
#: result prints for the user to re-run (``halfcar check --layout ...``), not prose.
ARGV_TOKEN = re.compile(r"--[a-z][a-z0-9-]*")


def core_strings(path: Path):
    """(line, text) of every string constant (docstrings and f-string parts included)."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            yield node.lineno, node.value


@pytest.mark.parametrize("mod", sorted(m for m in MODULES if layer(m) < 2))
def test_cores_do_not_speak_command_line(mod):
    """The cores take typed values: no argparse, and no ``--option`` in their messages or
    docstrings (the application phrases errors in its own option names)."""
    path = MODULES[mod]
    for name, line, _, _ in imports(path, mod):
        assert name.split(".")[0] != "argparse", f"{mod}:{line} imports argparse"
    for line, text in core_strings(path):
        if ARGV_TOKEN.fullmatch(text):
            continue  # one token of a command line a result prints (the re-check line)
        m = CLI_OPTION.search(text)
        assert not m, f"{mod}:{line}: command-line option in a core string: {text[:80]!r}"


def test_the_option_checker_sees_a_planted_option(tmp_path):
    planted = tmp_path / "x.py"
    planted.write_text('"""Parameters\n----------\n"""\nMSG = f"--speeds {1}: bad"\n')
    hits = [line for line, text in core_strings(planted) if CLI_OPTION.search(text)]
    assert hits == [4]


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _dotted(node) -> str | None:
    """``a.b.c`` of a chain of attributes on a name, None for anything else."""
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        head = _dotted(node.value)
        return head and f"{head}.{node.attr}"
    return None


def private_imports(path: Path, module: str):
    """(line, "module._name") for every private name of another of our modules used here.

    Two ways: ``from x import _name`` (unless ``x._name`` is itself a module, a package's
    private helper module such as ``lti._validate``, whose public names may be shared),
    and ``m._name`` where ``m`` (or a dotted ``a.b``) names one of our modules bound by an
    import.
    """
    tree = ast.parse(path.read_text())
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found, bound = [], {}  # bound: local name -> the module (or package root) it names
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if ours(a.name):
                    bound[a.asname or a.name.split(".")[0]] = (a.name if a.asname
                                                               else a.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            target = (".".join(base + ([node.module] if node.module else [])) if node.level
                      else node.module)
            if not ours(target):
                continue
            for a in node.names:
                full = f"{target}.{a.name}"
                if full in MODULES:
                    bound[a.asname or a.name] = full
                elif _private(a.name):
                    found.append((node.lineno, full))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            name = _dotted(node.value)
            root, _, rest = (name or "").partition(".")
            if root in bound:
                owner = bound[root] + (f".{rest}" if rest else "")
                if owner in MODULES:
                    found.append((node.lineno, f"{owner}.{node.attr}"))
    return found


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_no_module_uses_another_modules_private_names(mod):
    bad = private_imports(MODULES[mod], mod)
    assert not bad, f"{mod} uses private names of other modules: {bad}"


def test_the_checker_sees_private_names(tmp_path):
    """The private-name walk on a planted bad module, and what it must let through."""
    bad = tmp_path / "nonlinear" / "bad.py"
    bad.parent.mkdir()
    bad.write_text("from lti.swarm import _axle_bounds, axle_bounds\n"
                   "from .model import _fluid_of as fluid\n"
                   "import nonlinear.simulator.cost as cost\n"
                   "from nonlinear.simulator import step_limits\n"
                   "import lti.norm\n"
                   "from lti._validate import positive_finite\n"
                   "from lti import _validate\n"
                   "from lti.app.markdown import fmt as _fmt\n"
                   "def f(x):\n"
                   "    y = cost._chunk_steps(1, 2, 3, 4) + step_limits._grid(x)\n"
                   "    return y + lti.norm._augment + x._own + _validate.positive_finite\n")
    found = private_imports(bad, "nonlinear.bad")
    assert sorted(found) == [(1, "lti.swarm._axle_bounds"), (2, "nonlinear.model._fluid_of"),
                             (10, "nonlinear.simulator.cost._chunk_steps"),
                             (10, "nonlinear.simulator.step_limits._grid"),
                             (11, "lti.norm._augment")]
