"""lti/app/reports/output.py: every report file is written atomically, and holds only what
another machine writes too (lti/app/reproducible.py: the digits, the figure's texts)."""

import csv
import itertools
import math
import struct
from types import SimpleNamespace

import numpy as np
import pytest

from lti.app.reports.output import save_figure, write_csv, write_report
from lti.app.reproducible import grid_design, significant


def test_a_failed_write_leaves_the_old_report(tmp_path):
    path = tmp_path / "r.md"
    write_report(path, "old\n")

    class Boom:
        def savefig(self, fh, **kw):
            fh.write(b"half a fig")
            raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        save_figure(Boom(), path)
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["r.md"]  # no temporary file left


def test_csv_bytes_are_the_csv_modules(tmp_path):
    rows = [["a", 1.5], ["b, c", 2]]
    write_csv(tmp_path / "x.csv", ["name", "value"], rows)
    with open(tmp_path / "y.csv", "w", newline="") as fh:  # the reference: csv itself
        w = csv.writer(fh)
        w.writerow(["name", "value"])
        w.writerows(rows)
    assert (tmp_path / "x.csv").read_bytes() == (tmp_path / "y.csv").read_bytes()


# ---------------------------------------------------------------------------------------
# what another machine reproduces (issue 23, item 22; lti/app/reproducible.py)

def test_csv_floats_are_written_to_nine_significant_digits(tmp_path):
    rows = [[0.14462950547230224, np.float64(1 / 3), 3, np.int64(4), True, "x",
             float("nan"), float("inf"), -0.0, 1378.0837681275839]]
    write_csv(tmp_path / "x.csv", ["a"] * 10, rows)
    line = (tmp_path / "x.csv").read_text().splitlines()[1]
    assert line == "0.144629505,0.333333333,3,4,True,x,nan,inf,0.0,1378.08377"
    write_csv(tmp_path / "y.csv", ["a"], [[1378.0837681275839]], digits=4)
    assert (tmp_path / "y.csv").read_text().splitlines()[1] == "1378.0"


def test_significant_rounds_the_decimal_value():
    # decimal rounding of the float's exact value, half to even: 0.125 is exact in binary
    assert significant(0.125, 2) == 0.12 and significant(0.135, 2) == 0.14
    assert significant(2.675, 3) == 2.67  # 2.675 is 2.67499999... in binary
    assert significant(-9999.6, 4) == -10000.0 and repr(significant(1 / 3)) == "0.333333333"
    assert repr(significant(-0.0)) == "0.0" and math.isnan(significant(float("nan")))
    for bad in (0, 18, 2.0, True):
        with pytest.raises(ValueError, match="digits must be an integer from 1 to 17"):
            significant(1.0, bad)


class _Toy:
    """J = sum of squared relative distances from ``target`` (plus ``flat`` x the last
    value's), constraint x0 + x1 >= ``limit``: a toy design problem (no units)."""

    def __init__(self, target, limit, flat=1.0, noise=0.0):
        self.target, self.limit, self.flat, self.noise = np.array(target), limit, flat, noise
        self.xl, self.xu = np.array([1000.0, 1000.0]), np.array([3000.0, 3000.0])

    def evaluate(self, X):
        X = np.atleast_2d(X)
        d = (X / self.target - 1) ** 2
        J = d[:, 0] + self.flat * d[:, 1] + 1.0
        J = J * (1 + self.noise * np.sin(1e3 * X.sum(axis=1)))  # another machine's rounding
        return SimpleNamespace(J=J, violation=np.maximum(self.limit - X[:, 0] - X[:, 1], 0))


def test_grid_design_keeps_an_active_constraint_met():
    """The optimum sits on x0 + x1 >= 3579.88: rounding to nearest (1234, 2345) breaks it;
    the design written is the best grid point around it that meets it, found here by brute
    force over a 7 x 7 neighbourhood of the 4-digit grid."""
    toy = _Toy([1234.44, 2345.44], 3579.88)
    x = grid_design(toy, toy.target)
    assert toy.evaluate([1234.0, 2345.0]).violation[0] > 0  # nearest rounding: infeasible
    grid = np.array(list(itertools.product(np.arange(1231.0, 1238.0),
                                           np.arange(2342.0, 2349.0))))
    ev = toy.evaluate(grid)
    ok = ev.violation == 0
    assert x.tolist() == grid[ok][np.argmin(ev.J[ok])].tolist() == [1234.0, 2346.0]


def test_grid_design_ties_go_to_the_nearest_and_bounds_stay():
    # J does not depend on x1 (up to 1e-15 noise, as another machine's): x1 = 2345.3 is
    # rounded to the nearest, 2345, whatever the noise; x0 on the bound 1000 stays
    for noise in (0.0, 1e-15, -1e-15):
        toy = _Toy([1000.0, 2345.3], 0.0, flat=0.0, noise=noise)
        assert grid_design(toy, np.array([1000.0, 2345.3])).tolist() == [1000.0, 2345.0]
    # a value a hair inside its bound (the swarm's lo + u * span) is put on it
    toy = _Toy([999.0, 2000.0], 0.0)
    assert grid_design(toy, np.array([1000.0000000004, 2000.0])).tolist() == [1000.0, 2000.0]


def _png_chunks(data: bytes) -> list[tuple[bytes, bytes]]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    out, i = [], 8
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        out.append((data[i + 4:i + 8], data[i:i + 12 + n]))
        i += 12 + n
    return out


def test_a_figure_file_holds_the_drawing_only(tmp_path):
    """PNG: no ``Software`` text (the matplotlib version), and otherwise the very bytes
    matplotlib writes (its own file with that text chunk cut out); PDF: no dates."""
    from lti.app.reports.plotting import plt

    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1, 3])
    save_figure(fig, tmp_path / "a.png", dpi=40)
    fig.savefig(tmp_path / "plain.png", dpi=40)
    ours, plain = (tmp_path / "a.png").read_bytes(), (tmp_path / "plain.png").read_bytes()
    assert [k for k, _ in _png_chunks(plain)].count(b"tEXt") == 1 and b"Matplotlib" in plain
    assert b"tEXt" not in [k for k, _ in _png_chunks(ours)] and b"Matplotlib" not in ours
    assert ours == b"".join(c for k, c in ([(b"", plain[:8])] + _png_chunks(plain))
                            if k != b"tEXt")
    save_figure(fig, tmp_path / "a.pdf")
    assert b"CreationDate" not in (tmp_path / "a.pdf").read_bytes()
    plt.close(fig)
