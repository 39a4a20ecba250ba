"""Checkpoints under real faults (issue 18, item 1): every torn or odd ending of the file,
a file-size limit (``resource.setrlimit``), a full disk (``ENOSPC`` from ``os.write``), a
binary file, and two runs on one file.  Each case checks that every finished row
survives: the resumed ranking equals a clean run's, no row lost or duplicated.
"""

from __future__ import annotations

import errno
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from guards import AT_ONCE

from lti import checkpoint as ckpt
from lti.catalogue import enumerate_networks
from lti.search import CatalogueIncomplete, catalogue, read_checkpoint
from lti.swarm import PSOOptions

FAST = PSOOptions(particles=8, iterations=10)
SMALL = enumerate_networks(1, 1, 1, 3)  # 3 networks
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """A clean run and its checkpoint's lines (header, then one row per network)."""
    path = tmp_path_factory.mktemp("clean") / "clean.jsonl"
    res = catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    return res, path.read_bytes().splitlines(keepends=True)


def resumed(path, clean_result, resumed_rows):
    """Resume ``path``: the ranking equals the clean one, with the expected rows reused,
    and the file then holds every network exactly once and reads again."""
    res = catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    assert res.resumed == resumed_rows
    assert res.rows == clean_result.rows
    _, rows = read_checkpoint(path)
    assert sorted(r.network for r in rows) == sorted(SMALL.expressions)  # none twice
    again = catalogue(SMALL, options=FAST, workers=1, checkpoint=path)  # the next resume too
    assert again.resumed == 3 and again.rows == clean_result.rows


@pytest.mark.parametrize("ending, reused", [
    ("header-no-newline", 0),        # the header complete, its newline not yet written
    ("row-no-newline", 1),           # a complete row without its newline: kept
    ("torn-row", 1),                 # a fragment of the second row
    ("torn-row-newline", 1),         # a fragment ended by a newline
    ("blank-last-line", 1),          # a blank line at the end
    ("torn-header", 0),              # the very first write was cut
])
def test_every_ending_of_a_killed_write_resumes(clean, tmp_path, ending, reused):
    res, lines = clean
    head, row1, row2 = lines[0], lines[1], lines[2]
    data = {"header-no-newline": head.rstrip(b"\n"),
            "row-no-newline": head + row1.rstrip(b"\n"),
            "torn-row": head + row1 + row2[:40],
            "torn-row-newline": head + row1 + row2[:40] + b"\n",
            "blank-last-line": head + row1 + b"\n  \n",
            "torn-header": head[:25]}[ending]
    path = tmp_path / "run.jsonl"
    path.write_bytes(data)
    _, rows = read_checkpoint(path)
    assert len(rows) == reused
    resumed(path, res, reused)


def settings_of_file(lines) -> dict:
    return json.loads(lines[0])["settings"]


def test_a_torn_tail_is_cut_not_rewritten(clean, tmp_path):
    """The repair only shortens the file (same inode, the lines before byte for byte)."""
    _, lines = clean
    path = tmp_path / "run.jsonl"
    path.write_bytes(b"".join(lines[:2]) + lines[2][:50])
    inode = path.stat().st_ino
    ckpt.Appender(path, "halfcar-catalogue-checkpoint", 4, settings_of_file(lines),
                  dict).close()
    assert path.stat().st_ino == inode
    assert path.read_bytes() == b"".join(lines[:2])


def test_damage_before_the_last_line_is_refused_and_left_alone(clean, tmp_path):
    _, lines = clean
    path = tmp_path / "run.jsonl"
    data = lines[0] + b'{"network": "k | c", "J": 0.9\n' + lines[1]
    path.write_bytes(data)
    with pytest.raises(ValueError, match="line 2 is malformed"):
        catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    assert path.read_bytes() == data


def test_a_binary_file_is_refused_by_name(tmp_path):
    path = tmp_path / "photo.jsonl"
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(128, 256)) * 8)
    with pytest.raises(ValueError, match=r"checkpoint '.*photo.jsonl': line 1 is not UTF-8"):
        catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    header = json.dumps({"kind": "halfcar-catalogue-checkpoint", "version": 4}).encode()
    path.write_bytes(header + b"\n\xff\xfe\n")
    with pytest.raises(ValueError, match=r"photo.jsonl': line 2 is not UTF-8"):
        read_checkpoint(path)


