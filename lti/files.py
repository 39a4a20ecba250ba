"""Files halfcar writes and reads: atomic outputs, streams written in place, bounded input.

Every file halfcar writes as a whole (the command line's output files, a checkpoint
written at once) goes through :func:`atomic_writer`:

* **All or nothing.**  The data go to a temporary file in the target's folder, are
  flushed and fsynced, and the file is renamed over the target (``os.replace``): a reader
  sees the old file or the new one, never half of one.  A failure at any point (a full
  disk, a file-size limit, Ctrl-C, SIGTERM) removes the temporary file and leaves the
  target as it was.  A killed process (SIGKILL) cannot clean up: its temporary file is
  named after the target and the process id (``.<name>.<pid>.<random>.tmp``), and the next
  write of the same target removes those of processes that no longer run.
* **Only regular files are replaced.**  The rename happens only over a regular file or a
  name that does not exist yet (checked again just before it).  What is not a file is
  never replaced: a FIFO or a character device (``/dev/null``, a terminal) is written *in
  place*, as a stream (no temporary file, nothing to roll back); so is a descriptor of
  this process named as a file (``/dev/stdout``, ``/dev/fd/N``, ``/proc/self/fd/N``),
  written through that descriptor where it stands.  A FIFO with no reader is refused at
  once (never waited for); a block device, a socket or another process's descriptor is
  refused.  :func:`in_place` says which way a path is written.
* **Checked before the work.**  :func:`check_target` finds what :func:`atomic_writer`
  would refuse (it opens a stream the way the writer will: a FIFO that nobody reads is
  found then, not after an hour of work), so that a caller refuses a bad target before it
  starts.  The FIFO it opened is kept open for the writer, so its reader never sees an
  early end of file.
* **Symlinks are followed.**  Writing through ``link.csv`` replaces the file the link
  points to (written atomically beside *it*), so the link keeps working and its target is
  up to date; a dangling link creates its target.  The end of the chain is what the rules
  above judge (a link to a FIFO writes into the FIFO).
* **Permissions.**  An existing file keeps its mode (``chmod`` bits); a new file gets the
  usual ``0666`` less the process's umask, like any file a program creates (not the
  ``0600`` of :func:`tempfile.mkstemp`).
* **Errors name the file.**  An ``OSError`` is raised again with the target as its
  ``filename``, so the command line prints one line that says which file failed.

Every file halfcar reads as a whole is read with a bound: checkpoints and TLS credential
files through the functions below; vehicle and profile files check the same (a regular
file, its size) before they open, and are parsed by :func:`load_toml`.

* **Regular files only, never blocking.**  :func:`open_regular` looks (``stat``) before it
  opens and opens with ``O_NONBLOCK``, then checks the opened file again (``fstat``): a
  FIFO, a device such as ``/dev/zero``, a directory or a socket is refused in one line,
  and nothing waits for a writer.
* **A size cap.**  :func:`read_regular` reads at most its ``limit`` bytes: a larger file
  is refused, also one that grows while it is read or that reports no size (``/proc``).
* **TOML without bombs.**  :func:`load_toml` scans the text before :mod:`tomllib` parses
  it, in linear time, and refuses what would make the parser quadratic or recursive: a
  key or table header of more than :data:`TOML_MAX_DEPTH` dotted parts, values nested
  more than :data:`TOML_MAX_DEPTH` levels deep (tables, dotted keys, arrays and inline
  tables together), more than :data:`TOML_MAX_ITEMS` keys and array items, more than
  :data:`TOML_MAX_TOKENS` tokens (what keeps the scan itself fast).  A
  ``RecursionError`` inside the parser is refused the same way.  Each refusal is one
  ``ValueError`` line naming the file, the rule and the line number.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import stat
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import BinaryIO

from .errors import InputError, InputTypeError

__all__ = ["resolved", "kind_of", "in_place", "check_target", "atomic_writer",
           "write_atomic", "remove_stale", "open_regular", "read_regular", "read_limited",
           "load_toml", "read_toml", "TOML_MAX_DEPTH", "TOML_MAX_ITEMS", "TOML_MAX_TOKENS"]

#: Symlinks followed at most (a loop is refused like the operating system does).
MAX_LINKS = 40
#: Most dotted parts of a TOML key, and most levels of nesting of a TOML value.
TOML_MAX_DEPTH = 32
#: Most keys, table headers and array items of a TOML file.
TOML_MAX_ITEMS = 20_000
#: Most tokens (keys, values, strings, brackets and signs; not spaces and comments) of a
#: TOML file: the pre-scan takes about a microsecond each.
TOML_MAX_TOKENS = 100_000

#: A descriptor named as a file: /dev/fd/N, /proc/self/fd/N, /proc/PID[/task/TID]/fd/N.
_DESCRIPTOR = re.compile(r"^/(?:dev|proc/(self|thread-self|\d+)(?:/task/\d+)?)/fd/(\d+)$")


def _descriptor(p: Path) -> int | None:
    """The descriptor number ``p`` names, if it names one (of any process), else None."""
    m = _DESCRIPTOR.match(os.path.normpath(os.path.abspath(p)))
    return None if m is None else int(m.group(2))


def _own_descriptor(p: Path) -> bool:
    m = _DESCRIPTOR.match(os.path.normpath(os.path.abspath(p)))
    return m is not None and m.group(1) in (None, "self", "thread-self", str(os.getpid()))


def resolved(path: str | Path) -> Path:
    """The file a write to ``path`` should replace: ``path``, or the end of its symlinks.

    Relative links are taken from the link's folder.  A chain that reaches a descriptor
    named as a file (``/dev/stdout`` leads to ``/proc/self/fd/1``) ends there: what such a
    "link" names is the descriptor's open file, not a path.

    Parameters
    ----------
    path : str or Path
        The file named by the caller (it need not exist).

    Returns
    -------
    Path
        ``path`` itself if it is not a symlink, else the end of its chain of links.

    Raises
    ------
    OSError
        ``ELOOP`` for a chain longer than :data:`MAX_LINKS` (a loop).
    """
    p = Path(path)
    for _ in range(MAX_LINKS):
        if _descriptor(p) is not None or not p.is_symlink():
            return p
        target = Path(os.readlink(p))
        p = target if target.is_absolute() else p.parent / target
    raise OSError(errno.ELOOP, "too many levels of symbolic links", str(path))


def _kind(mode: int) -> str:
    """What a file of this ``st_mode`` is, as a noun phrase."""
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket"), (stat.S_ISREG, "a regular file")):
        if test(mode):
            return name
    return "not a regular file"


def kind_of(path: str | Path) -> str | None:
    """What ``path`` is at the end of its symlinks, as a noun phrase (None if missing).

    Parameters
    ----------
    path : str or Path
        The file (symlinks followed).

    Returns
    -------
    str or None
        ``"a regular file"``, ``"a FIFO"``, ``"a socket"``, ``"a directory"``, ...; None if
        it does not exist (nor its folder).

    Examples
    --------
    >>> from lti.files import kind_of
    >>> kind_of("/dev/null"), kind_of("/no/such/file")
    ('a character device', None)
    """
    try:
        return _kind(os.stat(path).st_mode)
    except (FileNotFoundError, NotADirectoryError):
        return None


def _refused(kind: str) -> OSError:
    return OSError(errno.EINVAL, f"it is {kind}: halfcar writes regular files, FIFOs and "
                                 "character devices")


#: FIFOs :func:`check_target` opened, by (device, inode): the writer takes them over.
_HELD: dict[tuple[int, int], int] = {}


def _no_reader() -> OSError:
    return OSError(errno.ENXIO, "it is a FIFO that nobody reads (start the reader first)")


def check_target(path: str | Path) -> bool:
    """Whether ``path`` is written in place, checked now as :func:`atomic_writer` will find it.

    As :func:`in_place`, and what the writer would raise later is raised now.
    A FIFO or a character device is opened for writing without blocking: a FIFO that
    nobody reads (``ENXIO``) or a device that cannot be opened is an error now.  An open
    FIFO is kept open and handed to the next :func:`atomic_writer` of it (closing it would
    give its reader an end of file).  For a file written atomically nothing is opened.

    Parameters
    ----------
    path : str or Path
        The file to write.

    Returns
    -------
    bool
        True for a stream written in place, False for a file replaced atomically.

    Raises
    ------
    OSError
        As :func:`in_place`, and ``ENXIO`` for a FIFO that nobody reads, or why the stream
        cannot be opened (``EACCES``, ...).
    """
    if not in_place(path):
        return False
    target = resolved(path)
    number = _descriptor(target)
    if number is not None:
        os.fstat(number)  # EBADF for a closed descriptor
        return True
    fd = _open_writer(target)
    st = os.fstat(fd)
    if stat.S_ISFIFO(st.st_mode):
        old = _HELD.pop((st.st_dev, st.st_ino), None)
        _HELD[(st.st_dev, st.st_ino)] = fd
        if old is not None:
            os.close(old)
    else:
        os.close(fd)
    return True


def _held(target: Path) -> int | None:
    """The descriptor :func:`check_target` kept open for the FIFO ``target``, if any."""
    if not _HELD:
        return None
    try:
        st = os.stat(target)
    except OSError:
        return None
    return _HELD.pop((st.st_dev, st.st_ino), None)


def in_place(path: str | Path) -> bool:
    """Whether :func:`atomic_writer` writes ``path`` in place (a stream) or atomically.

    In place: a descriptor of this process named as a file (``/dev/stdout``), or a FIFO or
    character device at the end of the path's symlinks.  Atomically: a regular file or a
    path that does not exist yet.

    Parameters
    ----------
    path : str or Path
        The file to write.

    Returns
    -------
    bool
        True for a stream written in place, False for a file replaced atomically.

    Raises
    ------
    OSError
        For what is neither (a directory, a block device, a socket, another process's
        descriptor), or a loop of symlinks; the message says what it is.
    """
    target = resolved(path)
    if _descriptor(target) is not None:
        if not _own_descriptor(target):
            raise OSError(errno.EINVAL, "it names another process's descriptor", str(path))
        return True
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return False
    if stat.S_ISREG(mode):
        return False
    if stat.S_ISFIFO(mode) or stat.S_ISCHR(mode):
        return True
    e = _refused(_kind(mode))
    raise OSError(e.errno, e.strerror, str(path))


def _temp_name(target: Path) -> str:
    return f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp"


def remove_stale(target: str | Path) -> int:
    """Remove the temporary files that killed processes left beside ``target``; how many.

    Only files named as :func:`atomic_writer` names them, by a process id that no longer
    runs, are removed.

    Parameters
    ----------
    target : str or Path
        The file whose leftover temporary files are removed.

    Returns
    -------
    int
        The number of files removed.
    """
    target = Path(target)
    folder = target.parent if str(target.parent) else Path(".")
    prefix, removed = f".{target.name}.", 0
    try:
        names = [n for n in os.listdir(folder) if n.startswith(prefix) and n.endswith(".tmp")]
    except OSError:
        return 0
    for name in names:
        pid = name[len(prefix):].split(".")[0]
        if not pid.isdigit() or int(pid) == os.getpid() or _alive(int(pid)):
            continue
        with contextlib.suppress(OSError):
            os.unlink(folder / name)
            removed += 1
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists, owned by someone else
        return True
    return True


def _mode_of(target: Path) -> int | None:
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        return None


def _blocking(fd: int) -> None:
    """Clear ``O_NONBLOCK`` (set only so that the open could not wait)."""
    try:
        os.set_blocking(fd, True)
    except BaseException:
        os.close(fd)
        raise


def _open_writer(target: Path) -> int:
    """``target`` (a FIFO or a character device) opened for writing without blocking;
    ``ENXIO``, a FIFO that nobody reads, becomes :func:`_no_reader`'s error."""
    try:
        return os.open(target, os.O_WRONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC)
    except OSError as e:
        if e.errno == errno.ENXIO:
            raise _no_reader() from None
        raise


