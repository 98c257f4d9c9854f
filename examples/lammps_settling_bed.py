"""Polydisperse glass beads settling through silicone oil onto a wall and onto each other, in LAMMPS.

    python examples/lammps_settling_bed.py                       # 2,000 beads, writes lammps_settling_bed.png
    mpiexec -n 2 python examples/lammps_settling_bed.py          # the same on two MPI ranks

The beads (radii log-uniform in [0.4, 0.8] mm, soda-lime glass) start on a
jittered lattice, each at its Stokes settling speed, in a box periodic in x
and y, and fall under
gravity minus buoyancy, ``g (1 - rho_f / rho_p)`` (``fix gravity``), with
Stokes drag ``6 pi eta R v`` (``fix viscous``, one drag coefficient per
radius class, ``--classes`` of them), onto the wall ``z = 0`` and onto each
other. The wet contact law (:class:`ehdcollide.dem.law.WetContact`: LAT film,
rigid suction, solid contact at the roughness; ``follow_gap`` so that the
pairs of a resting packing stay with the positions) acts through
:class:`ehdcollide.dem.lammps.LammpsCoupling`. Written: a picture of the bed
(a slab through its middle, beads at scale) and the histogram of the Stokes
numbers (eq. 28) of the impacts seen, each pair counted once when it comes
within the cut-off approaching.

Time step: 1 us. The law steps each pair on its own over ``dt`` (stable for
an isolated pair at any ``dt``), but in a packing a bead's contacts are split
from each other: 5 us (about a Hertz time) let the forming bed gain energy and
lose beads through the wall; 1.25 us stayed at the settling speed (docs/lammps.md).
The default 30,000 steps (30 ms) land the lowest layers on the wall while the
rest still falls (a few minutes on 2 cores); ``--steps 150000`` settles the bed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

import numpy as np

from ehdcollide.dem.lammps import LammpsCoupling, WetLaw, open_lammps
from ehdcollide.io.params import fluid as fluid_named
from ehdcollide.io.params import material as material_named

G = 9.81


def setup(lmp, n=2000, rmin=0.4e-3, rmax=0.8e-3, width=None, cutoff=20e-6, roughness=0.2e-6,
          fluid="silicone-oil-10cSt", dt=1e-6, classes=8, seed=1, drag=True, observer=None, threads=1):
    """Build the bed in ``lmp``; returns ``(coupling, info)``. ``width`` (m): box side in
    x and y (default: a starting lattice about 12 layers high)."""
    glass, fl = material_named("glass"), fluid_named(fluid)
    rng = np.random.default_rng(seed)
    radii = rmin * (rmax / rmin) ** rng.random(n)
    pitch = 2.0 * rmax * 1.05
    side = max(3, int(round(math.sqrt(n / 12.0)))) if width is None else max(1, int(width / pitch))
    width = side * pitch
    layers = -(-n // (side * side))
    height = (layers + 2) * pitch
    k = np.arange(n)
    pos = np.column_stack([(k % side + 0.5) * pitch, (k // side % side + 0.5) * pitch,
                           (k // (side * side) + 1.0) * pitch])
    pos[:, :2] += (rng.random((n, 2)) - 0.5) * 0.04 * pitch  # apart: the pitch leaves 0.05 pitch
    edges = np.geomspace(rmin, rmax, classes + 1)
    kind = np.clip(np.searchsorted(edges, radii, side="right"), 1, classes)
    skin = 0.2 * rmin
    lmp.commands_list([
        "units si", "atom_style sphere", "boundary p p f", "atom_modify map array",
        f"region box block 0 {width} 0 {width} {-pitch} {height}", f"create_box {classes} box",
    ])
    g_eff = G * (1.0 - fl.density / glass.density)
    vel = np.zeros_like(pos)  # each bead at its Stokes settling speed
    vel[:, 2] = -2.0 / 9.0 * (glass.density - fl.density) * G * radii**2 / fl.viscosity
    lmp.create_atoms(n, list(range(1, n + 1)), kind.tolist(), pos.ravel().tolist(), vel.ravel().tolist())
    nlocal = lmp.extract_global("nlocal")
    tag = lmp.numpy.extract_atom("id", nelem=nlocal)
    lmp.numpy.extract_atom("radius", nelem=nlocal)[:] = radii[tag - 1]
    lmp.numpy.extract_atom("rmass", nelem=nlocal)[:] = glass.density * 4.0 / 3.0 * math.pi * radii[tag - 1] ** 3
    lmp.commands_list([
        f"comm_modify vel yes cutoff {LammpsCoupling.ghost_cutoff(rmax, cutoff, skin)}",
        f"neighbor {skin} bin", "neigh_modify every 1 delay 0 check yes",
        "fix nve all nve/sphere", f"fix grav all gravity {g_eff} vector 0 0 -1", f"timestep {dt}",
    ])
    if drag:  # F = -6 pi eta R v, R the class's mean radius
        mid = np.sqrt(edges[:-1] * edges[1:])
        scale = " ".join(f"scale {t + 1} {mid[t] / mid[0]:.6g}" for t in range(classes))
        lmp.command(f"fix drag all viscous {6.0 * math.pi * fl.viscosity * mid[0]} {scale}")
    from ehdcollide.dem import Particles, WetContact

    law = WetContact(Particles(radius=radii, E=glass.E, nu=glass.nu, density=glass.density), viscosity=fl.viscosity,
                     cutoff=cutoff, roughness=roughness, wall=dict(E=glass.E, nu=glass.nu), follow_gap=True)
    coupling = LammpsCoupling(lmp, WetLaw(law), wall_z=0.0, observer=observer, threads=threads)
    v_t = 2.0 / 9.0 * (glass.density - fl.density) * G * np.mean(radii) ** 2 / fl.viscosity
    info = {"n": n, "width_m": width, "height_m": height, "dt_s": dt, "g_eff": g_eff, "drag": drag,
            "stokes_settling_speed_m_s": float(v_t), "fluid": fl.name, "cutoff_m": cutoff, "roughness_m": roughness}
    return coupling, law, radii, info


def bed_figure(x, radii, width, st, rank_files=None):
    """A slab through the middle of the bed (x-z, beads at scale) and the impact-St histogram."""
    from matplotlib.collections import PatchCollection
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    fig = Figure(figsize=(10, 4.5), layout="constrained")
    ax, bx = fig.subplots(1, 2, width_ratios=[1.3, 1])
    slab = np.abs(x[:, 1] - width / 2) < radii
    patches = [Circle((x[k, 0] * 1e3, x[k, 2] * 1e3), radii[k] * 1e3) for k in np.flatnonzero(slab)]
    coll = PatchCollection(patches, cmap="viridis", edgecolor="k", linewidth=0.3)
    coll.set_array(radii[slab] * 1e3)
    ax.add_collection(coll)
    fig.colorbar(coll, ax=ax, label="radius (mm)")
    ax.axhline(0.0, color="k")
    ax.set(xlim=(0, width * 1e3), ylim=(-0.5, max(x[:, 2].max() * 1e3 + 1, 1)), aspect="equal",
           xlabel="x (mm)", ylabel="z (mm)", title="bed, slab through y = width/2")
    if len(st):
        bins = np.geomspace(max(st.min(), 1e-3), st.max() * 1.01, 40)
        bx.hist(st, bins=bins)
    bx.set(xscale="log", xlabel="impact Stokes number St (eq. 28)", ylabel="impacts",
           title=f"{len(st)} impacts")
    return fig


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=2000, help="number of beads")
    p.add_argument("--steps", type=int, default=30_000)
    p.add_argument("--dt", type=float, default=1e-6, help="LAMMPS time step (s)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--no-drag", action="store_true", help="without Stokes drag")
    p.add_argument("--out", default="lammps_settling_bed.png", help="picture ('' for none)")
    p.add_argument("--positions", help="write the final positions (by atom id) to this .npy file")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    impacts = []

    def observe(pairs):
        new = pairs.entered & pairs.primary
        if new.any():
            impacts.append((pairs.tag_i[new], pairs.tag_j[new], pairs.v[new]))

    lmp = open_lammps()
    rank, size = lmp.extract_setting("world_rank"), lmp.extract_setting("world_size")
    threads = max(1, (os.cpu_count() or 1) // size)  # the cores of this rank for the law
    coupling, law, radii, info = setup(lmp, n=args.n, dt=args.dt, seed=args.seed, drag=not args.no_drag,
                                       observer=observe, threads=threads)
    t0 = time.perf_counter()
    coupling.run(args.steps)
    wall = time.perf_counter() - t0
    x = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)  # by id, on every rank
    st = np.empty(0)
    if impacts:
        ti, tj, v = (np.concatenate(c) for c in zip(*impacts))
        st = law.impact_numbers(ti - 1, np.where(tj < 0, -1, tj - 1), v)[0]
    tmp = Path(f".lammps_bed_impacts.{rank}.npy")
    np.save(tmp, st)
    coupling.run(0)  # every rank has written its impacts
    summary = coupling.summary()
    lmp.close()
    if rank != 0:
        return
    st = np.concatenate([np.load(f".lammps_bed_impacts.{r}.npy") for r in range(size)])
    for r in range(size):
        Path(f".lammps_bed_impacts.{r}.npy").unlink()
    if args.positions:
        np.save(args.positions, x)
    if args.out:
        bed_figure(x, radii, info["width_m"], st).savefig(args.out, dpi=130)
    out = dict(info, ranks=size, steps=args.steps, seconds=round(wall, 2), steps_per_s=round(args.steps / wall, 1),
               impacts=int(len(st)), St_median=float(np.median(st)) if len(st) else None,
               bed_top_m=float(x[:, 2].max()), lowest_gap_m=float((x[:, 2] - radii).min()), rank0=summary)
    print(json.dumps(out) if args.json else "\n".join(f"{k:>28}: {v}" for k, v in out.items()))


if __name__ == "__main__":
    main()
