"""Per-client rate limit of one topic, holding at most one message per client: the newest.

A dashboard that draws the grains needs the latest cloud, not every cloud. Each client gets a message at most every
1/max_rate_hz seconds; what arrives in between waits in the client's single slot, and a newer message replaces it
(the replaced one is dropped and counted). `due()` hands out the waiting messages whose interval has passed, so the
last cloud of a run always arrives. Memory per client is bounded by one message, whatever the clients' speed.
No ROS and no I/O here: the node feeds it receive times and sends what it returns.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Dict, Generic, List, Optional, Tuple, TypeVar

T = TypeVar("T")


@dataclass
class _ClientSlot(Generic[T]):
    last_sent_s: Optional[float] = None
    pending: Optional[T] = None
    sent: int = 0
    dropped: int = 0


@dataclass
class ThrottleStats:
    clients: int
    sent: int
    dropped: int
    per_client: Dict[int, Tuple[int, int]] = field(default_factory=dict)  # client id -> (sent, dropped)


class ClientThrottle(Generic[T]):
    """At most max_rate_hz messages per second per client; one message waits per client, the oldest is dropped."""

    def __init__(self, max_rate_hz: float) -> None:
        if not max_rate_hz > 0.0:
            raise ValueError(f"max_rate_hz: {max_rate_hz!r} must be > 0")
        self.min_interval_s = 1.0 / float(max_rate_hz)
        self._clients: Dict[int, _ClientSlot[T]] = {}
        self._lock = threading.Lock()
        self._sent_departed = 0      # counts of clients that have gone, so totals never decrease
        self._dropped_departed = 0

    def add_client(self, client_id: int) -> None:
        with self._lock:
            self._clients.setdefault(client_id, _ClientSlot())

    def remove_client(self, client_id: int) -> None:
        with self._lock:
            slot = self._clients.pop(client_id, None)
            if slot is not None:
                self._sent_departed += slot.sent
                self._dropped_departed += slot.dropped + (1 if slot.pending is not None else 0)

    def clients(self) -> List[int]:
        with self._lock:
            return list(self._clients)

    def offer(self, message: T, now_s: float) -> List[Tuple[int, T]]:
        """A new message: (client, message) pairs to send now; the other clients keep it waiting."""
        out: List[Tuple[int, T]] = []
        with self._lock:
            for client_id, slot in self._clients.items():
                if slot.last_sent_s is None or now_s - slot.last_sent_s >= self.min_interval_s:
                    if slot.pending is not None:  # the newer message wins; the waiting one is dropped
                        slot.dropped += 1
                        slot.pending = None
                    slot.last_sent_s = now_s
                    slot.sent += 1
                    out.append((client_id, message))
                else:
                    if slot.pending is not None:
                        slot.dropped += 1
                    slot.pending = message
        return out

    def due(self, now_s: float) -> List[Tuple[int, T]]:
        """Waiting messages whose client's interval has passed: (client, message) pairs to send now."""
        out: List[Tuple[int, T]] = []
        with self._lock:
            for client_id, slot in self._clients.items():
                if slot.pending is not None and (slot.last_sent_s is None
                                                 or now_s - slot.last_sent_s >= self.min_interval_s):
                    out.append((client_id, slot.pending))
                    slot.pending = None
                    slot.last_sent_s = now_s
                    slot.sent += 1
        return out

    def stats(self) -> ThrottleStats:
        with self._lock:
            per = {c: (s.sent, s.dropped) for c, s in self._clients.items()}
            return ThrottleStats(clients=len(per), sent=self._sent_departed + sum(s for s, _ in per.values()),
                                 dropped=self._dropped_departed + sum(d for _, d in per.values()), per_client=per)

