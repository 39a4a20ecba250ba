"""The presets S0-S3b against the paper's Table 3, typed in from the paper's text.

Reference: ``../shared/paper/half-car-fluid-inerter.txt`` (relative to the repository),
Table 3 "parameters optimization results", lines 207-208:

    S_0: k_f = 17000 N/m, c_f = 2500 Ns/m, k_r = 22000 N/m, c_r = 2000 Ns/m
    S_1: k_1f = 10000 N/m, c_1f = 1759 Ns/m, b_1f = 800 kg,
         k_1r = 10000 N/m, c_1r = 1325 Ns/m, b_1r = 455 kg
    S_2: k_21f = 10000 N/m, k_22f = 1000 N/m, c_2f = 1572 Ns/m, b_2f = 800 kg,
         k_21r = 10000 N/m, k_22r = 1000 N/m, c_2r = 1656 Ns/m, b_2r = 800 g (read as kg)
    S_3: k_31f = 10000 N/m, k_32f = 12469 N/m, c_3f = 1737 Ns/m, b_3f = 343 kg,
         k_31r = 10000 N/m, k_32r = 1000 N/m, c_3r = 1588 Ns/m, b_3r = 445 kg

The layouts are from section 2.2 (line 53): S1 "the inerter b_1 is in series with the
damping c_1, and then they are connected with spring k_1 in parallel"; S2 "connecting in
parallel the damping c_2, main spring k_21 and the inerter b_2 while there is an auxiliary
spring k_22 connecting in series with b_2"; S3 "the inerter b_3 connected in series with
the auxiliary spring k_32 and damping c_3 and then connected in parallel with main spring
k_31", read both ways (NOTES 4).  Our names: main spring k or k1, auxiliary spring k2.
"""

import re
from pathlib import Path

import pytest
import sympy as sp

from lti.network import Network
from lti.presets import LAYOUTS, layout
from lti.scenario import Scenario
from lti.suspension import Suspension

PAPER = Path(__file__).resolve().parents[1] / ".." / "shared" / "paper" / \
    "half-car-fluid-inerter.txt"

# Table 3, typed from lines 207-208 of the paper (b_2r = "800 g" is 800 kg, NOTES 5)
TABLE3 = {
    "S0": ({"k": 17000, "c": 2500}, {"k": 22000, "c": 2000}),
    "S1": ({"k": 10000, "c": 1759, "b": 800}, {"k": 10000, "c": 1325, "b": 455}),
    "S2": ({"k1": 10000, "k2": 1000, "c": 1572, "b": 800},
           {"k1": 10000, "k2": 1000, "c": 1656, "b": 800}),
    "S3": ({"k1": 10000, "k2": 12469, "c": 1737, "b": 343},
           {"k1": 10000, "k2": 1000, "c": 1588, "b": 445}),
}
# the paper's symbol (without the axle letter) of each of our element names, per layout
SYMBOLS = {
    "S0": {"k": "k_", "c": "c_"},
    "S1": {"k": "k_1", "c": "c_1", "b": "b_1"},
    "S2": {"k1": "k_21", "k2": "k_22", "c": "c_2", "b": "b_2"},
    "S3": {"k1": "k_31", "k2": "k_32", "c": "c_3", "b": "b_3"},
}


@pytest.mark.parametrize("name, row", [("S0", "S0"), ("S1", "S1"), ("S2", "S2"), ("S3", "S3"),
                                       ("S3b", "S3")])
def test_presets_carry_table_3(name, row):
    lay = LAYOUTS[name]
    front, rear = TABLE3[row]
    assert lay.front.as_dict() == front and lay.rear.as_dict() == rear
    assert set(lay.network.names) == set(front)


def test_typed_table_3_is_the_papers_text():
    """The typed TABLE3 above against lines 207-208 of the paper, parsed."""
    if not PAPER.exists():
        pytest.skip(f"paper text not found at {PAPER}")
    lines = PAPER.read_text().splitlines()
    text = lines[206] + lines[207]  # lines 207-208 (1-based)
    assert text.startswith("S_0") and "Table 3" in lines[204]
    found = {f"{m[1]}_{m[2]}{m[3]}": (float(m[4]), m[5]) for m in re.finditer(
        r"\$([kcb])_\{?(\d*)([fr])\}? = (\d+)(N/m|Ns/m|kg|g)\$", text)}
    assert len(found) == 4 + 6 + 8 + 8
    units = {"k": "N/m", "c": "Ns/m", "b": "kg"}
    for row, (front, rear) in TABLE3.items():
        for axle, values in (("f", front), ("r", rear)):
            for ours, value in values.items():
                value_txt, unit = found[SYMBOLS[row][ours] + axle]
                assert value_txt == value, (row, ours, axle)
                if (row, ours, axle) == ("S2", "b", "r"):
                    assert unit == "g"  # the typo of NOTES 5
                else:
                    assert unit == units[ours[0]]


def test_layout_expressions():
    # section 2.2 (line 53), in our grammar
    assert LAYOUTS["S0"].network.expression == "k | c"
    assert LAYOUTS["S1"].network.expression == "k | (b - c)"
    assert LAYOUTS["S2"].network.expression == "k1 | c | (b - k2)"
    assert LAYOUTS["S3"].network.expression == "k1 | (b - k2 - c)"
    assert LAYOUTS["S3b"].network.expression == "k1 | (b - (k2 | c))"
    assert all(lay.name == key for key, lay in LAYOUTS.items())
    assert set(LAYOUTS) == {"S0", "S1", "S2", "S3", "S3b"}


