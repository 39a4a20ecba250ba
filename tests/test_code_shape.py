"""The shape issue 24 set for the code, enforced: one way to pass a design, a scenario as a
value, run policy in the command line, a thin application layer.

The measures (issue 24, "Measures"): at most 8 functions keep the per-axle five-argument
convention ``(front, front_params, rear, rear_params)`` (the numerical kernels); no
``objective_kwargs``; no library verb takes ``force`` or raises ``BudgetExceeded`` (the
command line's :mod:`lti.app.policy` decides); ``lti/app`` holds at most 5,000 code lines
(not docstrings, comments or blank lines).
"""

from __future__ import annotations

import ast
import functools
import io
import tokenize
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The kernels that may keep per-axle arrays (issue 24 allows at most 8).
KERNELS = {"design_batch", "design_arrays", "build_model", "_groups", "event_response_batch",
           "linearise_batch"}
#: The ceiling of lti/app's code lines.  Issue 24's target was 5,000, met at 4,987 and held
#: through issue 25; issue 26 adds ``halfcar bounds`` (45 lines), ``make limits`` (100) and
#: its bench section (38), each a thin caller of lti.bounds (no computation in lti/app), so
#: the ceiling moved to 5,200 with this reason (see the CHANGELOG); then to 5,250 for the
#: issue's bench of the whole six-element catalogue on 1 and 2 workers and on Dask
#: (``make bench-six``, 40 lines: a Dask cluster's start and a table); then to 5,550 for
#: issue 27's full car (``make fullcar``'s maker with its pothole and bars tables, about
#: 140 lines, a thin caller of lti.optimize, lti.evaluate and lti.event; its two bench
#: sections, 80; ``--coherence``, ``--side``, ``--anti-roll*`` and ``vehicle --full``), and
#: to 5,600 for the fixes of a new-user trial of it (five commands refusing a full car in one
#: line, the options' own checks and messages, the saved design's anti-roll networks), and
#: to 5,650 for issue 27's fluid inerters on four corners: their bench section (the
#: linearisation and the simulator beside the half car's, 45 lines) and ``make fullcar``'s
#: fluid table (linearised, simulated, the pothole's flight: 25), thin callers of
#: nonlinear's linearise, simulate and event_fluid; simulate's ``--anti-roll`` and the
#: verify line's coherence and bars.
#: The ratchet below still stops any growth beyond its slack without a reason written here.
APP_CODE_LINES_MAX = 5650


@functools.cache
def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text())


def _functions(*packages):
    for pkg in packages:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            for node in ast.walk(_tree(path)):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    yield path, node


def _params(node) -> list[str]:
    a = node.args
    return [x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)]


def test_at_most_eight_functions_take_per_axle_arrays():
    five = sorted(f"{p.relative_to(ROOT)}:{n.name}" for p, n in _functions("lti", "nonlinear")
                  if {"front_params", "rear_params"} <= set(_params(n)))
    assert len(five) <= 8, five
    assert {s.rsplit(":", 1)[1] for s in five} <= KERNELS, five


def test_no_objective_kwargs():
    hits = [str(p.relative_to(ROOT)) for pkg in ("lti", "nonlinear", "tests", "docs")
            for p in sorted((ROOT / pkg).rglob("*.py"))
            if "objective_kwargs" in p.read_text() and p.name != "test_code_shape.py"]
    assert not hits, hits


def _flag(node, name: str) -> bool:
    """Whether ``node`` takes a keyword ``name`` with a True/False default (a run-policy
    switch; a ``force`` array of the physics is no such thing)."""
    a = node.args
    pairs = [*zip(a.args[len(a.args) - len(a.defaults):], a.defaults),
             *zip(a.kwonlyargs, a.kw_defaults)]
    return any(p.arg == name and isinstance(d, ast.Constant) and isinstance(d.value, bool)
               for p, d in pairs)


def test_library_verbs_take_no_force_and_never_refuse():
    lib = [(p, n) for p, n in _functions("lti", "nonlinear") if "app" not in p.parts]
    forced = [f"{p.relative_to(ROOT)}:{n.name}" for p, n in lib if _flag(n, "force")]
    assert not forced, forced
    refusing: list[str] = []
    for pkg in ("lti", "nonlinear"):
        for path in sorted((ROOT / pkg).rglob("*.py")):
            if "app" in path.relative_to(ROOT).parts:
                continue
            for node in ast.walk(_tree(path)):
                names = ({a.name for a in node.names} if isinstance(node, ast.ImportFrom)
                         else {node.id} if isinstance(node, ast.Name) else set())
                if names & {"BudgetExceeded", "refuse", "refuser"}:
                    refusing.append(str(path.relative_to(ROOT)))
    assert not refusing, refusing


def _code_lines(path: Path) -> int:
    src = path.read_text()
    docs = set()
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(
                    getattr(body[0], "value", None), ast.Constant) \
                    and isinstance(body[0].value.value, str):
                docs.update(range(body[0].lineno, body[0].end_lineno + 1))
    skip = (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
            tokenize.ENDMARKER)
    lines = set()
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type not in skip:
            lines.update(range(tok.start[0], tok.end[0] + 1))
    return len(lines - docs)


def test_code_lines_counts_code_only(tmp_path):
    # a known snippet: 2 code lines (the def and the return), not its docstring or comment
    probe = tmp_path / "probe.py"
    probe.write_text('def f():\n    """Doc.\n\n    More.\n    """\n    # note\n\n'
                     '    return (1 +\n            2)\n')
    assert _code_lines(probe) == 3


#: lti/app's code lines when this test was last run against its target (issue 24: 7,248 at
#: the start of the work; 4,897 with the report makers' prose in their templates; 4,987 with
#: issue 25's options --baseline, --design, --save, --damper-asymmetry and make realcar;
#: 5,186 with issue 26's halfcar bounds, make limits and its bench section; 5,241 with
#: make bench-six and the catalogue's "up to" estimate; 5,566 with issue 27's make fullcar,
#: its benches, --coherence, --side, --anti-roll, vehicle --full and the trial's fixes;
#: 5,624 with its fluid inerters on four corners: their bench and report sections).
APP_CODE_LINES_NOW = 5624


def test_application_layer_is_thin():
    total = sum(_code_lines(p) for p in sorted((ROOT / "lti" / "app").rglob("*.py")))
    assert total <= APP_CODE_LINES_MAX, total


def test_the_application_layer_does_not_grow_back():
    """A ratchet under the target: no change may add code lines to lti/app (a little slack
    for a fix) without moving :data:`APP_CODE_LINES_NOW`."""
    total = sum(_code_lines(p) for p in sorted((ROOT / "lti" / "app").rglob("*.py")))
    assert total <= APP_CODE_LINES_NOW + 50, total