def _limited(script: str, limit: int, cwd: Path) -> subprocess.CompletedProcess:
    """Run ``script`` in a fresh interpreter under a file-size limit of ``limit`` bytes."""
    import resource

    def cap():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", script], cwd=cwd, env=env, preexec_fn=cap,
                          capture_output=True, text=True, timeout=120)


RESUME = """
import sys
from lti.catalogue import enumerate_networks
from lti.search import CatalogueIncomplete, catalogue
from lti.swarm import PSOOptions
try:
    catalogue(enumerate_networks(1, 1, 1, 3), options=PSOOptions(particles=8, iterations=10),
              workers=1, checkpoint="run.jsonl")
except CatalogueIncomplete as e:
    print(f"{e.unsaved} {len(e.result.rows)} {e.checkpoint_error.filename}")
    print(e)
"""


@pytest.mark.faults  # a real fault: make test-faults (CI)
def test_a_file_size_limit_loses_no_row(clean, tmp_path):
    """Under ``ulimit -f`` at the torn file's size the repair works (it only shortens) and
    the first row that does not fit stops the run with the file intact."""
    res, lines = clean
    path = tmp_path / "run.jsonl"
    good = b"".join(lines[:2])
    path.write_bytes(good + lines[2][:300])  # a torn row after one good one
    out = _limited(RESUME, path.stat().st_size, tmp_path)
    assert out.returncode == 0, out.stderr
    unsaved, finished, name = out.stdout.splitlines()[0].split(" ", 2)
    assert (unsaved, finished, name) == ("1", "2", "run.jsonl")
    assert "could not be written (File too large)" in out.stdout
    assert path.read_bytes() == good  # the torn tail cut, the good row kept, no fragment
    resumed(path, res, 1)


