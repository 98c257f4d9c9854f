"""ehd::tangential_steps (the tangential parts of n pairs at once, the film pairs' lubrication in vector lanes)
against n calls of ehd::tangential_step, bit for bit, through the shim src/lammps_plugin/tangential_capi.cpp."""

from __future__ import annotations

import ctypes
import pathlib
import subprocess

import numpy as np
import pytest

from plugin_guard import require_cxx
from test_law_cxx import FLAGS, PLUGIN

#: ehd::TangentialPair's layout (tangential_capi.cpp checks it)
PAIR = np.dtype([("n", "f8", 3), ("v", "f8", 3), ("wi", "f8", 3), ("wj", "f8", 3), ("ri", "f8"), ("rj", "f8"),
                 ("phase", "i4"), ("film", "f8"), ("overlap", "f8"), ("fn", "f8"), ("damp_n", "f8")], align=True)


def build_shim(out_dir, cxx, extra=()):
    """The shim (``ehd_tangential_steps``) built with ``cxx`` in ``out_dir`` and loaded, with its argument types."""
    so = pathlib.Path(out_dir) / "libtang.so"
    subprocess.run([cxx, *FLAGS, *extra, "-o", str(so), str(PLUGIN / "tangential.cpp"),
                    str(PLUGIN / "tangential_capi.cpp")], check=True, capture_output=True)
    lib = ctypes.CDLL(str(so))
    dp, d = ctypes.POINTER(ctypes.c_double), ctypes.c_double
    lib.ehd_tangential_steps.argtypes = [ctypes.c_int64, dp, d, d, ctypes.c_int, ctypes.c_void_p, d, dp, dp,
                                         ctypes.c_int]
    lib.ehd_tangential_steps.restype = d
    return lib


@pytest.fixture(scope="module")
def shim(tmp_path_factory):
    return build_shim(tmp_path_factory.mktemp("tangential_batch"), require_cxx())


def _pairs(rng, n):
    """Varied pairs: walls (their wj NaN: not read), equal and unequal radii, every phase, solid ones with and without
    overlap, spins zero or not, gaps below the floor."""
    p = np.zeros(n, PAIR)
    nrm = rng.normal(size=(n, 3))
    p["n"] = nrm / np.linalg.norm(nrm, axis=1)[:, None]
    p["v"] = rng.normal(size=(n, 3)) * 1e-2
    spin = rng.random(n) < 0.7
    p["wi"] = rng.normal(size=(n, 3)) * 5.0 * spin[:, None]
    p["wj"] = rng.normal(size=(n, 3)) * 5.0 * (rng.random(n) < 0.7)[:, None]
    p["ri"] = rng.choice([5e-4, 5e-4, 3e-4, 1e-3], n)
    p["rj"] = np.where(rng.random(n) < 0.5, 5e-4, rng.choice([2e-4, 8e-4, 2e-3], n))
    wall = rng.random(n) < 0.25
    p["rj"][wall] = 0.0
    p["wj"][wall] = np.nan
    p["phase"] = rng.choice([0, 1, 2, 3, 3], n)
    p["film"] = 10.0 ** rng.uniform(-9, -5, n)
    solid = p["phase"] == 3
    p["overlap"] = np.where(solid & (rng.random(n) < 0.8), rng.uniform(0, 1e-7, n), 0.0)
    p["fn"] = rng.uniform(0, 0.05, n)
    p["damp_n"] = rng.uniform(0, 1e-2, n)
    return p


def _coeffs(rng, n):
    return np.column_stack([rng.uniform(0, 0.6, n), rng.choice([0.0, 0.1], n), rng.choice([0.0, 0.4], n),
                            rng.uniform(1e10, 1e11, n), rng.uniform(0, 1, n), rng.choice([-1.0, 1e4], n),
                            rng.uniform(0, 1e-3, n), rng.uniform(1e10, 1e11, n)])


def _steps(shim, pairs, coeffs, hist, film, batched):
    dp = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    out = np.full((len(pairs), 9), np.nan)
    shim.ehd_tangential_steps(len(pairs), dp(coeffs), 0.0093, 2e-8, film, pairs.ctypes.data, 2.5e-7, dp(hist),
                              dp(out), batched)
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 7, 8, 9, 17, 300])
def test_batched_steps_equal_the_scalar_steps_bit_for_bit(shim, n):
    """Forces, torques and histories of 12 steps (each its own pairs, the histories carried), the film on and off:
    every bit of the batched entry's equals the scalar entry's, at every count of pairs (the lanes' padding)."""
    rng = np.random.default_rng(n)
    coeffs = _coeffs(rng, n)
    for film in (1, 0):
        h_scalar = rng.normal(size=(n, 7)) * 1e-9
        h_batched = h_scalar.copy()
        lubricated = 0
        for _ in range(12):
            pairs = _pairs(rng, n)
            a = _steps(shim, pairs, coeffs, h_scalar, film, 0)
            b = _steps(shim, pairs, coeffs, h_batched, film, 1)
            assert (a.view(np.uint64) == b.view(np.uint64)).all()
            assert (h_scalar.view(np.uint64) == h_batched.view(np.uint64)).all()
            assert np.isfinite(a).all()
            lubricated += int((pairs["phase"] != 0).sum()) if film else 0
        assert not film or lubricated > 0
