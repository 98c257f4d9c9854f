"""``collide``: one collision, from ``(St, eps)`` or from physical inputs."""

from __future__ import annotations

import inspect
import math
import warnings

from ehdcollide.io.params import InputError, PhysicalCase, physical_case, positive
from ehdcollide.core.result import Collision


def _solver(model: str):
    if model == "rigid":
        from ehdcollide.models.rigid import solve
    elif model == "lat":
        from ehdcollide.models.lat import solve
    elif model == "wells":
        from ehdcollide.models.profile import solve_wells as solve
    elif model == "profile":
        from ehdcollide.models.profile import solve
    elif model == "ehd":
        from ehdcollide.models.ehd import solve
    else:
        raise InputError(f"model: unknown '{model}' (known: {', '.join(MODELS)})")
    return solve


#: Model names accepted by :func:`collide`.
MODELS = ("rigid", "lat", "wells", "profile", "ehd")

_PHYSICAL = ("radius", "velocity", "gap", "material", "fluid", "viscosity", "E", "nu",
             "density", "radius2", "material2", "wall")


def _check_options(model: str, solve, options: dict) -> None:
    params = inspect.signature(solve).parameters
    open_ended = any(p.kind is p.VAR_KEYWORD for p in params.values())  # the model checks them
    known = [n for n, p in params.items() if n not in ("St", "eps") and p.kind is not p.VAR_KEYWORD]
    for key, value in options.items():
        if key not in known and not open_ended:
            hint = f" (options of '{model}': {', '.join(known)})" if known else f" ('{model}' takes none)"
            raise InputError(f"{key}: not an option of model '{model}'{hint}")
        if isinstance(value, float) and not math.isfinite(value):
            raise InputError(f"{key} must be finite, got {value!r}")
    if model in ("lat", "profile") and "ck" in options:
        ck = options["ck"]
        if not (isinstance(ck, (int, float)) and math.isfinite(ck) and 0.0 < ck <= 0.5):
            raise InputError(f"ck must lie in (0, 0.5], got {ck!r}")
        options["ck"] = float(ck)


def collide(St: float | None = None, eps: float | None = None, *, model: str = "lat",
            case: PhysicalCase | None = None, **options) -> Collision:
    """Compute one collision.

    Parameters
    ----------
    St, eps : float
        Stokes number (eq. 28) and elasticity parameter (eq. 29). Leave them
        out when the collision is given by physical inputs.
    model : {"rigid", "lat", "wells", "profile", "ehd"}
        ``rigid``: eq. (7); ``lat``: the closed form, eqs. (10) and (27);
        ``wells``: eq. (8) with the Reynolds equation solved for it;
        ``profile``: another prescribed profile (``shape="hertz"``, ``"taylor"``,
        ``"lat-exact"``, ``"lat-paper"``); ``ehd``: the full
        elastohydrodynamic solution (Davis et al. 1986).
    case : PhysicalCase, optional
        Physical inputs (see :func:`ehdcollide.params.physical_case`).
    **options
        Model options (``ck`` for ``lat``, default 0.25, or ``"auto"`` for the
        value calibrated against ``ehd``, see docs/sweeps.md; solver settings), or
        physical inputs by keyword: ``radius``, ``velocity``, ``gap``,
        ``material``, ``fluid``, ``viscosity``, ``E``, ``nu``, ``density``,
        ``radius2``, ``material2``, ``wall`` (strings with units accepted).

    Returns
    -------
    Collision
        With :attr:`Collision.scales` set when the inputs were physical.

    Raises
    ------
    InputError
        A one-line message naming the bad parameter.
    """
    physical = {k: options.pop(k) for k in _PHYSICAL if k in options}
    if physical:
        if case is not None:
            raise InputError("case: give either a PhysicalCase or physical keywords, not both")
        for needed in ("radius", "velocity", "gap"):
            if needed not in physical:
                raise InputError(f"{needed}: required with physical inputs")
        case = physical_case(
            radius=physical["radius"], velocity=physical["velocity"], gap=physical["gap"],
            fluid_name=physical.get("fluid", "water"), viscosity=physical.get("viscosity"),
            material_name=physical.get("material"), E=physical.get("E"), nu=physical.get("nu"),
            density=physical.get("density"), radius2=physical.get("radius2"),
            material2=physical.get("material2"), wall=bool(physical.get("wall", False)),
        )
    if case is not None:
        if St is not None or eps is not None:
            raise InputError("St/eps: give either St and eps or physical inputs, not both")
        St, eps = case.St, case.eps
    if St is None or eps is None:
        raise InputError("St and eps: both are required (or give physical inputs)")
    St, eps = positive(St, "St"), positive(eps, "eps")
    if options.get("ck") == "auto":
        if model != "lat":
            raise InputError(f"ck: 'auto' is calibrated for the lat model, not '{model}'")
        from ehdcollide.studies.calibration import auto_ck

        options["ck"] = auto_ck(St, eps)
    solve = _solver(model)
    _check_options(model, solve, options)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            result = solve(St, eps, **options)
    except InputError:
        raise
    except ValueError as exc:  # a model's own check of its settings
        raise InputError(str(exc).splitlines()[0]) from exc
    # A model's warnings travel with its result (and reach the caller too).
    for w in caught:
        text = str(w.message)
        if issubclass(w.category, RuntimeWarning) and text not in result.warnings:
            result.warnings.append(text)
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if case is not None:
        result.scales = case.scales
    return result
