"""No finished work lost (issue 18): real faults against real ``halfcar`` processes.

Every fault is simulated for real: SIGINT, SIGTERM and SIGKILL of a running
``halfcar catalogue`` (then no child process may be left, and a pipe reading its output
must end), a full disk (a small tmpfs), a file-size limit (``resource.setrlimit``), a
folder removed under the run, real symlinks.  Each test that stops a search checks that
every finished row survives: resuming gives the clean run's ranking, no row lost or
duplicated.  The slow ones (real catalogue processes) carry the ``faults`` marker and run
in CI (``make test-faults``).
"""

from __future__ import annotations

import json
import os
import re
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from guards import capped

from lti import files
from lti.app.cli import cmd_catalogue
from lti.app.cli import parser as cli
from lti.search import read_checkpoint

ROOT = Path(__file__).resolve().parents[1]
#: The module (the package's name lti.search is the search function).
search_module = sys.modules[read_checkpoint.__module__]
#: 16 networks, about 0.5 s each: long enough to be stopped in the middle.
CAT = ["catalogue", "--springs", "2", "--dampers", "1", "--inerters", "1", "--max-elements",
       "4", "--particles", "20", "--iterations", "60", "--restarts", "1"]
#: 3 networks, fast.
SMALL = ["catalogue", "--springs", "1", "--dampers", "1", "--inerters", "1",
         "--max-elements", "3", "--particles", "8", "--iterations", "10"]
PARTIAL = re.compile(r"--resume (\S+\.partial\.jsonl)$")


def halfcar(*argv, cwd, **kw) -> subprocess.Popen:
    """A real ``halfcar`` process (this checkout's code)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("HALFCAR_DEBUG", None)
    return subprocess.Popen([sys.executable, "-m", "lti.app.cli", *argv], cwd=cwd, env=env,
                            stdout=kw.pop("stdout", subprocess.PIPE),
                            stderr=kw.pop("stderr", subprocess.PIPE), text=True, **kw)


def run_cli(*argv, cwd, timeout=300) -> tuple[int, str, str]:
    p = halfcar(*argv, cwd=cwd)
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def descendants(pid: int) -> set[int]:
    """Every live process below ``pid`` (from /proc)."""
    parent_of = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if fields[0] != "Z":
                parent_of[int(d.name)] = int(fields[1])
    out, frontier = set(), {pid}
    while frontier:
        frontier = {c for c, p in parent_of.items() if p in frontier} - out
        out |= frontier
    return out


def alive(pid: int) -> bool:
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return False
    return fields[0] != "Z"


def wait_for_rows(proc: subprocess.Popen, rows: int, timeout: float = 120) -> list[str]:
    """Read the progress lines on stderr until ``rows`` rows have finished."""
    lines, end = [], time.monotonic() + timeout
    while time.monotonic() < end:
        line = proc.stderr.readline()
        if not line:
            break
        lines.append(line)
        m = re.match(r"\s+\[(\d+)/\d+\]", line)
        if m and int(m.group(1)) >= rows:
            return lines
    raise AssertionError(f"no {rows} rows finished: {''.join(lines)}")


def ranking(out: str) -> list:
    """(network, J, front, rear) of every row of a ``--json`` catalogue."""
    return [(r["network"], r["J"], r["front"], r["rear"]) for r in json.loads(out)["rows"]]


def resume(path, tmp_path, argv=CAT) -> tuple[list, int]:
    """Resume a checkpoint: the ranking and how many rows were reused; the file then
    holds every network once."""
    code, out, err = run_cli(*argv, "--workers", "2", "--json", "--resume", str(path),
                             cwd=tmp_path)
    assert code == 0, err
    reused = re.search(r"(\d+) networks to tune", err)
    total = len(json.loads(out)["rows"])
    _, rows = read_checkpoint(path)
    names = [r.network for r in rows]
    assert len(names) == len(set(names)) == total  # none lost, none twice
    return ranking(out), total - int(reused.group(1))


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """The clean runs' rankings, by argument list."""
    where = tmp_path_factory.mktemp("clean")
    out = {}
    for name, argv in (("cat", CAT), ("small", SMALL)):
        code, text, err = run_cli(*argv, "--workers", "2", "--json", cwd=where)
        assert code == 0, err
        out[name] = ranking(text)
    return out


# -- signals -------------------------------------------------------------------------------