def _open_stream(target: Path) -> int:
    """A descriptor to write the stream ``target`` in place (see :func:`in_place`)."""
    number = _descriptor(target)
    if number is not None:
        for stream in (sys.stdout, sys.stderr):  # what was printed comes first
            if stream is not None and getattr(stream, "fileno", None) is not None:
                with contextlib.suppress(OSError, ValueError, AttributeError):
                    if stream.fileno() == number:
                        stream.flush()
        return os.dup(number)
    fd = _held(target)
    if fd is None:
        fd = _open_writer(target)
    mode = os.fstat(fd).st_mode
    if not (stat.S_ISFIFO(mode) or stat.S_ISCHR(mode)):  # replaced between stat and open
        os.close(fd)
        raise OSError(errno.EAGAIN, f"it became {_kind(mode)} while it was opened")
    _blocking(fd)
    return fd


@contextlib.contextmanager
def _stream_writer(target: Path) -> Iterator[BinaryIO]:
    fd = _open_stream(target)
    with os.fdopen(fd, "wb") as fh:
        yield fh


@contextlib.contextmanager
def _file_writer(target: Path, replace: bool) -> Iterator[BinaryIO]:
    folder = target.parent if str(target.parent) else Path(".")
    tmp = None
    try:
        remove_stale(target)
        mode = _mode_of(target)
        tmp = folder / _temp_name(target)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # umask applies
        with os.fdopen(fd, "wb") as fh:
            if mode is not None:
                os.fchmod(fd, mode)
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        if replace:
            _still_replaceable(target)
            os.replace(tmp, target)
        else:
            os.link(tmp, target)  # atomic, and never over an existing file
        tmp = None if replace else tmp
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def _still_replaceable(target: Path) -> None:
    """Raise if ``target`` is no longer a regular file or missing (it changed meanwhile)."""
    try:
        mode = os.lstat(target).st_mode
    except FileNotFoundError:
        return
    if not stat.S_ISREG(mode):
        raise _refused(_kind(mode) if not stat.S_ISLNK(mode) else "a symlink made meanwhile")


