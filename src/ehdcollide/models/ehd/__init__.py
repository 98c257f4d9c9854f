"""Full elastohydrodynamic model (Davis, Serayssol & Hinch 1986): ``solve(St, eps)``."""

from .profiles import Profiles
from .solver import DEFAULTS, solve

__all__ = ["solve", "DEFAULTS", "Profiles"]
