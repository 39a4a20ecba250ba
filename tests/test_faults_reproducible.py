"""Bit-reproducible reports (issue 18, item 11): one table maker run three times, with its
BLAS pinned to one thread (:func:`lti.app.reproducible.pin_threads`, as the report makers
call it), with two BLAS threads and ``lti.norm``'s thread split forced on for every batch,
and under two extra busy processes: the CSV files and ``tables.md`` are the same bytes.
And on another machine (issue 23, item 22): ``make tables`` with every J and RMS perturbed
as another processor's rounding would, the same bytes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MAKER = """
import sys
from pathlib import Path
mode = sys.argv[2]
if mode == "pinned":
    from lti.app.reproducible import pin_threads
    assert set(pin_threads(1).values()) == {1}
elif mode == "threads":
    import lti.norm
    lti.norm.THREAD_MIN_BATCH = 1  # every batch of 32 designs or more on two threads
from lti.app.reports import tables
from lti.swarm import PSOOptions
out = Path(sys.argv[1])
out.mkdir()
tables.build(out, options=PSOOptions(particles=16, iterations=30))
"""


def _make(out: Path, mode: str, blas: int) -> dict[str, bytes]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg",
               OPENBLAS_NUM_THREADS=str(blas))
    subprocess.run([sys.executable, "-c", MAKER, str(out), mode], env=env, check=True,
                   timeout=600, capture_output=True)
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())
            if p.suffix in (".csv", ".md")}


@pytest.mark.faults
def test_a_table_is_the_same_bytes_under_any_thread_setting_and_load(tmp_path):
    pinned = _make(tmp_path / "pinned", "pinned", 1)
    assert {"table3.csv", "J.csv", "tables.md"} <= set(pinned)
    assert _make(tmp_path / "threads", "threads", 2) == pinned
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        loaded = _make(tmp_path / "loaded", "default", 2)
    finally:
        for p in busy:
            p.kill()
            p.wait()
    assert loaded == pinned


@pytest.mark.slow  # make tables twice at its own settings (about 30 s)
def test_make_tables_is_the_same_bytes_when_the_rounding_differs(tmp_path, monkeypatch):
    """Issue 23, item 22, at ``make tables``' own settings (40 particles x 200 iterations,
    the fluid study): another machine's rounding, a pseudo-random 1e-15 (relative) on every
    J the swarms see and on every exact RMS, moves the PSO optima by up to ~1e-6; every file
    is still the same bytes (each optimum written to 4 significant digits, every other
    number to 9, lti.app.reproducible)."""
    import dataclasses
    import hashlib

    import numpy as np

    from lti import problem
    from lti.app.reports import tables
    from nonlinear.study import linearise_study

    def noise(x) -> float:  # in [-1, 1), a function of the design's bits
        h = hashlib.sha256(np.ascontiguousarray(x, dtype=float).tobytes()).digest()
        return int.from_bytes(h[:4], "little") / 2**31 - 1

    evaluate, rms = problem.DesignProblem.evaluate, tables.rms

    def noisy_evaluate(self, X, **kw):
        ev = evaluate(self, X, **kw)
        z = np.array([noise(x) for x in np.atleast_2d(np.asarray(X, dtype=float))])
        return dataclasses.replace(ev, J=ev.J * (1 + 1e-15 * z))

    def noisy_rms(*args, **kwargs):
        return {k: v * (1 + 1e-15 * noise([v])) for k, v in rms(*args, **kwargs).items()}

    raw = {}
    printed = tables.printed_optimum
    study = linearise_study()
    for where in ("here", "there"):
        with monkeypatch.context() as m:
            if where == "there":
                m.setattr(problem.DesignProblem, "evaluate", noisy_evaluate)
                m.setattr(tables, "rms", noisy_rms)
            m.setattr(tables, "printed_optimum",
                      lambda o, w=where: raw.setdefault(w, []).append(o.result.x) or printed(o))
            (tmp_path / where).mkdir()
            tables.build(tmp_path / where, study=study)
    moved = max(np.max(np.abs(b / a - 1)) for a, b in zip(raw["here"], raw["there"]))
    assert 1e-8 < moved < 1e-5  # the swarm amplified the rounding, as measured
    files = sorted(p.name for p in (tmp_path / "here").iterdir())
    assert len(files) == 9
    for name in files:
        assert (tmp_path / "here" / name).read_bytes() == (tmp_path / "there" / name
                                                           ).read_bytes(), name
