"""``make fullcar`` (lti.app.reports.fullcar): the vehicle file, the table's J beside the
half car's, the pothole table and the re-check commands, with short tunings (the real ones
run in ``make fullcar``)."""

import re
import shlex

import pytest

import lti
from lti.app.cli.parser import main
from lti.app.reports import fullcar
from lti.full_car import FullCar
from lti.swarm import PSOOptions


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    quick = lti.optimize

    def short(*args, **kw):  # a short swarm: the report's arithmetic, not the optimum
        return quick(*args, options=PSOOptions(particles=8, iterations=15), restarts=1,
                     max_restarts=1, **kw)

    mp = pytest.MonkeyPatch()
    mp.setattr(fullcar.lti, "optimize", short)
    mp.setattr(fullcar, "FLUID_SECONDS", 60.0)  # a short simulation: the report's wiring
    out = tmp_path_factory.mktemp("reports")
    networks = ("S0", "S1")
    results = fullcar.compute(networks)
    fullcar.build(out, results, networks, fullcar.fluid_rows(results, networks))
    mp.undo()
    return out


def test_the_vehicle_file_is_the_stated_car(report):
    assert lti.read_vehicle(report / fullcar.CAR_FILE) == FullCar()


def _table(text):
    part = text.split("## J of each network")[1].split("\n## ")[0]
    return {m[0]: [float(x) for x in re.findall(r"[0-9.]+", m[1])]
            for m in re.findall(r"^\| (S\d) \|(.*)$", part, flags=re.M)}


def test_the_half_car_and_identical_tracks_agree(report):
    """The same problem tuned twice (the half car, equal weights; the full car, identical
    tracks): the report's two columns agree (the maker's own consistency check)."""
    for row in _table((report / "fullcar.md").read_text()).values():
        assert row[0] == pytest.approx(row[1], abs=2e-4)


def test_every_recheck_command_prints_the_reports_J(report, capsys, monkeypatch):
    """Each command, run by the CLI beside the report, prints the isotropic column's J."""
    text = (report / "fullcar.md").read_text()
    table = _table(text)
    commands = re.findall(r"^  (halfcar check .*)$", text, flags=re.M)
    assert len(commands) == 2
    monkeypatch.chdir(report.parent)
    for cmd, net in zip(commands, ("S0", "S1")):
        argv = shlex.split(cmd.replace("reports/", f"{report.name}/"))[1:]
        assert main(argv) == 0
        out = capsys.readouterr().out
        J = float(re.search(r"^J \(.*\): ([0-9.]+)$", out, flags=re.M)[1])
        assert J == pytest.approx(table[net][2], abs=1e-4)


def test_the_pothole_table_is_the_event_commands(report):
    """The pothole row of S0 against ``lti.event`` run directly on its printed design."""
    text = (report / "fullcar.md").read_text()
    part = text.split("## A pothole under the left wheels")[1].split("\n## ")[0]
    row = re.search(r"^\| S0 \| ([0-9.]+) \|", part, flags=re.M)
    cmd = re.findall(r"^  (halfcar check .*)$", text, flags=re.M)[0]
    argv = shlex.split(cmd)
    front = dict(kv.split("=") for kv in argv[argv.index("--front") + 1].split(","))
    rear = dict(kv.split("=") for kv in argv[argv.index("--rear") + 1].split(","))
    design = lti.Suspension("k | c", {k: float(v) for k, v in front.items()},
                            {k: float(v) for k, v in rear.items()})
    m = fullcar._pothole(FullCar(), design, "left")
    assert float(row[1]) == pytest.approx(m["roll_acc"]["peak"], abs=1e-3)


def test_the_bars_table_repeats_the_struts_alone_column(report):
    """The bars table's 'struts alone' column is the main table's isotropic column, and
    every tuned bar lies within lti.problem.ANTI_ROLL_BOUNDS (kN m/rad)."""
    text = (report / "fullcar.md").read_text()
    part = text.split("## The anti-roll bars tuned with the struts")[1].split("\n## ")[0]
    rows = {m[0]: [float(x) for x in re.findall(r"[0-9.]+", m[1])]
            for m in re.findall(r"^\| (S\d) \|(.*)$", part, flags=re.M)}
    table = _table(text)
    lo, hi = (v / 1e3 for v in lti.problem.ANTI_ROLL_BOUNDS["spring"])
    for net, row in rows.items():
        assert row[0] == pytest.approx(table[net][2], abs=1e-4)
        assert lo * (1 - 1e-3) <= row[2] <= hi and lo * (1 - 1e-3) <= row[3] <= hi


def test_the_fluid_table_is_the_fluid_check_and_the_simulation(report, capsys, monkeypatch):
    """The fluid row of S1: its linearised J is what ``halfcar check --fluid geometry``
    prints for the re-check command's design, and the simulated roll and body acceleration
    lie within the Gaussian closure's 3 % plus twice their 95 % half-width of the
    linearised ones (an independent computation: the time simulation)."""
    text = (report / "fullcar.md").read_text()
    part = text.split("## Fluid inerters on the four corners")[1].split("\n## ")[0]
    row = re.search(r"^\| S1 \|(.*)$", part, flags=re.M)[1].split("|")
    cells = [c.strip() for c in row if c.strip()]
    J = float(cells[1])
    roll_lin, body_lin = float(cells[3]), float(cells[5])
    roll_sim, roll_ci = (float(x) for x in cells[4].split(" ± "))
    body_sim, body_ci = (float(x) for x in cells[6].split(" ± "))
    assert "S0" not in re.findall(r"^\| (S\d) \|", part, flags=re.M)  # no inerter
    cmd = re.findall(r"^  (halfcar check .*)$", text, flags=re.M)[1]
    monkeypatch.chdir(report.parent)
    argv = shlex.split(cmd.replace("reports/", f"{report.name}/"))[1:] + ["--fluid",
                                                                           "geometry"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert float(re.search(r"^J \(.*\): ([0-9.]+)$", out, flags=re.M)[1]) == \
        pytest.approx(J, abs=1e-4)
    assert abs(roll_sim - roll_lin) <= 0.03 * roll_lin + 2 * roll_ci
    assert abs(body_sim - body_lin) <= 0.03 * body_lin + 2 * body_ci
