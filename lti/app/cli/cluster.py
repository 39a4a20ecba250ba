"""What the search commands share: their run options and where their work units run.

``catalogue`` and ``pareto`` cut their work into independent units (:mod:`lti.executor`)
that run in this process (``--workers 1``), on a local process pool (``--workers N``,
default every core) or on a Dask cluster (``--scheduler ADDRESS``).

Local pool: its workers die with this process (even when it is killed with SIGKILL) and
an interrupted or failed run kills them at once instead of waiting for their units
(:class:`lti.executor.LocalPool`).

Cluster
-------
* **Addresses** are ``tcp://HOST:PORT`` or ``tls://HOST:PORT``; a malformed one, or a port
  outside 1-65535, is refused at once.  A scheduler that does not answer is given
  :data:`CONNECT_TIMEOUT` seconds.
* **Security.**  A Dask scheduler runs whatever its clients send it, as the user its
  workers run as: anyone who can reach a plain ``tcp://`` scheduler can run any code on
  every worker.  Keep such a scheduler on a private network, or require TLS with client
  certificates: start the scheduler and every worker with ``--tls-ca-file``,
  ``--tls-cert`` and ``--tls-key`` (``dask scheduler --protocol tls ...``), or set
  ``distributed.comm.require-encryption: true`` and ``distributed.comm.tls.*`` in their
  Dask configuration, so that only holders of a certificate signed by that CA get in.
  Then connect with a ``tls://`` address and ``--security FILE``, a TOML file naming the
  client's credentials (paths relative to the file; a regular file of at most
  :data:`SECURITY_FILE_MAX` bytes)::

      ca = "ca.pem"       # the CA that signed the scheduler's certificate
      cert = "client.pem" # this client's certificate ...
      key = "client.key"  # ... and its key (or put both in cert)

  Without ``--security`` the credentials come from Dask's own configuration
  (``distributed.comm.tls.ca-file``, ``distributed.comm.tls.client.cert`` and ``.key``); a
  ``tls://`` address with neither is refused in one line.
* **A lost scheduler** cancels the units still out (after Dask's own reconnection
  attempts, at most :data:`CONNECT_TIMEOUT` seconds): the error line says so and where the
  finished rows are; disconnecting then takes at most :data:`CLOSE_TIMEOUT` seconds.
* **Messages.**  ``distributed`` logs its own view of a failure (a lost scheduler, a
  retried connection) with tracebacks; they are silenced, so an error is the one
  ``halfcar: error:`` line, and shown with ``--debug``.
"""

from __future__ import annotations

import logging
import os
import re
from pathlib import Path

from lti.budget import MAX_WORKERS
from lti.errors import InputError
from lti.files import load_toml, read_regular

from .common import COUNT, SEED, Once, OnceFlag

__all__ = ["add_search_args", "Executors", "workers_of", "security_of", "check_address",
           "CONNECT_TIMEOUT"]

#: Seconds given to a scheduler to answer before the run is refused.
CONNECT_TIMEOUT = 30
#: Seconds given to the disconnection from a cluster (a lost scheduler cannot answer).
CLOSE_TIMEOUT = 5
#: The loggers of dask's cluster code (silenced unless --debug).
_LOGGERS = ("distributed", "tornado", "asyncio")
_ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9a-fA-F:.]+\]|[A-Za-z0-9_.-]+):([0-9]+)$")
#: An in-process scheduler of this very process (a test's LocalCluster(processes=False)).
_INPROC = re.compile(r"^inproc://[^\s]+$")
#: Largest --security file read, bytes (three short lines are expected).
SECURITY_FILE_MAX = 64 * 1024
#: The keys of a --security file and the Security fields they fill.
_SECURITY_KEYS = {"ca": "tls_ca_file", "cert": "tls_client_cert", "key": "tls_client_key"}


def add_search_args(p) -> None:
    """``--particles``, ``--iterations``, ``--seed``, ``--workers``, ``--scheduler``,
    ``--security``, ``--force`` and ``--json``."""
    p.add_argument("--particles", type=COUNT, default=40, action=Once,
                   help="PSO swarm size of every run")
    p.add_argument("--iterations", type=COUNT, default=200, action=Once,
                   help="PSO iterations of every run")
    p.add_argument("--seed", type=SEED, default=0, action=Once,
                   help="base seed (each run's seed is a SHA-256 hash of it and the network)")
    p.add_argument("--workers", type=int, default=None, action=Once,
                   help=f"local worker processes, 1-{MAX_WORKERS} (default: every core; 1 "
                        "runs in this process)")
    p.add_argument("--scheduler", default=None, action=Once, metavar="ADDRESS",
                   help="run on a Dask cluster instead, tcp://HOST:PORT or tls://HOST:PORT "
                        "(needs pip install 'halfcar[dask]'). A scheduler runs any code its "
                        "clients send: keep a tcp:// one on a private network, or require "
                        "TLS with client certificates")
    p.add_argument("--security", default=None, action=Once, metavar="FILE.toml",
                   help="TLS credentials for a tls:// scheduler: a TOML file with ca = , "
                        "cert = and key = (PEM file paths, relative to the file); default: "
                        "Dask's distributed.comm.tls configuration")
    p.add_argument("--force", action=OnceFlag,
                   help="start even when the size or time estimate exceeds the limit")
    p.add_argument("--json", action=OnceFlag, help="print one JSON object (SI units)")


def workers_of(args) -> int:
    """The checked ``--workers`` (default: every core)."""
    from lti.executor import pool_size  # lazy: the executor module loads with the search

    try:
        return pool_size(None, args.workers)
    except (TypeError, ValueError) as e:
        raise InputError(f"--workers: {e} (local processes; use --scheduler for a cluster)") \
            from None


