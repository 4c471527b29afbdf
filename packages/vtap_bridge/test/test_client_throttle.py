"""The per-client rate limit: at most one message per interval per client, one waiting, the oldest dropped."""
import pytest

from vtap_bridge.client_throttle import ClientThrottle


def test_a_burst_reaches_each_client_at_the_rate_and_ends_with_the_newest():
    throttle = ClientThrottle(max_rate_hz=5.0)  # one message per 0.2 s per client
    throttle.add_client(1)
    sent = []
    for i in range(100):  # 100 messages in 1 s (100 Hz)
        now = i * 0.01
        sent += [(now, c, m) for c, m in throttle.offer(i, now)]
        sent += [(now, c, m) for c, m in throttle.due(now)]
    sent += [(1.2, c, m) for c, m in throttle.due(1.2)]
    times = [t for t, _, _ in sent]
    assert all(b - a >= 0.2 - 1e-9 for a, b in zip(times, times[1:], strict=False))
    assert len(sent) == 6  # t = 0, 0.2, 0.4, 0.6, 0.8 and the waiting newest at 1.2
    assert sent[-1][2] == 99, "the last message of the burst is delivered"
    stats = throttle.stats()
    assert stats.sent == 6 and stats.dropped == 94 and stats.sent + stats.dropped == 100


def test_clients_are_throttled_independently():
    throttle = ClientThrottle(max_rate_hz=10.0)
    throttle.add_client(1)
    assert throttle.offer("a", 0.0) == [(1, "a")]
    throttle.add_client(2)  # joins mid-interval: gets the next message at once
    assert throttle.offer("b", 0.05) == [(2, "b")]
    assert throttle.due(0.1) == [(1, "b")]
    assert throttle.due(0.12) == []
    assert throttle.stats().per_client == {1: (2, 0), 2: (1, 0)}


def test_a_departed_client_keeps_its_counts_and_holds_nothing():
    throttle = ClientThrottle(max_rate_hz=1.0)
    throttle.add_client(7)
    throttle.offer(b"x" * 10, 0.0)
    throttle.offer(b"y" * 10, 0.1)  # waits
    throttle.remove_client(7)
    assert throttle.clients() == []
    assert throttle.due(5.0) == []
    stats = throttle.stats()
    assert (stats.sent, stats.dropped) == (1, 1)


@pytest.mark.parametrize("rate", [0.0, -1.0, float("nan")])
def test_a_rate_that_is_not_positive_is_refused(rate):
    with pytest.raises(ValueError, match="max_rate_hz"):
        ClientThrottle(rate)
