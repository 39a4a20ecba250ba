"""Append-only JSON-lines checkpoints: finished work that survives a killed run.

A checkpoint file holds one header line ``{"kind", "version", "settings"}`` and then one
JSON object per finished work unit, appended as it finishes with ``os.write`` on a file
opened ``O_APPEND`` and fsynced.  The file is never rewritten in place, so no failure can
lose a line that was complete before it:

* **A torn last line** (a run killed, or a disk full, while writing it; with or without a
  newline after the fragment) is ignored when reading, and cut off when the file is next
  opened to append, by truncating the file to the end of its last complete line
  (``os.ftruncate``: it only shortens the file, so it works on a full disk and under a
  file-size limit, and a kill during it leaves either the old or the shortened file).
* **A complete last line without its newline** (the header or a row) is kept, and the
  newline is written before the next line.
* **A torn header** (the only line, unfinished: the very first write was cut) counts as
  an empty checkpoint.  Anything else that is not a header of the expected kind and
  version is refused, and the file is left untouched.
* **Blank lines** are ignored anywhere.
* **Only a torn line is cut.**  A line is torn when it is a prefix of a JSON object (the
  decoder runs out of text: inside a string, a number, a word, or after a comma); only the
  last line may be torn.  Any other line that does not decode, also the last one, means
  the file was edited or damaged: it is refused with the line number and the reason (e.g.
  a row whose ``J`` is negative: the ``decode`` function judges), never silently dropped.
  So is a file that is not UTF-8 text (the message names the file).
* **A regular file, read with a bound.**  A checkpoint must be a regular file (a FIFO or
  a device such as ``/dev/zero`` is refused at once, never opened in a way that could
  wait) of at most :data:`MAX_BYTES` (:func:`lti.files.open_regular`).
* **The header first.**  The file is read a chunk at a time, a line at a time, and its
  first line is judged before anything else is read: a file that is not a checkpoint
  (a gigabyte of junk) is refused in milliseconds, with little memory.  No line may be
  longer than :data:`MAX_LINE` (refused as soon as it is reached); :func:`header` reads
  the header alone.
* **A failed append** (``ENOSPC``, ``EFBIG``, an I/O error) cuts the file back to where
  the line began, so the file stays a valid checkpoint of the lines before it, and raises
  an ``OSError`` that names the file.
* **One writer at a time**: an appender holds an exclusive lock (``fcntl.lockf``, POSIX;
  not inherited by forked worker processes) for as long as it is open; a run in another
  process on the same file is refused at once instead of interleaving its rows.  (POSIX
  drops the lock when the holding process closes any descriptor of the file, so a reader
  of the file in that same process, e.g. :func:`read` while appending, lifts it.)
* **Settings judged under the lock.**  The appender reads the header again once it holds
  the lock and refuses a file written for other settings: another run may have created
  and filled the file between a caller's first (unlocked) :func:`read` and the lock.

:func:`write` writes a whole checkpoint at once, atomically (:mod:`lti.files`).
"""

from __future__ import annotations

import errno
import json
import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from .errors import InputError
from .files import open_regular, write_atomic

try:  # POSIX; elsewhere there is no lock
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]  # no module: no lock off POSIX

__all__ = ["read", "header", "Appender", "write", "difference", "MAX_BYTES", "MAX_LINE"]

#: Largest checkpoint read, bytes (a million rows of a few hundred bytes).
MAX_BYTES = 2**30
#: Longest line of a checkpoint, bytes: a row has a few hundred, the header (the settings)
#: a few thousand.  A longer line is refused when it is reached, the header's at once.
MAX_LINE = 2**20
#: Bytes read at a time.
CHUNK = 2**20


def _what(path: Path) -> str:
    return f"checkpoint {str(path)!r}"


def _chunks(path: Path, fd: int):
    """The file's bytes in chunks of :data:`CHUNK`, read through ``fd`` with ``os.pread``
    (closing another descriptor of the file would drop this process's ``lockf`` lock on
    it), at most :data:`MAX_BYTES` in all (also for a file that grows while it is read)."""
    size = os.fstat(fd).st_size
    if size > MAX_BYTES:
        raise InputError(f"{_what(path)} has {size} bytes; at most {MAX_BYTES} are read")
    pos = 0
    while True:
        chunk = os.pread(fd, CHUNK, pos)
        if not chunk:
            return
        pos += len(chunk)
        if pos > MAX_BYTES:
            raise InputError(f"{_what(path)} has more than {MAX_BYTES} bytes (it grew while "
                             f"it was read); at most {MAX_BYTES} are read")
        yield chunk


