"""Argument types shared by the vtap commands: a bad value stops argparse before any work, with the flag, the value
and the allowed range in the message (exit status 2)."""
from __future__ import annotations

import argparse
from typing import Callable


def integer_at_least(lowest: int, meaning: str = "") -> Callable[[str], int]:
    """An argparse type: an integer >= lowest; `meaning` explains a special value (e.g. "0 = all cores")."""
    allowed = f"allowed an integer >= {lowest}" + (f" ({meaning})" if meaning else "")

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: {allowed}") from None
        if value < lowest:
            raise argparse.ArgumentTypeError(f"{value}: {allowed}")
        return value

    parse.__name__ = f"integer >= {lowest}"  # what argparse calls the type in its own messages
    return parse
