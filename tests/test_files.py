"""Files under hostile input (issue 23, items 17, 19, 20): :mod:`lti.files`.

* Outputs: only regular files are replaced; FIFOs, character devices and descriptors are
  written in place; a FIFO nobody reads, a socket, a block device are refused at once.
  Real FIFOs, sockets and device nodes are made in a temporary folder (``os.mknod``, where
  allowed): a regression replaces those, never ``/dev/null``.
* Inputs: regular files only, never blocking, with a size cap (real FIFOs, ``/dev/zero``,
  a ``/proc`` file of size 0).
* TOML bombs (long dotted keys, long headers, deep nesting) through the vehicle, profile
  and ``--security`` readers, in a fresh interpreter under ``RLIMIT_AS`` and a timer, so a
  regression fails the test instead of exhausting the machine.
"""

from __future__ import annotations

import errno
import json
import os
import re
import socket
import stat
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest
from guards import AT_ONCE, capped

from lti import files
from lti.app.cli import parser as cli
from lti.files import TOML_MAX_DEPTH, load_toml, read_regular

ROOT = Path(__file__).resolve().parents[1]


def _cli(capsys, *argv):
    code = cli.main(list(argv))
    return (code, *capsys.readouterr())


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("halfcar: error: "), err
    return lines[0]


def private_device(folder: Path, name: str, major: int, minor: int) -> Path:
    """A character device node of our own in ``folder`` (e.g. 1, 3: a null device)."""
    path = folder / name
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(major, minor))
    except (PermissionError, OSError) as e:
        pytest.skip(f"cannot make a device node here ({e.strerror})")
    return path


# -- outputs: what is not a regular file is never replaced ---------------------------------

def test_a_fifo_behind_a_symlink_is_written_into_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    (tmp_path / "out.csv").symlink_to("pipe")
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # someone reads it
    try:
        files.write_atomic(tmp_path / "out.csv", lambda fh: fh.write(b"a,b\n1,2\n"))
        assert os.read(reader, 1000) == b"a,b\n1,2\n"
    finally:
        os.close(reader)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv", "pipe"]  # no temporary


def test_check_target_finds_what_the_writer_would_and_keeps_the_fifo_open(tmp_path):
    """``check_target`` opens a stream as the writer will, before the work: a FIFO that
    nobody reads is ENXIO now.  A FIFO that opens is kept open for the writer, so its
    reader sees no end of file between the check and the write (a probe that closed it
    would end a reader such as ``cat`` before the data came)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(OSError, match="FIFO that nobody reads") as e:
        files.check_target(fifo)
    assert e.value.errno == errno.ENXIO
    assert files.check_target(tmp_path / "new.csv") is False
    assert files.check_target("/dev/null") is True
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    try:
        assert files.check_target(fifo) is True
        with pytest.raises(BlockingIOError):  # a writer is there: no data yet, no EOF
            os.read(reader, 10)
        files.write_atomic(fifo, lambda fh: fh.write(b"a,b\n"))
        assert os.read(reader, 10) == b"a,b\n"
        assert os.read(reader, 10) == b""  # the writer closed it: the end
    finally:
        os.close(reader)
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(tmp_path / "sock.csv"))
    sock.close()
    assert files.kind_of(tmp_path / "sock.csv") == "a socket"
    assert files.kind_of(tmp_path / "none" / "x") is None
    with pytest.raises(OSError, match="it is a socket"):
        files.check_target(tmp_path / "sock.csv")


def test_a_fifo_nobody_reads_is_refused_at_once(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    t0 = time.perf_counter()
    with capped(seconds=5), pytest.raises(OSError, match="FIFO that nobody reads") as e:
        files.write_atomic(fifo, lambda fh: fh.write(b"x"))
    assert time.perf_counter() - t0 < AT_ONCE
    assert e.value.errno == errno.ENXIO and e.value.filename == str(fifo)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


@pytest.mark.parametrize("minor, failure", [(3, None), (7, "No space left on device")])
def test_a_device_behind_a_symlink_is_written_in_place(tmp_path, minor, failure):
    """A private null (1, 3) and full (1, 7) device: the first takes the data, the second
    fails with ENOSPC in one OSError; both nodes stay devices."""
    node = private_device(tmp_path, "dev", 1, minor)
    link = tmp_path / "out.csv"
    link.symlink_to(node)
    if failure is None:
        files.write_atomic(link, lambda fh: fh.write(b"data\n"))
    else:
        with pytest.raises(OSError, match=failure) as e:
            files.write_atomic(link, lambda fh: fh.write(b"data\n"))
        assert e.value.filename == str(link)
    st = os.lstat(node)
    assert stat.S_ISCHR(st.st_mode) and st.st_rdev == os.makedev(1, minor)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dev", "out.csv"]


def test_a_descriptor_named_as_a_file_is_written_through(tmp_path):
    """``/dev/fd/N`` (what ``/dev/stdout`` leads to) is written through descriptor N, at
    its offset, not replaced by a file named after the link's text (``pipe:[...]``)."""
    r, w = os.pipe()
    try:
        files.write_atomic(f"/dev/fd/{w}", lambda fh: fh.write(b"through the pipe\n"))
        os.close(w)
        assert os.read(r, 100) == b"through the pipe\n"
    finally:
        os.close(r)
    log = tmp_path / "log.txt"
    with open(log, "w") as fh:  # a regular file behind the descriptor: appended at its offset
        fh.write("before\n")
        fh.flush()
        files.write_atomic(f"/proc/self/fd/{fh.fileno()}", lambda out: out.write(b"after\n"))
        assert files.in_place(f"/proc/self/fd/{fh.fileno()}")
    assert log.read_text() == "before\nafter\n"
    assert files.resolved("/dev/stdout") == Path("/proc/self/fd/1")