def check_address(address: str) -> str:
    """The scheme (``tcp``, ``tls`` or ``inproc``) of a well-formed scheduler address, else
    ValueError."""
    if _INPROC.match(address):
        return "inproc"
    m = _ADDRESS.match(address)
    if m is None:
        raise InputError(f"--scheduler must be tcp://HOST:PORT or tls://HOST:PORT, got "
                         f"{address[:100]!r}")
    port = int(m.group(3))
    if not 1 <= port <= 65535:
        raise InputError(f"--scheduler {address!r}: the port must be 1-65535, got {port}")
    return m.group(1)


def _read_security(path: str) -> dict:
    """The Security fields a ``--security`` file names: a regular file of at most
    :data:`SECURITY_FILE_MAX` bytes of TOML (:func:`lti.files.load_toml`)."""
    import tomllib  # lazy: only --security needs it

    p, where = Path(path), f"--security {path!r}"
    try:
        data = load_toml(read_regular(p, SECURITY_FILE_MAX, where).decode("utf-8"), where)
    except OSError as e:
        raise InputError(f"{where}: cannot read it ({e.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{where} is not a TOML file ({e})") from None
    unknown = sorted(set(data) - set(_SECURITY_KEYS))
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r}; the keys are "
                         f"{', '.join(_SECURITY_KEYS)}")
    out = {}
    for key, value in ((k, data[k]) for k in _SECURITY_KEYS if k in data):
        if not isinstance(value, str) or not value:
            raise InputError(f"{where}: {key} must be a file path, got {value!r}")
        f = p.parent / value  # an absolute path stays as it is
        if not f.is_file():
            raise InputError(f"{where}: {key} file {str(f)!r} does not exist")
        out[_SECURITY_KEYS[key]] = str(f)
    need = next((k for k in ("ca", "cert") if _SECURITY_KEYS[k] not in out), None)
    if need is not None:
        raise InputError(f"{where} must name {need} (and key, unless the key is in the cert "
                         "file)")
    return out


def security_of(args):
    """The ``distributed.security.Security`` of ``--scheduler``/``--security``, or None
    for a ``tcp://`` address (the module docstring)."""
    if check_address(args.scheduler) != "tls":
        if args.security is not None:
            raise InputError("--security needs a tls:// scheduler address, got "
                             f"{args.scheduler!r}")
        return None
    from distributed.security import Security  # lazy: dask is optional

    if args.security is not None:
        return Security(require_encryption=True, **_read_security(args.security))
    sec = Security(require_encryption=True)  # Dask's distributed.comm.tls.* configuration
    if not (sec.tls_ca_file and sec.tls_client_cert):
        raise InputError(f"--scheduler {args.scheduler!r} is a tls:// address: give "
                         "--security FILE (ca, cert, key) or set Dask's "
                         "distributed.comm.tls.ca-file and .client.cert/.key")
    return sec


def _quiet_dask(debug: bool) -> None:
    """Silence dask's loggers (their handlers and every child logger with its own level),
    or let them speak with ``--debug``."""
    level = logging.DEBUG if debug else logging.CRITICAL + 1
    for name in {*_LOGGERS, *(n for n in logging.root.manager.loggerDict
                              if n.split(".")[0] in _LOGGERS)}:
        logger = logging.getLogger(name)
        logger.setLevel(level)
        for handler in logger.handlers:
            handler.setLevel(level)


class Executors:
    """The executor chosen by ``--workers`` / ``--scheduler`` and its worker count.

    ``executor`` is None for one local worker (the units run in this process).  Used as a
    context manager: leaving it after an error or an interrupt kills a local pool's
    workers at once; after success it waits for them to exit.
    """

    def __init__(self, args):
        self.client, self.executor, self.workers = None, None, workers_of(args)
        if getattr(args, "security", None) is not None and args.scheduler is None:
            raise InputError("--security needs --scheduler tls://HOST:PORT")
        if args.scheduler is not None:
            self._connect(args)
        elif self.workers > 1:
            from lti.executor import local_executor  # lazy: loads with the search

            self.executor = local_executor(self.workers)

    def _connect(self, args) -> None:
        if args.workers is not None:
            raise InputError("give --workers or --scheduler, not both (the cluster's "
                             "workers are used)")
        check_address(args.scheduler)
        try:
            # lazy: dask is an optional extra, needed only for --scheduler
            from dask.distributed import Client
        except ImportError:
            raise InputError("--scheduler needs dask: pip install 'halfcar[dask]'") from None
        _quiet_dask(bool(getattr(args, "debug", False) or os.environ.get("HALFCAR_DEBUG")))
        security = security_of(args)  # before connecting: a bad file is refused at once
        try:
            self.client = Client(args.scheduler, timeout=CONNECT_TIMEOUT, security=security)
        except (OSError, TimeoutError) as e:
            raise InputError(f"--scheduler {args.scheduler!r}: cannot connect ({e})") \
                from None
        self.executor = self.client.get_executor()
        self.workers = max(1, sum(self.client.nthreads().values()))

    def close(self, now: bool = False) -> None:
        """Shut the pool down (``now``: kill its workers) or disconnect from the cluster."""
        if self.client is not None:
            try:
                self.client.close(timeout=CLOSE_TIMEOUT)
            except (OSError, TimeoutError):  # the scheduler is gone: nothing to close
                if not now:
                    raise
        elif self.executor is not None:
            from lti.executor import stop  # lazy: loaded with the pool already

            stop(self.executor, now)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, *exc) -> None:
        self.close(now=exc_type is not None)
