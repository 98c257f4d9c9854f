"""The compiled LAMMPS plugin (pair_style ehd/wet, fix ehd/wall): loading, errors, restitution, ranks, restarts.

Needs the plugin, compiled when ehdcollide is installed (a C++ compiler and the ``[lammps]`` extra).
Without it the module is skipped, saying why; with the environment variable ``CI`` set, a missing
plugin is a failure. The decks run through the lammps module in this process or through the
wheel's ``lmp`` under ``mpiexec`` (the mpich wheel's, next to the Python executable).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

from ehdcollide.dem import lammps_plugin
from ehdcollide.io.params import fluid, material
from plugin_guard import require_plugin

PLUGIN = require_plugin()

BIN = Path(sys.executable).parent
GLASS = material("glass")
QUIET = ["-log", "none", "-screen", "none"]
#: ``EHD_TEST_TANGENTIAL=no``: the decks without the tangential parts (a build whose tangential law is a stand-in)
TANGENTIAL = os.environ.get("EHD_TEST_TANGENTIAL", "yes") == "yes"


def _open():
    return lammps_plugin.lammps(cmdargs=QUIET)


def _lmp_env():
    """The environment of ``lmp``: the plugin's folder on LAMMPS_PLUGIN_PATH as the wheel's ``lmp`` puts it
    there from the entry point, unless this ehdcollide is installed with the entry point (then ``lmp``
    does it itself, which is what is tested)."""
    env = dict(os.environ)
    env.pop("LAMMPS_PLUGIN_PATH", None)
    if not _entry_point_registered():  # a source tree: its package and its plugin
        env["PYTHONPATH"] = str(Path(lammps_plugin.__file__).resolve().parents[2])
        env["LAMMPS_PLUGIN_PATH"] = lammps_plugin.plugin_dir()
    return env


def _entry_point_registered():
    eps = metadata.entry_points(group="lammps.plugins")
    return any(ep.value == "ehdcollide.dem.lammps_plugin:plugin_dir" for ep in eps)


def _run_lmp(deck, tmp_path, ranks=1, name="in.deck"):
    """``[mpiexec -n ranks] lmp -in deck``: the finished process."""
    path = tmp_path / name
    path.write_text(deck)
    cmd = [str(BIN / "lmp"), "-log", "none", "-in", str(path)]
    if ranks > 1:
        cmd = [str(BIN / "mpiexec"), "-n", str(ranks), *cmd]
    for exe in cmd[:1]:
        if not Path(exe).exists():
            pytest.skip(f"no {exe} (the lammps and mpich wheels put lmp and mpiexec there)")
    return subprocess.run(cmd, env=_lmp_env(), capture_output=True, text=True, timeout=300, cwd=tmp_path)


# -- loading ------------------------------------------------------------------------------------------------

def test_the_entry_point_names_the_plugins_folder():
    assert Path(lammps_plugin.plugin_dir()) == PLUGIN.parent
    assert PLUGIN.name.endswith("plugin.so")  # the files LAMMPS loads from a folder of LAMMPS_PLUGIN_PATH


def test_lmp_knows_the_styles_without_plugin_load(tmp_path):
    done = _run_lmp("units si\natom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
                    "pair_style ehd/wet 0.01 2e-5\ninfo styles pair\n", tmp_path)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "ehd/wet" in done.stdout


def test_plugin_load_with_the_printed_path(tmp_path):
    printed = subprocess.run([sys.executable, "-m", "ehdcollide.cli", "lammps", "plugin-path"], capture_output=True,
                             text=True, env=_lmp_env(), timeout=60)
    assert printed.returncode == 0 and Path(printed.stdout.strip()) == PLUGIN
    # in a fresh process (a plugin loaded once stays known to every later LAMMPS instance of a process), and
    # without the LAMMPS_PLUGIN_PATH that importing lammps sets from the entry points of an installed ehdcollide
    check = ("import os, lammps\n"
             "os.environ.pop('LAMMPS_PLUGIN_PATH', None)\n"
             f"lmp = lammps.lammps(cmdargs={QUIET!r})\n"
             "before = lmp.has_style('pair', 'ehd/wet')\n"
             f"lmp.command('plugin load {printed.stdout.strip()}')\n"
             "print(before, lmp.has_style('pair', 'ehd/wet'), lmp.has_style('fix', 'ehd/wall'))\n"
             "lmp.close()\n")
    done = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, env=_lmp_env(), timeout=120)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert done.stdout.split()[-3:] == ["False", "True", "True"], done.stdout[-2000:]


# -- errors: one LAMMPS error line naming what is wrong ------------------------------------------------------

BOX = ["units si", "atom_style sphere", "atom_modify map array", "region b block 0 0.01 0 0.01 0 0.01",
       "create_box 2 b", "create_atoms 1 single 0.005 0.005 0.005", "set type 1 diameter 1e-3",
       "set type 1 density 2500", "comm_modify vel yes", "fix nve all nve/sphere", "timestep 1e-7"]
INFINITE_SPIN = ["variable big atom 1e308*10", "set atom 1 omega v_big 0 0", "run 1"]  # (set refuses NaN)


@pytest.mark.parametrize(("setup", "says"), [
    (["units si", "atom_style sphere", "pair_style ehd/wet -1 2e-5"], "VISCOSITY (Pa s) must be a positive number"),
    (["units si", "atom_style sphere", "pair_style ehd/wet 0.01 0"], "CUTOFF (m) must be a positive number"),
    (["units si", "atom_style sphere", "pair_style ehd/wet 0.01 2e-5 ramp 2"], "ramp must lie in [0, 1)"),
    (["units si", "atom_style sphere", "pair_style ehd/wet 0.01 2e-5 colour red"], "unknown keyword colour"),
    (["units si", "atom_style sphere", "pair_style ehd/wet 0.01 2e-5 ck 0.6"], "ck must lie in (0, 0.5]"),
    (["units cgs", "atom_style sphere", "pair_style ehd/wet 0.01 2e-5"], "needs units si"),
    ([*BOX[:1], "atom_style atomic", "region b block 0 1 0 1 0 1", "create_box 1 b", "create_atoms 1 single 0 0 0",
      "mass 1 1", "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", "run 0"], "needs atom_style sphere"),
    ([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff 1 1 6e10 0.23", "run 0"], "All pair coeffs are not set"),
    ([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff 1 2 6e10 0.23", "pair_coeff 2 2 6e10 0.23", "run 0"],
     "All pair coeffs are not set"),
    ([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.7"], "POISSON must lie in (-1, 0.5)"),
    ([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23 friction -1"],
     "friction must be a number >= 0"),
    ([*BOX[:-3], "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", "fix nve all nve/sphere", "run 0"],
     "comm_modify vel yes"),
    ([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", *INFINITE_SPIN],
     "atom 1 has a position, velocity"),
    (["units si", "atom_style sphere 1", *BOX[2:], "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23",
      "variable d equal 1e-3+1e-6*step",
      "fix grow all adapt 1 atom diameter v_d", "run 2"], "atom 1 is larger than the atoms of its type were"),
    ([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", "fix w all ehd/wall zplane 1 0 6e10 0.2"],
     "LO must be below HI"),
    ([*BOX, "pair_style lj/cut 1e-3", "pair_coeff * * 1 1e-3", "fix w all ehd/wall zplane 0 NULL 6e10 0.2", "run 0"],
     "fix ehd/wall needs pair_style ehd/wet"),
])
def test_nonsense_stops_with_one_error_line(setup, says):
    lmp = _open()
    try:
        with pytest.raises(Exception) as err:
            lmp.commands_list(setup)
    finally:
        lmp.close()
    errors = [ln for ln in str(err.value).splitlines() if ln.startswith("ERROR")]  # (LAMMPS adds the input line)
    assert len(errors) == 1 and says in errors[0], str(err.value)


def test_an_error_stops_every_rank(tmp_path):
    deck = "\n".join([*BOX, "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", *INFINITE_SPIN]) + "\n"
    done = _run_lmp(deck, tmp_path, ranks=2)
    assert done.returncode != 0
    lines = [ln for ln in (done.stdout + done.stderr).splitlines() if ln.startswith("ERROR")]
    assert len(lines) == 1 and "Pair ehd/wet: atom 1 has a position, velocity" in lines[0], lines


def test_an_unresolved_film_force_warns_once_a_run(tmp_path):
    """Two beads of 1e200 kg each approaching in the film: the film force's velocity change is below
    RESOLUTION of the speed (kernel.UNRESOLVED): the run goes on, with one warning naming the pair; an
    ordinary pair (density 2500) gives none."""
    def deck(density):
        return "\n".join([
            *BOX[:2], "atom_modify map array", "region b block 0 0.01 0 0.01 0 0.01", "create_box 1 b",
            "create_atoms 1 single 0.005 0.005 0.004", "create_atoms 1 single 0.005 0.005 0.005011",
            "set type 1 diameter 1e-3", f"set type 1 density {density}", "velocity all set 0 0 0",
            "set atom 1 vz 0.01", "comm_modify vel yes", "fix nve all nve/sphere", "timestep 1e-7",
            "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", "run 20"]) + "\n"
    heavy = _run_lmp(deck(1e200 / (4 / 3 * math.pi * 0.5e-3**3)), tmp_path)
    assert heavy.returncode == 0, heavy.stdout[-2000:]
    warned = [ln for ln in heavy.stdout.splitlines() if ln.startswith("WARNING: Pair ehd/wet: the film force")]
    assert len(warned) == 1 and "atoms 1 and 2" in warned[0], heavy.stdout[-2000:]
    light = _run_lmp(deck(2500), tmp_path)
    assert light.returncode == 0 and "WARNING: Pair ehd/wet" not in light.stdout


def test_an_unresolved_wall_film_force_warns_once_a_run(tmp_path):
    """fix ehd/wall as the pair style: a bead of 1e200 kg approaching the wall in the film warns once a run (two
    runs: two warnings) naming the atom, and the run goes on; an ordinary bead gives no warning."""
    def deck(density):
        return "\n".join([
            *BOX[:2], "atom_modify map array", "region b block 0 0.01 0 0.01 0 0.01", "create_box 1 b",
            "create_atoms 1 single 0.005 0.005 0.000505", "set type 1 diameter 1e-3", f"set type 1 density {density}",
            "velocity all set 0 0 -0.01", "comm_modify vel yes", "fix nve all nve/sphere", "timestep 1e-7",
            "pair_style ehd/wet 0.01 2e-5", "pair_coeff * * 6e10 0.23", "fix w all ehd/wall zplane 0 NULL 6e10 0.23",
            "run 20", "run 20"]) + "\n"
    heavy = _run_lmp(deck(1e200 / (4 / 3 * math.pi * 0.5e-3**3)), tmp_path)
    assert heavy.returncode == 0, heavy.stdout[-2000:]
    warned = [ln for ln in heavy.stdout.splitlines() if ln.startswith("WARNING: fix ehd/wall: the film force")]
    assert len(warned) == 2 and all("atom 1 and the wall" in w for w in warned), heavy.stdout[-2000:]
    light = _run_lmp(deck(2500), tmp_path)
    assert light.returncode == 0 and "WARNING: fix ehd/wall" not in light.stdout


# -- two bodies against collide -----------------------------------------------------------------------------

def _hertz_time(m, R, E, v):
    """Duration of a dry Hertz impact, ``2.87 (m*^2 / (R* E*^2 v))^(1/5)`` (s)."""
    return 2.87 * (m * m / (R * E * E * v)) ** 0.2


def two_body_restitution(tmp_path, wall, fluid_name, velocity=0.5, radius=1e-3, cutoff=20e-6, steps_per_hertz=50,
                         follow="no", ck="0.25"):
    """Head-on, ``roughness 0 ramp 0``, started just beyond the cut-off: the largest separating speed over
    the approach speed, seen at every step (the LAMMPS velocities). ``follow no``: the pair keeps its own
    separation, exact for an isolated pair at any timestep (``follow yes``, for packings, moves it with the
    positions, with the integrator's error: +1.1e-2 in e at St 59, docs/lammps.md)."""
    eta = fluid(fluid_name).viscosity
    m = GLASS.density * 4.0 / 3.0 * math.pi * radius**3
    mred, Rred = (m, radius) if wall else (m / 2, radius / 2)
    Ered = 1.0 / ((1 - GLASS.nu**2) / GLASS.E * (1 if wall else 2))  # the wall rigid
    dt = _hertz_time(mred, Rred, Ered, velocity) / steps_per_hertz
    start = (radius if wall else 2 * radius) + 1.05 * cutoff
    out = tmp_path / "vrel.txt"
    lmp = _open()
    try:
        lmp.commands_list([
            "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
            "region box block -0.02 0.02 -0.02 0.02 -0.02 0.02", "create_box 1 box",
            *([f"create_atoms 1 single 0 0 {start}"] if wall else
              [f"create_atoms 1 single 0 0 {-start / 2}", f"create_atoms 1 single 0 0 {start / 2}"]),
            f"set type 1 diameter {2 * radius}", f"set type 1 density {GLASS.density}",
            "comm_modify vel yes", f"neighbor {1e-4 * radius} bin",
            f"pair_style ehd/wet {eta} {cutoff} roughness 0 ramp 0 follow {follow} ck {ck} "
            f"tangential {'yes' if TANGENTIAL else 'no'}",
            f"pair_coeff 1 1 {GLASS.E} {GLASS.nu}",
            *([f"fix wall all ehd/wall zplane 0 NULL inf {GLASS.nu}", f"velocity all set 0 0 {-velocity}",
               "variable vrel equal -vz[1]"] if wall else
              ["group low id 1", "group high id 2", f"velocity low set 0 0 {velocity / 2}",
               f"velocity high set 0 0 {-velocity / 2}", "variable vrel equal vz[1]-vz[2]"]),
            "fix nve all nve/sphere", f"timestep {dt}",
            f'fix seen all print 1 "${{vrel}}" file {out} screen no',
        ])
        for _ in range(200):  # until past the largest separating speed: it has halved, or the pair left the range
            lmp.command("run 200")
            seen = np.loadtxt(out, comments="#")
            most = -seen.min()
            z = np.sort(lmp.numpy.extract_atom("x")[:, 2])
            gap = z[0] - radius if wall else z[1] - z[0] - 2 * radius
            if most > 0 and (-seen[-1] < 0.5 * most or gap > 1.5 * cutoff):
                break
        return most / velocity
    finally:
        lmp.close()


@pytest.mark.parametrize(("wall", "fluid_name"), [
    (False, "silicone-oil-100cSt"),  # St 5.8: the case of the issue
    (True, "silicone-oil-100cSt"),  # at the wall the same fluid sticks (e ~ 3e-5)
    (True, "silicone-oil-10cSt"),  # St 30: a real rebound from the wall
    (False, "silicone-oil-10cSt"),  # St 59
])
def test_restitution_equals_collide(tmp_path, wall, fluid_name):
    from ehdcollide import collide

    e = two_body_restitution(tmp_path, wall, fluid_name)
    ref = collide(model="lat", radius=1e-3, velocity=0.5, gap=20e-6, material="glass", fluid=fluid_name,
                  wall=wall).restitution
    assert e == pytest.approx(ref, abs=1e-3)
    if not (wall and fluid_name == "silicone-oil-100cSt"):
        assert ref > 0.05  # a real rebound, so that 1e-3 is a test


@pytest.mark.parametrize("fluid_name", ["silicone-oil-100cSt", "silicone-oil-10cSt"])  # St 5.8, 59
def test_ck_auto_restitution_equals_collide_auto(tmp_path, fluid_name):
    """``ck auto``: two spheres rebound as ``collide(model="lat", ck="auto")`` (within 1e-3), not as ``ck 0.25``."""
    from ehdcollide import collide

    e = two_body_restitution(tmp_path, False, fluid_name, ck="auto")
    case = dict(model="lat", radius=1e-3, velocity=0.5, gap=20e-6, material="glass", fluid=fluid_name)
    ref, fixed = collide(**case, ck="auto").restitution, collide(**case).restitution
    assert e == pytest.approx(ref, abs=1e-3) and abs(ref - fixed) > 5e-3 and ref > 0.05


# -- many bodies: ranks and restarts ------------------------------------------------------------------------

R_BED, CUT_BED, DT_BED = 0.5e-3, 20e-6, 2e-7


def bed_deck(steps, *, dump, restart_out=None, restart_in=None, tangential=True):
    """24 glass beads (R 0.5 mm) in 10 cSt oil on a 4 x 2 x 3 grid, seeded random velocities of 0.1-0.3 m/s,
    the two halves meeting in the middle, all drifting at 2 m/s along x through a box periodic in x that the
    ranks split along x (pairs in the film cross the ranks' boundary and the periodic face), gravity, the wall
    z = 0; friction, rolling and twisting; the positions and velocities by atom id at the end (``dump``)."""
    eta = fluid("silicone-oil-10cSt").viscosity
    pitch = 2 * R_BED + 40e-6
    L = 4 * pitch
    if restart_in:  # the pair style, its coefficients and its contacts come from the file
        lines = ["processors * 1 1", f"read_restart {restart_in}"]
    else:
        rng = np.random.default_rng(7)
        grid = np.array([(i, j, k) for i in range(4) for j in range(2) for k in range(3)], dtype=float)
        x = (grid + 0.5) * pitch
        v = rng.uniform(-1, 1, x.shape)
        v *= rng.uniform(0.1, 0.3, (len(x), 1)) / np.linalg.norm(v, axis=1, keepdims=True)
        v[:, 0] -= 0.2 * np.sign(x[:, 0] - 2 * pitch)
        v[:, 0] += 2.0
        lines = ["units si", "atom_style sphere", "boundary p f f", "atom_modify map array", "processors * 1 1",
                 f"region box block 0 {L} 0 {L} 0 {L}", "create_box 1 box"]
        for k, (xk, vk) in enumerate(zip(x, v)):
            lines += [f"create_atoms 1 single {float(xk[0])!r} {float(xk[1])!r} {float(xk[2])!r}",
                      f"set atom {k + 1} vx {float(vk[0])!r} vy {float(vk[1])!r} vz {float(vk[2])!r}"]
        lines += [f"set type 1 diameter {2 * R_BED}", f"set type 1 density {GLASS.density}",
                  f"pair_style ehd/wet {eta} {CUT_BED} tangential {'yes' if tangential else 'no'}",
                  f"pair_coeff 1 1 {GLASS.E} {GLASS.nu} friction 0.3 rolling 0.01 twisting 0.01"]
    lines += ["comm_modify vel yes", f"neighbor {0.1 * R_BED} bin", "neigh_modify every 1 delay 0 check yes",
              f"fix wall all ehd/wall zplane 0 NULL {GLASS.E} {GLASS.nu} friction 0.2",
              "fix nve all nve/sphere", "fix grav all gravity 9.81 vector 0 0 -1", f"timestep {DT_BED}",
              f"run {steps}"]
    if restart_out:
        lines += [f"write_restart {restart_out}"]
    lines += [f"write_dump all custom {dump} id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g"]
    return "\n".join(lines) + "\n"


def _dumped(path):
    return np.loadtxt(path, skiprows=9)[:, 1:]


def _bed(tmp_path, name, steps, ranks=1, **kw):
    kw.setdefault("tangential", TANGENTIAL)
    done = _run_lmp(bed_deck(steps, dump=tmp_path / f"{name}.dump", **kw), tmp_path, ranks, name=f"in.{name}")
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    return _dumped(tmp_path / f"{name}.dump")


def _same(a, b, what, rel=1e-9):
    scale = np.maximum(np.abs(a).max(axis=0), 1e-300)  # per column (the spins are 0 without tangential forces)
    worst = (np.abs(a - b).max(axis=0) / scale).max()
    assert worst < rel, f"{what}: differ by {worst:.3g} relative"
    return worst


FOUR = pytest.mark.slow  # 4 ranks: minutes on a 2-core machine that is busy


@pytest.mark.parametrize(("ranks", "tangential"),
                         [(2, TANGENTIAL), (2, False), pytest.param(4, TANGENTIAL, marks=FOUR)])
def test_more_ranks_give_the_trajectory_of_one(tmp_path, ranks, tangential):
    one = _bed(tmp_path, "one", 2000, tangential=tangential)
    more = _bed(tmp_path, "more", 2000, ranks=ranks, tangential=tangential)
    _same(one, more, f"1 vs {ranks} ranks")
    assert np.abs(one[:, 3:6] - _bed(tmp_path, "free", 0, tangential=tangential)[:, 3:6]).max() > 1e-3  # they met


# (written on 4 and read on 2 caught a restart size taken from rank 0's atoms alone)
@pytest.mark.parametrize(("written", "read"), [(1, 1), (2, 1), (1, 2), pytest.param(4, 2, marks=FOUR)])
def test_a_restart_halfway_continues_the_run(tmp_path, written, read):
    whole = _bed(tmp_path, "whole", 2000)
    _bed(tmp_path, "first", 1000, ranks=written, restart_out=tmp_path / "half.restart")
    second = _bed(tmp_path, "second", 1000, ranks=read, restart_in=tmp_path / "half.restart")
    _same(whole, second, f"restart written on {written} rank(s), read on {read}")


# -- the virial: compute pressure, stress/atom and pair/local see the wet forces ----------------------------

def test_pressure_stress_and_pair_local_see_the_wet_forces():
    """Two pairs in the film (one oblique, so that the tangential parts act): the virial that compute pressure
    reports equals the pairs' own ``sum del . F`` from compute pair/local (the force on i of the last step,
    its p1..p3), and compute stress/atom sums to it."""
    R, Sc = 0.5e-3, 20e-6
    lmp = _open()
    try:
        lmp.commands_list([
            "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
            "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01", "create_box 1 box",
            "create_atoms 1 single 0 0 0", f"create_atoms 1 single {0.1 * R} {0.05 * R} {2 * R + 0.5 * Sc}",
            f"create_atoms 1 single {2 * R + 0.4 * Sc} 0 0",
            f"set type 1 diameter {2 * R}", f"set type 1 density {GLASS.density}",
            "set atom 2 vz -0.05", "set atom 3 vx -0.02", "set atom 2 omega 30 -20 10",
            "comm_modify vel yes", f"neighbor {0.1 * R} bin",
            f"pair_style ehd/wet {fluid('silicone-oil-10cSt').viscosity} {Sc} "
            f"tangential {'yes' if TANGENTIAL else 'no'}",
            f"pair_coeff 1 1 {GLASS.E} {GLASS.nu}", "fix nve all nve/sphere", "timestep 1e-7",
            "compute p all pressure NULL virial", "compute s all stress/atom NULL virial",
            "compute pl all pair/local dx dy dz p1 p2 p3 p4", "thermo_style custom step c_p", "run 20",
        ])
        volume = 0.02**3
        pressure = lmp.extract_compute("p", 0, 0)
        local = np.array(lmp.numpy.extract_compute("pl", 2, 2), copy=True)
        stress = np.array(lmp.numpy.extract_compute("s", 1, 2)[: lmp.extract_global("nlocal")], copy=True)
    finally:
        lmp.close()
    assert local.shape == (2, 7) and (local[:, 6] > 0).all()  # both pairs in range (phase > 0)
    virial = np.sum(local[:, 0:3] * local[:, 3:6])
    assert abs(virial) > 0
    assert pressure * 3 * volume == pytest.approx(virial, rel=1e-12)
    assert -stress[:, :3].sum() / (3 * volume) == pytest.approx(pressure, rel=1e-12)


def test_the_walls_virial_is_in_compute_pressure():
    R, Sc = 0.5e-3, 20e-6
    lmp = _open()
    try:
        lmp.commands_list([
            "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
            "region box block -0.01 0.01 -0.01 0.01 -0.001 0.01", "create_box 1 box",
            f"create_atoms 1 single 0 0 {R + 0.5 * Sc}", f"set type 1 diameter {2 * R}",
            f"set type 1 density {GLASS.density}", "set atom 1 vz -0.05", "set atom 1 vx 0.02",
            "comm_modify vel yes", f"pair_style ehd/wet {fluid('silicone-oil-10cSt').viscosity} {Sc}",
            f"pair_coeff 1 1 {GLASS.E} {GLASS.nu}", f"fix wall all ehd/wall zplane 0 NULL {GLASS.E} {GLASS.nu}",
            "fix nve all nve/sphere", "timestep 1e-7", "compute p all pressure NULL virial",
            "thermo_style custom step c_p", "run 20"])
        pressure = lmp.extract_compute("p", 0, 0)
        z, f = lmp.numpy.extract_atom("x")[0, 2], np.array(lmp.numpy.extract_atom("f")[0], copy=True)
    finally:
        lmp.close()
    assert f[2] > 0 and f[0] != 0  # the film pushes up and resists the sliding
    assert pressure * 3 * 0.02 * 0.02 * 0.011 == pytest.approx(z * f[2], rel=1e-12)


@pytest.mark.parametrize("plane", ["xplane", "yplane"])
def test_every_plane_and_side_bounces_alike(plane):
    """A sphere driven at the wall HI of xplane or yplane moves as one driven at zplane's LO (mirrored)."""
    R, Sc, steps = 1e-3, 20e-6, 4000

    def normal_speed(which, side):
        d = "xyz".index(which[0])
        at = [0.0, 0.0, 0.0]
        at[d] = R + 1.05 * Sc if side == "lo" else 0.01 - R - 1.05 * Sc
        v = [0.0, 0.0, 0.0]
        v[d] = -0.5 if side == "lo" else 0.5
        lmp = _open()
        try:
            lmp.commands_list([
                "units si", "atom_style sphere", "boundary f f f", "region box block -0.01 0.01 -0.01 0.01 "
                "-0.01 0.01", "create_box 1 box", f"create_atoms 1 single {at[0]} {at[1]} {at[2]}",
                f"set type 1 diameter {2 * R}", f"set type 1 density {GLASS.density}",
                f"velocity all set {v[0]} {v[1]} {v[2]}", "comm_modify vel yes",
                f"pair_style ehd/wet {fluid('silicone-oil-10cSt').viscosity} {Sc} follow no",
                f"pair_coeff 1 1 {GLASS.E} {GLASS.nu}",
                f"fix wall all ehd/wall {which} {'0 NULL' if side == 'lo' else 'NULL 0.01'} inf {GLASS.nu}",
                "fix nve all nve/sphere", "timestep 2e-8", f"run {steps}"])
            return abs(lmp.numpy.extract_atom("v")[0, d])
        finally:
            lmp.close()

    reference = normal_speed("zplane", "lo")
    assert 0.05 < reference < 0.45  # slowed by the film, not stopped yet
    assert normal_speed(plane, "hi") == pytest.approx(reference, rel=1e-9)


# -- one step against the reference: WetContact.step_contacts -----------------------------------------------

@pytest.mark.parametrize("film", [True, False])
@pytest.mark.parametrize("wall", [True, False])
@pytest.mark.parametrize("gap", [5e-6, -3e-7])  # in the film; in solid contact (an overlap: Mindlin, sds, marshall)
def test_the_first_step_is_wetcontact_step_contacts(wall, gap, film):
    """An oblique, spinning contact's first step: the force and torques LAMMPS applies are those of
    ``WetContact.step_contacts`` given the same bodies (the gap half a step back; ``film no``: the gap at the
    positions), to the bit."""
    from ehdcollide.dem import Particles, WetContact

    R, Sc, dt, eta = 1e-3, 20e-6, 1e-7, fluid("silicone-oil-10cSt").viscosity
    E, nu, rho = GLASS.E, GLASS.nu, GLASS.density
    v = [[0.0, 0.0, 0.0], [0.03, -0.01, -0.2]]  # body 2 falls on body 1 (or on the wall)
    w = [[3.0, -2.0, 1.0], [0.0, 40.0, 5.0]]
    x = [[0.0, 0.0, 0.0], [1e-5, 2e-5, 2 * R + gap]]
    if wall:
        v, w, x = v[1:], w[1:], [[0.0, 0.0, R + gap]]
    lmp = _open()
    try:
        lmp.commands_list([
            "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
            "region box block -0.01 0.01 -0.01 0.01 -0.001 0.01", "create_box 1 box",
            *(f"create_atoms 1 single {a!r} {b!r} {c!r}" for a, b, c in x),
            f"set type 1 diameter {2 * R!r}", f"set type 1 density {rho!r}",
            *(f"set atom {k + 1} vx {a!r} vy {b!r} vz {c!r}" for k, (a, b, c) in enumerate(v)),
            *(f"set atom {k + 1} omega {a!r} {b!r} {c!r}" for k, (a, b, c) in enumerate(w)),
            "comm_modify vel yes", f"pair_style ehd/wet {eta!r} {Sc!r} film {'yes' if film else 'no'}",
            f"pair_coeff 1 1 {E!r} {nu!r} friction 0.3 rolling 0.02 twisting 0.01",
            *([f"fix wall all ehd/wall zplane 0 NULL {E!r} {nu!r}"] if wall else []),
            "fix nve all nve/sphere", f"timestep {dt!r}", "run 1"])
        f = np.array(lmp.numpy.extract_atom("f"), copy=True)
        t = np.array(lmp.numpy.extract_atom("torque"), copy=True)
        order = np.argsort(lmp.numpy.extract_atom("id"))
    finally:
        lmp.close()
    f, t = f[order], t[order]
    v, w, x = np.array(v), np.array(w), np.array(x) + np.array(v) * dt  # the step's drift (no force at setup)
    law = WetContact(Particles(radius=[R] * len(x), E=E, nu=nu, density=rho), eta, Sc, wall=dict(E=E, nu=nu),
                     follow_gap=True, tangential=True, friction=0.3, rolling_friction=0.02, twisting_friction=0.01,
                     film=film)
    if wall:
        i, j, n, g, u = [0], [-1], np.array([[0.0, 0.0, -1.0]]), x[0, 2] - R, -v[0, 2]
    else:
        d = x[1] - x[0]
        r = math.sqrt(d @ d)
        i, j, n = [0], [1], (d / r)[None]
        g, u = r - 2 * R, (v[0] - v[1]) @ n[0]
    g = g + 0.5 * u * dt if film else g
    F, Ti, Tj, _ = law.step_contacts(i, j, n, [g], v, w, dt, law.new_state(1), law.new_history(1))
    assert (np.abs(F[0]).max() > 0 and np.abs(Ti[0]).max() > 0) == (film or g < 0) and (g < 0) == (gap < 0)
    assert np.array_equal(f[0], F[0]) and np.array_equal(t[0], Ti[0])
    if not wall:
        assert np.array_equal(f[1], -F[0]) and np.array_equal(t[1], Tj[0])


# -- film no: the dry limit against LAMMPS's own granular style -------------------------------------------------

def _sheared_packing(style, steps, R=1e-3, rho=2500.0, dt=1e-7):
    """Forces and torques, step by step, on 27 overlapping beads in a prescribed shearing, spinning motion (no
    integrator: both styles see the same bodies at every step): ``[(f, torque), ...]``."""
    a = 2 * R * (1 - 4e-4)  # square layers stacked in their hollows, every neighbour overlapping by 4e-7 m
    x0 = np.array([(a * (i + 0.5 * (k % 2)), a * (j + 0.5 * (k % 2)), a * k * 0.5**0.5)
                   for i in range(3) for j in range(3) for k in range(3)])
    N = len(x0)
    rng = np.random.default_rng(4)
    v = rng.normal(0.0, 0.02, (N, 3))
    v[:, 0] += 20.0 * (x0[:, 2] - x0[:, 2].mean())  # sheared along x
    w = rng.normal(0.0, 20.0, (N, 3))
    lmp = _open()
    try:
        lmp.commands_list([
            "units si", "atom_style sphere", "boundary f f f", "atom_modify map array sort 0 0",
            "region box block -0.01 0.02 -0.01 0.02 -0.01 0.02", "create_box 1 box", "comm_modify vel yes",
            "neighbor 2e-4 bin", "neigh_modify every 1 delay 0 check no",
            *(f"create_atoms 1 single {float(p)!r} {float(q)!r} {float(r)!r}" for p, q, r in x0),
            f"set type 1 diameter {2 * R!r}", f"set type 1 density {rho!r}", *style, f"timestep {dt!r}", "run 0"])
        out = []
        for k in range(steps):
            lmp.numpy.extract_atom("x")[:N] = x0 + v * dt * (k + 1)
            lmp.numpy.extract_atom("v")[:N] = v
            lmp.numpy.extract_atom("omega")[:N] = w
            lmp.command("run 1 pre no post no")
            out.append((np.array(lmp.numpy.extract_atom("f")[:N]), np.array(lmp.numpy.extract_atom("torque")[:N])))
    finally:
        lmp.close()
    return out


def test_film_no_equals_lammps_granular_on_a_sheared_packing():
    """``film no``, no damping: the forces and torques on a sheared dense packing are those of ``pair_style granular
    hertz/material E 0 nu tangential mindlin NULL 0 mu rolling sds k 0 mu_r twisting marshall`` to 1e-9
    relative, over 100 steps in which the sliding reaches the Coulomb limits."""
    E, nu, mu, mu_r, k_r = GLASS.E, GLASS.nu, 0.4, 0.1, 2e3
    granular = "pair_coeff * * hertz/material {E!r} 0 {nu!r} tangential mindlin NULL 0 {mu!r} " \
               "rolling sds {k_r!r} 0 {mu_r!r} twisting marshall"
    dry = _sheared_packing(["pair_style granular", granular.format(E=E, nu=nu, mu=mu, k_r=k_r, mu_r=mu_r)], 100)
    ehd = _sheared_packing(["pair_style ehd/wet 0.01 2e-5 film no",
                            f"pair_coeff 1 1 {E!r} {nu!r} friction {mu!r} rolling {mu_r!r} twisting {mu!r} "
                            f"rolling_k {k_r!r}"], 100)
    for (fd, td), (fe, te) in zip(dry, ehd):
        assert np.abs(fe - fd).max() <= 1e-9 * np.abs(fd).max()
        assert np.abs(te - td).max() <= 1e-9 * np.abs(td).max()
    assert np.abs(dry[-1][1]).max() > 0.0
    # the Coulomb limits act (without them the forces differ)
    free = _sheared_packing(["pair_style granular", granular.format(E=E, nu=nu, mu=1e6, k_r=k_r, mu_r=1e6)], 100)
    assert np.abs(free[-1][0] - dry[-1][0]).max() > 1e-3 * np.abs(dry[-1][0]).max()