def test_what_is_neither_a_file_nor_a_stream_is_refused(tmp_path):
    sock = tmp_path / "sock.csv"
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(sock))
    try:
        with pytest.raises(OSError, match="it is a socket"):
            files.write_atomic(sock, lambda fh: fh.write(b"x"))
        assert stat.S_ISSOCK(os.lstat(sock).st_mode)
    finally:
        server.close()
    other = f"/proc/{os.getppid()}/fd/1"
    with pytest.raises(OSError, match="another process's descriptor"):
        files.in_place(other)


def test_a_fifo_made_during_the_write_is_not_replaced(tmp_path):
    """The target is judged again just before the rename."""
    target = tmp_path / "out.csv"

    def write(fh):
        fh.write(b"x")
        os.mkfifo(target)  # something else took the name meanwhile

    with pytest.raises(OSError, match="it is a FIFO"):
        files.write_atomic(target, write)
    assert stat.S_ISFIFO(os.lstat(target).st_mode)
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]  # the temporary removed


def test_a_stream_is_never_written_when_nothing_may_be_replaced(tmp_path):
    node = private_device(tmp_path, "null", 1, 3)
    with pytest.raises(FileExistsError):
        files.write_atomic(node, lambda fh: fh.write(b"x"), replace=False)


def test_regular_files_and_new_names_are_still_atomic(tmp_path):
    assert not files.in_place(tmp_path / "new.csv")
    (tmp_path / "old.csv").write_text("old")
    assert not files.in_place(tmp_path / "old.csv")
    inode = (tmp_path / "old.csv").stat().st_ino
    files.write_atomic(tmp_path / "old.csv", lambda fh: fh.write(b"new"))
    assert (tmp_path / "old.csv").read_text() == "new"
    assert (tmp_path / "old.csv").stat().st_ino != inode  # renamed over, not written into


# -- inputs: regular files only, never blocking, with a size cap ---------------------------

def test_reads_refuse_fifos_devices_folders_and_missing_paths_at_once(tmp_path):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)  # nobody writes: a blocking open would wait for ever
    (tmp_path / "zero.toml").symlink_to("/dev/zero")
    cases = {fifo: "is not a regular file (it is a FIFO)",
             tmp_path / "zero.toml": "is not a regular file (it is a character device)",
             tmp_path: "is not a regular file (it is a directory)",
             tmp_path / "missing.toml": "does not exist"}
    t0 = time.perf_counter()
    with capped(extra=64 * 2**20, seconds=5):
        for path, message in cases.items():
            with pytest.raises(ValueError, match=rf"^the file {re.escape(message)}$"):
                read_regular(path, 1000, "the file")
    assert time.perf_counter() - t0 < AT_ONCE