@pytest.mark.faults  # a real fault: make test-faults (CI)
def test_a_full_disk_cuts_the_failed_line_back(clean, tmp_path, monkeypatch):
    """``os.write`` writes part of a row and then fails with ENOSPC: the file is cut back
    to the row's start and the exception holds every finished row."""
    res, lines = clean
    path = tmp_path / "run.jsonl"
    real, calls = os.write, []

    def full(fd, data):
        if os.fstat(fd).st_ino == path.stat().st_ino:
            calls.append(len(data))
            if len(calls) == 3:  # the second row: half of it, then the disk is full
                return real(fd, bytes(data[: len(data) // 2]))
            if len(calls) > 3:
                raise OSError(errno.ENOSPC, "No space left on device")
        return real(fd, data)

    monkeypatch.setattr(os, "write", full)
    with pytest.raises(CatalogueIncomplete, match=r"run.jsonl' could not be written \(No space "
                                               r"left on device\).*2 of 3.*1 of them") as e:
        catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    monkeypatch.setattr(os, "write", real)
    assert e.value.unsaved == 1 and len(e.value.result.rows) == 2
    assert e.value.checkpoint_error.errno == errno.ENOSPC
    _, rows = read_checkpoint(path)
    assert len(rows) == 1 and path.read_bytes().endswith(b"\n")  # no fragment left
    assert all(r in e.value.result.rows for r in rows)
    resumed(path, res, 1)


@pytest.mark.faults  # a real fault: make test-faults (CI)
def test_a_second_run_on_the_same_file_is_refused(clean, tmp_path):
    path = tmp_path / "run.jsonl"
    path.write_bytes(clean[1][0])
    holder = subprocess.Popen(
        [sys.executable, "-c", "import json, sys, time; from lti import checkpoint as c; "
         "a = c.Appender(sys.argv[1], 'halfcar-catalogue-checkpoint', 4, "
         "json.loads(sys.argv[2]), dict); print('held', flush=True); time.sleep(60)",
         str(path), json.dumps(settings_of_file(clean[1]))],
        env=dict(os.environ, PYTHONPATH=str(ROOT)), stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(ValueError, match="is in use by another run"):
            catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    finally:
        holder.kill()
        holder.wait()
    assert path.read_bytes() == clean[1][0]
    resumed(path, clean[0], 0)  # free again once the other run has gone


def test_whole_checkpoint_writes_never_replace_when_told(tmp_path):
    path = tmp_path / "kept.jsonl"
    ckpt.write(path, "k", 1, {}, [{"a": 1}])
    with pytest.raises(FileExistsError):
        ckpt.write(path, "k", 1, {}, [{"a": 2}], replace=False)
    assert ckpt.read(path, "k", 1, dict) == ({}, [{"a": 1}])
    assert [p.name for p in tmp_path.iterdir()] == ["kept.jsonl"]  # no temporary left


# -- issue 23, item 18: the settings judged under the lock; every complete row judged -----

def test_a_file_made_between_the_read_and_the_lock_is_judged_again(clean, tmp_path,
                                                                    monkeypatch):
    """The race, made deterministic: the first (unlocked) read finds no file; before the
    lock is taken another run, of other settings, creates and fills it.  The run must
    refuse instead of appending its rows under the other run's header."""
    res, lines = clean
    path = tmp_path / "run.jsonl"
    module = sys.modules[catalogue.__module__]
    real = module.read_checkpoint
    other = dict(settings_of_file(lines), seed=99)

    def read_then_race(p):
        found = real(p)  # nothing there yet
        assert found == (None, [])
        ckpt.write(p, "halfcar-catalogue-checkpoint", 4, other, [json.loads(lines[1])])
        return found

    monkeypatch.setattr(module, "read_checkpoint", read_then_race)
    before = None
    with pytest.raises(ValueError, match=r"run.jsonl' was written for other settings "
                                         r"\(seed: 99 in the file, 0 now\)"):
        try:
            catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
        finally:
            before = path.read_bytes()
    assert before.count(b"\n") == 2  # the other run's header and row, nothing appended
    assert ckpt.read(path, "halfcar-catalogue-checkpoint", 4, dict)[0] == other


def test_an_appender_refuses_a_header_of_other_settings(tmp_path):
    path = tmp_path / "run.jsonl"
    ckpt.write(path, "k", 1, {"seed": 1}, [{"a": 1}])
    data = path.read_bytes()
    with pytest.raises(ValueError, match=r"other settings \(seed: 1 in the file, 2 now\)"):
        ckpt.Appender(path, "k", 1, {"seed": 2}, dict)
    assert path.read_bytes() == data
    with ckpt.Appender(path, "k", 1, {"seed": 1}, dict) as out:  # the same: resumed
        assert out.rows == [{"a": 1}]
        out.write({"a": 2})
    assert ckpt.read(path, "k", 1, dict) == ({"seed": 1}, [{"a": 1}, {"a": 2}])


def _row(line: bytes, **change) -> bytes:
    d = json.loads(line)
    d.update(change)
    return (json.dumps(d) + "\n").encode()


@pytest.mark.parametrize("change, reason", [
    (dict(J=-0.5), "J must be finite and non-negative, got -0.5"),
    (dict(J=None), "J must be finite and non-negative, got None"),  # inf with no reason
    (dict(J=float("nan")), "J must be finite and non-negative, got nan"),
    (dict(network=None, J=None, front=None), "J must be finite"),
])
@pytest.mark.parametrize("where", ["middle", "last", "last-no-newline"])
def test_a_row_that_does_not_decode_is_refused_with_its_line(clean, tmp_path, change,
                                                             reason, where):
    """Only a torn line may be cut: a complete row that does not decode (a J that cannot
    be, a missing key) is refused wherever it is, and the file is left as it was."""
    _, lines = clean
    bad = _row(lines[1], **change)
    if where == "middle":
        data, number = lines[0] + bad + lines[2], 2
    else:
        data, number = lines[0] + lines[2] + bad, 3
        if where == "last-no-newline":
            data = data.rstrip(b"\n")
    path = tmp_path / "run.jsonl"
    path.write_bytes(data)
    with pytest.raises(ValueError, match=rf"line {number} is malformed \({re.escape(reason)}"):
        read_checkpoint(path)
    with pytest.raises(ValueError, match=rf"line {number} is malformed"):
        catalogue(SMALL, options=FAST, workers=1, checkpoint=path)
    assert path.read_bytes() == data


def test_a_complete_row_without_a_key_is_refused_not_cut(clean, tmp_path):
    _, lines = clean
    d = json.loads(lines[1])
    del d["rear"]
    path = tmp_path / "run.jsonl"
    path.write_bytes(lines[0] + lines[2] + json.dumps(d).encode() + b"\n")
    with pytest.raises(ValueError, match=r"line 3 is malformed \(no 'rear'\)"):
        read_checkpoint(path)


def test_an_infeasible_row_keeps_its_infinite_j(clean, tmp_path):
    _, lines = clean
    path = tmp_path / "run.jsonl"
    path.write_bytes(lines[0] + _row(lines[1], J=None, infeasible="no design met it"))
    _, rows = read_checkpoint(path)
    assert rows[0].J == float("inf") and rows[0].infeasible == "no design met it"


def test_every_prefix_of_a_row_is_torn_and_damage_is_not(clean, tmp_path):
    """A torn last line is a prefix of a row, cut wherever the write stopped; a line
    damaged elsewhere (not a prefix) is refused with its number."""
    _, lines = clean
    path = tmp_path / "run.jsonl"
    row = lines[2].rstrip(b"\n")
    cuts = {*range(1, len(row), max(1, len(row) // 60)), *range(len(row) - 8, len(row))}
    for cut in sorted(cuts):  # inside strings, numbers, words, after commas and colons
        path.write_bytes(lines[0] + lines[1] + row[:cut])
        assert len(read_checkpoint(path)[1]) == 1, row[:cut]
    damaged = row.replace(b'"J": ', b'"J": oops ', 1)
    path.write_bytes(lines[0] + lines[1] + damaged + b"\n")
    with pytest.raises(ValueError, match=r"line 3 is malformed \(not JSON"):
        read_checkpoint(path)


def _timed_refusal(path, read) -> tuple[str, float]:
    """The message of ``read(path)``'s refusal and the seconds it took, under a cap of
    64 MB more address space than now (a regression fails here, not the machine)."""
    import time

    from guards import capped

    t0 = time.perf_counter()
    with capped(extra=64 * 2**20, seconds=10), pytest.raises(ValueError) as e:
        read(path)
    return str(e.value), time.perf_counter() - t0


@pytest.mark.parametrize("junk", ["sparse", "newlines", "text"])
def test_a_huge_junk_file_is_refused_from_its_first_line(tmp_path, junk):
    """A 1 GB junk --resume file cost 2.1 GB and 6.8 s before 'not a halfcar checkpoint':
    the whole file was read first.  Here 200 MB (a sparse file of zeros, a file of blank
    lines, one line of text) are refused from the header in well under 0.5 s, in 64 MB."""
    path = tmp_path / "junk.jsonl"
    with open(path, "wb") as fh:
        if junk == "sparse":
            fh.truncate(200 * 2**20)
        else:
            block = (b"\n" if junk == "newlines" else b"x") * 2**20
            for _ in range(200):
                fh.write(block)
    for read in (read_checkpoint, lambda p: ckpt.header(p, "halfcar-catalogue-checkpoint",
                                                        4)):
        message, seconds = _timed_refusal(path, read)
        assert "is not a halfcar checkpoint" in message and "junk.jsonl" in message
        assert "\n" not in message and seconds < AT_ONCE, (message, seconds)


def test_junk_after_a_good_header_is_refused_when_reached(clean, tmp_path):
    """A valid header, a row, then 200 MB of one junk line: refused at line 3 (longer than
    MAX_LINE), without reading the rest."""
    path = tmp_path / "run.jsonl"
    with open(path, "wb") as fh:
        fh.writelines(clean[1][:2])
        fh.truncate(200 * 2**20)
    message, seconds = _timed_refusal(path, read_checkpoint)
    assert f"line 3 is longer than MAX_LINE = {ckpt.MAX_LINE} bytes" in message
    assert seconds < AT_ONCE
    with pytest.raises(ValueError, match="line 3 is longer"):  # the appender reads alike
        ckpt.Appender(path, "halfcar-catalogue-checkpoint", 4, {}, dict)


def test_the_header_alone_is_read_by_header(clean, tmp_path):
    """``header`` reads the settings from the first line: the rows after it are not
    decoded (a damaged row is found by ``read``, not by ``header``)."""
    path = tmp_path / "run.jsonl"
    path.write_bytes(b"".join(clean[1][:2]) + b'{"not": "a row"}\n' + b"".join(clean[1][2:]))
    settings, _ = read_checkpoint(tmp_path / "missing.jsonl")
    assert settings is None
    assert ckpt.header(path, "halfcar-catalogue-checkpoint", 4) == \
        json.loads(clean[1][0])["settings"]
    with pytest.raises(ValueError, match="line 3 is malformed"):
        read_checkpoint(path)
    assert ckpt.header(tmp_path / "missing.jsonl", "x", 1) is None
    torn = tmp_path / "torn.jsonl"
    torn.write_bytes(clean[1][0][:20])
    assert ckpt.header(torn, "halfcar-catalogue-checkpoint", 4) is None
