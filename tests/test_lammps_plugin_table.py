"""fix ehd/contacts's table (docs/lammps.md, where the state lives): what reads the records within a run gets
the table's, written back to the atoms, and leaves the table as it was.

A bed of 72 glass beads in 10 cSt oil (a jittered 6 x 6 x 2 lattice, 10 um between neighbours: every pair in
the film), periodic in x and y, falling onto the wall ``z = 0`` with random velocities and spins, with a thin
skin so that LAMMPS re-neighbours every few steps, runs 120 steps twice: plainly, and with ``compute
pair/local`` dumped every 3 steps (the pair style's ``single``) and restart files written every 7 (the fix's
restart hooks), each of which writes the records back between two steps on the table. The trajectories must
agree to the bit, and the run continued from a restart file written mid-run must follow the plain one.
benchmarks/plugin_identity.py compares whole runs with another build of the plugin.
"""

from __future__ import annotations

import numpy as np

from ehdcollide.dem import lammps_plugin
from ehdcollide.io.params import fluid, material
from plugin_guard import require_plugin

require_plugin()

GLASS, OIL = material("glass"), fluid("silicone-oil-10cSt")
R, CUT, GAP, DT, STEPS = 0.5e-3, 20e-6, 10e-6, 2e-7, 120


def build(lmp):
    rng = np.random.default_rng(5)
    pitch = 2 * R + GAP
    grid = np.array([(i, j, k) for k in range(2) for j in range(6) for i in range(6)], dtype=float)
    x = (grid + 0.5) * pitch + rng.uniform(-0.2, 0.2, grid.shape) * GAP
    v, w = rng.normal(0, 0.3, x.shape), rng.normal(0, 300.0, x.shape)
    v[:, 2] -= 0.1
    lmp.commands_list(["units si", "atom_style sphere", "boundary p p f", "atom_modify map array",
                       f"region box block 0 {6 * pitch} 0 {6 * pitch} {-R} {4 * pitch}", "create_box 1 box"])
    n = len(x)
    lmp.create_atoms(n, list(range(1, n + 1)), [1] * n, x.ravel().tolist(), v.ravel().tolist())
    for k, wk in enumerate(w.tolist()):
        lmp.command(f"set atom {k + 1} omega {wk[0]!r} {wk[1]!r} {wk[2]!r}")
    lmp.commands_list([f"set type 1 diameter {2 * R}", f"set type 1 density {GLASS.density}",
                       f"pair_style ehd/wet {OIL.viscosity} {CUT}",
                       f"pair_coeff 1 1 {GLASS.E} {GLASS.nu} friction 0.3 rolling 0.01 twisting 0.01"])


def settings(lmp):
    """What a restart file does not hold."""
    lmp.commands_list(["comm_modify vel yes", "neighbor 2e-6 bin", "neigh_modify every 1 delay 0 check yes",
                       f"fix wall all ehd/wall zplane 0 NULL {GLASS.E} {GLASS.nu} friction 0.3",
                       "fix nve all nve/sphere", "fix grav all gravity 9.81 vector 0 0 -1", f"timestep {DT}"])


def state(lmp):
    n = lmp.get_natoms()
    return np.stack([np.ctypeslib.as_array(lmp.gather_atoms(k, 1, 3)).reshape(n, 3).copy()
                     for k in ("x", "v", "omega")])


def run(tmp_path, read=False, restart=None):
    """The state after the run, and the largest |force| compute pair/local gave at its end."""
    lmp = lammps_plugin.lammps(cmdargs=["-log", "none", "-screen", "none"])
    try:
        if restart:
            lmp.command(f"read_restart {restart}")
        else:
            build(lmp)
        settings(lmp)
        if read:
            lmp.commands_list(["compute pl all pair/local p1 p2 p3",
                               f"dump pl all local 3 {tmp_path}/pairs.txt c_pl[*]", f"restart 7 {tmp_path}/r.*.bin"])
        if restart:
            lmp.command(f"run {STEPS} upto")
        else:
            lmp.command(f"run {STEPS // 2}")
            lmp.command(f"run {STEPS - STEPS // 2}")
        force = np.abs(lmp.numpy.extract_compute("pl", 2, 2)).max() if read else None
        return state(lmp), force
    finally:
        lmp.close()


def test_reading_the_records_changes_no_trajectory(tmp_path):
    plain, _ = run(tmp_path)
    read, force = run(tmp_path, read=True)
    assert force > 1e-6  # compute pair/local found the records (the forces of the last step, N)
    assert plain.tobytes() == read.tobytes()
    continued, _ = run(tmp_path, restart=tmp_path / "r.77.bin")
    assert np.abs(continued[0] - plain[0]).max() < 1e-12 * R  # x
    for q in (1, 2):  # v, omega
        assert np.abs(continued[q] - plain[q]).max() < 1e-9 * np.abs(plain[q]).max()
