"""CPU seconds of every thread of a process, from /proc (Linux): where the node's time goes, whatever the load.

On a shared machine wall-time rates move with everybody else's load; CPU time per step does not (much), so the
benchmark reports both: the simulation node's physics thread (the busiest thread while it steps) and all its
threads together, against the bare engine's process CPU time.
"""
from __future__ import annotations

import os
from typing import Dict

_TICK_S = 1.0 / os.sysconf("SC_CLK_TCK")


def thread_cpu_s(pid: int) -> Dict[int, float]:
    """thread id -> user + system CPU seconds so far (threads that ended are gone; a process that ended: {})."""
    out: Dict[int, float] = {}
    base = f"/proc/{pid}/task"
    try:
        tids = os.listdir(base)
    except FileNotFoundError:
        return out
    for tid in tids:
        try:
            with open(f"{base}/{tid}/stat", encoding="ascii") as f:
                fields = f.read().rsplit(")", 1)[1].split()  # after "pid (comm)": state is fields[0]
        except (FileNotFoundError, ProcessLookupError):
            continue
        out[int(tid)] = (int(fields[11]) + int(fields[12])) * _TICK_S  # utime, stime (stat fields 14, 15)
    return out


def cpu_deltas(before: Dict[int, float], after: Dict[int, float]) -> Dict[int, float]:
    """CPU seconds each thread used between two snapshots (a thread born in between counts from 0)."""
    return {tid: t - before.get(tid, 0.0) for tid, t in after.items()}
