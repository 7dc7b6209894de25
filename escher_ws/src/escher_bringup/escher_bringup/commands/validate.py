"""argparse value checks shared by the sub-commands: the message names the argument and what is accepted."""
from __future__ import annotations

import argparse
import math


def finite_number(name: str, minimum: float = 0.0, inclusive: bool = False):
    """An argparse `type` accepting a finite number > minimum (>= with inclusive)."""
    accepted = f"{'>=' if inclusive else '>'} {minimum:g}"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got '{text}'") from None
        if not math.isfinite(value) or value < minimum or (value == minimum and not inclusive):
            raise argparse.ArgumentTypeError(f"{name} must be finite and {accepted}, got {text}")
        return value

    return parse


def finite_positive(name: str):
    """An argparse `type` accepting a finite number > 0."""
    return finite_number(name)


def finite_nonnegative(name: str):
    """An argparse `type` accepting a finite number >= 0."""
    return finite_number(name, inclusive=True)
