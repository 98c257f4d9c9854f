"""Film and pressure profiles of an EHD collision, and how to save them."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Profiles", "FORMATS"]

#: The file extensions :meth:`Profiles.save` writes (the command checks
#: ``--profiles`` against them before it computes).
FORMATS = (".nc", ".nc4", ".netcdf", ".npz")

_UNITS = {
    "rho": ("radial coordinate r/sqrt(R* S0)", "sqrt(R* S0)"),
    "t": ("time v0 t/S0", "S0/v0"),
    "H": ("film thickness h/S0 (eq. 2)", "S0"),
    "Pi": ("pressure p S0^2/(eta v0 R*)", "eta v0 R*/S0^2"),
}


@dataclass
class Profiles:
    """``H[nt, nr]`` and ``Pi[nt, nr]`` on the grid ``rho`` at the times ``t``."""

    rho: np.ndarray
    t: np.ndarray
    H: np.ndarray
    Pi: np.ndarray
    attrs: dict = field(default_factory=dict)

    def at(self, time: float) -> tuple[np.ndarray, np.ndarray]:
        """``(H, Pi)`` at the saved time nearest ``time``."""
        k = int(np.argmin(np.abs(self.t - time)))
        return self.H[k], self.Pi[k]

    def save(self, path) -> Path:
        """Write ``.nc`` (xarray, engine h5netcdf; netCDF3 via scipy when h5py is
        missing) or ``.npz``, chosen by extension. Units are attributes."""
        path = Path(path)
        ext = path.suffix.lower()
        if ext == ".npz":
            units = {k: v[1] for k, v in _UNITS.items()}
            np.savez(path, rho=self.rho, t=self.t, H=self.H, Pi=self.Pi,
                     units=np.array(str(units)), attrs=np.array(str(self.attrs)))
        elif ext in FORMATS:
            import xarray as xr

            ds = xr.Dataset(
                {"H": (("t", "rho"), self.H), "Pi": (("t", "rho"), self.Pi)},
                coords={"t": self.t, "rho": self.rho},
                attrs={k: (int(v) if isinstance(v, bool) else v if isinstance(v, (int, float, str)) else str(v))
                       for k, v in self.attrs.items()},
            )
            for k, (name, unit) in _UNITS.items():
                ds[k].attrs.update(long_name=name, units=unit)
            try:  # h5netcdf needs h5py; without it write netCDF3 with scipy
                import h5py  # noqa: F401

                engine = "h5netcdf"
            except ImportError:
                engine = "scipy"
            ds.attrs["engine"] = engine
            ds.to_netcdf(path, engine=engine)
        else:
            raise ValueError(f"path: cannot write {ext or 'no extension'!r} (formats: "
                             f"{', '.join(f[1:] for f in FORMATS)})")
        return path
