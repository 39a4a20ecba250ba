"""Every public function and class of ``lti`` and ``nonlinear`` has a numpydoc docstring that
matches its signature (issue 19), in the style of python-control's
``control/tests/docstrings_test.py``.

The public surface is the ``__all__`` of every module whose dotted name has no private part,
outside the application (``lti.app``: commands, reports and benches are not in the API
reference), together with the curated namespaces ``lti`` and ``nonlinear``.  Each object is
checked where it is defined, once.  For each callable the test parses the docstring with
:mod:`numpydoc.docscrape` and fails when

* the docstring is missing, or its summary is not one line;
* numpydoc's parser warns or refuses (a malformed section: what breaks a Sphinx build with
  warnings as errors);
* a parameter of the signature is not under ``Parameters`` (``*args`` and ``**kwargs``
  documented as such, or, for ``**kwargs``, every key the code reads from it by name), or a
  documented parameter is not in the signature (unless the signature takes ``**kwargs``);
* a documented parameter has no type or no description;
* a function that returns something (annotation other than ``None``) has no ``Returns``
  (or ``Yields``), or one annotated ``-> None`` has one;
* a dataclass or named tuple leaves a field out of ``Attributes`` and ``Parameters``, or
  documents a name that is neither a field nor an attribute of the class;
* another class leaves a parameter of its constructor out of the class's ``Parameters``;
* one of the main entry points has no ``Examples`` (they run as doctests, pyproject's
  ``--doctest-modules``).

Every module, the application's included, has a module docstring.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import re
import warnings
from collections.abc import Callable
from pathlib import Path

import numpydoc.docscrape as npd  # the dev extra installs it
import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("lti", "nonlinear")


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def all_modules() -> list[str]:
    """Every module of both packages, the application's and the private ones included
    (``__main__`` scripts left out: importing them runs their command)."""
    return sorted(module_name(p) for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")
                  if p.name != "__main__.py")


def api_modules() -> list[str]:
    """The modules whose ``__all__`` is the API: no private part, not the application."""
    return [m for m in all_modules()
            if not any(p.startswith("_") for p in m.split(".")[1:])
            and not (m == "lti.app" or m.startswith("lti.app."))]


def ours(obj: object) -> bool:
    mod = getattr(obj, "__module__", None) or ""
    return mod.split(".")[0] in PACKAGES and not mod.startswith("lti.app")


def api_objects() -> dict[str, object]:
    """Qualified name -> every public function and class, and every public method and
    property of those classes (defined in the class itself), each once."""
    seen: dict[int, str] = {}
    out: dict[str, object] = {}
    for mod in api_modules():
        module = importlib.import_module(mod)
        for name in module.__all__:
            obj = getattr(module, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)) or not ours(obj) \
                    or id(obj) in seen:
                continue
            qual = f"{obj.__module__}.{obj.__qualname__}"
            seen[id(obj)] = qual
            out[qual] = obj
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    if isinstance(member, (staticmethod, classmethod)):
                        member = member.__func__
                    if inspect.isfunction(member) or isinstance(member, property):
                        out[f"{qual}.{attr}"] = member
    return out


OBJECTS = api_objects()

#: The main entry points: each has an ``Examples`` section that runs.
EXAMPLES = [
    "lti.assessment.evaluate", "lti.norm.rms", "lti.norm.rms_batch", "lti.model.statespace",
    "lti.sweep.sweep", "lti.swarm.optimize", "lti.swarm.tune",
    "lti.problem.DesignProblem", "lti.presets.resolve_layout", "lti.road.Road.iso",
    "lti.vehicle.HalfCar", "lti.network.Network", "lti.network.Strut", "lti.modes.modes",
    "lti.transient.event_response", "lti.event_metrics.event_metrics",
    "lti.pareto.pareto", "lti.catalogue.enumerate_networks",
    "nonlinear.simulator.driver.simulate", "nonlinear.linearise.linearise",
    "nonlinear.fluid_inerter.fluid_for",
]


# -- parsing -----------------------------------------------------------------------------------


def parse(obj: object) -> tuple[npd.NumpyDocString, list[str]]:
    """numpydoc's reading of the docstring and the warnings its parser gave."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if inspect.isclass(obj):
            doc = npd.ClassDoc(obj, doc=own_doc(obj), config={"show_class_members": False})
        elif isinstance(obj, property):
            doc = npd.ObjDoc(obj, doc=own_doc(obj))
        else:
            doc = npd.FunctionDoc(obj)
    return doc, [str(w.message) for w in caught]