@contextlib.contextmanager
def atomic_writer(path: str | Path, replace: bool = True) -> Iterator[BinaryIO]:
    """A binary file to write ``path``'s new content into (see the module docstring).

    For a regular file (or a new one): on a clean exit of the ``with`` block the file is
    fsynced and renamed over the target (``replace=False``: linked to the target's name,
    so that an existing file is never replaced, ``FileExistsError``); on any exception
    (``KeyboardInterrupt`` too) it is removed and the exception goes on, an ``OSError``
    with ``path`` as its ``filename``.  For a stream (:func:`in_place`) the data are
    written into it as they come.

    Parameters
    ----------
    path : str or Path
        The file to write (symlinks followed, :func:`resolved`).
    replace : bool
        Replace an existing file; with False an existing file (or stream) is never
        replaced or written.

    Yields
    ------
    BinaryIO
        The temporary file (or the stream), open for binary writing.

    Raises
    ------
    OSError
        If a step fails (``FileExistsError`` for an existing file and ``replace=False``;
        ``EINVAL`` for what is neither a file nor a stream, :func:`in_place`; ``ENXIO`` for
        a FIFO that nobody reads); its ``filename`` is ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from lti.files import atomic_writer
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> with atomic_writer(path) as fh:
    ...     _ = fh.write(b"done")
    >>> path.read_text()
    'done'
    """
    try:
        target = resolved(path)
        if not replace and os.path.lexists(target):  # a file, a stream, a folder: kept
            raise FileExistsError(errno.EEXIST, "File exists")
        stream = in_place(path)
        writer = _stream_writer(target) if stream else _file_writer(target, replace)
        with writer as fh:
            yield fh
    except OSError as e:
        raise OSError(e.errno, e.strerror or str(e), str(path)) from None