@pytest.mark.faults
@pytest.mark.parametrize("how", ["ctrl-c", "sigterm"])
def test_an_interrupt_stops_at_once_and_keeps_the_rows(clean, tmp_path, how):
    """Ctrl-C (SIGINT to the whole process group, as a terminal sends it) and SIGTERM (to
    the main process only): stopped within a second, one line saying where the rows are,
    no child left, and the rows resume to the clean ranking."""
    proc = halfcar(*CAT, "--workers", "2", cwd=tmp_path, start_new_session=True)
    wait_for_rows(proc, 3)
    workers = descendants(proc.pid)
    assert len(workers) >= 2
    t0 = time.monotonic()
    if how == "ctrl-c":
        os.killpg(proc.pid, signal.SIGINT)
    else:
        proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    seconds = time.monotonic() - t0
    assert seconds < 1.0, f"took {seconds:.2f} s to stop"
    assert proc.returncode == (130 if how == "ctrl-c" else 143)
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    word = "interrupted" if how == "ctrl-c" else "terminated"
    assert re.match(rf"halfcar: {word} with (\d+) of 16 networks finished; the \1 finished "
                    r"rows are in '(\S+)': run again with --resume \2$", last), last
    assert not [p for p in workers if alive(p)]
    partial = tmp_path / PARTIAL.search(last).group(1)
    rows, reused = resume(partial, tmp_path)
    assert rows == clean["cat"] and reused >= 3


@pytest.mark.faults
def test_sigkill_leaves_no_worker_and_the_pipe_ends(clean, tmp_path):
    """SIGKILL of the main process only: its workers die too (parent-death signal), so a
    reader of its output (``halfcar catalogue ... | cat``) sees the end at once; the
    checkpoint (perhaps with a torn last line) resumes to the clean ranking."""
    ck = tmp_path / "run.jsonl"
    proc = halfcar(*CAT, "--workers", "2", "--resume", str(ck), cwd=tmp_path)
    wait_for_rows(proc, 3)
    workers = descendants(proc.pid)
    assert len(workers) >= 2
    proc.kill()
    t0 = time.monotonic()
    proc.stdout.read()  # EOF once every process holding the pipe is gone
    assert time.monotonic() - t0 < 2.0
    proc.wait(timeout=10)
    deadline = time.monotonic() + 2
    while any(alive(p) for p in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not [p for p in workers if alive(p)]
    rows, reused = resume(ck, tmp_path)
    assert rows == clean["cat"] and reused >= 3


@pytest.mark.faults
def test_a_shell_pipe_ends_when_halfcar_is_killed(tmp_path):
    """The same through a real shell pipe: ``halfcar catalogue ... | cat`` ends."""
    shell = subprocess.Popen(
        ["bash", "-c", f"{sys.executable} -m lti.app.cli {' '.join(CAT)} --workers 2 | cat"],
        cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(ROOT)), stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True)
    wait_for_rows(shell, 2)
    main = [p for p in descendants(shell.pid)
            if "lti.app.cli" in Path(f"/proc/{p}/cmdline").read_text()
            and Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()[1]
            == str(shell.pid)]
    assert len(main) == 1
    os.kill(main[0], signal.SIGKILL)
    shell.communicate(timeout=5)  # would hang for ever with orphaned workers
    assert not descendants(shell.pid)


@pytest.mark.faults
def test_sigkill_during_a_checkpoint_repair_loses_nothing(tmp_path):
    """A big checkpoint with a torn tail, its repair killed at many moments: the file
    always reads with every row (truncation only shortens it; each repair that finishes
    appends one more row)."""
    from lti import checkpoint as ckpt

    path = tmp_path / "big.jsonl"
    row = {"network": "k | c", "pad": "x" * 300}
    n = 60_000  # about 20 MB
    with open(path, "wb") as fh:
        fh.write(json.dumps({"kind": "t", "version": 1, "settings": {}}).encode() + b"\n")
        line = json.dumps(row).encode() + b"\n"
        fh.write(line * n)
        fh.write(line[:100])
    script = ("import sys; from lti import checkpoint as c; "
              "c.Appender(sys.argv[1], 't', 1, {}, dict).write({'network': 'new'})")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for delay in (0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.8):
        p = subprocess.Popen([sys.executable, "-c", script, str(path)], env=env)
        time.sleep(delay)
        p.kill()
        p.wait()
        _, rows = ckpt.read(path, "t", 1, dict)
        assert rows[:n] == [row] * n and rows[n:] == [{"network": "new"}] * (len(rows) - n)


# -- a full disk, a file-size limit -----------------------------------------------------------

@pytest.fixture
def tmpfs(tmp_path):
    """``tmpfs(bytes)``: a new folder on a tmpfs of that size (root only; skipped where it
    cannot be mounted)."""
    mounted = []

    def make(size: int) -> Path:
        mnt = tmp_path / f"disk{len(mounted)}"
        mnt.mkdir()
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(mnt)],
                           capture_output=True)
        if r.returncode != 0:
            pytest.skip("cannot mount a tmpfs here (needs root)")
        mounted.append(mnt)
        return mnt

    yield make
    for mnt in mounted:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


