"""Run the LAMMPS decks of this folder, check them, and plot the sheared layer wet against dry.

    python examples/lammps/run_examples.py                 # all decks, one rank; docs/figures/lammps_shear.png
                                                           # and docs/figures/lammps_pendular.png
    python examples/lammps/run_examples.py --ranks 2       # each deck under mpiexec -n 2
    python examples/lammps/run_examples.py --only shear --out /tmp/run

Each deck runs as ``[mpiexec -n RANKS] lmp -in DECK`` (the ``lmp`` and ``mpiexec`` of the lammps and
mpich wheels, next to this Python) in ``--out``. A deck that fails, or leaves no output, is reported
with the end of its output and the script exits 1; otherwise it prints one line per deck and exits 0.
Started under ``mpiexec`` itself, it says so and exits 2 on every rank.
``in.two_spheres``'s restitution is compared with ``collide(model="lat")`` for the same case;
``in.shear`` runs wet and dry (``-var wet 0``) and the figure shows their shear stresses (a mean over
``--window`` steps) against the shear strain. ``in.pendular_column`` runs with liquid bridges and without
(``-var wet 0``): the two deposits, their run-out, height and flank angle, and the liquid's total, which must
not change (a relative change above ``LIQUID_TOL`` fails the deck).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
BIN = Path(sys.executable).parent
FIGURES = HERE.parents[1] / "docs" / "figures"
#: the liquid's total may change by its sums' round-off only (relative): compute reduce and compute pair add a
#: thousand values or more in an order that changes with the atoms' order (the dry run, whose liquid never
#: moves, shows a change of the same size)
LIQUID_TOL = 1e-13


class DeckFailed(RuntimeError):
    pass


def lmp_env():
    """The environment for ``lmp``: the plugin's folder on LAMMPS_PLUGIN_PATH unless the installed ehdcollide
    registers it itself (the ``lammps.plugins`` entry point, which the wheel's ``lmp`` reads)."""
    from ehdcollide.dem import lammps_plugin

    env = dict(os.environ)
    registered = any(ep.value == "ehdcollide.dem.lammps_plugin:plugin_dir"
                     for ep in metadata.entry_points(group="lammps.plugins"))
    if not registered:
        lammps_plugin.plugin_path()  # says what is missing
        env["LAMMPS_PLUGIN_PATH"] = lammps_plugin.plugin_dir()
        env["PYTHONPATH"] = os.pathsep.join([str(Path(lammps_plugin.__file__).resolve().parents[2]),
                                             env.get("PYTHONPATH", "")])
    return env


def run_deck(deck, out, ranks=1, variables=None, outputs=()):
    """``[mpiexec -n ranks] lmp -in deck -var K V ...`` in ``out``; its stdout. DeckFailed when LAMMPS exits
    non-zero or an expected output file is missing or empty."""
    cmd = [str(BIN / "lmp"), "-log", "none", "-in", str(HERE / deck)]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    if ranks > 1:
        cmd = [str(BIN / "mpiexec"), "-n", str(ranks), *cmd]
    out.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(cmd, cwd=out, env=lmp_env(), capture_output=True, text=True)
    tail = (done.stdout + done.stderr)[-2000:]
    if done.returncode != 0:
        raise DeckFailed(f"{deck} failed (exit {done.returncode}):\n{tail}")
    for name in outputs:
        path = out / name
        if not path.is_file() or path.stat().st_size == 0:
            raise DeckFailed(f"{deck} ran but wrote no {name}:\n{tail}")
    return done.stdout


def two_spheres(out, ranks, steps=None):
    text = run_deck("in.two_spheres", out, ranks, {"steps": steps} if steps else None)
    found = re.search(r"restitution e = ([0-9.eE+-]+)", text)
    if not found:
        raise DeckFailed(f"in.two_spheres printed no restitution:\n{text[-2000:]}")
    e = float(found.group(1))
    from ehdcollide import collide

    ref = collide(model="lat", radius=1e-3, velocity=0.5, gap=20e-6, material="glass",
                  fluid="silicone-oil-100cSt").restitution
    return f"two spheres: e = {e:.6f} (collide: {ref:.6f}, difference {e - ref:+.1e})"


def settling_bed(out, ranks, steps=None):
    text = run_deck("in.settling_bed", out, ranks, {"steps": steps} if steps else None,
                    outputs=("settling_bed.dat", "settling_bed.dump"))
    return next(ln for ln in text.splitlines() if ln.startswith("settling bed:"))


def shear(out, ranks, steps=None):
    """Both runs; returns the line and ``{"wet": rows, "dry": rows}`` (time, strain, shear, normal stress)."""
    rows = {}
    for name, wet in (("wet", 1), ("dry", 0)):
        variables = {"wet": wet, **({"steps": steps} if steps else {})}
        run_deck("in.shear", out, ranks, variables, outputs=(f"shear_{name}.dat",))
        rows[name] = np.loadtxt(out / f"shear_{name}.dat", comments="#", ndmin=2)
    means = ", ".join(f"{k} {v[:, 2].mean():.4g} Pa" for k, v in rows.items())
    return f"sheared layer: mean shear stress {means}", rows


def plot_shear(rows, path, window):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    styles = {"wet": ("tab:blue", "pair_style ehd/wet"), "dry": ("tab:red", "pair_style granular")}
    for name, (colour, style) in styles.items():
        t = rows[name]
        k = max(1, min(len(t), window // 100))  # rows every 100 steps
        mean = np.convolve(t[:, 2], np.ones(k) / k, mode="valid")
        ax.plot(t[k - 1:, 1], mean, color=colour, label=f"{name} ({style})")
    ax.set_xlabel("shear strain")
    ax.set_ylabel(f"shear stress (Pa), mean over {window} steps")
    ax.set_title("Glass beads sheared between two walls, in 10 cSt oil and dry")
    ax.legend(frameon=False)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def pendular(out, ranks, steps=None, settle=None, radius=1e-3):
    """The pendular column wet and dry, the beads' largest radius ``radius`` (the deck scales its lattice, dt,
    roughness and steps with it): the line and ``{"wet": ..., "dry": ...}``, each with its rows (time, front,
    height, kinetic energy, pair and wall bridges, liquid free, in pair bridges, in wall bridges, total) and
    the deposit (:func:`deposit`) of its dump. DeckFailed when the liquid's total changes by more than
    ``LIQUID_TOL`` of itself."""
    runs = {}
    for name, wet in (("wet", 1), ("dry", 0)):
        variables = {"wet": wet, "R": radius, **({"steps": steps} if steps is not None else {}),
                     **({"settle": settle} if settle is not None else {})}
        text = run_deck("in.pendular_column", out, ranks, variables,
                        outputs=(f"pendular_{name}.dat", f"pendular_{name}.dump"))
        rows = np.loadtxt(out / f"pendular_{name}.dat", comments="#", ndmin=2)
        total = rows[:, 9]
        change = float(np.abs(total - total[0]).max() / total[0])
        printed = re.search(r"relative change over the run ([0-9.eE+-]+)", text)
        if printed is None:
            raise DeckFailed(f"in.pendular_column printed no liquid total:\n{text[-2000:]}")
        change = max(change, abs(float(printed.group(1))))
        if change > LIQUID_TOL:
            raise DeckFailed(f"in.pendular_column ({name}): the liquid's total changed by {change:.2e} of itself")
        runs[name] = {"rows": rows, "liquid_change": change,
                      **deposit(np.loadtxt(out / f"pendular_{name}.dump", skiprows=9, ndmin=2), radius)}
    parts = [f"{k} run-out {v['runout'] * 1e3:.1f} mm, height {v['height'] * 1e3:.1f} mm (at the wall "
             f"{v['wall'] * 1e3:.1f} mm), flank "
             f"{v['angle']:.0f} deg, bridges {v['rows'][-1, 4]:g} + {v['rows'][-1, 5]:g} at walls, liquid's "
             f"total changed by {v['liquid_change']:.1e}" for k, v in runs.items()]
    return "pendular column: " + "; ".join(parts), runs


def deposit(beads, radius=1e-3):
    """The deposit of a dump's beads (columns id type radius x y z ...; ``radius`` the deck's ``R``): its
    profile (the highest bead top in each bin of ``2 R`` along x, above the floor's top ``2.1 R``: the floor
    beads of radius R at ``a/2 = 1.1 R``), run-out (the end of the first bin from the wall x = 0 that
    holds no bead: rollers beyond a gap do not count), height (the profile's largest but in the first bin,
    where the wet run leaves a sheet of beads held by their bridges with the wall: ``wall``, that bin's height)
    and flank angle (degrees: a straight line fitted to the profile between a quarter and three quarters of the
    height, from the highest bin to the run-out)."""
    x, z, r = beads[:, 3], beads[:, 5], beads[:, 2]
    width, floor = 2 * radius, 2.1 * radius
    k = (x // width).astype(int)
    profile = np.zeros(k.max() + 1)
    np.maximum.at(profile, k, z + r - floor)
    empty = np.flatnonzero(profile <= 0)
    end = int(empty[0]) if len(empty) else len(profile)
    height = float(profile[1:end].max())
    centres = (np.arange(len(profile)) + 0.5) * width
    top = 1 + int(np.argmax(profile[1:end]))
    flank = [i for i in range(top, end) if 0.25 * height <= profile[i] <= 0.75 * height]
    slope = np.polyfit(centres[flank], profile[flank], 1)[0] if len(flank) >= 2 else np.nan
    return {"x": x, "z": z, "r": r, "centres": centres[:end], "profile": profile[:end], "runout": end * width,
            "floor": floor, "radius": radius, "height": height, "wall": float(profile[0]),
            "angle": float(np.degrees(np.arctan(-slope))), "flank": flank}


def plot_pendular(by_radius, path):
    """One column of panels per radius (``{radius: pendular()'s runs}``): the wet and the dry deposit (the beads,
    the profile, the fitted flank), and below, the fronts against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection

    colours = {"wet": "tab:blue", "dry": "tab:red"}
    labels = {"wet": "wet (bridge yes)", "dry": "dry (bridge no)"}
    radii = sorted(by_radius, reverse=True)
    widths = [max(v["x"].max() + v["r"].max() for v in by_radius[r].values()) for r in radii]
    fig = plt.figure(figsize=(4 + 4 * len(radii), 7.2))
    grid = fig.add_gridspec(3, len(radii), height_ratios=(1, 1, 1.2), width_ratios=widths)
    front = fig.add_subplot(grid[2, :])
    styles = ("-", ":", "--")
    for col, radius in enumerate(radii):
        runs = by_radius[radius]
        top = 1.1e3 * max(max(v["height"], v["wall"]) + v["floor"] for v in runs.values())
        for row, name in enumerate(("wet", "dry")):
            d = runs[name]
            ax = fig.add_subplot(grid[row, col])
            sizes, centres = 2e3 * d["r"], np.column_stack([1e3 * d["x"], 1e3 * d["z"]])
            ax.add_collection(EllipseCollection(sizes, sizes, 0, units="xy", offsets=centres,
                                                offset_transform=ax.transData, facecolors=colours[name], alpha=0.45,
                                                linewidths=0))
            ax.plot(1e3 * d["centres"], 1e3 * (d["profile"] + d["floor"]), color="k", lw=0.8, drawstyle="steps-mid")
            if len(d["flank"]) >= 2:
                c, p = d["centres"][d["flank"]], d["profile"][d["flank"]]
                ax.plot(1e3 * c, 1e3 * (np.polyval(np.polyfit(c, p, 1), c) + d["floor"]), color="k", lw=2)
            ax.axhline(1e3 * d["floor"], color="0.5", lw=0.8)
            ax.set_xlim(0, 1.05e3 * widths[col])
            ax.set_ylim(0, top)
            ax.set_aspect("equal")
            ax.set_ylabel("z (mm)")
            if row == 1:
                ax.set_xlabel("x (mm)")
            flank = "none (it stands)" if np.isnan(d["angle"]) else f"{d['angle']:.0f} deg"
            ax.set_title(f"R {0.9e3 * radius:.2g}-{1e3 * radius:.2g} mm, {labels[name]}\nrun-out "
                         f"{1e3 * d['runout']:.1f} mm, height {1e3 * d['height']:.1f} mm, flank {flank}", fontsize=8)
            t = d["rows"]
            front.plot(1e3 * t[:, 0], 1e3 * t[:, 1], color=colours[name], ls=styles[col % 3],
                       label=f"R {1e3 * radius:.2g} mm, {name}")
    front.set_xlabel("time after the gate's removal (ms)")
    front.set_ylabel("front: largest x (mm)")
    front.legend(frameon=False, fontsize=8, ncol=2)
    fig.suptitle("A column of glass beads released on a rough floor, with water's bridges and without", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ranks", type=int, default=1)
    p.add_argument("--out", type=Path, default=Path("lammps_examples_out"), help="folder the decks run in")
    p.add_argument("--only", choices=("two_spheres", "settling_bed", "shear", "pendular"), action="append")
    p.add_argument("--steps", type=int, help="steps of each deck (default: the deck's own)")
    p.add_argument("--window", type=int, default=1000, help="steps the plotted shear stress is averaged over")
    p.add_argument("--figure", type=Path, default=FIGURES / "lammps_shear.png")
    p.add_argument("--pendular-figure", type=Path, default=FIGURES / "lammps_pendular.png")
    p.add_argument("--pendular-radius", type=float, nargs="+", default=[1e-3, 0.5e-3],
                   help="the columns' largest bead radii (m), one pair of runs each")
    args = p.parse_args(argv)
    if args.ranks < 1:
        print("run_examples: --ranks must be >= 1", file=sys.stderr)
        return 2
    if any(k in os.environ for k in ("PMI_RANK", "PMI_SIZE", "OMPI_COMM_WORLD_SIZE")):  # under mpiexec
        print("run_examples: run this script without mpiexec; --ranks N runs each deck under mpiexec -n N",
              file=sys.stderr)
        return 2
    chosen = args.only or ["two_spheres", "settling_bed", "shear", "pendular"]
    try:
        for name in chosen:
            if name == "shear":
                line, rows = shear(args.out, args.ranks, args.steps)
                plot_shear(rows, args.figure, args.window)
                line += f"; figure {args.figure}"
            elif name == "pendular":
                by_radius = {}
                for radius in args.pendular_radius:
                    line, by_radius[radius] = pendular(args.out / f"pendular_R{radius:g}", args.ranks, args.steps,
                                                       radius=radius)
                    print(f"R {radius:g} m: {line}", flush=True)
                plot_pendular(by_radius, args.pendular_figure)
                line = f"pendular column: figure {args.pendular_figure}"
            else:
                line = {"two_spheres": two_spheres, "settling_bed": settling_bed}[name](args.out, args.ranks,
                                                                                        args.steps)
            print(line, flush=True)
    except (DeckFailed, RuntimeError, OSError) as err:
        print(f"run_examples: failed: {err}", file=sys.stderr)
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
