"""Guards for tests of hostile input: a regression fails the test instead of the machine.

:func:`capped` limits this process's address space (``RLIMIT_AS``, soft limit only, put
back afterwards) to what it uses now plus ``extra`` bytes, and its time to ``seconds``
(``SIGALRM`` raises ``TimeoutError``).  An allocation beyond the cap raises
``MemoryError``; a read that blocks is interrupted.
"""

from __future__ import annotations

import contextlib
import resource
import signal
from collections.abc import Iterator

#: Longest wall time of a refusal "at once", s.  The refusals pinned with it came after 8 to
#: 15 s of work before their fix, or never (a hang, an allocation that grew until the cap);
#: measured here 0.05 to 0.35 s alone and up to 0.63 s beside the other worker of ``make
#: test`` (one per core): a limit of 0.5 s failed there, so 3 s leaves the margin.
AT_ONCE = 3.0


def address_space() -> int:
    """This process's virtual memory size now, bytes (``VmSize`` of /proc/self/status)."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmSize in /proc/self/status")


@contextlib.contextmanager
def capped(extra: int = 512 * 2**20, seconds: float = 10.0) -> Iterator[None]:
    """At most ``extra`` more bytes of address space and ``seconds`` of wall time."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = address_space() + extra
    if hard != resource.RLIM_INFINITY:
        cap = min(cap, hard)

    def expire(signum, frame):
        raise TimeoutError(f"still running after {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        signal.signal(signal.SIGALRM, previous)
