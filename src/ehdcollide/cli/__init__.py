"""The ``ehd`` command, a thin layer over the library."""

from ehdcollide.cli.main import main

__all__ = ["main"]
