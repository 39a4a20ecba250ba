"""The local pool and the watchdog (issue 18, items 4 and 5), on real processes: workers
that die with their parent (Linux's parent-death signal, and the portable polling thread),
that ignore Ctrl-C and can be killed at once; the watchdog of a unit that never ends;
an interrupt of a catalogue keeping its rows."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from concurrent import futures
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from lti.catalogue import enumerate_networks
from lti.executor import (
    STALL_MIN,
    LocalPool,
    Stalled,
    local_executor,
    run_units,
    stall_limit,
    stop,
)
from lti.search import CatalogueInterrupted, catalogue, read_checkpoint
from lti.swarm import PSOOptions

ROOT = Path(__file__).resolve().parents[1]


def alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def gone_within(pids, seconds: float) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if not any(alive(p) for p in pids):
            return True
        time.sleep(0.02)
    return False


PARENT = """
import os, sys, time
from lti.executor import {what}
{setup}
print(" ".join(map(str, pids)), flush=True)
time.sleep(60)
"""
POOL = """pool = LocalPool(2)
list(pool.map(abs, range(4)))
pids = [pool.submit(os.getpid).result() for _ in range(8)]
pids = sorted(set(pids))"""
#: a plain child process that runs only the portable polling thread
POLLER = """import multiprocessing as mp
def child(parent):
    watch_parent(parent, poll=0.05)
    time.sleep(60)
p = mp.get_context("fork").Process(target=child, args=(os.getpid(),))
p.start()
pids = [p.pid]"""


@pytest.mark.parametrize("what, setup", [("LocalPool", POOL), ("watch_parent", POLLER)],
                         ids=["parent-death-signal", "polling-thread"])
def test_workers_die_with_a_killed_parent(what, setup):
    parent = subprocess.Popen([sys.executable, "-c", PARENT.format(what=what, setup=setup)],
                              env=dict(os.environ, PYTHONPATH=str(ROOT)),
                              stdout=subprocess.PIPE, text=True)
    pids = [int(p) for p in parent.stdout.readline().split()]
    assert pids and all(alive(p) for p in pids)
    parent.kill()  # SIGKILL: no handler, no atexit, nothing of the parent runs
    parent.wait()
    assert gone_within(pids, 2.0)


def test_workers_ignore_ctrl_c_and_are_killed_at_once():
    pool = local_executor(2)
    try:
        pids = sorted({pool.submit(os.getpid).result() for _ in range(6)})
        for p in pids:
            os.kill(p, signal.SIGINT)  # Ctrl-C reaches the whole group: the parent decides
        assert pool.submit(abs, -3).result(timeout=10) == 3
        slow = pool.submit(time.sleep, 30)
        time.sleep(0.2)
        t0 = time.monotonic()
        stop(pool, now=True)
        assert time.monotonic() - t0 < 2.0 and gone_within(pids, 2.0)
        # the pool's management thread fails the running unit when it sees its worker die:
        # soon after, not necessarily before stop() returns
        futures.wait([slow], timeout=2.0)
        assert slow.done()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _sleepy(seconds):
    time.sleep(seconds)
    return seconds


@pytest.mark.faults  # a real fault: make test-faults (CI)
def test_the_watchdog_names_the_unit_that_never_finishes():
    with ThreadPoolExecutor(2) as ex:
        t0 = time.monotonic()
        got = list(run_units(_sleepy, [0.05, 3.0, 0.1], ex, stall=0.5))
        seconds = time.monotonic() - t0
    assert [(i, r) for i, r, e in got if e is None] == [(0, 0.05), (2, 0.1)]
    (i, _, error), = [g for g in got if g[2] is not None]
    assert i == 1 and isinstance(error, Stalled) and "0.5 s" in str(error)
    assert seconds < 1.5  # 0.1 s to the last finished unit, then 0.5 s of silence
    assert stall_limit(0.01) == STALL_MIN and stall_limit(100.0) == 2000.0


@pytest.mark.faults  # a real fault: make test-faults (CI)
def test_an_interrupted_search_keeps_its_rows(tmp_path):
    """A KeyboardInterrupt after two rows (raised in the caller's progress callback, where
    Ctrl-C lands): CatalogueInterrupted holds them, and so does the checkpoint."""
    nets = enumerate_networks(1, 1, 1, 3)
    opts = PSOOptions(particles=8, iterations=10)

    def progress(done, total, row):
        if done == 2:
            raise KeyboardInterrupt

    ck = tmp_path / "run.jsonl"
    with pytest.raises(CatalogueInterrupted, match=r"interrupted with 2 of 3 networks finished; "
                                                r"they are in .*run.jsonl") as e:
        catalogue(nets, options=opts, workers=2, checkpoint=ck, progress=progress)
    assert isinstance(e.value, KeyboardInterrupt) and len(e.value.result.rows) == 2
    assert sorted(r.network for r in read_checkpoint(ck)[1]) == \
        sorted(r.network for r in e.value.result.rows)
    clean = catalogue(nets, options=opts, workers=1)
    assert catalogue(nets, options=opts, workers=1, checkpoint=ck).rows == clean.rows


def test_a_local_pool_is_the_default_executor():
    pool = local_executor(1)
    try:
        assert isinstance(pool, LocalPool) and pool.submit(abs, -1).result() == 1
    finally:
        stop(pool, now=False)