def _lines(path: Path, fd: int):
    """(line number, start offset, line bytes without newline, newline-terminated) of
    every line, read a chunk at a time: a line of more than :data:`MAX_LINE` bytes is
    refused as soon as it is seen (the whole file is never held at once)."""
    rest, start, number = b"", 0, 0
    for chunk in _chunks(path, fd):
        parts = (rest + chunk).split(b"\n")
        rest = parts.pop()
        for raw in parts:
            number += 1
            yield number, start, raw, True
            start += len(raw) + 1
        if len(rest) > MAX_LINE:
            raise _too_long(path, number + 1)
    if rest:
        yield number + 1, start, rest, False


def _too_long(path: Path, number: int) -> InputError:
    what = f"{str(path)!r} is not a halfcar checkpoint: its first line" if number == 1 \
        else f"checkpoint {str(path)!r}: line {number}"
    return InputError(f"{what} is longer than MAX_LINE = {MAX_LINE} bytes (is it a "
                      "checkpoint?)")


def _text(raw: bytes, path: Path, number: int) -> str:
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"checkpoint {str(path)!r}: line {number} is not UTF-8 text (is it "
                         "a checkpoint?)") from None


def _header(kind: str, version: int, settings) -> dict:
    return {"kind": kind, "version": version, "settings": settings}


def _torn(text: str) -> bool:
    """Whether ``text`` is a prefix of a JSON value: the decoder ran out of text (in a
    string, or within the last few characters: a number, a word, an escape)."""
    text = text.rstrip()
    try:
        json.loads(text)
    except json.JSONDecodeError as e:
        return e.msg.startswith("Unterminated string") or (
            e.msg != "Extra data" and e.pos >= len(text) - 5)  # 5: "\\u123", "fals"
    return False


def _reason(e: Exception) -> str:
    """Why a line did not decode, briefly."""
    if isinstance(e, json.JSONDecodeError):
        return f"not JSON: {e.msg}"
    if isinstance(e, KeyError):
        return f"no {e.args[0]!r}" if e.args else "a key is missing"
    return str(e)[:120] or type(e).__name__


def difference(saved: object, settings: object) -> str:
    """The first value that differs between two settings, down to the leaf.

    It is given as ``path: X in the file, Y now``.  Dictionaries are compared key by key
    (sorted), lists of one length item by item; ``settings`` is taken through JSON first (as
    the file holds it).

    Parameters
    ----------
    saved : object
        The settings of a checkpoint's header.
    settings : object
        The settings of this run.

    Returns
    -------
    str
        E.g. ``"scenario.conditions[0].speed: 10.0 in the file, 20.0 now"``; ``"none"``
        if they are equal.

    Examples
    --------
    >>> from lti.checkpoint import difference
    >>> difference({"pso": {"particles": 40}, "seed": 0}, {"pso": {"particles": 8}, "seed": 0})
    'pso.particles: 40 in the file, 8 now'
    """
    def short(x) -> str:
        text = repr(x)
        return text if len(text) <= 80 else text[:77] + "..."

    def first(a, b, path: str) -> str | None:
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b), key=str):
                if a.get(k) != b.get(k):
                    sub = f"{path}.{k}" if path else str(k)
                    if k in a and k in b:
                        return first(a[k], b[k], sub)
                    return f"{sub}: {short(a.get(k))} in the file, {short(b.get(k))} now"
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            for i, (x, y) in enumerate(zip(a, b)):
                if x != y:
                    return first(x, y, f"{path}[{i}]")
        elif a != b:
            return f"{path + ': ' if path else ''}{short(a)} in the file, {short(b)} now"
        return None

    return first(saved, json.loads(json.dumps(settings)), "") or "none"


def _torn_header(text: str, kind: str, version: int) -> bool:
    """Whether an unfinished only line is the start of this kind's header."""
    lead = json.dumps(_header(kind, version, None)).split('"settings"')[0]
    return lead.startswith(text) or text.startswith(lead)


@dataclass(frozen=True)
class _Parsed:
    settings: dict | None
    rows: list
    end: int  # offset just past the last complete line (0: no header yet)
    newline: bool  # the last complete line lacks its newline


def _content(lines, path: Path, kind: str):
    """The lines that are not blank; blank lines before the header only up to
    :data:`MAX_LINE` bytes (a file of nothing but newlines is not a checkpoint)."""
    seen = False
    for number, off, raw, nl in lines:
        if raw.strip():
            seen = True
            yield number, off, raw, nl
        elif not seen and off > MAX_LINE:
            raise _no_header(path, kind)


def _no_header(path: Path, kind: str) -> InputError:
    return InputError(f"{str(path)!r} is not a halfcar checkpoint of kind {kind!r} (more "
                      f"than MAX_LINE = {MAX_LINE} blank bytes before its first line)")


