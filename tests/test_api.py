"""The public Python API: the packages' curated names, ``__all__`` everywhere, type hints on
every public signature, and a start-up that imports nothing heavy."""

from __future__ import annotations

import ast
import importlib
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("lti", "nonlinear")


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def public_modules() -> dict[str, Path]:
    """Every module of both packages whose dotted name has no private part (``_x``);
    ``__main__`` scripts are left out of the import (they run their command)."""
    out = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            name = module_name(path)
            if not any(p.startswith("_") for p in name.split(".")[1:]):
                out[name] = path
    return out


MODULES = public_modules()


def literal_all(path: Path) -> list[str] | None:
    """The module's ``__all__`` as written (a literal list), None without one."""
    for node in ast.parse(path.read_text()).body:
        target = (node.targets[0] if isinstance(node, ast.Assign) and len(node.targets) == 1
                  else node.target if isinstance(node, ast.AnnAssign) else None)
        if isinstance(target, ast.Name) and target.id == "__all__":
            return list(ast.literal_eval(node.value))
    return None


def test_the_walk_sees_the_modules():
    assert {"lti", "lti.assessment", "lti.app.cli.parser", "nonlinear",
            "nonlinear.simulator.driver"} <= set(MODULES)
    assert not any(m.split(".")[-1].startswith("_") for m in MODULES if m not in PACKAGES)


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_every_public_module_has_a_literal_all(mod):
    names = literal_all(MODULES[mod])
    assert names is not None, f"{mod} has no literal __all__"
    assert len(names) == len(set(names)), f"{mod}.__all__ repeats a name"


@pytest.mark.parametrize("mod", sorted(m for m in MODULES if not m.endswith("__main__")))
def test_every_name_in_all_exists(mod):
    module = importlib.import_module(mod)
    missing = [n for n in module.__all__ if not hasattr(module, n)]
    assert not missing, f"{mod}.__all__ names what it does not define: {missing}"


# -- the packages' curated names ---------------------------------------------------------------