@pytest.fixture
def small_disk(tmpfs):
    """An 8 KiB disk."""
    return tmpfs(8192)


@pytest.mark.faults
def test_a_checkpoint_disk_that_fills_keeps_every_row(clean, tmp_path, small_disk):
    ck = small_disk / "run.jsonl"
    code, out, err = run_cli(*CAT, "--workers", "2", "--resume", str(ck), cwd=tmp_path)
    assert code == 1 and out == ""
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    m = re.match(rf"halfcar: error: checkpoint '{ck}' could not be written \(No space left "
                 r"on device\): stopped with (\d+) of 16 networks finished, (\d+) of them in "
                 r"the file; the \1 finished rows are in '(\S+)': run again with --resume "
                 r"\3$", last)
    assert m, last
    _, rows = read_checkpoint(ck)  # what fitted is a valid checkpoint
    assert len(rows) == int(m.group(2)) > 0
    assert [p.name for p in small_disk.iterdir()] == ["run.jsonl"]
    rows, reused = resume(tmp_path / m.group(3), tmp_path)
    assert rows == clean["cat"] and reused == int(m.group(1))


@pytest.mark.faults
def test_a_file_size_limit_stops_with_one_line(clean, tmp_path):
    """``ulimit -f``: the checkpoint keeps what fitted; the rows that did not fit anywhere
    are said to be lost, in one line; resuming finishes with the clean ranking."""
    import resource

    ck = tmp_path / "run.jsonl"
    limit = 5000

    def cap():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    p = halfcar(*CAT, "--workers", "2", "--resume", str(ck), cwd=tmp_path, preexec_fn=cap)
    out, err = p.communicate(timeout=300)
    assert p.returncode == 1 and "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert re.match(rf"halfcar: error: checkpoint '{ck}' could not be written \(File too "
                    r"large\): stopped with \d+ of 16 networks finished, \d+ of them in the "
                    r"file; the \d+ finished rows could not be kept \(File too large\)$",
                    last), last
    kept = len(read_checkpoint(ck)[1])
    assert kept > 0 and ck.stat().st_size <= limit
    rows, reused = resume(ck, tmp_path)
    assert rows == clean["cat"] and reused == kept


@pytest.mark.faults
def test_out_failing_after_the_search_prints_and_keeps_the_ranking(clean, tmp_path,
                                                                    small_disk):
    (small_disk / "filler").write_bytes(b"x" * 8192)  # the disk is full
    code, out, err = run_cli(*SMALL, "--workers", "2", "--json", "--out",
                             str(small_disk / "rank.md"), cwd=tmp_path)
    assert code == 1 and ranking(out) == clean["small"]  # printed despite the failure
    last = err.strip().splitlines()[-1]
    assert re.match(rf"halfcar: error: '{small_disk}/rank.md': cannot write it: No space "
                    r"left on device; the ranking is printed above; the 3 finished rows are "
                    r"in '(\S+)': run again with --resume \1$", last), last
    assert sorted(p.name for p in small_disk.iterdir()) == ["filler"]  # no temporary file
    rows, reused = resume(tmp_path / PARTIAL.search(last).group(1), tmp_path, SMALL)
    assert rows == clean["small"] and reused == 3