def test_reads_stop_at_the_cap_whatever_the_size_says(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(b"x" * 101)
    with pytest.raises(ValueError, match="has 101 bytes; at most 100"):
        read_regular(big, 100, "the file")
    assert read_regular(big, 101, "the file") == b"x" * 101
    # a /proc file reports size 0: it is read to its end, and refused beyond the cap
    assert os.stat("/proc/self/status").st_size == 0
    with pytest.raises(ValueError, match="has more than 10 bytes"):
        read_regular("/proc/self/status", 10, "the file")


# -- TOML bombs ---------------------------------------------------------------------------

#: The bombs of the issue: a 60 KB dotted key (2.9 GB in tomllib), a header of 100 000
#: parts (39 s), deep arrays and inline tables (RecursionError).
BOMBS = {
    "dotted key": "[vehicle]\na" + ".a" * 30_000 + " = 1\n",
    "header": "[a" + ".a" * 100_000 + "]\n",
    "inline dotted key": "x = {" + "a." * 30_000 + "a = 1}\n",
    "deep arrays": "x = " + "[" * 5_000 + "]" * 5_000 + "\n",
    "deep tables": "x = " + "{a = " * 400 + "1" + "}" * 400 + "\n",
    "many keys": "".join(f"k{i} = 1\n" for i in range(60_000)),  # 0.6 MB
}

READERS = """
import json, signal, sys, time, types
from pathlib import Path
from lti.vehicle import HalfCar
from lti.profile import read_profile

from lti.app.cli.cluster import security_of
import distributed.security  # imported before the clock starts

def security(path):
    return security_of(types.SimpleNamespace(scheduler="tls://127.0.0.1:8786",
                                             security=str(path)))

def expire(*_):
    raise TimeoutError("still parsing after 5 s")

signal.signal(signal.SIGALRM, expire)
readers = {"vehicle": HalfCar.from_toml, "profile": read_profile, "security": security}
for path in sys.argv[1:]:
    for name, read in readers.items():
        t0 = time.perf_counter()
        signal.alarm(5)
        try:
            read(path)
            kind, message = "none", ""
        except BaseException as e:
            kind, message = type(e).__name__, str(e)
        signal.alarm(0)
        print(json.dumps({"file": Path(path).name, "reader": name, "error": kind,
                          "message": message[:300], "seconds": time.perf_counter() - t0}))
"""


@pytest.fixture(scope="module")
def bomb_results(tmp_path_factory):
    """Every bomb through every reader, in a fresh interpreter under a 1.5 GB address
    space limit (the interpreter and numpy take about 0.2 GB of it)."""
    pytest.importorskip("distributed")
    import resource

    folder = tmp_path_factory.mktemp("bombs")
    paths = []
    for i, text in enumerate(BOMBS.values()):
        paths.append(folder / f"bomb{i}.toml")
        paths[-1].write_text(text)

    def cap():
        resource.setrlimit(resource.RLIMIT_AS, (1536 * 2**20, 1536 * 2**20))

    out = subprocess.run([sys.executable, "-c", READERS, *map(str, paths)],
                         env=dict(os.environ, PYTHONPATH=str(ROOT)), preexec_fn=cap,
                         capture_output=True, text=True, timeout=240)
    assert out.returncode == 0, out.stderr
    rows = [json.loads(line) for line in out.stdout.splitlines()]
    return {(r["file"], r["reader"]): r for r in rows}


@pytest.mark.parametrize("reader", ["vehicle", "profile", "security"])
@pytest.mark.parametrize("bomb", list(BOMBS))
def test_toml_bombs_are_refused_at_once(bomb_results, bomb, reader):
    row = bomb_results[(f"bomb{list(BOMBS).index(bomb)}.toml", reader)]
    assert row["error"] == "InputError", row
    assert "\n" not in row["message"] and f"bomb{list(BOMBS).index(bomb)}.toml" in \
        row["message"]
    assert "refused" in row["message"] or "at most" in row["message"]  # or too large
    assert row["seconds"] < AT_ONCE, row


def test_a_vehicle_bomb_is_one_error_line_and_status_2(capsys, tmp_path):
    for name, text in BOMBS.items():
        path = tmp_path / "car.toml"
        path.write_text(text)
        t0 = time.perf_counter()
        with capped(seconds=10):
            code, _, err = _cli(capsys, "check", "--vehicle", str(path))
        assert code == 2, (name, err)
        line = one_error_line(err)
        assert "vehicle file" in line and "car.toml" in line and "refused" in line
        assert time.perf_counter() - t0 < AT_ONCE, name


def test_a_profile_bomb_is_one_error_line_and_status_2(capsys, tmp_path):
    path = tmp_path / "profile.toml"
    path.write_text(BOMBS["header"])
    with capped(seconds=10):
        code, _, err = _cli(capsys, "check", "--profile", str(path))
    assert code == 2
    assert "profile file" in one_error_line(err)


@pytest.mark.parametrize("text", [
    # what halfcar's own files hold
    "[vehicle]\nbody_mass = 690.0  # kg\npitch_inertia = 1222.0\n",
    '[[condition]]\nname = "city"\nroad = "B"\nspeed = 13.9\nshare = 0.4\n\n'
    '[[condition]]\nname = "motorway"\nroad = "A"\nspeed = 33.3\nshare = 0.6\n\n'
    '[[load]]\nname = "empty"\nshare = 1\n',
    'ca = "ca.pem"        # the CA\ncert = "client.pem"\nkey = "client.key"\n',
    # the rest of TOML: dotted keys, quoted keys, strings of every kind, arrays, dates
    'a.b."c.d".e = 1\n"x y" = 2\n\'lit.eral\' = 3\n',
    's = "a \\"quoted\\" [not an array] # not a comment"\n'
    "t = 'C:\\path\\[x]'\n"
    'u = """\nmulti\nline \\""" ""\n[not a table]\n"""\n'
    "v = '''two\nlines''''\n",
    "x = [1, [2.5, -3e-2], {a.b = 1979-05-27T07:32:00.999-07:00}, [], 'x']\n"
    "y = { p = [ { q = 1 } ], r = 1979-05-27 }\n[t.u]\nw = inf\n[[arr.of]]\nz = 0x1f\n"
    "[[arr.of]]\nz = 1_000\n",
    # exactly at the limits
    ".".join(["k"] * TOML_MAX_DEPTH) + " = 1\n",
    "x = " + "[" * (TOML_MAX_DEPTH - 1) + "]" * (TOML_MAX_DEPTH - 1) + "\n",
])
def test_the_scan_lets_valid_toml_through_unchanged(text):
    assert load_toml(text, "f") == tomllib.loads(text)


@pytest.mark.parametrize("text, rule", [
    (".".join(["k"] * (TOML_MAX_DEPTH + 1)) + " = 1\n", "a dotted key of more than"),
    ("x = " + "[" * TOML_MAX_DEPTH + "]" * TOML_MAX_DEPTH + "\n", "a value nested more than"),
    ("[" + ".".join(["a"] * 20) + "]\n" + ".".join(["b"] * 20) + " = 1\n",
     "a value nested more than"),  # a header and a key together, 40 levels
    ("[[a]]\n" + "x = 1\n" * 3 + "y = [" + "1," * 30_000 + "]\n", "more than TOML_MAX_ITEMS"),
    ("a " * 200_000, "more than TOML_MAX_TOKENS"),
])
def test_the_scan_refuses_one_step_beyond_the_limits(text, rule):
    with pytest.raises(ValueError, match=rf"^f: line \d+: {rule}"):
        load_toml(text, "f")


def test_a_recursion_error_in_the_parser_is_an_input_error(monkeypatch):
    def deep(text):
        raise RecursionError("maximum recursion depth exceeded")

    monkeypatch.setattr(tomllib, "loads", deep)
    with pytest.raises(ValueError, match="^f: nested too deeply to parse"):
        load_toml("x = 1", "f")
