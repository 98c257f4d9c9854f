"""Output paths of ``ehd map``, ``ehd critical`` and ``ehd calibrate``, checked before any computation.

Each check raises an :class:`InputError` naming the option: an extension the
command cannot write (with the formats it can), a missing directory, a
directory that cannot be written, or a path that is a directory.
"""

from __future__ import annotations

import os

from ehdcollide.core.errors import InputError

#: What a map dataset can be written as.
DATASET_FORMATS = {".nc": "NetCDF-4", ".zarr": "Zarr, needs the zarr package"}
#: What a calibration can be written as.
JSON_FORMATS = {".json": "JSON"}


def plot_formats() -> dict:
    """The formats matplotlib can write (extension with its dot -> name), without pyplot."""
    from matplotlib.backend_bases import FigureCanvasBase

    return {f".{ext}": name for ext, name in FigureCanvasBase.get_supported_filetypes().items()}


def extension(path) -> str:
    """The lower-case extension of ``path`` with its dot (``""`` for none); ``a.zarr/`` is ``.zarr``."""
    return os.path.splitext(os.fspath(path).rstrip("/"))[1].lower()


def check_output(path, option: str, formats: dict, *, directory_ok: bool = False) -> str:
    """``path`` as a string, if a file of one of ``formats`` can be written there."""
    path = os.fspath(path)
    ext = extension(path)
    if ext not in formats:
        known = (", ".join(f"{e} ({name})" for e, name in formats.items()) if len(formats) <= 3
                 else ", ".join(sorted(formats)))
        what = f"'{ext}'" if ext else "a file without an extension"
        raise InputError(f"{option}: cannot write {what} ({path}); it writes {known}")
    parent = os.path.dirname(os.path.abspath(path.rstrip("/")))
    if not os.path.isdir(parent):
        raise InputError(f"{option}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise InputError(f"{option}: directory {parent} is not writable")
    if os.path.isdir(path) and not directory_ok:
        raise InputError(f"{option}: {path} is a directory")
    return path


def check_dataset_path(path, option: str = "--out") -> str:
    """A map dataset: ``.nc``, or ``.zarr`` when zarr is installed."""
    path = check_output(path, option, DATASET_FORMATS, directory_ok=extension(path) == ".zarr")
    if extension(path) == ".zarr":
        try:
            import zarr  # noqa: F401
        except ImportError:
            raise InputError(f"{option}: writing .zarr needs the zarr package (not installed); use .nc") from None
    return path


def check_plot_path(path, option: str = "--plot") -> str:
    """A figure: any format matplotlib writes (PNG, SVG, PDF, ...)."""
    return check_output(path, option, plot_formats())


def check_json_path(path, option: str) -> str:
    """A JSON file."""
    return check_output(path, option, JSON_FORMATS)
