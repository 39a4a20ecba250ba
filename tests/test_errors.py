"""lti.errors: one hierarchy for what a user can get wrong, mapped to exit statuses by type.

Before issue 24 the command line chose exit 2 by the file of the traceback's last frame, so a
``ValueError`` raised by numpy inside our own frame (``float("x")``) passed as "bad input"
and a refusal raised in a helper outside the packages passed as a bug.
"""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli

import lti.app.cli.cmd_info as cmd_info
from lti.errors import InputError, InputTypeError, RunIncomplete

ROOT = Path(__file__).resolve().parents[1]


def _bare_raises(path: Path, root: Path = ROOT) -> list[str]:
    """``raise ValueError(...)`` / ``raise TypeError(...)`` (or ``return`` of one) in a file."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        value = node.exc if isinstance(node, ast.Raise) else (
            node.value if isinstance(node, ast.Return) else None)
        if isinstance(value, ast.Call) and isinstance(value.func, ast.Name) \
                and value.func.id in ("ValueError", "TypeError"):
            found.append(f"{path.relative_to(root)}: {node.lineno}: {value.func.id}")
    return found


def test_no_bare_value_or_type_errors_in_the_packages():
    files = sorted((ROOT / "lti").rglob("*.py")) + sorted((ROOT / "nonlinear").rglob("*.py"))
    assert len(files) > 50
    bare = [hit for f in files for hit in _bare_raises(f)]
    assert not bare, "raise InputError / InputTypeError (lti.errors) instead:\n" + "\n".join(bare)


def test_the_scan_finds_a_planted_bare_raise(tmp_path):
    planted = tmp_path / "planted.py"
    planted.write_text("def f(x):\n    if x:\n        raise ValueError('x')\n"
                       "    return TypeError('y')\n")
    hits = sorted(h.split(": ", 1)[1] for h in _bare_raises(planted, tmp_path))
    assert hits == ["3: ValueError", "4: TypeError"]


def test_hierarchy():
    assert issubclass(InputError, ValueError) and issubclass(InputTypeError, TypeError)
    assert issubclass(InputTypeError, InputError) and issubclass(RunIncomplete, RuntimeError)
    from lti.app.policy import BudgetExceeded
    from lti.norm import UnstableDesignError
    from lti.problem import Infeasible
    from lti.search import CatalogueIncomplete
    from nonlinear.linearise import LinearisationError
    for cls in (UnstableDesignError, Infeasible, BudgetExceeded, LinearisationError):
        assert issubclass(cls, InputError), cls
    assert issubclass(CatalogueIncomplete, RunIncomplete)


def _raising(exc):
    def command(args):
        raise exc
    return command


@pytest.mark.parametrize("exc", [InputError("speed must be positive, got -1"),
                                 InputTypeError("speed must be a number, got 'x'")])
def test_input_errors_exit_2_with_one_line(capsys, monkeypatch, exc):
    monkeypatch.setattr(cmd_info, "cmd_roads", _raising(exc))
    code, out, err = run_cli(capsys, "roads")
    assert code == 2 and out == "" and err == f"halfcar: error: {exc}\n"


def test_a_run_incomplete_exits_1_with_its_message(capsys, monkeypatch):
    monkeypatch.setattr(cmd_info, "cmd_roads", _raising(RunIncomplete("2 of 9 kept")))
    code, _, err = run_cli(capsys, "roads")
    assert code == 1 and err == "halfcar: error: 2 of 9 kept\n"


def _numpy_value_error(args):
    np.linalg.cholesky(-np.eye(2))  # LinAlgError, a ValueError raised inside numpy


def _builtin_value_error(args):
    float("x")  # raised in this (our own) frame: the path rule counted it as bad input


@pytest.mark.parametrize("command", [_numpy_value_error, _builtin_value_error,
                                     _raising(RuntimeError("no"))])
def test_other_errors_are_reported_as_bugs(capsys, monkeypatch, command):
    monkeypatch.setattr(cmd_info, "cmd_roads", command)
    code, _, err = run_cli(capsys, "roads")
    assert code == 1 and err.startswith("halfcar: internal error: ") and "bug" in err
    assert err.count("\n") == 1