@pytest.mark.faults
def test_simulate_out_needs_no_second_copy_and_leaves_no_temporary(tmp_path, tmpfs):
    """The CSV streams into its final file: a disk with room for one copy is enough (the
    old copy-behind-the-header needed two), and a failure leaves no hidden file."""
    args = ["simulate", "--layout", "S1", "--duration", "5", "--seed", "1"]
    code, _, err = run_cli(*args, "--out", str(tmp_path / "ref.csv"), cwd=tmp_path)
    assert code == 0, err
    size = (tmp_path / "ref.csv").stat().st_size
    disk = tmpfs((size // 4096 + 4) * 4096)  # room for the file once, not twice
    code, _, err = run_cli(*args, "--out", str(disk / "run.csv"), cwd=tmp_path)
    assert code == 0, err
    assert (disk / "run.csv").read_bytes() == (tmp_path / "ref.csv").read_bytes()
    code, _, err = run_cli(*args, "--out", str(disk / "more.csv"), cwd=tmp_path)  # full
    assert code == 1 and "Traceback" not in err and err.count("\n") == 1
    assert err.startswith(f"halfcar: error: '{disk}/more.csv': cannot write it: No space "
                          "left on device"), err
    assert sorted(p.name for p in disk.iterdir()) == ["run.csv"]  # no temporary file left
    assert (disk / "run.csv").read_bytes() == (tmp_path / "ref.csv").read_bytes()


# -- the partial file (fast, in this process) -------------------------------------------------

def _cli(capsys, *argv):
    """``halfcar`` in this process (its main returns the status, even for usage errors)."""
    code = cli.main(list(argv))
    return (code, *capsys.readouterr())


@pytest.fixture
def flaky(monkeypatch):
    """Every unit of a network with an inerter fails."""
    real = search_module.tune

    def tune(task):
        if "b" in task.network:
            raise RuntimeError("worker lost")
        return real(task)

    monkeypatch.setattr(search_module, "tune", tune)
    return real


def _partial_of(err: str) -> str:
    return PARTIAL.search(err.strip().splitlines()[-1]).group(1)


def test_a_failed_unit_leaves_a_partial_checkpoint(capsys, tmp_path, monkeypatch, flaky):
    monkeypatch.chdir(tmp_path)
    code, _, err = _cli(capsys, *SMALL, "--workers", "1")
    assert code == 1  # a run that could not finish, not bad input
    last = err.strip().splitlines()[-1]
    assert last.startswith("halfcar: error: 2 of 3 networks did not finish")
    partial = _partial_of(err)
    assert (tmp_path / partial).is_file()  # a new file of its own, in the current folder
    monkeypatch.setattr(search_module, "tune", flaky)
    code, out, _ = _cli(capsys, *SMALL, "--workers", "1", "--resume", partial)
    assert code == 0 and "1 resumed" in out


def test_two_failing_runs_never_share_a_partial_file(capsys, tmp_path, monkeypatch, flaky):
    monkeypatch.chdir(tmp_path)
    first = _partial_of(_cli(capsys, *SMALL, "--workers", "1")[2])
    before = Path(first).read_bytes()
    second = _partial_of(_cli(capsys, *SMALL, "--workers", "1", "--seed", "5")[2])
    assert first != second and Path(first).read_bytes() == before
    assert json.loads(Path(second).read_text().splitlines()[0])["settings"]["seed"] == 5


def test_a_folder_in_the_way_gets_another_name(capsys, tmp_path, monkeypatch, flaky):
    monkeypatch.chdir(tmp_path)
    names = iter(["taken.partial.jsonl", "free.partial.jsonl"])
    monkeypatch.setattr(cmd_catalogue, "partial_name", lambda n=0: next(names))
    (tmp_path / "taken.partial.jsonl").mkdir()
    code, _, err = _cli(capsys, *SMALL, "--workers", "1")
    assert code == 1 and _partial_of(err) == "free.partial.jsonl"
    assert len(read_checkpoint("free.partial.jsonl")[1]) == 1


def test_an_unusable_current_folder_falls_back_to_the_temporary_one(capsys, tmp_path,
                                                                     monkeypatch, flaky):
    gone = tmp_path / "gone"
    gone.mkdir()
    monkeypatch.chdir(gone)
    gone.rmdir()  # the current folder was removed under the run: nothing can be made in it
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)
    code, _, err = _cli(capsys, *SMALL, "--workers", "1")
    assert code == 1 and "Traceback" not in err
    path = Path(_partial_of(err))
    assert path.parent == tmp_path and len(read_checkpoint(path)[1]) == 1
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(search_module, "tune", flaky)
    code, out, _ = _cli(capsys, *SMALL, "--workers", "1", "--resume", str(path))
    assert code == 0 and "1 resumed" in out


# -- output files through symlinks, modes, temporary files (fast) ---------------------------------

def test_a_symlinked_output_updates_its_target(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").mkdir()
    target = tmp_path / "data" / "sweep.csv"
    target.write_text("old\n")
    target.chmod(0o640)
    (tmp_path / "link.csv").symlink_to("data/sweep.csv")
    code, _, err = _cli(capsys, "sweep", "--roads", "A", "--speeds", "10", "--csv", "link.csv")
    assert code == 0, err
    assert (tmp_path / "link.csv").is_symlink()  # still a link ...
    assert target.read_text().startswith("#") or "body_acc" in target.read_text()
    assert target.read_text() != "old\n"  # ... to the new data
    assert stat.S_IMODE(target.stat().st_mode) == 0o640  # the file's mode kept
    assert sorted(p.name for p in (tmp_path / "data").iterdir()) == ["sweep.csv"]


def test_a_new_output_file_follows_the_umask(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    old = os.umask(0o027)
    try:
        code, _, err = _cli(capsys, "sweep", "--roads", "A", "--speeds", "10", "--csv",
                            "new.csv")
    finally:
        os.umask(old)
    assert code == 0, err
    assert stat.S_IMODE((tmp_path / "new.csv").stat().st_mode) == 0o640  # 0666 & ~027


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("halfcar: error: "), err
    return lines[0]


def _device(folder: Path, name: str, minor: int) -> Path:
    """A memory device node of our own (1, 3: null; 1, 7: full), never /dev's."""
    path = folder / name
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, minor))
    except OSError as e:
        pytest.skip(f"cannot make a device node here ({e.strerror})")
    return path


def test_an_output_through_a_symlink_to_a_fifo_goes_into_the_fifo(capsys, tmp_path,
                                                                   monkeypatch):
    monkeypatch.chdir(tmp_path)
    os.mkfifo("pipe")
    Path("link.csv").symlink_to("pipe")
    reader = os.open("pipe", os.O_RDONLY | os.O_NONBLOCK)  # the sweep fits the pipe's buffer
    try:
        code, _, err = _cli(capsys, "sweep", "--roads", "A", "--speeds", "10", "--csv",
                            "link.csv")
        data = os.read(reader, 65536)
    finally:
        os.close(reader)
    assert code == 0, err
    assert b"body_acc" in data and data.endswith(b"\n")
    assert stat.S_ISFIFO(os.lstat("pipe").st_mode) and Path("link.csv").is_symlink()
    assert sorted(os.listdir()) == ["link.csv", "pipe"]


def test_an_output_fifo_nobody_reads_is_one_line_at_once(capsys, tmp_path, monkeypatch):
    """Bad input, found before the work: status 2 (it was 1, found when writing)."""
    monkeypatch.chdir(tmp_path)
    os.mkfifo("pipe.csv")
    t0 = time.perf_counter()
    with capped(seconds=20):
        code, _, err = _cli(capsys, "sweep", "--roads", "A", "--speeds", "10", "--csv",
                            "pipe.csv")
    assert code == 2 and "FIFO that nobody reads" in _one_line(err)
    assert time.perf_counter() - t0 < 5
    assert stat.S_ISFIFO(os.lstat("pipe.csv").st_mode)


#: A command for each option that writes a file: (argv before the option, option, suffix).
WRITERS = [
    (["sweep", "--roads", "A", "--speeds", "10"], "--csv", ".csv"),
    (["sweep", "--roads", "A", "--speeds", "10"], "--plot", ".png"),
    (SMALL + ["--workers", "1"], "--out", ".md"),
    (SMALL + ["--workers", "1"], "--resume", ".jsonl"),
    (["pareto", "--points", "3"], "--csv", ".csv"),
    (["simulate"], "--out", ".csv"),
    (["event", "--event", "bump:height=0.05,length=0.5"], "--csv", ".csv"),
    (["bode"], "--out", ".png"),
    (["psd"], "--out", ".csv"),
]


def _bad_target(kind: str, suffix: str) -> str:
    """Make, in the current folder, an output target of this kind; its name."""
    import socket

    if kind == "fifo":  # through a symlink, as the audit found it
        os.mkfifo("pipe")
        Path("link" + suffix).symlink_to("pipe")
        return "link" + suffix
    if kind == "socket":
        sock = socket.socket(socket.AF_UNIX)
        sock.bind("sock" + suffix)
        sock.close()
        return "sock" + suffix
    if kind == "directory":
        os.mkdir("dir" + suffix)
        return "dir" + suffix
    if kind == "missing-folder":
        return "no/such/out" + suffix
    Path("file").write_text("")  # a folder that is a file
    return "file/out" + suffix


@pytest.mark.parametrize("kind, message", [
    ("fifo", "FIFO that nobody reads"), ("socket", "it is a socket"),
    ("directory", "is a directory"), ("missing-folder", "does not exist"),
    ("folder-is-file", "is not a folder")])
@pytest.mark.parametrize("argv, option, suffix", WRITERS,
                         ids=[f"{w[0][0]}{w[1]}" for w in WRITERS])
def test_an_unusable_output_is_refused_before_the_work(capsys, tmp_path, monkeypatch, argv,
                                                       option, suffix, kind, message):
    """``catalogue --out link.md`` (a symlink to a FIFO nobody reads) computed everything,
    exited 1 and left a partial file behind.  Every output of every command is checked
    before the work: status 2, one line naming the option, nothing computed (the
    catalogue's search is replaced by a failure), no file left behind."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(search_module, "catalogue", _never)
    target = _bad_target(kind, suffix)
    before = sorted(os.listdir())
    t0 = time.perf_counter()
    with capped(seconds=20):
        code, _, err = _cli(capsys, *argv, option, target)
    line = _one_line(err)
    assert code == 2, err
    if option == "--resume" and kind in ("fifo", "socket"):  # read back: only a file
        message = "(it is a FIFO)" if kind == "fifo" else "(it is a socket)"
        assert "--resume must be a regular file" in line and "halfcar writes" not in line
    assert option in line and message in line, line
    assert sorted(os.listdir()) == before
    assert time.perf_counter() - t0 < 5


def _never(*args, **kwargs):
    raise AssertionError("the search ran before its output was checked")


def test_a_fifo_with_a_reader_gets_the_catalogue(capsys, tmp_path, monkeypatch):
    """The up-front check opens the FIFO and keeps it open for the writer: the reader sees
    the ranking, not an early end of file."""
    monkeypatch.chdir(tmp_path)
    os.mkfifo("pipe")
    Path("link.md").symlink_to("pipe")
    reader = os.open("pipe", os.O_RDONLY | os.O_NONBLOCK)
    try:
        code, _, err = _cli(capsys, *SMALL, "--workers", "1", "--out", "link.md")
        data = os.read(reader, 65536)
        eof = os.read(reader, 1)
    finally:
        os.close(reader)
    assert code == 0, err
    assert b"halfcar catalogue" in data and eof == b""
    assert sorted(os.listdir()) == ["link.md", "pipe"]


def test_a_junk_resume_file_is_refused_before_the_enumeration(capsys, tmp_path,
                                                              monkeypatch):
    """A 1 GB junk --resume file cost 2.1 GB and 6.8 s: here 200 MB are refused from the
    first line, before the networks are enumerated, under a memory cap."""
    import importlib

    catalogue = importlib.import_module("lti.catalogue")  # lti.catalogue is the verb
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(catalogue, "enumerate_networks", _never)
    with open("junk.jsonl", "wb") as fh:
        fh.truncate(200 * 2**20)
    t0 = time.perf_counter()
    with capped(extra=128 * 2**20, seconds=20):
        code, _, err = _cli(capsys, *SMALL, "--workers", "1", "--resume", "junk.jsonl")
    assert code == 2 and "is not a halfcar checkpoint" in _one_line(err)
    assert time.perf_counter() - t0 < 0.5


@pytest.mark.parametrize("minor, status, message", [(3, 0, None),
                                                    (7, 1, "No space left on device")])
def test_an_output_through_a_symlink_to_a_device_never_replaces_it(capsys, tmp_path,
                                                                    monkeypatch, minor,
                                                                    status, message):
    """As root a rename over /dev/full destroyed the node: here a private node."""
    monkeypatch.chdir(tmp_path)
    node = _device(tmp_path, "dev", minor)
    Path("link.csv").symlink_to(node)
    code, _, err = _cli(capsys, "sweep", "--roads", "A", "--speeds", "10", "--csv",
                        "link.csv")
    assert code == status, err
    if message is not None:
        line = _one_line(err)
        assert message in line and "link.csv" in line
    st = os.lstat(node)
    assert stat.S_ISCHR(st.st_mode) and st.st_rdev == os.makedev(1, minor)


@pytest.mark.parametrize("what", ["fifo", "/dev/zero"])
def test_resume_from_a_fifo_or_dev_zero_is_refused_at_once(capsys, tmp_path, monkeypatch,
                                                           what):
    """Before: a FIFO blocked for ever, /dev/zero was read until the machine ran out of
    memory.  Here under a memory and time cap."""
    monkeypatch.chdir(tmp_path)
    if what == "fifo":
        os.mkfifo("run.jsonl")
    else:
        Path("run.jsonl").symlink_to(what)
    kind = "a FIFO" if what == "fifo" else "a character device"
    t0 = time.perf_counter()
    with capped(extra=256 * 2**20, seconds=20):
        code, _, err = _cli(capsys, *SMALL, "--workers", "1", "--resume", "run.jsonl")
    assert code == 2, err
    assert f"'run.jsonl' is not a regular file (it is {kind})" in _one_line(err)
    assert time.perf_counter() - t0 < 5


@pytest.mark.parametrize("what", ["fifo", "/dev/zero"])
def test_security_from_a_fifo_or_dev_zero_is_refused_at_once(capsys, tmp_path, what):
    pytest.importorskip("distributed")
    path = tmp_path / "tls.toml"
    if what == "fifo":
        os.mkfifo(path)
    else:
        path.symlink_to(what)
    kind = "a FIFO" if what == "fifo" else "a character device"
    with capped(extra=256 * 2**20, seconds=20):
        code, _, err = _cli(capsys, *SMALL, "--scheduler", "tls://127.0.0.1:8786",
                            "--security", str(path))
    assert code == 2, err
    assert f"tls.toml' is not a regular file (it is {kind})" in _one_line(err)


def test_a_killed_writer_s_temporary_file_is_removed_next_time(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f".out.csv.{dead.pid}.0badc0de.tmp"
    stale.write_text("half")
    mine = tmp_path / f".out.csv.{os.getpid()}.feedf00d.tmp"  # a live writer's: kept
    mine.write_text("busy")
    files.write_atomic(tmp_path / "out.csv", lambda fh: fh.write(b"x\n"))
    assert sorted(p.name for p in tmp_path.iterdir()) == [mine.name, "out.csv"]


def test_a_failed_write_leaves_the_target_and_no_temporary(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")

    def fail(fh):
        fh.write(b"half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        files.write_atomic(target, fail)
    assert target.read_text() == "old\n" and [p.name for p in tmp_path.iterdir()] == ["out.csv"]


# -- repeated --bounds, start-up interrupts, stdout ------------------------------------------------

@pytest.mark.parametrize("command", [
    ["optimize", "--particles", "5", "--iterations", "2"],
    ["design-inerter", "--layout", "S1"],
])
def test_bounds_given_twice_are_refused(capsys, command):
    code, _, err = _cli(capsys, *command, "--bounds", "b=50:60,b=700:800")
    assert code == 2 and err == "halfcar: error: --bounds: 'b' is given more than once\n"


def test_a_huge_echoed_value_is_cut_in_the_error_line(capsys):
    code, _, err = _cli(capsys, "check", "--front", "k" + "x" * 100_000 + "=1")
    assert code == 2 and err.count("\n") == 1 and len(err) < 800
    assert "characters left out" in err


def _numpy_loaded(pid: int) -> bool:
    try:
        return "_multiarray_umath" in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


@pytest.mark.faults
def test_ctrl_c_during_start_up_prints_no_traceback(tmp_path):
    """SIGINT while ``halfcar check`` imports numpy and its modules (the first ~0.3 s, where
    it used to print a traceback; seen from /proc once numpy's core is mapped) and after:
    one line, or nothing once it has finished."""
    for delay in (0.0, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.25):
        p = halfcar("check", cwd=tmp_path)
        end = time.monotonic() + 30
        while not _numpy_loaded(p.pid) and p.poll() is None and time.monotonic() < end:
            time.sleep(0.001)
        time.sleep(delay)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
        assert "Traceback" not in err, (delay, err)
        assert err in ("", "halfcar: interrupted\n"), (delay, err)
        assert p.returncode in (0, 130, -signal.SIGINT), (delay, p.returncode)


@pytest.mark.parametrize("argv", [["check", "--json"], ["sweep"], ["roads"], ["--help"],
                                  ["check", "--help"], []])
def test_a_full_stdout_is_one_error_line(tmp_path, argv):
    with open("/dev/full", "w") as full:
        p = halfcar(*argv, cwd=tmp_path, stdout=full)
        _, err = p.communicate(timeout=60)
    assert p.returncode == 1
    assert err == "halfcar: error: cannot write to standard output: No space left on device\n"


def test_a_closed_stdout_is_one_error_line(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run(f"{sys.executable} -m lti.app.cli check >&-", shell=True, cwd=tmp_path,
                       env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert r.stderr == ("halfcar: error: standard output is closed: nothing could be "
                        "printed\n")


# -- a cluster: a frozen worker, a lost scheduler, TLS (only on 127.0.0.1) ------------------------

def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.faults
def test_a_frozen_dask_worker_is_named_by_the_watchdog(clean, tmp_path):
    """One of two workers of a LocalCluster on 127.0.0.1 is SIGSTOPped: the run stops once
    nothing has finished for --stall-timeout, names the stuck network and says how to
    resume; the rows resume to the clean ranking."""
    distributed = pytest.importorskip("distributed")
    ck = tmp_path / "run.jsonl"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        victim = sorted(client.run(os.getpid).values())[0]
        os.kill(victim, signal.SIGSTOP)
        try:
            t0 = time.monotonic()
            code, out, err = run_cli(*SMALL, "--scheduler", cluster.scheduler_address,
                                     "--stall-timeout", "5", "--resume", str(ck), cwd=tmp_path)
            seconds = time.monotonic() - t0
        finally:
            os.kill(victim, signal.SIGCONT)
    assert code == 1 and "Traceback" not in err and seconds < 30
    last = err.strip().splitlines()[-1]
    assert re.match(r"halfcar: error: \d of 3 networks did not finish \('[^']+'.*: Stalled: "
                    r"no work unit finished for 5 s \(a stopped or unreachable worker\?\)\); "
                    rf"\d finished; they are in '{ck}': run again with it to resume$",
                    last), last
    rows, _ = resume(ck, tmp_path, SMALL)
    assert rows == clean["small"]


@pytest.mark.faults
def test_a_killed_scheduler_is_one_line_and_keeps_the_rows(clean, tmp_path):
    pytest.importorskip("distributed")
    port = _free_port()
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler",
                                  "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], **quiet)
    workers = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker",
                                f"tcp://127.0.0.1:{port}", "--nthreads", "1", "--nworkers",
                                "2", "--no-dashboard", "--host", "127.0.0.1"], **quiet)
    try:
        proc = halfcar(*CAT, "--scheduler", f"tcp://127.0.0.1:{port}", cwd=tmp_path)
        wait_for_rows(proc, 3)
        scheduler.kill()
        t0 = time.monotonic()
        out, err = proc.communicate(timeout=240)
        seconds = time.monotonic() - t0
    finally:
        scheduler.kill()
        workers.terminate()
        workers.wait(timeout=30)
    assert proc.returncode == 1 and "Traceback" not in err and "distributed" not in err
    assert seconds < 40  # at once, or after dask's 30 s of reconnection attempts
    last = err.strip().splitlines()[-1]
    assert "cancelled (the executor was shut down, or the cluster lost its scheduler)" in last
    rows, reused = resume(tmp_path / PARTIAL.search(last).group(1), tmp_path)
    assert rows == clean["cat"] and reused >= 3


def test_an_impossible_port_is_refused_at_once(capsys):
    t0 = time.monotonic()
    code, _, err = _cli(capsys, *SMALL, "--scheduler", "tcp://127.0.0.1:99999")
    assert code == 2 and time.monotonic() - t0 < 2
    assert err == ("halfcar: error: --scheduler 'tcp://127.0.0.1:99999': the port must be "
                   "1-65535, got 99999\n")
    code, _, err = _cli(capsys, *SMALL, "--scheduler", "127.0.0.1:8786")
    assert code == 2 and "--scheduler must be tcp://HOST:PORT or tls://HOST:PORT" in err


def _credentials(folder: Path, name: str) -> Path:
    """A self-signed certificate and key (``Security.temporary()``, or openssl where the
    ``cryptography`` package is missing) and a --security file naming them."""
    try:
        from distributed.security import Security

        sec = Security.temporary()
        (folder / f"{name}.pem").write_text(sec.tls_client_cert)
        (folder / f"{name}.key").write_text(sec.tls_client_key)
    except ImportError:
        subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days",
                        "2", "-subj", "/CN=dask-internal", "-addext",
                        "subjectAltName=DNS:dask-internal", "-keyout", str(folder / f"{name}.key"),
                        "-out", str(folder / f"{name}.pem")], check=True, capture_output=True)
    toml = folder / f"{name}.toml"
    toml.write_text(f'ca = "{name}.pem"\ncert = "{name}.pem"\nkey = "{name}.key"\n')
    return toml


@pytest.mark.faults
def test_tls_refuses_a_client_without_the_certificate(clean, tmp_path):
    distributed = pytest.importorskip("distributed")
    from distributed.security import Security

    good, bad = _credentials(tmp_path, "good"), _credentials(tmp_path, "bad")
    pem, key = str(tmp_path / "good.pem"), str(tmp_path / "good.key")
    sec = Security(tls_ca_file=pem, tls_scheduler_cert=pem, tls_scheduler_key=key,
                   tls_worker_cert=pem, tls_worker_key=key, tls_client_cert=pem,
                   tls_client_key=key, require_encryption=True)
    # the client trusts the cluster's CA, so only the cluster can say no (to bad.pem)
    bad.write_text('ca = "good.pem"\ncert = "bad.pem"\nkey = "bad.key"\n')
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tls", host="127.0.0.1", security=sec,
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tls://127.0.0.1:")
        code, _, err = run_cli(*SMALL, "--scheduler", address, cwd=tmp_path)
        assert code == 2 and err.count("\n") == 1 and "give --security FILE" in err
        code, _, err = run_cli(*SMALL, "--scheduler", address, "--security", str(bad),
                               cwd=tmp_path)
        assert code == 2 and err.count("\n") == 1 and "cannot connect" in err, err
        code, _, err = run_cli(*SMALL, "--scheduler", address.replace("tls", "tcp"),
                               cwd=tmp_path)
        assert code == 2 and "cannot connect" in err
        code, out, err = run_cli(*SMALL, "--scheduler", address, "--security", str(good),
                                 "--json", cwd=tmp_path)
    assert code == 0, err
    assert ranking(out) == clean["small"]


def test_security_needs_a_tls_address_and_a_complete_file(capsys, tmp_path):
    (tmp_path / "s.toml").write_text('ca = "nope.pem"\n')
    code, _, err = _cli(capsys, *SMALL, "--security", str(tmp_path / "s.toml"))
    assert code == 2 and "--security needs --scheduler tls://HOST:PORT" in err
    code, _, err = _cli(capsys, *SMALL, "--scheduler", "tcp://127.0.0.1:8786", "--security",
                        str(tmp_path / "s.toml"))
    assert code == 2 and "--security needs a tls:// scheduler address" in err
    pytest.importorskip("distributed")
    code, _, err = _cli(capsys, *SMALL, "--scheduler", "tls://127.0.0.1:8786", "--security",
                        str(tmp_path / "s.toml"))
    assert code == 2 and "ca file" in err and "does not exist" in err
