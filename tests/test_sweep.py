"""A sweep is one batched solve; each row against an independent evaluation."""

import numpy as np
from conftest import dynamic_stiffness_response, frequency_rms

from lti.presets import LAYOUTS
from lti.road import Road
from lti.sweep import sweep
from lti.vehicle import HalfCar


def test_rows_against_frequency_integration():
    v, lay = HalfCar(), LAYOUTS["S2"]
    roads, speeds = ["A", "C"], [5.0, 17.0, 40.0]
    r = sweep(v, lay.front, lay.rear, roads, speeds)
    for i, g in enumerate(roads):
        for j, u in enumerate(speeds):
            ref = frequency_rms(lambda w: dynamic_stiffness_response(v, lay.front, lay.rear, w),
                                Road.iso(g), u, v.wheelbase / u, panels=1024)
            np.testing.assert_allclose(r[i, j], ref, rtol=1e-7)


def test_roughness_scaling_is_exact():
    """RMS scales with sqrt(G_q(n0)): grade C is 4x grade A (256/16 = 16)."""
    v, lay = HalfCar(), LAYOUTS["S1"]
    r = sweep(v, lay.front, lay.rear, ["A", "C"], [12.0], ("body_acc", "comfort_av"))
    np.testing.assert_allclose(r[1] / r[0], 4.0, rtol=1e-12)




def test_sweep_flags_rows_beyond_the_linear_range(capsys, tmp_path):
    """Audit finding 4: sweep printed 0.47 / 0.545 m of RMS travel on H at 40 m/s without a
    word. Rows beyond check's rule are marked, with one warning line (text), listed per row
    and as warnings (JSON), and noted in the CSV. S1's front sag by hand: the front's share
    of the body's weight over k = 10 kN/m, 690 kg 9.80665 m/s^2 1.5/2.8 / 1e4 = 0.3625 m."""
    import json

    from conftest import run_cli

    sag_front = 690 * 9.80665 * 1.5 / 2.8 / 1e4  # m; the limit is sag/3 = 0.121 m
    csv = tmp_path / "s.csv"
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A,H", "--speeds",
                           "10,40", "--csv", str(csv))
    rows = [x for x in out.splitlines() if x.strip().startswith(("A ", "H "))]
    assert code == 0 and len(rows) == 4
    assert [x.endswith(" *") for x in rows] == [False, False, True, True]
    (line,) = [x for x in out.splitlines() if x.startswith("warning: ")]
    assert line.startswith("warning: 2 of 4 rows (marked * in the table) are beyond the "
                           f"linear model's range (an RMS travel above sag/3 = "
                           f"{sag_front / 3:.3g} / ")
    assert "halfcar simulate" in out
    assert "# warning: 2 of 4 rows are beyond the linear model's range" in csv.read_text()
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A,H", "--speeds",
                           "10,40", "--json")
    d = json.loads(out)
    h40 = d["rows"][3]
    assert (h40["road"], h40["speed"]) == ("H", 40.0) and h40["travel_front"] > sag_front / 3
    assert set(h40["beyond_range"]) == {f"{q}_{ax}" for q in ("travel", "tire_load_ratio")
                                        for ax in ("front", "rear")}
    assert d["rows"][0]["beyond_range"] == [] and d["rows"][1]["beyond_range"] == []
    assert {w["case"] for w in d["warnings"]} == {"H@10", "H@40"}
    w = next(w for w in d["warnings"] if (w["case"], w["output"]) == ("H@40", "travel_front"))
    assert abs(w["limit"] - sag_front / 3) < 1e-9 * sag_front
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A", "--speeds", "10")
    assert "warning" not in out and not out.rstrip().endswith("*")
