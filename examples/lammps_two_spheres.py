"""Head-on collision of two glass spheres in silicone oil inside LAMMPS, against collide(model="lat").

    python examples/lammps_two_spheres.py --json          # needs: pip install 'ehdcollide[lammps]'
    python examples/lammps_two_spheres.py --wall --velocity 0.2 --json

LAMMPS integrates the two spheres (velocity Verlet, ``fix nve/sphere``); the
lubricated contact law acts through ``fix external``
(:class:`ehdcollide.dem.lammps.LammpsCoupling`). They start just beyond the
cut-off ``S_c`` with approach speed ``v``, so the law starts the LAT model at
``S_c`` with ``v0 = v``: the physical case of ``collide(..., gap=S_c)``.
``ramp = 0``: the force jumps to the rigid force of eq. (7) at the cut-off,
which is collide's start (the default smooth onset over 2 % of the cut-off
would add a few 1e-4 to e). The LAMMPS restitution is the largest separating
speed seen in the LAMMPS velocities over the approach speed, collide's
definition.
"""

from __future__ import annotations

import argparse
import json
import math

from ehdcollide import collide
from ehdcollide.dem.lammps import LammpsCoupling, WetLaw, open_lammps
from ehdcollide.dem.law import WetContact
from ehdcollide.dem.particles import Particles
from ehdcollide.io.params import fluid as fluid_named
from ehdcollide.io.params import material as material_named


def hertz_time(m, R, E, v):
    """Duration of a dry Hertz impact, ``2.87 (m*^2 / (R* E*^2 v))^(1/5)`` (s)."""
    return 2.87 * (m * m / (R * E * E * v)) ** 0.2


def run(radius=1e-3, velocity=0.5, cutoff=20e-6, fluid="silicone-oil-100cSt", material="glass", wall=False,
        steps_per_hertz=50, max_steps=100_000, lmp_args=("-log", "none", "-screen", "none")):
    """Run the collision in LAMMPS; returns the JSON dict of the example."""
    mat, fl = material_named(material), fluid_named(fluid)
    rho = mat.density
    n = 1 if wall else 2
    particles = Particles(radius=[radius] * n, E=mat.E, nu=mat.nu, density=rho)
    # smooth surfaces (roughness 0) and no onset ramp: collide's physical case
    law = WetContact(particles, fl.viscosity, cutoff, roughness=0.0, ramp=0.0,
                     wall=dict(E=math.inf, nu=mat.nu) if wall else None)
    R, m, E = (float(a[0]) for a in law.reduced([0], [-1 if wall else 1]))
    St, eps = (float(a[0]) for a in law.impact_numbers([0], [-1 if wall else 1], [velocity]))
    dt = hertz_time(m, R, E, velocity) / steps_per_hertz
    seen = []  # the approach speed LAMMPS gives the pair at each step (nan: out of range)

    def observe(p):
        seen.append(float(p.v[0]) if len(p.v) else math.nan)

    lmp = open_lammps(lmp_args)
    L = 20 * radius
    start = 2 * radius + 1.05 * cutoff if not wall else radius + 1.05 * cutoff
    lmp.commands_list([
        "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        f"region box block {-L} {L} {-L} {L} {-L} {L}", "create_box 1 box",
    ])
    if wall:
        lmp.command(f"create_atoms 1 single 0 0 {start}")
    else:
        lmp.commands_list([f"create_atoms 1 single 0 0 {-start / 2}", f"create_atoms 1 single 0 0 {start / 2}"])
    lmp.commands_list([
        f"set type 1 diameter {2 * radius}", f"set type 1 density {rho}",
        f"comm_modify vel yes cutoff {LammpsCoupling.ghost_cutoff(radius, cutoff, 1e-4 * radius)}",
        f"neighbor {1e-4 * radius} bin", "fix nve all nve/sphere", f"timestep {dt}",
    ])
    if wall:
        lmp.command(f"velocity all set 0 0 {-velocity}")
    else:  # atom 1 is the lower sphere: it moves up, atom 2 down
        lmp.commands_list(["group low id 1", "group high id 2", f"velocity low set 0 0 {velocity / 2}",
                           f"velocity high set 0 0 {-velocity / 2}"])
    coupling = LammpsCoupling(lmp, WetLaw(law), wall_z=0.0 if wall else None, observer=observe)
    for _ in range(max_steps // 100):
        coupling.run(100)
        if separated(seen):
            break
    lmp.close()
    sep = [-v for v in seen if v == v]
    if not separated(seen):
        raise RuntimeError(f"no rebound within {max_steps} steps")
    e_lammps = max(sep) / velocity
    ref = collide(model="lat", radius=radius, velocity=velocity, gap=cutoff, material=material, fluid=fluid,
                  wall=wall)
    return {"restitution_lammps": e_lammps, "restitution_collide": ref.restitution,
            "St": St, "eps": eps, "wall": wall, "dt_s": dt,
            "steps": coupling.counters.steps, "flagged": coupling.counters.flagged}


def separated(seen):
    """Past the largest separating speed: the pair has left the range, or the suction has
    taken half of that speed back."""
    if not seen or not any(v < 0 for v in seen if v == v):
        return False
    most = max(-v for v in seen if v == v)
    return seen[-1] != seen[-1] or -seen[-1] < 0.5 * most


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--radius", type=float, default=1e-3, help="sphere radius (m)")
    p.add_argument("--velocity", type=float, default=0.5, help="approach speed (m/s)")
    p.add_argument("--cutoff", type=float, default=20e-6, help="cut-off S_c = start gap of collide (m)")
    p.add_argument("--fluid", default="silicone-oil-100cSt")
    p.add_argument("--wall", action="store_true", help="a sphere on a rigid plane wall instead")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    out = run(args.radius, args.velocity, args.cutoff, args.fluid, wall=args.wall)
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:>20}: {v}")


if __name__ == "__main__":
    main()
