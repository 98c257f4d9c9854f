"""The LAMMPS plugin's tests need it built: :func:`require_plugin` skips the calling module without it; the tests
that build parts of it themselves need a C++ compiler: :func:`require_cxx`."""

from __future__ import annotations

import importlib
import os
import shutil

import pytest

from ehdcollide.dem import lammps_plugin


def require_plugin(*, load_mpi=True):
    """The plugin's path. Without the plugin (or the MPI library, or with ``load_mpi`` the lammps module,
    loaded after it) the calling module is skipped, saying why; with the environment variable ``CI`` set
    that is a failure."""
    try:
        path = lammps_plugin.plugin_path()
        if load_mpi:
            lammps_plugin.load_mpi()
            importlib.import_module("lammps")
        else:
            lammps_plugin.mpi_library()
        return path
    except (RuntimeError, ImportError) as err:
        if os.environ.get("CI"):
            pytest.fail(f"CI: the LAMMPS plugin must be built and loadable: {err}", pytrace=False)
        pytest.skip(f"the LAMMPS plugin is not available: {err}", allow_module_level=True)


def require_cxx():
    """The C++ compiler (``g++``, else ``c++``); without one the calling test is skipped (with ``CI`` set: fails)."""
    cxx = shutil.which("g++") or shutil.which("c++")
    if cxx is None:
        if os.environ.get("CI"):
            pytest.fail("no C++ compiler on CI")
        pytest.skip("no C++ compiler")
    return cxx