def _head(path: Path, kind: str, version: int, content) -> tuple[dict | None, int, bool]:
    """The header's settings, the offset past it and whether it lacks its newline, from
    the first content line; ``(None, 0, False)`` for an empty file or a torn header."""
    first = next(content, None)
    if first is None:
        return None, 0, False
    number, off, raw, nl = first
    if off > MAX_LINE:
        raise _no_header(path, kind)
    text = _text(raw, path, number)
    try:
        head = json.loads(text)
    except json.JSONDecodeError:
        if not nl and _torn_header(text.strip(), kind, version):
            return None, 0, False  # the first write was cut (the only line): start again
        head = None
    if not isinstance(head, dict) or head.get("kind") != kind:
        raise InputError(f"{str(path)!r} is not a halfcar checkpoint of kind {kind!r}")
    if head.get("version") != version:
        raise InputError(f"checkpoint {str(path)!r} has version {head.get('version')!r}, "
                         f"expected {version} (written by another halfcar version: resume "
                         "it with that version, or give a new file)")
    return head.get("settings"), off + len(raw) + int(nl), not nl


def _parse(path: Path, kind: str, version: int, decode: Callable[[Mapping], object],
           fd: int, rows: bool = True) -> _Parsed:
    """The checkpoint read through ``fd``, a line at a time: the header first (junk is
    refused after its first line), then every row (``rows``; else the header alone)."""
    content = _content(_lines(path, fd), path, kind)
    settings, end, newline = _head(path, kind, version, content)
    if not end or not rows:
        return _Parsed(settings, [], end, newline)
    out: list = []
    failed = None  # a line that did not decode: refused unless it is the last
    for number, off, raw, nl in content:
        if failed is not None:
            raise failed
        text = _text(raw, path, number)
        try:
            out.append(decode(json.loads(text)))
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as e:
            failed = InputError(f"checkpoint {str(path)!r}: line {number} is malformed "
                                f"({_reason(e)})")
            if not (isinstance(e, json.JSONDecodeError) and _torn(text)):
                raise failed from None
            continue  # torn: cut off when appending, if it is the last line
        end, newline = off + len(raw) + int(nl), not nl
    return _Parsed(settings, out, end, newline)


def header(path: str | Path, kind: str, version: int) -> dict | None:
    """The settings of a checkpoint's header, read from its first line alone.

    Milliseconds for any file: a file that is not such a checkpoint is refused without
    reading on.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    kind : str
        The kind the header must name.
    version : int
        The format version the header must name.

    Returns
    -------
    dict or None
        The header's settings; None if the file does not exist, is empty or holds only a
        torn header.

    Raises
    ------
    ValueError
        As :func:`read`, for the header (the rows are not read).
    """
    p = Path(path)
    if not p.exists():
        return None
    if p.is_dir():
        raise InputError(f"checkpoint {str(p)!r} is a directory; give a file name")
    fd = open_regular(p, os.O_RDONLY, _what(p))
    try:
        return _parse(p, kind, version, dict, fd, rows=False).settings
    finally:
        os.close(fd)


def read(path: str | Path, kind: str, version: int,
         decode: Callable[[Mapping], object]) -> tuple[dict | None, list]:
    """The settings and the rows of a checkpoint.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    kind : str
        The kind the header must name, e.g. ``"search"``.
    version : int
        The format version the header must name.
    decode : callable
        Turns one row's JSON object into a row; a ``KeyError``/``TypeError``/``ValueError``
        marks the line as malformed.

    Returns
    -------
    settings : dict or None
        The header's settings; None if the file does not exist, is empty or holds only a
        torn header.
    rows : list
        The decoded rows, in file order (a torn last line left out); empty with no header.

    Raises
    ------
    ValueError
        For a file that is not such a checkpoint (other kind or version, not UTF-8, a
        directory, not a regular file, more than :data:`MAX_BYTES`) or a line that does
        not decode and is not a torn last line (the message gives its number).
    """
    p = Path(path)
    if not p.exists():
        return None, []
    if p.is_dir():
        raise InputError(f"checkpoint {str(p)!r} is a directory; give a file name")
    fd = open_regular(p, os.O_RDONLY, _what(p))
    try:
        parsed = _parse(p, kind, version, decode, fd)
    finally:
        os.close(fd)
    return parsed.settings, parsed.rows


def _named(e: OSError, path: Path) -> OSError:
    """``e`` with the checkpoint as its file name (so the error line names it)."""
    return OSError(e.errno, e.strerror or str(e), str(path))


