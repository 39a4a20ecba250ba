"""lti/budget.py: the pieces of the time estimates (closed forms and a real busy loop)."""

import subprocess
import sys
import time

import pytest

from lti import budget


def test_makespan_is_longest_processing_time_first():
    # three equal units on two workers: two rounds, not one and a half
    assert budget.makespan([1.0, 1.0, 1.0], 2) == 2.0
    # LPT on [3, 3, 2, 2, 2] with two workers: 3 | 3, then 2 -> 5 | 3, 2 -> 5 | 5,
    # 2 -> 7 | 5: 7 (the optimum is 6; LPT is within 4/3 - 1/(3m) of it, Graham 1969)
    assert budget.makespan([2.0, 3.0, 2.0, 3.0, 2.0], 2) == 7.0
    assert budget.makespan([5.0], 8) == 5.0 and budget.makespan([], 2) == 0.0
    assert budget.makespan([1.0] * 6, 1) == 6.0


def test_fair_share(monkeypatch):
    monkeypatch.setattr(budget.os, "cpu_count", lambda: 2)
    assert budget.fair_share(2, 0.0) == 2.0
    assert budget.fair_share(2, 1.0) == pytest.approx(4 / 3)  # 3 runnable on 2 cores
    assert budget.fair_share(1, 1.0) == 1.0


def test_busy_cores_sees_a_busy_loop():
    proc = subprocess.Popen([sys.executable, "-c", "while 1: pass"])
    try:
        time.sleep(0.5)
        assert budget.busy_cores(0.3) >= 0.7  # one core spinning (the rest of the machine
    finally:                                   # may add to it, never take from it)
        proc.kill()
        proc.wait()


def test_measure_warms_up_then_times(monkeypatch):
    """``measure`` calls for MEASURE_WARM untimed seconds, then for min_seconds timed ones,
    and returns the median of the timed calls."""
    import time

    import lti.budget

    monkeypatch.setattr(lti.budget, "MEASURE_WARM", 0.05)
    calls = []

    def work():
        calls.append(time.perf_counter())
        time.sleep(0.005)

    start = time.perf_counter()
    one = lti.budget.measure(work, min_seconds=0.03)
    assert time.perf_counter() - start >= 0.05 + 0.03  # warm-up and timing, both whole
    assert one >= 0.005 and len(calls) >= 3


def test_refusal_is_the_command_lines_policy():
    """Run policy lives in lti.app.policy: a library verb reports its estimate to an
    ``on_estimate`` callback; :func:`refuser` refuses one beyond its limit unless forced."""
    from lti.app.policy import BudgetExceeded, refuse, refuser
    from lti.budget import Estimate

    big, small = Estimate("this run", 5000.0), Estimate("this run", 5.0)
    assert refuse(small, force=False) is small and refuse(big, force=True) is big
    with pytest.raises(BudgetExceeded, match="this run would take about 5000 s .* limit of "
                                             "600 s: use fewer, or pass force=True"):
        refuse(big, force=False, advice="use fewer")
    seen = []
    on_estimate = refuser(False, report=seen.append)
    on_estimate(small)
    with pytest.raises(BudgetExceeded) as err:
        on_estimate(big)
    assert seen == [small, big] and err.value.estimate is big
    with pytest.raises(TypeError, match="force must be True or False"):
        refuser("yes")


def test_the_simulator_reports_and_never_refuses_by_itself():
    """nonlinear.simulator.simulate takes no force: it reports the step count and the
    wall time to on_estimate; only the memory limit is its own."""
    from lti.app.policy import BudgetExceeded, refuser
    from lti.scenario import Scenario
    from nonlinear.simulator import Case, simulate

    case = Case(Scenario(road="A", speed=10.0), "S1")
    seen = []
    simulate([case], 2.0, burn_in=0.0, on_estimate=seen.append)
    assert [e.unit for e in seen] == ["steps per run", "s"]
    assert seen[0].value == 1000 and seen[1].value > 0
    with pytest.raises(BudgetExceeded, match="steps per run"):
        simulate([case], 1e7, store=(), on_estimate=refuser(False))
