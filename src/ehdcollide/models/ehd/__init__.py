"""Full elastohydrodynamic model (Davis, Serayssol & Hinch 1986): ``solve(St, eps)``.

Modules: :mod:`.kernel` (elastic operator, eq. 1), :mod:`.grid` (radial grid),
:mod:`.reynolds` (finite-volume system, eqs. 2-5), :mod:`.integrator`
(adaptive BDF2 + Newton), :mod:`.solver` (``solve``, outcome), :mod:`.profiles`
(saved profiles), :mod:`.plots` (figures). See ``docs/ehd.md``.
"""

from .plots import animate, plot_profiles
from .profiles import Profiles
from .solver import DEFAULTS, solve

__all__ = ["solve", "DEFAULTS", "Profiles", "plot_profiles", "animate"]