def own_doc(obj: object) -> str:
    """The object's own docstring, cleaned: not a base class's (``inspect.getdoc`` falls back
    to ``Exception``'s), not the signature :mod:`dataclasses` writes when there is none."""
    raw = getattr(obj, "__doc__", None)
    if inspect.isclass(obj):
        raw = vars(obj).get("__doc__")
        if raw and dataclasses.is_dataclass(obj) and raw.startswith(f"{obj.__name__}("):
            raw = None  # written by @dataclass
    elif raw is None and (inspect.isfunction(obj) or isinstance(obj, property)):
        raw = inspect.getdoc(obj)  # a method may inherit its base's documentation
    return inspect.cleandoc(raw) if raw else ""


def documented(doc: npd.NumpyDocString, *sections: str) -> dict[str, npd.Parameter]:
    """Name -> entry, with ``a, b : float`` split and ``*args``/``**kwargs`` as written."""
    out = {}
    for section in sections:
        for par in doc[section]:
            for name in par.name.split(","):
                out[name.strip()] = par
    return out


def kwargs_keys(func: Callable, var: str) -> set[str]:
    """The keys a function reads from its ``**var`` by name (python-control's rule)."""
    try:
        source = inspect.getsource(func)
    except (OSError, TypeError):
        return set()
    keys = re.findall(var + r"(?:\[|\.pop\(|\.get\()['\"](\w+)['\"]", source)
    return {k for k in keys if not k.startswith("_")}


# -- the rules ---------------------------------------------------------------------------------


def parameter_problems(func: Callable, doc: npd.NumpyDocString, skip_first: bool) -> list[str]:
    """What is wrong between a signature and the ``Parameters`` of its docstring."""
    problems = []
    params = list(inspect.signature(func).parameters.values())
    if skip_first and params:
        params = params[1:]  # self or cls
    have = documented(doc, "Parameters", "Other Parameters")
    has_var_keyword = False
    for p in params:
        if p.name.startswith("_"):
            continue
        if p.kind is p.VAR_POSITIONAL:
            if f"*{p.name}" not in have:
                problems.append(f"*{p.name} is not documented")
        elif p.kind is p.VAR_KEYWORD:
            has_var_keyword = True
            if f"**{p.name}" in have:
                continue
            for key in sorted(kwargs_keys(func, p.name) - set(have)):
                problems.append(f"keyword {key!r} (read from **{p.name}) is not documented")
        elif p.name not in have:
            problems.append(f"parameter {p.name!r} is not documented")
    names = {p.name for p in params} | {f"*{p.name}" for p in params} \
        | {f"**{p.name}" for p in params}
    if not has_var_keyword:
        for name in have:
            if name not in names:
                problems.append(f"{name!r} is documented but not in the signature")
    for name, par in have.items():
        if not par.type.strip():
            problems.append(f"parameter {name!r} has no type")
        if not "".join(par.desc).strip():
            problems.append(f"parameter {name!r} has no description")
    return problems


def returns_problems(func: Callable, doc: npd.NumpyDocString) -> list[str]:
    ret = inspect.signature(func).return_annotation
    says_none = ret in (None, "None")
    if inspect.isgeneratorfunction(inspect.unwrap(func)):  # a contextmanager's too
        return [] if doc["Yields"] else ["a generator without a Yields section"]
    if not says_none and not doc["Returns"]:
        return [f"returns {ret if ret is not inspect.Signature.empty else 'a value'} "
                "but has no Returns section"]
    if says_none and doc["Returns"]:
        return ["is annotated -> None but has a Returns section"]
    return []


def field_problems(cls: type, doc: npd.NumpyDocString) -> list[str]:
    """A dataclass or a named tuple: every field documented, nothing else."""
    if dataclasses.is_dataclass(cls):
        fields = [f.name for f in dataclasses.fields(cls)]
        init = {f.name for f in dataclasses.fields(cls) if f.init}
    else:
        fields = list(cls._fields)  # type: ignore[attr-defined]
        init = set(fields)
    init |= {n for n in inspect.signature(cls).parameters}
    params, attrs = documented(doc, "Parameters"), documented(doc, "Attributes")
    problems = [f"field {f!r} is documented under neither Attributes nor Parameters"
                for f in fields if not f.startswith("_") and f not in params | attrs]
    problems += [f"{n!r} is under Parameters but is not a constructor argument"
                 for n in params if n not in init]
    problems += [f"{n!r} is under Attributes but is not an attribute of the class"
                 for n in attrs if n not in fields and not hasattr(cls, n)]
    for name, par in (params | attrs).items():
        if not par.type.strip():
            problems.append(f"{name!r} has no type")
        if not "".join(par.desc).strip():
            problems.append(f"{name!r} has no description")
    return problems


