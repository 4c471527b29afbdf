"""`vtap run` progress: a tqdm bar on a terminal, periodic plain status lines (no carriage returns) in logs."""
import io

from vtap_bringup.progress import StatusProgress, TapProgress


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_not_a_terminal_prints_periodic_status_lines_and_the_last_tap():
    out, clock = io.StringIO(), FakeClock()
    with TapProgress(10, stream=out, period_s=5.0, clock=clock) as progress:
        assert not progress.interactive
        for tap in range(11):
            progress.update(tap, 10, 1500.0 + tap, 0.60 + 0.001 * tap)
            clock.t += 1.0  # one tap per wall second
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    assert lines == ["vtap run: tap 0/10: 1.5000 g/mL, phi 0.6000",
                     "vtap run: tap 5/10: 1.5050 g/mL, phi 0.6050",
                     "vtap run: tap 10/10: 1.5100 g/mL, phi 0.6100"]


def test_extension_taps_raise_the_total_and_quiet_prints_nothing():
    out = io.StringIO()
    progress = TapProgress(4, stream=out, period_s=1e9, clock=FakeClock())
    progress.update(0, 4, 1500.0, 0.6)
    progress.update(4, 6, 1510.0, 0.61)  # extension: 2 more taps planned, not the end yet
    progress.update(6, 6, 1512.0, 0.612)
    assert out.getvalue().splitlines()[1:] == ["vtap run: tap 6/6: 1.5120 g/mL, phi 0.6120"]
    quiet = io.StringIO()
    silent = TapProgress(4, stream=quiet, disable=True)
    silent.update(4, 4, 1500.0, 0.6)
    assert quiet.getvalue() == ""


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_terminal_gets_the_tqdm_bar():
    out = Tty()
    with TapProgress(3, stream=out) as progress:
        assert progress.interactive
        progress.update(2, 3, 1500.0, 0.6)
    assert "tapping" in out.getvalue() and "\r" in out.getvalue()


def test_long_items_repeat_the_status_while_nothing_finishes():
    # a sweep whose points take minutes: the status (with its moving ETA) again every repeat_s, not only per point
    out, clock = io.StringIO(), FakeClock()
    with StatusProgress(2, stream=out, period_s=5.0, clock=clock, prefix="vtap sweep", repeat_s=60.0) as progress:
        for second in range(0, 181, 2):
            clock.t = float(second)
            done = 0 if second < 150 else 1
            progress.update(done, 2, f"{second} s elapsed")
    assert out.getvalue().splitlines() == ["vtap sweep: 0/2: 0 s elapsed", "vtap sweep: 0/2: 60 s elapsed",
                                           "vtap sweep: 0/2: 120 s elapsed", "vtap sweep: 1/2: 150 s elapsed"]