def write_atomic(path: str | Path, write: Callable[[BinaryIO], object],
                 replace: bool = True) -> None:
    """Call ``write(file_object)`` inside :func:`atomic_writer` of ``path``.

    Parameters
    ----------
    path : str or Path
        The file to write.
    write : callable
        Writes the content into the binary file object it is given.
    replace : bool
        Replace an existing file; with False an existing file is never replaced.

    Raises
    ------
    OSError
        As for :func:`atomic_writer`.
    """
    with atomic_writer(path, replace) as fh:
        write(fh)


# -- bounded reading ---------------------------------------------------------------------

def open_regular(path: str | Path, flags: int, what: str, mode: int = 0o666) -> int:
    """Open a regular file (or create one, with ``os.O_CREAT``) without ever blocking.

    The path is looked at first (``os.stat``: a FIFO or a device is never opened), opened
    with ``O_NONBLOCK`` (a FIFO swapped in meanwhile cannot make it wait) and checked again
    through the descriptor (``os.fstat``); ``O_NONBLOCK`` is then cleared.

    Parameters
    ----------
    path : str or Path
        The file (symlinks followed).
    flags : int
        ``os.open`` flags, e.g. ``os.O_RDONLY`` or ``os.O_RDWR | os.O_CREAT``.
    what : str
        How messages name the file, e.g. ``"checkpoint 'run.jsonl'"``.
    mode : int
        Permission bits of a created file (less the umask).

    Returns
    -------
    int
        The open descriptor (the caller closes it).

    Raises
    ------
    ValueError
        ``"<what> does not exist"`` (without ``O_CREAT``), or ``"<what> is not a regular
        file (it is a FIFO)"`` and the like.
    OSError
        If it cannot be opened otherwise (permissions, ...).
    """
    try:
        st = os.stat(path)
    except FileNotFoundError:
        if not flags & os.O_CREAT:
            raise InputError(f"{what} does not exist") from None
    else:
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{what} is not a regular file (it is {_kind(st.st_mode)})")
    try:
        fd = os.open(path, flags | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC, mode)
    except FileNotFoundError:
        if flags & os.O_CREAT:  # its folder is missing: the OSError says so
            raise
        raise InputError(f"{what} does not exist") from None
    kind = os.fstat(fd).st_mode
    if not stat.S_ISREG(kind):
        os.close(fd)
        raise InputError(f"{what} is not a regular file (it is {_kind(kind)})")
    _blocking(fd)
    return fd


