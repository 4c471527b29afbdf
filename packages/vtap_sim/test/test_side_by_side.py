"""Runs side by side: every call's result comes back under its own index, a worker's error reaches the caller, and
the cores of one run are shared between the runs."""
import math
import os

import pytest

from vtap_sim import side_by_side


def test_every_call_comes_back_under_its_index_from_worker_processes():
    calls = [(2, 10), (3, 4), (5, 3), (7, 2)]
    results = dict(side_by_side.as_completed(pow, calls, workers=2))
    assert results == {0: 1024, 1: 81, 2: 125, 3: 49}


def test_a_worker_error_reaches_the_caller():
    with pytest.raises(ValueError, match="math domain error"):
        list(side_by_side.as_completed(math.sqrt, [(4.0,), (-1.0,)], workers=2))


def test_the_cores_of_one_run_are_shared_between_the_runs():
    assert side_by_side.threads_per_run(2, 2) == 1
    assert side_by_side.threads_per_run(4, 2) == 2
    assert side_by_side.threads_per_run(1, 3) == 1  # never below one thread
    assert side_by_side.threads_per_run(0, 1) == (os.cpu_count() or 1)  # 0: all cores