def constructor_problems(cls: type, doc: npd.NumpyDocString) -> list[str]:
    """A plain class: its constructor's arguments under the class's ``Parameters``."""
    init = next((vars(c)[m] for c in cls.__mro__ if ours(c)
                 for m in ("__init__", "__new__") if m in vars(c)), None)
    if init is None:
        return []
    if isinstance(init, staticmethod):
        init = init.__func__
    problems = parameter_problems(init, doc, skip_first=True)
    attrs = documented(doc, "Attributes")
    for name, par in attrs.items():
        if not "".join(par.desc).strip():
            problems.append(f"attribute {name!r} has no description")
    return problems


def problems_of(qual: str, obj: object) -> list[str]:
    text = own_doc(obj)
    if not text.strip():
        return ["has no docstring"]
    try:
        doc, caught = parse(obj)
    except Exception as exc:  # numpydoc refuses a malformed section with ValueError
        return [f"numpydoc cannot parse the docstring: {exc}"]
    problems = [f"numpydoc warns: {w}" for w in caught]
    if len(doc["Summary"]) != 1:
        problems.append(f"the summary is {len(doc['Summary'])} lines, not one")
    if isinstance(obj, property):
        return problems
    if inspect.isclass(obj):
        if doc["Returns"]:
            problems.append("a class with a Returns section")
        if dataclasses.is_dataclass(obj) or hasattr(obj, "_fields"):
            problems += field_problems(obj, doc)
        else:
            problems += constructor_problems(obj, doc)
        return problems
    owner = qual.rsplit(".", 1)[0]
    cls = OBJECTS.get(owner)
    member = vars(cls).get(obj.__name__) if inspect.isclass(cls) else None
    method = inspect.isclass(cls) and not isinstance(member, staticmethod)
    problems += parameter_problems(obj, doc, skip_first=method)
    problems += returns_problems(obj, doc)
    return problems


# -- the tests ---------------------------------------------------------------------------------


def test_the_walk_sees_the_api():
    assert {"lti.assessment.evaluate", "lti.norm.UnstableDesignError", "lti.road.Road.iso",
            "nonlinear.simulator.driver.simulate", "lti.vehicle.HalfCar"} <= set(OBJECTS)
    assert not any(q.startswith("lti.app") for q in OBJECTS)
    assert len(OBJECTS) > 300


@pytest.mark.parametrize("qual", sorted(OBJECTS))
def test_docstring(qual):
    problems = problems_of(qual, OBJECTS[qual])
    assert not problems, f"{qual}:\n  " + "\n  ".join(problems)


@pytest.mark.parametrize("qual", EXAMPLES)
def test_main_entry_points_have_examples(qual):
    doc, _ = parse(OBJECTS[qual])
    assert any(line.lstrip().startswith(">>>") for line in doc["Examples"]), \
        f"{qual} has no Examples section with a doctest"


@pytest.mark.parametrize("mod", all_modules())
def test_every_module_has_a_docstring(mod):
    path = ROOT / Path(*mod.split("."))
    path = path / "__init__.py" if path.is_dir() else path.with_suffix(".py")
    import ast

    assert ast.get_docstring(ast.parse(path.read_text())), f"{mod} has no module docstring"


# -- the checker sees what it should -----------------------------------------------------------


def _planted(x: float, y: int = 1) -> float:
    """Plant one documented parameter and one not.

    Parameters
    ----------
    x : float
        A length, m.
    z : float
        Not in the signature.
    """
    return x


def _wrong_section(x: float) -> None:
    """Plant a malformed section.

    Paramters
    ---------
    x : float
        A length, m.
    """


@dataclasses.dataclass(frozen=True)
class _PlantedFields:
    """Plant an undocumented field.

    Attributes
    ----------
    a : float
        A mass, kg.
    """

    a: float
    b: float


def test_the_checker_sees_planted_faults():
    found = problems_of("tests._planted", _planted)
    assert "parameter 'y' is not documented" in found
    assert "'z' is documented but not in the signature" in found
    assert any("no Returns" in p for p in found)
    assert any("numpydoc warns" in p or "cannot parse" in p
               for p in problems_of("tests._wrong_section", _wrong_section))
    assert problems_of("tests._PlantedFields", _PlantedFields) == [
        "field 'b' is documented under neither Attributes nor Parameters"]
    assert problems_of("tests.undocumented", lambda: None) == ["has no docstring"]
