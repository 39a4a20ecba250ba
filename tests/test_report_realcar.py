"""``make realcar`` (lti.app.reports.realcar): the cars' vehicle files, the table's J and the
re-check commands, with short tunings (the real ones run in ``make realcar``)."""

import re
import shlex

import pytest

import lti
from lti.app.cli.parser import main
from lti.app.reports import realcar
from lti.swarm import PSOOptions


@pytest.fixture
def report(tmp_path, monkeypatch):
    quick = lti.optimize

    def short(*args, **kw):  # a short swarm: the report's arithmetic, not the optimum
        return quick(*args, options=PSOOptions(particles=8, iterations=15), restarts=1, **kw)

    monkeypatch.setattr(realcar.lti, "optimize", short)
    monkeypatch.setattr(realcar, "CARS", (realcar.CARS[0], realcar.CARS[3]))  # and a seat
    networks = ("S0", "S1")
    realcar.build(tmp_path, realcar.compute(networks), networks)
    return tmp_path


def test_the_vehicle_files_are_the_stated_cars(report):
    for _, name, keys in realcar.CARS[1:]:
        assert lti.HalfCar.from_toml(report / name) == lti.HalfCar(**keys)


def test_every_recheck_command_prints_the_reports_J(report, capsys, monkeypatch):
    """Each command, run by the CLI in the report's folder, prints the J of its cell."""
    text = (report / "realcar.md").read_text()
    first = text.split("## J and rank")[1].split("\n## ")[0]
    table = {m[0]: re.findall(r"([0-9.]+) \(\d+\)", m[1])
             for m in re.findall(r"^\| (S\d) \|(.*)$", first, flags=re.M)}
    commands = re.findall(r"^  (halfcar check .*)$", text, flags=re.M)
    assert len(commands) == 2 * 2 and table.keys() == {"S0", "S1"}
    cells = [table[net][i] for i in range(2) for net in ("S0", "S1")]  # cars outer
    monkeypatch.chdir(report.parent)
    seat = {m[0]: m[1:] for m in re.findall(r"^\| (S\d) \| ([0-9.]+) \| ([0-9.]+) \|$",
                                            text.split("## At the seat")[1].split("\n## ")[0],
                                            flags=re.M)}
    assert seat.keys() == {"S0", "S1"}
    for k, (cmd, want) in enumerate(zip(commands, cells)):
        argv = shlex.split(cmd.replace("reports/", f"{report.name}/"))[1:]
        assert main([*argv, "--sag-max", str(realcar.SAG_MAX)]) == 0
        out = capsys.readouterr().out
        got = re.search(r"^J \(eq 24.*\): ([0-9.]+)", out, flags=re.M)
        assert got.group(1) == want, cmd
        if k >= 2:  # the seat's car: its seat_acc_wk and SEAT value as check prints them
            acc, value = (float(re.search(rf"^{n}\s+\S+\s+([0-9.]+)", out, flags=re.M).group(1))
                          for n in ("seat_acc_wk", "seat_value"))
            want_acc, want_value = seat[("S0", "S1")[k - 2]]
            assert f"{value:.1f}" == want_value
            assert acc == pytest.approx(float(want_acc), abs=5e-5)  # check prints 5 digits
