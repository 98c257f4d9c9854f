"""LAMMPS steps per second: the native dry granular step against the wet law's, one system, one process.

    python benchmarks/bench_lammps.py --json          # 10,000 spheres

The same settling system twice, each in a fresh LAMMPS instance of this
process: 10,000 glass beads (radius 0.5 mm) in 10 cSt silicone oil on a
jittered lattice (gap ``--gap`` between neighbours) in a box periodic in x and y,
falling at their Stokes settling speed with random velocity jitter onto the
wall ``z = 0`` and onto each other, gravity minus buoyancy and Stokes drag
(``fix viscous``), the same time step (a twentieth of the Hertz time, which the
dry step needs). The contact:

* native: ``pair_style granular`` with ``hertz/material`` and
  ``damping coeff_restitution`` (e = 0.5; no tangential friction, the wet law is
  normal only) and ``fix wall/gran`` with the same model for the wall;
* ehd: :class:`ehdcollide.dem.lammps.LammpsCoupling` with the wet law
  (:class:`ehdcollide.dem.law.WetContact`: roughness 1e-3 of the cut-off,
  glass wall, ``follow_gap`` as in examples/lammps_settling_bed.py), no pair style,
  its pass on ``--threads`` numba threads (default 1: the native step has one core).

Each run: ``--warm`` steps untimed (numba kernels load from cache, LAMMPS sets
up), then ``--steps`` timed. Printed: steps per second of each, ``ratio`` =
native / ehd (the wet step's cost in dry steps), the pairs in range per step
and the shares of the wall time in the callback and in its stepping pass
(geometry, the law).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from ehdcollide.dem.lammps import LammpsCoupling, WetLaw, open_lammps
from ehdcollide.dem.law import WetContact
from ehdcollide.dem.particles import Particles
from ehdcollide.io.params import fluid, material

R, CUTOFF = 0.5e-3, 20e-6


def build(lmp, n, gap, seed, wet, threads=1):
    """The settling system in ``lmp``; returns the coupling (wet) or None."""
    glass, oil = material("glass"), fluid("silicone-oil-10cSt")
    rng = np.random.default_rng(seed)
    pitch = 2 * R + gap
    side = int(math.ceil(math.sqrt(n / 4)))
    k = np.arange(n)
    x = np.column_stack([(k % side + 0.5) * pitch, (k // side % side + 0.5) * pitch,
                         k // (side * side) * pitch + R + gap / 2])
    x += rng.uniform(-0.2, 0.2, x.shape) * gap
    g_eff = 9.81 * (1 - oil.density / glass.density)
    v_t = 2 / 9 * (glass.density - oil.density) * 9.81 * R * R / oil.viscosity
    v = rng.normal(0.0, 0.2 * v_t, x.shape)
    v[:, 2] -= v_t
    m_star = glass.density * 4 / 3 * math.pi * R**3 / 2
    E_star = glass.E / (2 * (1 - glass.nu**2))
    dt = 2.87 * (m_star**2 / (R / 2 * E_star**2 * v_t)) ** 0.2 / 20
    L, H = side * pitch, (n // (side * side) + 3) * pitch
    skin = 0.1 * R
    lmp.commands_list(["units si", "atom_style sphere", "boundary p p f", "atom_modify map array",
                       f"region box block 0 {L} 0 {L} {-R} {H}", "create_box 1 box"])
    lmp.create_atoms(n, list(range(1, n + 1)), [1] * n, x.ravel().tolist(), v.ravel().tolist())
    lmp.commands_list([
        f"set type 1 diameter {2 * R}", f"set type 1 density {glass.density}",
        f"neighbor {skin} bin", "neigh_modify every 1 delay 0 check yes",
        "fix nve all nve/sphere", f"fix grav all gravity {g_eff} vector 0 0 -1",
        f"fix drag all viscous {6 * math.pi * oil.viscosity * R}", f"timestep {dt}",
    ])
    if not wet:
        model = f"hertz/material {glass.E} 0.5 {glass.nu} tangential linear_nohistory 0 0 damping coeff_restitution"
        lmp.commands_list(["comm_modify vel yes", "pair_style granular", f"pair_coeff * * {model}",
                           f"fix wall all wall/gran granular {model} zplane 0.0 NULL"])
        return None
    law = WetContact(Particles(radius=np.full(n, R), E=glass.E, nu=glass.nu, density=glass.density),
                     oil.viscosity, CUTOFF, wall=dict(E=glass.E, nu=glass.nu), follow_gap=True)
    lmp.command(f"comm_modify vel yes cutoff {LammpsCoupling.ghost_cutoff(R, CUTOFF, skin)}")
    return LammpsCoupling(lmp, WetLaw(law), wall_z=0.0, threads=threads)


def measure(n, gap, seed, wet, warm, steps, threads=1):
    lmp = open_lammps()
    coupling = build(lmp, n, gap, seed, wet, threads)
    lmp.command(f"run {warm}")
    c = coupling.counters if coupling else None
    s0, a0, p0 = (c.seconds, c.advance_seconds, c.pair_steps) if c else (0.0, 0.0, 0)
    t = time.perf_counter()
    lmp.command(f"run {steps}")
    wall = time.perf_counter() - t
    if coupling is not None:
        coupling.check()
    out = {"steps_per_s": steps / wall}
    if coupling is not None:
        out.update(pairs_per_step=(c.pair_steps - p0) / steps, callback_share=(c.seconds - s0) / wall,
                   advance_share=(c.advance_seconds - a0) / wall, flagged=c.flagged)
    lmp.close()
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=10_000)
    p.add_argument("--gap", type=float, default=10e-6, help="lattice gap between neighbours (m; cut-off 20 um)")
    p.add_argument("--warm", type=int, default=50)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--threads", type=int, default=1,
                   help="numba threads of the wet step's pass (default 1: LAMMPS runs on one core)")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    native = measure(args.n, args.gap, args.seed, False, args.warm, args.steps)
    ehd = measure(args.n, args.gap, args.seed, True, args.warm, args.steps, args.threads)
    out = {"steps_per_s_native": round(native["steps_per_s"], 2), "steps_per_s_ehd": round(ehd["steps_per_s"], 2),
           "ratio": round(native["steps_per_s"] / ehd["steps_per_s"], 3), "n": args.n,
           "ehd_pairs_per_step": round(ehd["pairs_per_step"], 1), "ehd_callback_share": round(ehd["callback_share"], 3),
           "ehd_advance_share": round(ehd["advance_share"], 3), "ehd_flagged": ehd["flagged"],
           "ehd_threads": args.threads}
    print(json.dumps(out) if args.json else "\n".join(f"{k:>22}: {v}" for k, v in out.items()))


if __name__ == "__main__":
    main()