def read_limited(fd: int, limit: int, what: str) -> bytes:
    """Everything from the start of ``fd`` to its end, at most ``limit`` bytes.

    Read up to the end of the file, not up to its reported size (a file that grows, or a
    ``/proc`` file of size 0, is read as it is), and never more than ``limit + 1`` bytes.

    Parameters
    ----------
    fd : int
        An open descriptor of a regular file (read with ``os.pread``: its offset is kept).
    limit : int
        Most bytes accepted.
    what : str
        How the message names the file.

    Returns
    -------
    bytes
        The content.

    Raises
    ------
    ValueError
        ``"<what> has N bytes; at most LIMIT"`` for a larger file.
    """
    size = os.fstat(fd).st_size
    if size > limit:
        raise InputError(f"{what} has {size} bytes; at most {limit} are read")
    parts, pos = [], 0
    while pos <= limit:
        chunk = os.pread(fd, min(limit + 1 - pos, 2**24), pos)
        if not chunk:
            break
        parts.append(chunk)
        pos += len(chunk)
    if pos > limit:
        raise InputError(f"{what} has more than {limit} bytes (it grew while it was read); "
                         f"at most {limit} are read")
    return b"".join(parts)


def read_regular(path: str | Path, limit: int, what: str) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes.

    Opened by :func:`open_regular`, read by :func:`read_limited`.

    Parameters
    ----------
    path : str or Path
        The file.
    limit : int
        Most bytes accepted.
    what : str
        How messages name the file, e.g. ``"vehicle file 'car.toml'"``.

    Returns
    -------
    bytes
        The content.

    Raises
    ------
    ValueError
        For a missing path, anything but a regular file, or a file of more than ``limit``
        bytes (one line, starting with ``what``).
    OSError
        If it cannot be read otherwise.

    Examples
    --------
    >>> from lti.files import read_regular
    >>> read_regular("/dev/zero", 100, "the file")
    Traceback (most recent call last):
    ...
    lti.errors.InputError: the file is not a regular file (it is a character device)
    """
    fd = open_regular(path, os.O_RDONLY, what)
    try:
        return read_limited(fd, limit, what)
    finally:
        os.close(fd)


# -- TOML without bombs ------------------------------------------------------------------

_TOML_TOKEN = re.compile(r"""
    (?P<skip>(?:[ \t\r\n]|\#[^\n]*)+)
  | (?P<long>\"\"\"|''')
  | (?P<part>"[^"\\\n]*(?:\\.[^"\\\n]*)*"|'[^'\n]*'|[^ \t\r\n\#"'\[\]{}=,.]+)
  | (?P<punct>[\[\]{}=,.])
  | (?P<other>.)
""", re.VERBOSE | re.DOTALL)


def _long_string_end(text: str, start: int, quote: str) -> int:
    """The offset just past the multi-line string whose content starts at ``start``; -1
    if it is not closed (the parser reports it)."""
    pos = start
    while True:
        i = text.find(quote * 3, pos)
        if i < 0:
            return -1
        if quote == '"':  # an odd run of backslashes escapes the first quote
            k = i
            while k > start and text[k - 1] == "\\":
                k -= 1
            if (i - k) % 2:
                pos = i + 1
                continue
        end = i + 3
        while end < len(text) and end < i + 5 and text[end] == quote:
            end += 1  # up to two quotes of the content may touch the closing ones
        return end


class _TomlScan:
    """The linear pre-scan of :func:`load_toml` (the module docstring gives the rules).

    It only measures: keys (their dotted parts), the depth at which each value sits (the
    table's, plus the key's parts, plus one per array), and the number of keys, headers
    and array items.  What it cannot follow (a syntax error) ends the scan, and the parser
    reports it.
    """

    def __init__(self, text: str, where: str):
        self.text, self.where = text, where
        self.line = 1
        self.stack: list[list] = []  # [kind, depth inside]: "[" array, "{" table, "h" header
        self.table = 0  # depth of the current [table]'s keys
        self.value = 0  # depth of the value after the last "="
        self.dots = 0  # dots of the current dotted chain
        self.after_dot = False
        self.items = 0
        self.new_line = True  # top level, at the start of a line: a "[" opens a header

    def refuse(self, rule: str) -> ValueError:
        return InputError(f"{self.where}: line {self.line}: {rule}; refused before parsing "
                          "(is it a halfcar file?)")

    def run(self) -> None:
        text, pos, tokens = self.text, 0, 0
        while pos < len(text):
            m = _TOML_TOKEN.match(text, pos)
            assert m is not None  # the pattern's last branch matches any character
            kind, tok, pos = m.lastgroup, m.group(), m.end()
            if kind == "skip":
                newlines = tok.count("\n")
                self.line += newlines
                if newlines and not self.stack:
                    self.new_line = True
                continue
            tokens += 1
            if tokens > TOML_MAX_TOKENS:
                raise self.refuse(f"more than TOML_MAX_TOKENS = {TOML_MAX_TOKENS} keys, "
                                  "values and signs")
            if kind == "long":
                end = _long_string_end(text, pos, tok[0])
                if end < 0:
                    return
                self.line += text.count("\n", pos, end)
                pos, kind = end, "part"
            if kind == "part":
                self.part()
            elif kind == "punct":
                skip = self.punct(tok, text, pos)
                if skip < 0:
                    return
                pos += skip  # the second bracket of [[array of tables]]
            self.new_line = False

    def part(self) -> None:
        if not self.after_dot:
            self.dots = 0
        self.after_dot = False

    def key_depth(self) -> int:
        top = self.stack[-1] if self.stack else None
        base = top[1] if top is not None and top[0] == "{" else self.table
        return base + self.dots + 1

    def count(self) -> None:
        self.items += 1
        if self.items > TOML_MAX_ITEMS:
            raise self.refuse(f"more than TOML_MAX_ITEMS = {TOML_MAX_ITEMS} keys and "
                              "array items")

    def deep(self, depth: int) -> None:
        if depth > TOML_MAX_DEPTH:
            raise self.refuse(f"a value nested more than TOML_MAX_DEPTH = {TOML_MAX_DEPTH} "
                              "levels deep (tables, dotted keys and arrays)")

    def punct(self, tok: str, text: str, pos: int) -> int:
        """Take one punctuation token: the characters after it that it also takes (1 for
        the second bracket of ``[[`` and ``]]``), or -1 to end the scan (the parser reports
        what it could not follow)."""
        if tok == ".":
            self.dots += 1
            self.after_dot = True
            if self.dots >= TOML_MAX_DEPTH:
                raise self.refuse(f"a dotted key of more than TOML_MAX_DEPTH = "
                                  f"{TOML_MAX_DEPTH} parts")
            return 0
        self.after_dot = False
        skip = 0
        top = self.stack[-1] if self.stack else None
        if tok == "=":
            self.count()
            self.value = self.key_depth()
            self.deep(self.value)
        elif tok == ",":
            self.count()
        elif tok == "[" and top is None and self.new_line:
            skip = int(pos < len(text) and text[pos] == "[")
            self.stack.append(["h", -1 if skip else 0])
            self.count()
        elif tok in "[{":
            here = top[1] if top is not None and top[0] == "[" else self.value
            self.stack.append([tok, here + 1 if tok == "[" else here])
            self.deep(here + 1)
        elif tok == "]" and top is not None and top[0] == "h":
            self.stack.pop()
            aot = top[1] == -1
            skip = int(aot and pos < len(text) and text[pos] == "]")
            self.table = self.dots + 1 + int(aot)
            self.deep(self.table)
        elif (tok == "]" and top is not None and top[0] == "[") or \
                (tok == "}" and top is not None and top[0] == "{"):
            self.stack.pop()
        else:
            return -1  # a bracket that closes nothing
        self.dots = 0
        return skip


def load_toml(text: str, where: str) -> dict:
    """Parse TOML with :mod:`tomllib`, after a linear scan that refuses TOML bombs.

    See the module docstring for the rules (:data:`TOML_MAX_DEPTH`,
    :data:`TOML_MAX_ITEMS`, :data:`TOML_MAX_TOKENS`); the scan takes at most about a
    quarter of a second.

    Parameters
    ----------
    text : str
        The file's text.
    where : str
        How the messages name the file, e.g. ``"vehicle file car.toml"``.

    Returns
    -------
    dict
        The parsed document.

    Raises
    ------
    ValueError
        ``"<where>: line N: <rule>; refused before parsing ..."`` for a document beyond
        the limits, or ``"<where>: nested too deeply to parse"`` for a ``RecursionError``.
    tomllib.TOMLDecodeError
        For invalid TOML (from the parser itself).

    Examples
    --------
    >>> from lti.files import load_toml
    >>> load_toml("a.b = 1", "the file")
    {'a': {'b': 1}}
    >>> try:
    ...     load_toml("x = " + "[" * 40 + "]" * 40, "the file")
    ... except ValueError as e:
    ...     print(str(e)[:62])
    the file: line 1: a value nested more than TOML_MAX_DEPTH = 32
    """
    import tomllib  # lazy: only the files that need it

    _TomlScan(text, where).run()
    try:
        return tomllib.loads(text)
    except RecursionError:
        raise InputError(f"{where}: nested too deeply to parse; refused (is it a halfcar "
                         "file?)") from None


def read_toml(path: str | os.PathLike, limit: int, what: str, hint: str = "",
              limit_name: str = "") -> dict:
    """Read a TOML input file as a whole: a regular file of at most ``limit`` bytes.

    The checks of every TOML input (a vehicle, a profile, a design file): the path must
    exist and be a regular file of at most ``limit`` bytes (looked at first, for the
    messages, and again through the descriptor by :func:`read_regular`, so a FIFO or a
    larger file swapped in meanwhile neither blocks nor exhausts memory), UTF-8 with or
    without a BOM, and TOML that :func:`load_toml` accepts.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    limit : int
        Most bytes accepted.
    what : str
        How messages name the file, e.g. ``"design file car.toml"``.
    hint : str, default ""
        Added to the message of a missing file, e.g. ``" (see `halfcar vehicle` for the
        format)"``.
    limit_name : str, default ""
        The name of the constant ``limit`` is, said in the message of a file too large
        (``"at most VEHICLE_FILE_MAX = 1000000"``).

    Returns
    -------
    dict
        The parsed document.

    Raises
    ------
    TypeError
        If ``path`` is not a str or path-like.
    ValueError
        One line starting with ``what``: a missing file, not a regular file, more than
        ``limit`` bytes, unreadable, not UTF-8 or not valid TOML.
    """
    import tomllib  # lazy: only the files that need it

    if not isinstance(path, (str, os.PathLike)):
        raise InputTypeError(f"path must be a file name, got {path!r}")
    try:
        if not os.path.exists(path):
            raise InputError(f"{what}: it does not exist{hint}")
        if not os.path.isfile(path):
            raise InputError(f"{what}: it is not a regular file")
        if os.path.getsize(path) > limit:
            named = f"{limit_name} = " if limit_name else ""
            raise InputError(f"{what}: it has {os.path.getsize(path)} bytes; at most "
                             f"{named}{limit}")
        raw = read_regular(os.fspath(path), limit, f"{what}:")
        return load_toml(raw.decode("utf-8-sig"), what)
    except OSError as e:
        raise InputError(f"{what}: cannot read it ({e.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, ValueError) as e:
        if str(e).startswith(what):
            raise
        raise InputError(f"{what}: not valid TOML ({str(e)[:120]})") from None