class Appender:
    """Appends rows to a checkpoint, one fsynced line each (see the module docstring).

    A new (missing or empty) file gets the header first; an existing one is checked, under
    the lock (kind, version, and settings equal to ``settings`` once through JSON; every
    row decodes), and cut back to its last complete line.  Use it as a context manager,
    or call :meth:`close`.

    Parameters
    ----------
    path : str or Path
        The checkpoint file (created if missing).
    kind : str
        The kind written to, or required of, the header.
    version : int
        The format version written to, or required of, the header.
    settings : dict
        The settings written to a new file's header, and required of an existing one's
        (JSON-serialisable).
    decode : callable
        Turns one row's JSON object into a row, as for :func:`read` (the existing rows
        are checked with it).

    Attributes
    ----------
    rows : list
        The rows the file held when it was opened (read under the lock).

    Raises
    ------
    ValueError
        The file is not such a checkpoint (or not a regular file), was written for other
        settings, or another run is appending to it.
    OSError
        The file cannot be opened or repaired (the error names it).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from lti.checkpoint import Appender, read
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "run.jsonl"
    >>> with Appender(path, "demo", 1, {"seed": 0}, dict) as out:
    ...     out.write({"x": 1.5})
    >>> read(path, "demo", 1, dict)
    ({'seed': 0}, [{'x': 1.5}])
    """

    def __init__(self, path: str | Path, kind: str, version: int, settings: dict,
                 decode: Callable[[Mapping], object]):
        self.path = Path(path)
        if self.path.is_dir():
            raise InputError(f"checkpoint {str(self.path)!r} is a directory; give a file name")
        try:
            self.fd = open_regular(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND,
                                   _what(self.path))
        except OSError as e:
            raise _named(e, self.path) from None
        try:
            self._lock()
            parsed = _parse(self.path, kind, version, decode, self.fd)
            wanted = json.loads(json.dumps(settings))
            if parsed.end and parsed.settings != wanted:
                raise InputError(f"checkpoint {str(self.path)!r} was written for other "
                                 f"settings ({difference(parsed.settings, wanted)}): use "
                                 "another file or the same settings")
            self.rows = parsed.rows
            self.size = os.fstat(self.fd).st_size
            if parsed.end < self.size:  # a torn tail: only ever shortened, never rewritten
                self._cut(parsed.end)
            if parsed.end == 0:
                self.write(_header(kind, version, settings))
            elif parsed.newline:
                self._append(b"\n")
        except BaseException:
            self.close()
            raise

    def _lock(self) -> None:
        if fcntl is None:  # pragma: no cover - Windows
            return
        try:
            fcntl.lockf(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as e:
            if e.errno in (errno.EACCES, errno.EAGAIN):
                raise InputError(f"checkpoint {str(self.path)!r} is in use by another run "
                                 "(wait for it to end, or give another file)") from None
            raise _named(e, self.path) from None

    def _cut(self, size: int) -> None:
        try:
            os.ftruncate(self.fd, size)
        except OSError as e:
            raise _named(e, self.path) from None
        self.size = size

    def _append(self, data: bytes) -> None:
        """Write ``data`` at the end; on failure cut the file back to where it began."""
        start, view = self.size, memoryview(data)
        try:
            while view:
                view = view[os.write(self.fd, view):]
            os.fsync(self.fd)
        except OSError as e:
            try:
                os.ftruncate(self.fd, start)
            except OSError:
                pass  # the torn tail is cut off when the file is next opened
            raise _named(e, self.path) from None
        self.size = start + len(data)

    def write(self, obj: Mapping) -> None:
        """Append one JSON object as one line, fsynced.

        Parameters
        ----------
        obj : Mapping
            A JSON-serialisable object (no NaN or infinity).

        Raises
        ------
        OSError
            If the append fails (the file is cut back to where the line began).
        """
        self._append((json.dumps(obj, allow_nan=False) + "\n").encode())

    def close(self) -> None:
        """Close the file (and release its lock); a second call does nothing."""
        fd, self.fd = getattr(self, "fd", None), None  # type: ignore[assignment]  # closed
        if fd is not None:
            os.close(fd)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write(path: str | Path, kind: str, version: int, settings: dict,
          rows: Iterable[Mapping], replace: bool = True) -> None:
    """Write a whole checkpoint atomically: the complete new file, or ``path`` untouched.

    Written by :func:`lti.files.write_atomic`.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    kind : str
        The kind named by the header.
    version : int
        The format version named by the header.
    settings : dict
        The header's settings (JSON-serialisable).
    rows : iterable of Mapping
        The rows, one JSON line each (no NaN or infinity).
    replace : bool
        Replace an existing file; with False an existing file is never replaced.

    Raises
    ------
    FileExistsError
        If ``path`` exists and ``replace`` is false.
    """
    def dump(fh):
        fh.write((json.dumps(_header(kind, version, settings), allow_nan=False) + "\n").encode())
        for r in rows:
            fh.write((json.dumps(r, allow_nan=False) + "\n").encode())

    write_atomic(path, dump, replace)