def test_s3_readings_by_hand():
    """S3 (all in series) and S3b (inerter in series with k2 | c) admittances, by hand."""
    s = sp.Symbol("s")
    k1, b, k2, c = (sp.Symbol(n, positive=True) for n in ("k1", "b", "k2", "c"))
    s3 = k1 / s + 1 / (1 / (b * s) + s / k2 + 1 / c)
    s3b = k1 / s + 1 / (1 / (b * s) + 1 / (k2 / s + c))
    assert sp.simplify(LAYOUTS["S3"].network.admittance(s) - s3) == 0
    assert sp.simplify(LAYOUTS["S3b"].network.admittance(s) - s3b) == 0
    assert sp.simplify(s3 - s3b) != 0  # two different networks


def test_layout_lookup_and_errors():
    assert layout("S1") is LAYOUTS["S1"]
    assert layout("S3b").network == Network("k1 | (b - (k2 | c))")
    msg = (r"unknown layout 'S9': presets are S0, S1, S2, S3, S3b, or give a network "
           r"expression such as 'k \| \(b - c\)'")
    with pytest.raises(ValueError, match=msg):
        layout("S9")
    assert layout("s3B") is LAYOUTS["S3b"]  # names match in any case (issue 8)
    with pytest.raises(ValueError, match=re.escape("unknown layout 'k | c'")):
        layout("k | c")  # an expression is not a preset name


# -- one resolver for every entry point (lti.presets.resolve_layout) -------------------

SPELLINGS = ("s1", "S1", " S1 ")


@pytest.mark.parametrize("text", SPELLINGS)
def test_resolver_accepts_any_case_and_blanks(text):
    from lti.presets import resolve_layout

    r = resolve_layout(text)
    assert r.name == "S1" and r.network == LAYOUTS["S1"].network and r.preset is LAYOUTS["S1"]
    assert layout(text) is LAYOUTS["S1"]


def test_resolver_has_one_message_for_every_entry_point():
    from lti.presets import resolve_layout

    with pytest.raises(ValueError, match=r"layout 'S9' is neither a preset \(S0, S1, S2, S3, "
                                         r"S3b\) nor a network expression: unknown element"):
        resolve_layout("S9")
    with pytest.raises(TypeError, match="layout must be a preset name"):
        resolve_layout(3)
    assert resolve_layout("k | (b - c)").name is None


TINY = dict(particles=4, iterations=2)


@pytest.mark.parametrize("text", SPELLINGS)
def test_every_library_entry_point_takes_any_spelling(text):
    from lti.norm import rms
    from lti.pareto import pareto
    from lti.road import Road
    from lti.search import catalogue
    from lti.swarm import PSOOptions, optimize
    from lti.sweep import sweep
    from lti.vehicle import HalfCar
    from nonlinear.device_geometry import design_inerter
    from nonlinear.fluid_tuning import LinearisedFluid

    opts = PSOOptions(**TINY)
    s1 = Suspension("S1")
    assert Suspension(text) == s1 and Suspension(text).layout == "S1"
    assert rms(HalfCar(), text, "A", 10.0) == rms(HalfCar(), s1, "A", 10.0)
    grid = Scenario.grid(["A"], [10.0])
    assert sweep(text, grid).to_dict() == sweep(s1, grid).to_dict()
    assert optimize(text, options=opts, progress=False).problem.network == \
        LAYOUTS["S1"].network
    assert pareto(text, ["body_acc", "pitch_acc"], points=1, options=opts) \
        .problem.network == LAYOUTS["S1"].network
    assert catalogue([text], options=opts, restarts=1, max_restarts=1, workers=1).rows[0] \
        .network == LAYOUTS["S1"].network.expression
    assert optimize(text, options=opts, progress=False, model=LinearisedFluid()).problem.network \
        == LAYOUTS["S1"].network
    try:
        design_inerter(text, Scenario(road=Road.iso("A")), options=opts)
    except ValueError as e:  # a tiny search may find no buildable device; never the layout
        assert "layout" not in str(e) and "unknown element" not in str(e), e


@pytest.mark.parametrize("command", ["check", "sweep", "optimize", "pareto",
                                     pytest.param("bode", marks=pytest.mark.slow), "psd",
                                     pytest.param("simulate", marks=pytest.mark.slow),
                                     "design-inerter"])  # the two slow ones: 2 s, test-slow
def test_every_command_takes_any_spelling(command, tmp_path, capsys):
    from lti.app.cli import main

    extra = {"check": [], "sweep": ["--speeds", "10"],
             "optimize": ["--particles", "4", "--iterations", "2"],
             "pareto": ["--particles", "4", "--iterations", "2", "--points", "1",
                        "--workers", "1"],
             "bode": ["--out", str(tmp_path / "b.png")],
             "psd": ["--out", str(tmp_path / "p.csv")],
             "simulate": ["--duration", "2"],
             "design-inerter": ["--particles", "4", "--iterations", "2", "--restarts", "1",
                                "--duration", "0"]}[command]
    for text in SPELLINGS:
        code = main([command, "--layout", text, *extra])
        err = capsys.readouterr().err
        assert "layout" not in err and "unknown element" not in err, (text, err)
        assert code in (0, 2), err  # 2 only for a tiny design search that found nothing
