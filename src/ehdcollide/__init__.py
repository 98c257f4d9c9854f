"""ehdcollide: elastohydrodynamic collisions of elastic spheres in a viscous fluid."""

from importlib.metadata import PackageNotFoundError, version

from .api import collide
from .batch import collide_many
from .trajectory import REBOUND_THRESHOLD, Collision, Scales

try:
    __version__ = version("ehdcollide")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = ["collide", "collide_many", "Collision", "Scales", "REBOUND_THRESHOLD", "__version__"]