def exports_of(pkg: str) -> tuple[dict, dict]:
    """(``_EXPORTS`` as written, {name: module} of the ``TYPE_CHECKING`` imports)."""
    tree = ast.parse((ROOT / pkg / "__init__.py").read_text())
    exports, checked = {}, {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "_EXPORTS":
            exports = ast.literal_eval(node.value)
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            for imp in node.body:
                checked.update({a.name: imp.module for a in imp.names})
    return exports, checked


#: What the issues (19, 24) ask each package to export, at the least: the nouns, the verbs
#: and their results.
REQUIRED = {
    "lti": {"HalfCar", "Road", "Suspension", "Scenario", "Objective", "Network", "Strut",
            "LAYOUTS", "resolve_layout", "rms", "rms_batch", "weighted_rms_batch", "sweep",
            "SweepResult", "evaluate", "statespace", "optimize", "tune", "DesignProblem",
            "Condition", "LoadCase", "Constraint", "EventCase", "enumerate_networks",
            "catalogue", "pareto", "UnstableDesignError", "modes", "Bump", "Pothole",
            "HalfSine", "Step", "Ramp", "MeasuredProfile", "event_response", "event_metrics"},
    "nonlinear": {"simulate", "Case", "FluidInerter", "FluidParams", "fluid_for", "linearise",
                  "LinearisedFluid", "event_simulation"},
}


@pytest.mark.parametrize("pkg", PACKAGES)
def test_the_package_exports_resolve_and_agree(pkg):
    module = importlib.import_module(pkg)
    exports, checked = exports_of(pkg)
    assert REQUIRED[pkg] <= set(module.__all__)
    assert list(exports) == module.__all__
    # the type checkers' view is the same names from the same modules
    assert checked == {n: m for n, m in exports.items()}
    for name, where in exports.items():
        value = getattr(module, name)
        defined = importlib.import_module(f"{pkg}.{where}")
        assert value is getattr(defined, name), (pkg, name)
        assert name in dir(module)
    with pytest.raises(AttributeError, match="has no attribute 'nope'"):
        module.nope  # noqa: B018


@pytest.mark.parametrize("pkg", PACKAGES)
def test_dir_shows_the_public_names_and_no_helpers(pkg):
    # issue 24: dir(lti) showed TYPE_CHECKING, annotations and lazy_exports
    module = importlib.import_module(pkg)
    shown = [n for n in dir(module) if not n.startswith("__")]
    extra = [n for n in shown if n not in module.__all__
             and not inspect.ismodule(getattr(module, n))]
    assert not extra and set(module.__all__) <= set(shown)


def test_statespace_is_a_control_statespace():
    import control

    import lti

    sys_ = lti.statespace(lti.HalfCar(), lti.Suspension("S1"))
    assert isinstance(sys_, control.StateSpace)
    assert sys_.input_labels == ["road_front", "road_rear"]


SHADOW = ("import sys, importlib, types, {first}; import lti, nonlinear; "
          "names = ('catalogue', 'sweep', 'modes', 'pareto', 'event_metrics'); "
          "print(all(isinstance(getattr(lti, n), types.FunctionType) for n in names), "
          "isinstance(nonlinear.linearise, types.FunctionType), "
          "isinstance(importlib.import_module('lti.sweep'), types.ModuleType))")


@pytest.mark.parametrize("first", ["lti.catalogue, lti.sweep, lti.modes, lti.pareto, "
                                   "lti.event_metrics, nonlinear.linearise", "lti"])
def test_a_function_named_like_its_module_keeps_the_name_in_any_import_order(first):
    code = SHADOW.format(first=first)
    if first == "lti":  # the functions first, then their modules
        code = ("import lti, nonlinear; lti.catalogue, lti.sweep, lti.modes, lti.pareto, "
                "lti.event_metrics, nonlinear.linearise; import lti.catalogue, lti.sweep, "
                "lti.modes, lti.pareto, lti.event_metrics, nonlinear.linearise; ") + code
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout.split()
    assert out == ["True", "True", "True"]


def test_import_is_cheap():
    """``import lti, nonlinear`` imports no numpy (the CLI's interrupt handler goes first)."""
    code = ("import sys, lti, nonlinear; dir(lti); lti.__all__; "
            "print(sorted(m for m in ('numpy', 'scipy', 'control', 'sympy') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout
    assert out.strip() == "[]"


# -- type hints on public signatures ---------------------------------------------------------


def public_callables(mod: str):
    """(qualified name, function) of every function and public method named in __all__."""
    module = importlib.import_module(mod)
    for name in module.__all__:
        obj = getattr(module, name)
        if getattr(obj, "__module__", None) != mod:
            continue  # a re-export: checked where it is defined
        if inspect.isfunction(obj):
            yield name, obj
        elif inspect.isclass(obj):
            for attr, fn in vars(obj).items():
                if isinstance(fn, (staticmethod, classmethod)):
                    fn = fn.__func__
                if isinstance(fn, property):
                    fn = fn.fget
                if inspect.isfunction(fn) and fn.__module__ == mod and (
                        not attr.startswith("_") or attr in ("__init__", "__call__")):
                    yield f"{name}.{attr}", fn  # not typing's own (a Protocol's __init__)


def missing_hints(fn) -> list[str]:
    sig = inspect.signature(fn)
    ann = fn.__annotations__
    out = [p for p in sig.parameters if p not in ("self", "cls") and p not in ann]
    if "return" not in ann and fn.__name__ != "__init__":
        out.append("return")
    return out


#: The application (lti.app: commands, reports, benches) is not part of the scripting API.
TYPED = sorted(m for m in MODULES if not m.startswith("lti.app") and m not in PACKAGES)


@pytest.mark.parametrize("mod", TYPED)
def test_public_signatures_are_fully_annotated(mod):
    bad = {q: m for q, fn in public_callables(mod) if (m := missing_hints(fn))}
    assert not bad, f"{mod}: public signatures without type hints: {bad}"


def test_the_packages_ship_py_typed():
    for pkg in PACKAGES:
        assert (ROOT / pkg / "py.typed").is_file()
    text = (ROOT / "pyproject.toml").read_text()
    assert '"py.typed"' in text and "mypy" in text
