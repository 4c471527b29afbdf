"""Independent runs side by side in worker processes, sharing the cores of one run between them.

Two one-thread runs of a few hundred grains use two cores better than one two-thread run, and a run's results do
not depend on the thread count or the process that made them. Used by vtap validate's run cache and by hourglass
series.
"""
from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
from typing import Any, Callable, Iterator, Sequence, Tuple


def threads_per_run(threads: int, jobs: int) -> int:
    """Engine threads of each of `jobs` runs side by side on the cores of one run (threads; 0 = all cores)."""
    cores = threads if threads > 0 else (os.cpu_count() or 1)
    return max(1, cores // jobs)


def as_completed(function: Callable[..., Any], calls: Sequence[tuple], workers: int) -> Iterator[Tuple[int, Any]]:
    """(index of the call, function(*call)) for every call, in the order they finish, from `workers` worker processes.
    function must be importable by name (a module-level function). A worker's exception reaches the caller."""
    # spawn: a forked child would inherit the parent's engine threads and locks mid-state
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = {pool.submit(function, *call): index for index, call in enumerate(calls)}
        for future in concurrent.futures.as_completed(futures):
            yield futures[future], future.result()
