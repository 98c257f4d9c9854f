"""argparse ``type=`` functions shared by the ``ehd`` commands."""

from __future__ import annotations

import argparse
import math


def number(text: str) -> float:
    """A finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: '{text}'") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got '{text}'")
    return value


def positive_int(text: str) -> int:
    """An integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: '{text}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got '{text}'")
    return value


def _split(text: str):
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got '{text}'")
    return key, value


def setting(text: str):
    """``KEY=VALUE`` with a numeric value (int if it reads as one)."""
    key, value = _split(text)
    try:
        return key, int(value)
    except ValueError:
        return key, number(value)


_BOOLS = {"true": True, "yes": True, "on": True, "false": False, "no": False, "off": False}


def setting_or_text(text: str):
    """``KEY=VALUE``: an int, a float, true/false (yes/no, on/off), or else the
    text itself. The model's registry entry checks the key and the value."""
    key, value = _split(text)
    if value.strip().lower() in _BOOLS:
        return key, _BOOLS[value.strip().lower()]
    try:
        return key, int(value)
    except ValueError:
        pass
    try:
        return key, float(value)
    except ValueError:
        return key, value
