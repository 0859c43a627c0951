"""Work shared out over threads that stop at once when the user interrupts.

The compiled loop releases the interpreter lock, so runs go side by side on threads.
A plain thread pool, interrupted, still finishes every task it was given before the
interrupt reaches the user (hours, for a large Monte Carlo). :func:`run_shares` gives
each share a stop flag, waits in short slices so that Ctrl-C (or SIGTERM) reaches the
main thread at once, and sets the flag: each share stops before its next run.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait
from typing import TypeVar

T = TypeVar("T")

POLL_S = 0.1
"""How often the main thread looks up from waiting [s]."""


class StopRequestedError(Exception):
    """Raised by :func:`check` in a share once the work was told to stop."""


def check(stop: threading.Event) -> None:
    """Raise :class:`StopRequestedError` if the work was told to stop (call between runs)."""
    if stop.is_set():
        raise StopRequestedError


def run_shares(work: Callable[[range, threading.Event], T], n_items: int, workers: int) -> list[T]:
    """``work(share, stop)`` on interleaved shares of ``range(n_items)``, one per thread
    (in this thread when ``workers`` is 1); the results in share order. An interrupt or
    an error in any share stops the others before their next run and is raised here."""
    stop = threading.Event()
    workers = max(1, min(int(workers), max(n_items, 1)))
    shares: Sequence[range] = [range(k, n_items, workers) for k in range(workers)]
    if workers == 1:
        return [work(shares[0], stop)]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(work, share, stop) for share in shares]
        try:
            pending = set(futures)
            while pending:
                done, pending = wait(pending, timeout=POLL_S, return_when=FIRST_EXCEPTION)
                for f in done:
                    if f.exception() is not None:
                        raise f.exception()  # type: ignore[misc]
        except BaseException:
            stop.set()
            raise
    return [f.result() for f in futures]
