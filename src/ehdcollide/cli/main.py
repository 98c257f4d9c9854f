"""The ``ehd`` command: a thin layer over the library.

Exit codes: 0 success, 1 a solver failed, 2 bad input (one line on stderr).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings

import numpy as np

from ehdcollide import __version__
from ehdcollide.api import MODELS, collide
from ehdcollide.cli.argtypes import number, setting
from ehdcollide.studies.calibration import ck_argument
from ehdcollide.cli.sweeps import register as register_sweeps
from ehdcollide.io.params import FLUIDS, MATERIALS, InputError, physical_case


class _Parser(argparse.ArgumentParser):
    """argparse, but bad input is one line and exit code 2."""

    def error(self, message):
        raise InputError(message)


def _add_collide(sub):
    p = sub.add_parser(
        "collide", help="one collision",
        description="Compute one collision from (St, eps) or from physical inputs.",
        epilog=f"materials: {', '.join(MATERIALS)}. fluids: {', '.join(FLUIDS)}.",
    )
    p.add_argument("--model", default="lat", help=f"one of {', '.join(MODELS)} (default lat)")
    p.add_argument("--St", type=number, help="Stokes number, eq. (28)")
    p.add_argument("--eps", type=number, help="elasticity parameter, eq. (29)")
    p.add_argument("--ck", type=ck_argument,
                   help="LAT outer-deformation coefficient, 0 < ck <= 0.5 (default 0.25), or 'auto' "
                        "(calibrated against the ehd model)")
    p.add_argument("--shape", help="profile model: hertz, taylor, lat-exact or lat-paper (default hertz)")
    p.add_argument("--set", dest="settings", type=setting, action="append", default=[],
                   metavar="KEY=VALUE", help="a solver setting of the model (repeatable)")
    g = p.add_argument_group("physical inputs (bare numbers are SI; units such as 1mm, 0.05m/s, 10um)")
    g.add_argument("--material", help="sphere material")
    g.add_argument("--E", help="Young's modulus (overrides the material's)")
    g.add_argument("--nu", type=number, help="Poisson ratio (overrides the material's)")
    g.add_argument("--density", help="density (overrides the material's)")
    g.add_argument("--radius", help="sphere radius")
    g.add_argument("--radius2", help="radius of the second sphere (default: the same)")
    g.add_argument("--material2", help="material of the second sphere or of an elastic wall")
    g.add_argument("--wall", action="store_true", help="the second body is a plane wall (rigid unless --material2)")
    g.add_argument("--fluid", default=None, help="fluid (default water)")
    g.add_argument("--viscosity", help="fluid viscosity (overrides --fluid)")
    g.add_argument("--velocity", help="impact velocity")
    g.add_argument("--gap", help="initial gap S0 between the undeformed surfaces")
    o = p.add_argument_group("output")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("--csv", metavar="FILE", help="write the history as CSV")
    o.add_argument("--plot", metavar="FILE", help="draw the histories (PNG, SVG, PDF)")
    o.add_argument("--profiles", metavar="FILE", help="ehd model: write H and Pi snapshots (.nc or .npz)")
    o.add_argument("--animate", metavar="FILE", help="ehd model: animate the film (.gif)")
    p.set_defaults(run=_run_collide)


_PHYSICAL_FLAGS = ("material", "E", "nu", "density", "radius", "radius2", "material2",
                   "fluid", "viscosity", "velocity", "gap")


def _run_collide(args) -> int:
    physical = any(getattr(args, f) is not None for f in _PHYSICAL_FLAGS) or args.wall
    if args.model not in MODELS:
        raise InputError(f"--model: unknown '{args.model}' (known: {', '.join(MODELS)})")
    options = dict(args.settings)
    if args.ck is not None:
        if args.model not in ("lat", "profile"):
            raise InputError(f"--ck: only the lat and profile models take ck, not '{args.model}'")
        options["ck"] = args.ck
    if args.shape is not None:
        if args.model != "profile":
            raise InputError(f"--shape: only the profile model takes a shape, not '{args.model}'")
        options["shape"] = args.shape
    for flag in ("profiles", "animate"):
        if getattr(args, flag) and args.model != "ehd":
            raise InputError(f"--{flag}: only the ehd model has film profiles")
    case = None
    if physical:
        if args.St is not None or args.eps is not None:
            raise InputError("--St/--eps: give either St and eps or physical inputs, not both")
        for flag in ("radius", "velocity", "gap"):
            if getattr(args, flag) is None:
                raise InputError(f"--{flag}: required with physical inputs")
        if args.material is None and None in (args.E, args.nu, args.density):
            raise InputError("--material: give a material or all of --E, --nu and --density")
        case = physical_case(
            radius=args.radius, velocity=args.velocity, gap=args.gap,
            fluid_name=args.fluid or "water", viscosity=args.viscosity,
            material_name=args.material, E=args.E, nu=args.nu, density=args.density,
            radius2=args.radius2, material2=args.material2, wall=args.wall,
        )
    elif args.St is None or args.eps is None:
        raise InputError("--St and --eps are both required (or give physical inputs)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # they are in the result's warnings, printed below
        result = collide(args.St, args.eps, model=args.model, case=case, **options)

    summary = result.summary()
    if case is not None:
        summary["inputs"] = case.describe()
        summary["si"] = result.summary_si()
    if args.csv:
        _write_csv(result, args.csv)
    if args.plot:
        from ehdcollide.io.plot import save_history_plot

        save_history_plot(result, args.plot)
    if args.profiles:
        result.profiles.save(args.profiles)
    if args.animate:
        from ehdcollide.models.ehd.plots import animate

        animate(result, args.animate)
    if args.json:
        print(json.dumps(summary, allow_nan=False))
    else:
        print(_readable(summary))
    return 0


def _write_csv(result, path: str) -> None:
    names, table = result.history_table()
    opts = " ".join(f"{k}={v}" for k, v in result.options.items())
    meta = f"# ehdcollide {__version__}: model={result.model} St={result.St:.10g} eps={result.eps:.10g} {opts}"
    meta += f"\n# command: {' '.join(sys.argv)}"
    np.savetxt(path, table, delimiter=",", header=",".join(names), comments="",
               fmt="%.12g", encoding="utf-8")
    with open(path, encoding="utf-8") as f:
        body = f.read()
    with open(path, "w", encoding="utf-8") as f:
        f.write(meta + "\n" + body)


def _fmt(value) -> str:
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _readable(s: dict) -> str:
    lines = [f"model {s['model']}" + (f" (ck = {s['ck']:g})" if "ck" in s else "")
             + f", St = {s['St']:.6g}, eps = {s['eps']:.6g}"]
    rows = [
        ("restitution coefficient (max separating velocity / v0)", s["restitution"]),
        ("separating velocity at S0 / v0", s["restitution_at_S0"]),
        ("rebound", s["rebound"]),
        ("escaped back to S0", s["escaped"]),
        ("maximum deformation / S0", s["max_deformation"]),
        ("minimum film / S0", s["min_gap"]),
        ("time of closest approach / (S0/v0)", s["t_closest_approach"]),
        ("time of rebound / (S0/v0)", s["t_rebound"]),
    ]
    if "min_gap_radius" in s:
        rows.append(("radius of the minimum film / sqrt(R* S0)", s["min_gap_radius"]))
    if "si" in s:
        si = s["si"]
        rows += [
            ("separating velocity (m/s)", si["separating_velocity_m_s"]),
            ("separating velocity at S0 (m/s)", si["separating_velocity_at_S0_m_s"]),
            ("maximum deformation (m)", si["max_deformation_m"]),
            ("minimum film (m)", si["min_gap_m"]),
            ("maximum force (N)", si["max_force_N"]),
        ]
    width = max(len(r[0]) for r in rows)
    lines += [f"  {name:<{width}}  {_fmt(value)}" for name, value in rows]
    if s["status"] != "ok" and not any(s["status"] in w for w in s["warnings"]):
        lines.append(f"  status: {s['status']}")
    lines += [f"  warning: {w}" for w in s["warnings"]]
    return "\n".join(lines)


def _add_figures(sub):
    p = sub.add_parser("figures", help="recompute the paper's figures 2-8 and check its claims",
                       description="Recompute figures 2-8 of Lian, Adams & Thornton (1996) from the "
                                   "models (PNG and SVG) and check the claims of its section 4.")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    level = p.add_mutually_exclusive_group()
    level.add_argument("--fine", action="store_true", help="finer sweeps and ehd grid (slow)")
    level.add_argument("--smoke", action="store_true", help="coarsest settings, for a quick look or CI")
    p.add_argument("--json", action="store_true", help="print the claims and files as JSON")
    p.set_defaults(run=_run_figures)


def _run_figures(args) -> int:
    from ehdcollide.studies.figures import make_all

    resolution = "fine" if args.fine else "smoke" if args.smoke else "default"
    count = [0]

    def progress(what):
        count[0] += 1
        print(f"\r[{count[0]:3d}] {what:<70.70}", end="", file=sys.stderr, flush=True)

    result = make_all(args.out, resolution, progress=progress)
    print(file=sys.stderr)
    if args.json:
        print(json.dumps({k: result[k] for k in ("resolution", "files", "claims", "seconds")}, allow_nan=False))
    else:
        print(f"{len(result['files'])} files in {args.out} ({result['seconds']:.0f} s); claims:")
        for c in result["claims"]:
            print(f"  [{'holds' if c['holds'] else 'does not hold'}] {c['claim']}\n      {c['detail']}")
    return 0


def _add_materials(sub):
    p = sub.add_parser("materials", help="list the materials and fluids with their sources")
    p.add_argument("--json", action="store_true", help="print them as JSON")
    p.set_defaults(run=_run_materials)


def _run_materials(args) -> int:
    from dataclasses import asdict

    if args.json:
        print(json.dumps({"materials": [asdict(m) for m in MATERIALS.values()],
                          "fluids": [asdict(f) for f in FLUIDS.values()]}))
        return 0
    print("materials (E [GPa], nu, density [kg/m^3]):")
    for m in MATERIALS.values():
        print(f"  {m.name:<18} {m.E / 1e9:8.4g} {m.nu:6.3g} {m.density:8.0f}   {m.source}")
    print("fluids (viscosity [Pa s], 20 C):")
    for f in FLUIDS.values():
        print(f"  {f.name:<22} {f.viscosity:10.4g}   {f.source}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="ehd", description="Elastohydrodynamic collisions of elastic spheres in a viscous fluid.")
    parser.add_argument("--version", action="version", version=f"ehdcollide {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    _add_collide(sub)
    register_sweeps(sub)
    _add_figures(sub)
    _add_materials(sub)
    return parser


def main(argv=None) -> int:
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except InputError as exc:
        print(f"ehd: error: {exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:
        print(f"ehd: solver failed: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"ehd: error: {exc.filename}: {exc.strerror}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ehd: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: one line, the traceback with EHD_DEBUG=1
        if os.environ.get("EHD_DEBUG"):
            raise
        print(f"ehd: internal error: {type(exc).__name__}: {exc} (rerun with EHD_DEBUG=1 for the "
              "traceback, and please report it)", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
