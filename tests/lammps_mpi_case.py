"""A small wet collision run in LAMMPS for tests/test_lammps.py, run by ``mpiexec -n 1`` and ``-n 2``.

    mpiexec -n 2 python tests/lammps_mpi_case.py OUT.npy [SORT [NLAW]]

24 glass beads (radius 0.5 mm) in 10 cSt silicone oil on a 4 x 2 x 3 grid,
with seeded random velocities of 0.1-0.3 m/s and gravity, collide with each
other and with the wall ``z = 0``, while all drift along x at 2 m/s through the
box, periodic in x, which the ranks split along x (``processors * 1 1``): pairs
in the film cross the ranks' boundary (an atom migrates) and the periodic face
(an atom is re-imaged); a 25th bead crosses the ranks' boundary in the film of
the wall, so that its state is taken from the slots on the second rank. LAMMPS
sorts its atoms every ``SORT`` steps (``atom_modify sort``; default 0, never).
``NLAW`` (default 25): the particles the law is given (fewer: a pair it cannot
step, which must stop the run).
Each rank prints its coupling counters and whether its atoms are in id order (a JSON line); rank 0 writes the
positions and velocities by atom id (``OUT.npy``: rows id-1, columns x y z vx
vy vz).
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np

from ehdcollide.dem.lammps import LammpsCoupling, WetLaw, open_lammps
from ehdcollide.dem.law import WetContact
from ehdcollide.dem.particles import Particles
from ehdcollide.io.params import fluid, material

R, CUTOFF, STEPS, DRIFT = 0.5e-3, 20e-6, 2000, 2.0


def main(out, sort=0, nlaw=25):
    glass, oil = material("glass"), fluid("silicone-oil-10cSt")
    law = WetContact(Particles(radius=np.full(nlaw, R), E=glass.E, nu=glass.nu, density=glass.density),
                     oil.viscosity, CUTOFF, roughness=0.0, wall=dict(E=math.inf, nu=glass.nu))
    rng = np.random.default_rng(7)
    pitch = 2 * R + 40e-6
    grid = np.array([(i, j, k) for i in range(4) for j in range(2) for k in range(3)], dtype=float)
    x = (grid + 0.5) * pitch
    v = rng.uniform(-1, 1, x.shape)
    v *= rng.uniform(0.1, 0.3, (len(x), 1)) / np.linalg.norm(v, axis=1, keepdims=True)
    v[:, 0] -= 0.2 * np.sign(x[:, 0] - 2 * pitch)  # the two halves meet in the middle
    v[:, 0] += DRIFT
    # and one more just before the middle, in the film of the wall as it crosses
    x = np.vstack([x, [2 * pitch - 0.1e-3, 3.1e-3, R + 10e-6]])
    v = np.vstack([v, [DRIFT, 0.0, -0.02]])
    lmp = open_lammps()
    L = 4 * pitch
    lmp.commands_list(["units si", "atom_style sphere", "boundary p f f", f"atom_modify map array sort {sort} {2 * R}",
                       "processors * 1 1",
                       f"region box block 0 {L} 0 {L} 0 {L}", "create_box 1 box"])
    lmp.create_atoms(len(x), list(range(1, len(x) + 1)), [1] * len(x), x.ravel().tolist(), v.ravel().tolist())
    skin = 0.1 * R
    lmp.commands_list([
        f"set type 1 diameter {2 * R}", f"set type 1 density {glass.density}",
        f"comm_modify vel yes cutoff {LammpsCoupling.ghost_cutoff(R, CUTOFF, skin)}",
        f"neighbor {skin} bin", "neigh_modify every 1 delay 0 check yes",
        "fix nve all nve/sphere", "fix grav all gravity 9.81 vector 0 0 -1", "timestep 2e-7",
    ])
    coupling = LammpsCoupling(lmp, WetLaw(law), wall_z=0.0)
    try:
        coupling.run(STEPS)
    except Exception:
        lmp.close()
        raise
    xs = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)
    vs = np.ctypeslib.as_array(lmp.gather_atoms("v", 1, 3)).reshape(-1, 3)
    rank = lmp.extract_setting("world_rank")
    ids = lmp.numpy.extract_atom("id", nelem=lmp.extract_global("nlocal"))
    in_order = bool(np.all(ids[1:] > ids[:-1]))
    print(json.dumps({"rank": rank, "grid": lmp.extract_global("procgrid"), "ids_in_order": in_order,
                      **coupling.summary()}), flush=True)
    lmp.close()
    if rank == 0:
        np.save(out, np.hstack([xs, vs]))


if __name__ == "__main__":
    main(sys.argv[1], *map(int, sys.argv[2:]))
