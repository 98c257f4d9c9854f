"""Liquid bridges in the DEM law (issue 22 part 4): ehdcollide.dem.bridge, its C++ port (bridge.cpp, through
the shim bridge_capi.cpp, built here with the plugin's flags) and pair_style ehd/wet ... bridge yes."""

from __future__ import annotations

import ctypes
import math
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ehdcollide import capillary_force
from ehdcollide.dem import bridge

PLUGIN_SRC = Path(__file__).resolve().parents[1] / "src" / "lammps_plugin"
FLAGS = ("-O2", "-std=c++17", "-ffp-contract=off", "-fno-math-errno", "-fno-trapping-math", "-shared",
         "-fPIC")  # the plugin's (CMakeLists.txt)
GAMMA = 0.072  # water, N/m


@pytest.fixture(scope="module")
def shim(tmp_path_factory):
    cxx = shlex.split(os.environ.get("CXX", "")) or [c for c in (shutil.which("g++") or shutil.which("c++"),) if c]
    if not cxx:
        pytest.skip("no C++ compiler")
    lib = tmp_path_factory.mktemp("bridge") / "libehd_bridge.so"
    subprocess.run([*cxx, *FLAGS, "-o", str(lib), str(PLUGIN_SRC / "bridge.cpp"), str(PLUGIN_SRC / "bridge_capi.cpp")],
                   check=True, capture_output=True)
    so = ctypes.CDLL(str(lib))
    d = ctypes.c_double
    so.ehd_willett_force.argtypes, so.ehd_willett_force.restype = [d] * 5, d
    so.ehd_bridge_step.argtypes, so.ehd_bridge_step.restype = [ctypes.POINTER(d)] + [d] * 5, d
    return so


def _cases():
    R = 1e-3
    for vstar in (1e-5, 1e-4, 1e-3, 1e-2, 1e-1):
        for deg in (0.0, 20.0, 50.0):
            v = vstar * R**3
            for s in (0.0, *np.geomspace(1e-4, 1.0, 9) * bridge.rupture_distance(v, math.radians(deg))):
                yield float(s), v, R, math.radians(deg)


def test_the_closed_form_in_cxx_has_the_bits_of_python(shim):
    for s, v, R, th in _cases():
        assert shim.ehd_willett_force(s, v, R, GAMMA, th) == bridge.willett_force(s, v, R, GAMMA, th)


def test_the_closed_form_is_capillary_force_willett():
    for s, v, R, th in _cases():
        if s > bridge.rupture_distance(v, th) or s > 0.99 * (1 + th / 2) * (np.cbrt(v / R**3) * R):
            continue  # capillary_force cuts at (W4), the DEM law at (W3)
        ref = capillary_force(s, v, R, R, surface_tension=GAMMA, contact_angle=math.degrees(th),
                              method="willett")  # R of (W2) for two spheres of R: R
        assert bridge.willett_force(s, v, R, GAMMA, th) == pytest.approx(ref, rel=1e-13)


def test_a_bridge_forms_pulls_breaks_and_gives_its_liquid_back(shim):
    """BridgeLaw.step and bridge_step (C++) along a pull-off: the same bits throughout, the liquid kept."""
    law = bridge.BridgeLaw(GAMMA, 30.0)
    ra, rb, la, lb = 1e-3, 0.5e-3, 2e-12, 1e-12
    form = bridge.layer_thickness(la, ra) + bridge.layer_thickness(lb, rb)
    liquid, vol = np.array([la, lb]), np.zeros(1)
    cstate = (ctypes.c_double * 3)(0.0, la, lb)
    gaps = [2 * form, form, 0.0, -1e-7, *np.linspace(0, 1.2e-4, 50)]
    seen = []
    for g in gaps:
        pull = law.step(0, 1, g, ra, rb, liquid.copy(), liquid, vol)
        assert shim.ehd_bridge_step(cstate, g, ra, rb, GAMMA, law.theta) == pull
        assert list(cstate) == [vol[0], *liquid]
        assert liquid.sum() + vol[0] == pytest.approx(la + lb, rel=4e-16)
        seen.append((g, vol[0], pull))
    assert seen[0][1] == 0 and seen[1][1] == bridge.take_fraction(ra, rb) * la + bridge.take_fraction(rb, ra) * lb
    sc = bridge.rupture_distance(seen[1][1], law.theta)
    for g, v, pull in seen[1:]:
        assert (v > 0) == (g <= sc) and (pull > 0) == (v > 0)
    assert liquid[0] - la == pytest.approx(0.5 * seen[1][1] - bridge.take_fraction(ra, rb) * la, rel=1e-12)


def test_a_bridge_with_a_dry_wall_takes_half_and_gives_all_back(shim):
    law = bridge.BridgeLaw(GAMMA, 10.0)
    ra, la = 1e-3, 2e-12
    liquid, vol = np.array([la]), np.zeros(1)
    cstate = (ctypes.c_double * 3)(0.0, la, 0.0)
    h = bridge.layer_thickness(la, ra)
    for g in [2 * h, h, *np.linspace(0, 2e-4, 40)]:
        pull = law.step(0, -1, g, ra, 0.0, liquid.copy(), liquid, vol)
        assert shim.ehd_bridge_step(cstate, g, ra, 0.0, GAMMA, law.theta) == pull
        assert list(cstate) == [vol[0], liquid[0], 0.0]
        if g == h:
            assert vol[0] == 0.5 * la and pull == bridge.willett_force(h, 0.5 * la, 2 * ra, GAMMA, law.theta)
    assert vol[0] == 0 and liquid[0] == la


def test_wetcontact_adds_the_pull_along_the_normal():
    from ehdcollide.dem import Particles, WetContact

    p = Particles([1e-3, 1e-3], 6e10, 0.23, density=2500.0)
    law = WetContact(p, 1e-3, 1e-7, bridge=bridge.BridgeLaw(GAMMA, 0.0))
    liquid, vol = np.array([1e-11, 1e-11]), np.zeros(1)
    i, j, n = np.array([0]), np.array([1]), np.array([[0.0, 0.0, 1.0]])
    zero = np.zeros((2, 3))
    f, *_ = law.step_contacts(i, j, n, 1e-6, zero, zero, 1e-6, law.new_state(1), law.new_history(1),
                              liquid=liquid, bridges=vol)
    assert vol[0] > 0 and f[0, 2] == bridge.willett_force(1e-6, vol[0], 1e-3, GAMMA, 0.0)
    assert liquid.sum() + vol[0] == pytest.approx(2e-11, rel=4e-16)


# -- pair_style ehd/wet ... bridge yes ----------------------------------------------------------------------

sys.path.insert(0, str(Path(__file__).parent))
lmp_tests = pytest.importorskip("test_lammps_plugin")  # skips (the whole module's LAMMPS part) without the plugin

R, LIQ = 0.5e-3, 1e-2 * 0.5e-3**3


def _pull_deck(out, gap0=5e-7, speed=1e-3, steps=7000, bridge_on="yes"):
    """Two beads with ``LIQ`` each, the upper moved off at ``speed`` (fix move), the film range 1e-7 m below
    the start: the force is the bridge's alone."""
    return "\n".join([
        "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01", "create_box 1 box",
        f"create_atoms 1 single 0 0 {-(R + gap0 / 2)!r}", f"create_atoms 1 single 0 0 {R + gap0 / 2!r}",
        f"set type 1 diameter {2 * R!r}", "set type 1 density 2500",
        "fix liq all property/atom d_liquid", f"set type 1 d_liquid {LIQ!r}",
        "comm_modify vel yes", f"neighbor {1e-2 * R} bin",
        f"pair_style ehd/wet 1e-3 1e-7 bridge {bridge_on} surface_tension {GAMMA} contact_angle 20",
        "pair_coeff 1 1 6e10 0.23", "group two id 2", f"fix mv two move linear 0 0 {speed}",
        "compute br all pair ehd/wet", "variable l atom d_liquid", "compute lsum all reduce sum v_l",
        f"variable gap equal z[2]-z[1]-{2 * R!r}",
        f'fix pr all print 1 "$(v_gap:%.17g) $(fz[2]:%.17g) $(c_br[1]) $(c_br[2]:%.17g) $(c_lsum:%.17g)" '
        f"file {out} screen no",
        "timestep 1e-5", f"run {steps}"]) + "\n"


def test_the_pair_style_pulls_with_willett_and_breaks_at_lians_distance(tmp_path):
    out = tmp_path / "pull.txt"
    done = lmp_tests._run_lmp(_pull_deck(out), tmp_path)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    gap, fz, count, held, free = np.loadtxt(out, comments="#")[1:].T  # from step 1 (step 0: the setup)
    v = bridge.take_fraction(R, R) * LIQ * 2
    assert held[0] == v and count[0] == 1
    theta = math.radians(20.0)
    sc = bridge.rupture_distance(v, theta)
    at = gap - 0.5 * 1e-3 * 1e-5  # the law's gap: at the time of the velocities (half a step back)
    live = count == 1
    assert np.all(at[live] <= sc) and np.all(at[~live] > sc) and (~live).any()  # breaks in the first step past
    assert at[live][-1] > sc - 1.1e-8  # ... within the step's 1e-8 m
    w4 = (1 + theta / 2) * (np.cbrt(v / R**3) + 0.1 * np.cbrt(v / R**3) ** 2) * R
    check = live & (at < 0.99 * w4)
    ref = capillary_force(at[check], v, R, R, surface_tension=GAMMA, contact_angle=20.0, method="willett")
    np.testing.assert_allclose(-fz[check], ref, rtol=1e-9)  # the gap from positions differs in its last bits
    assert np.all(fz[~live] == 0)
    total = free + held
    assert np.abs(total - 2 * LIQ).max() <= 4e-16 * 2 * LIQ
    assert free[-1] == 2 * LIQ  # the halves back: each bead as it started


def _capture(tmp_path, bridge_on, speed=0.05):
    """Two beads approaching head-on at ``speed``: their separating speed at the end (> 0: rebound)."""
    out = tmp_path / f"cap_{bridge_on}.txt"
    deck = "\n".join([
        "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01", "create_box 1 box",
        f"create_atoms 1 single 0 0 {-(R + 0.6e-6)!r}", f"create_atoms 1 single 0 0 {R + 0.6e-6!r}",
        f"set type 1 diameter {2 * R!r}", "set type 1 density 2500",
        "fix liq all property/atom d_liquid", f"set type 1 d_liquid {LIQ!r}",
        "comm_modify vel yes", f"neighbor {1e-2 * R} bin",
        f"pair_style ehd/wet 1e-3 1e-6 bridge {bridge_on} surface_tension {GAMMA}",
        "pair_coeff 1 1 6e10 0.23", "group one id 1", "group two id 2",
        f"velocity one set 0 0 {speed / 2}", f"velocity two set 0 0 {-speed / 2}",
        "fix nve all nve/sphere", "compute br all pair ehd/wet", "timestep 2e-8",
        f'fix pr all print 100 "$(vz[2]-vz[1]:%.17g) $(c_br[1])" file {out} screen no', "run 20000"]) + "\n"
    done = lmp_tests._run_lmp(deck, tmp_path, name=f"in.{bridge_on}")
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return np.loadtxt(out, comments="#")


def test_a_wet_pair_sticks_where_a_dry_one_rebounds(tmp_path):
    dry = _capture(tmp_path, "no")
    wet = _capture(tmp_path, "yes")
    assert dry[-1, 0] > 0.1 * 0.05 and np.all(dry[:, 1] == 0)  # St ~ 30 in water: a rebound
    assert wet[-1, 1] == 1 and abs(wet[-1, 0]) < 0.02 * 0.05  # held by its bridge


def _wet_bed(steps, dump, out, restart_out=None, restart_in=None):
    """test_lammps_plugin's bed (24 beads in a box periodic in x, split along x by the ranks) with water's
    bridges (pairs and the wall z = 0): each bead 1e-3 R^3 of liquid, in the bed's 10 cSt oil film law; every 50
    steps to ``out``: the free liquid, the pair bridges and their liquid, the wall bridges and theirs."""
    deck = lmp_tests.bed_deck(steps, dump=dump, restart_out=restart_out, restart_in=restart_in)
    wet = ["fix liq all property/atom d_liquid"]
    if restart_in:
        deck = deck.replace(f"read_restart {restart_in}\n", f"read_restart {restart_in}\n" + wet[0] + "\n", 1)
    else:
        wet.append(f"set type 1 d_liquid {1e-3 * lmp_tests.R_BED**3!r}")
        deck = deck.replace(f"set type 1 density {lmp_tests.GLASS.density}\n",
                            f"set type 1 density {lmp_tests.GLASS.density}\n" + "\n".join(wet) + "\n", 1)
        deck = deck.replace(f" {lmp_tests.CUT_BED} tangential", f" {lmp_tests.CUT_BED} bridge yes surface_tension "
                                                                f"{GAMMA} contact_angle 10 tangential", 1)
    print_ = ("compute br all pair ehd/wet\nvariable l atom d_liquid\ncompute lsum all reduce sum v_l\n"
              f'fix pr all print 50 "$(c_lsum:%.17g) $(c_br[1]) $(c_br[2]:%.17g) $(f_wall[1]) $(f_wall[2]:%.17g)" '
              f"file {out} screen no\n")
    return deck.replace("fix nve all nve/sphere\n", "fix nve all nve/sphere\n" + print_, 1)


@pytest.mark.parametrize("ranks", [1, 2])
def test_a_wet_bed_keeps_its_liquid(tmp_path, ranks):
    out, dump = tmp_path / "liquid.txt", tmp_path / "bed.dump"
    done = lmp_tests._run_lmp(_wet_bed(2000, dump, out), tmp_path, ranks)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    free, count, held, at_wall, held_wall = np.loadtxt(out, comments="#").T
    total = 24 * 1e-3 * lmp_tests.R_BED**3
    assert np.abs(free + held + held_wall - total).max() <= 1e-14 * total
    assert count.max() >= 2 and np.any(np.diff(count) < 0)  # bridges formed, and some broke
    print(f"{ranks} rank(s): pair bridges up to {count.max():g}, wall bridges up to {at_wall.max():g}, "
          f"liquid off by {np.abs(free + held + held_wall - total).max() / total:.2g} of the total at worst")
    if ranks == 2:
        one = tmp_path / "one.dump"
        done = lmp_tests._run_lmp(_wet_bed(2000, one, tmp_path / "one.txt"), tmp_path, 1, name="in.one")
        assert done.returncode == 0
        lmp_tests._same(lmp_tests._dumped(one), lmp_tests._dumped(dump), "wet bed, 1 vs 2 ranks")


def test_a_wet_bed_keeps_its_liquid_through_a_restart(tmp_path):
    whole = tmp_path / "whole.dump"
    assert lmp_tests._run_lmp(_wet_bed(2000, whole, tmp_path / "w.txt"), tmp_path, name="in.w").returncode == 0
    half = tmp_path / "half.restart"
    first = lmp_tests._run_lmp(_wet_bed(1000, tmp_path / "a.dump", tmp_path / "a.txt", restart_out=half), tmp_path,
                               2, name="in.a")
    assert first.returncode == 0, first.stdout[-3000:]
    second = lmp_tests._run_lmp(_wet_bed(1000, tmp_path / "b.dump", tmp_path / "b.txt", restart_in=half), tmp_path,
                                name="in.b")
    assert second.returncode == 0, second.stdout[-3000:] + second.stderr[-2000:]
    lmp_tests._same(lmp_tests._dumped(whole), lmp_tests._dumped(tmp_path / "b.dump"), "wet bed through a restart")
    free, count, held, at_wall, held_wall = np.loadtxt(tmp_path / "b.txt", comments="#").T
    total = 24 * 1e-3 * lmp_tests.R_BED**3
    assert np.abs(free + held + held_wall - total).max() <= 1e-14 * total and count[0] > 0  # bridges across the restart


def test_a_bead_pulled_off_a_wet_wall(tmp_path):
    """A bead with LIQ at 1e-8 m above a dry wall (layer 1.6e-7 m), lifted at 1 mm/s: the wall bridge (fix
    ehd/wall's vector) holds half its liquid, pulls with (W1) of R = 2 R_a, breaks past (W3), gives all back."""
    out = tmp_path / "wall.txt"
    deck = _pull_deck(out, steps=11000).replace(f"create_atoms 1 single 0 0 {-(R + 5e-7 / 2)!r}\n", "")
    deck = deck.replace(f"create_atoms 1 single 0 0 {R + 5e-7 / 2!r}", f"create_atoms 1 single 0 0 {R + 1e-8!r}")
    deck = deck.replace("group two id 2", "group two id 1").replace("$(fz[2]:%.17g)", "$(fz[1]:%.17g)")
    deck = deck.replace(f"variable gap equal z[2]-z[1]-{2 * R!r}", f"variable gap equal z[1]-{R!r}")
    deck = deck.replace("compute br all pair ehd/wet", "fix wall all ehd/wall zplane 0 NULL 6e10 0.23")
    deck = deck.replace("$(c_br[1]) $(c_br[2]:%.17g)", "$(f_wall[1]) $(f_wall[2]:%.17g)")
    done = lmp_tests._run_lmp(deck, tmp_path)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    gap, fz, count, held, free = np.loadtxt(out, comments="#")[1:].T
    assert held[0] == 0.5 * LIQ and count[0] == 1
    sc = bridge.rupture_distance(0.5 * LIQ, math.radians(20.0))
    at = gap - 0.5 * 1e-3 * 1e-5
    live = count == 1
    assert np.all(at[live] <= sc) and np.all(at[~live] > sc) and (~live).any()
    check = live & (at > 1.5e-7)  # the film (cut-off 1e-7 m) adds its suction before
    ref = [bridge.willett_force(g, 0.5 * LIQ, 2 * R, GAMMA, math.radians(20.0)) for g in at[check]]
    np.testing.assert_allclose(-fz[check], ref, rtol=1e-9)
    assert np.abs(free + held - LIQ).max() <= 4e-16 * LIQ and free[-1] == LIQ


def _give_back(tmp_path, atoms, holder, held, after, ranks=1):
    """Beads (``atoms``: create_atoms lines) with ``LIQ`` each, held still, form their bridges over 10 steps
    (``holder``: the fix or compute whose thermo keyword ``held`` is the bridges' liquid); then ``after`` and 10
    steps more. The atoms' free liquid and the bridges' before ``after``, and the free liquid after it."""
    out = tmp_path / "free.txt"
    deck = "\n".join([
        "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01", "create_box 1 box", *atoms,
        f"set type 1 diameter {2 * R!r}", "set type 1 density 2500",
        "fix liq all property/atom d_liquid", f"set type 1 d_liquid {LIQ!r}", "comm_modify vel yes",
        f"neighbor {1e-2 * R} bin", f"pair_style ehd/wet 1e-3 1e-7 bridge yes surface_tension {GAMMA}",
        "pair_coeff 1 1 6e10 0.23", "fix hold all setforce 0 0 0", holder,
        "variable l atom d_liquid", "compute lsum all reduce sum v_l", "timestep 1e-5",
        f"thermo_style custom step c_lsum {held}", "run 10",
        f'print "$(c_lsum:%.17g) $({held}:%.17g)" file {out}', "thermo_style custom step c_lsum", *after,
        "run 10", f'print "$(c_lsum:%.17g) 0" append {out}'])
    done = lmp_tests._run_lmp(deck + "\n", tmp_path, ranks=ranks)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    (free0, held0), (free1, _) = np.loadtxt(out)
    return free0, held0, free1


def test_unfix_of_a_wet_wall_gives_its_bridges_liquid_back(tmp_path):
    """A bead at 1e-8 m above a dry wall forms a wall bridge (half its liquid); ``unfix`` of the wall gives that
    half back to the bead (no liquid lost with the fix's records)."""
    free0, held0, free1 = _give_back(tmp_path, [f"create_atoms 1 single 0 0 {R + 1e-8!r}"],
                                     "fix wall all ehd/wall zplane 0 NULL 6e10 0.23", "f_wall[2]", ["unfix wall"])
    assert held0 == 0.5 * LIQ and free0 == 0.5 * LIQ
    assert free1 == LIQ


@pytest.mark.parametrize("ranks", [1, 2])
def test_another_pair_style_gives_the_bridges_liquid_back(tmp_path, ranks):
    """Two beads 5e-7 m apart along x (on two ranks: one on each) form a bridge; replacing pair_style ehd/wet
    gives each bead its half back (no liquid lost with the contacts' records)."""
    atoms = [f"create_atoms 1 single {-(R + 2.5e-7)!r} 0 0", f"create_atoms 1 single {R + 2.5e-7!r} 0 0"]
    free0, held0, free1 = _give_back(tmp_path, atoms, "compute br all pair ehd/wet", "c_br[2]",
                                     ["uncompute br", "pair_style zero 0.002", "pair_coeff * *"], ranks=ranks)
    assert held0 > 0.0 and abs(free0 + held0 - 2 * LIQ) <= 4e-16 * LIQ
    assert abs(free1 - 2 * LIQ) <= 4e-16 * LIQ


@pytest.mark.parametrize(("setup", "says"), [
    ([*lmp_tests.BOX, "pair_style ehd/wet 0.01 2e-5 bridge yes"], "bridge yes needs surface_tension"),
    ([*lmp_tests.BOX, "pair_style ehd/wet 0.01 2e-5 bridge yes surface_tension 0.07 contact_angle 95"],
     "contact_angle must lie in [0, 90) degrees"),
    ([*lmp_tests.BOX, "pair_style ehd/wet 0.01 2e-5 bridge yes surface_tension -1"],
     "surface_tension (N/m) must be a positive number"),
    ([*lmp_tests.BOX, "pair_style ehd/wet 0.01 2e-5 bridge yes surface_tension 0.07", "pair_coeff * * 6e10 0.23",
      "run 0"], "bridge yes needs the per-atom liquid volume d_liquid"),
])
def test_bridge_nonsense_stops_with_one_error_line(tmp_path, setup, says):
    # in a process of its own: a plugin loaded here would stay loaded for test_lammps_plugin's loading tests
    done = lmp_tests._run_lmp("\n".join(setup) + "\n", tmp_path)
    errors = [ln for ln in done.stdout.splitlines() if ln.startswith("ERROR")]
    assert done.returncode != 0 and len(errors) == 1 and says in errors[0], done.stdout[-2000:]


L0 = 1.25e-12  # each bead's liquid in the reach decks, m^3 (V/R^3 = 1e-2): the reach is (W3) of 2 L0, 1.36e-4 m


def _reach_deck(who, grow, then="fix grow all set 10 0 atom {who} d_liquid v_more\nrun 40"):
    """Three beads of R 0.5 mm along x, each with ``L0``: 1 and 2 approaching each other (gap 20 um, 0.1 m/s
    each; across the two ranks' boundary x = 0 on 2 ranks), 3 far off; after 20 steps, ``then`` gives bead
    ``who`` the liquid ``grow`` (by default mid-run: ``fix set`` every 10 steps)."""
    return "\n".join([
        "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01", "create_box 1 box",
        f"create_atoms 1 single {-(R + 1e-5)!r} 0 0", f"create_atoms 1 single {R + 1e-5!r} 0 0",
        "create_atoms 1 single -0.008 0 0", f"set type 1 diameter {2 * R!r}", "set type 1 density 2500",
        "fix liq all property/atom d_liquid", f"set type 1 d_liquid {L0!r}", "set atom 1 vx 0.1", "set atom 2 vx -0.1",
        "comm_modify vel yes", f"pair_style ehd/wet 1e-3 1e-6 bridge yes surface_tension {GAMMA}",
        "pair_coeff 1 1 6e10 0.23", "fix nve all nve/sphere", "compute br all pair ehd/wet", "variable l atom d_liquid",
        "compute lsum all reduce sum v_l", "thermo_style custom step c_br[1] c_br[2] c_lsum",
        "thermo_modify format float %.17g", "thermo 10", "timestep 1e-6", "run 20", f"variable more atom {grow!r}",
        then.format(who=who)]) + "\n"


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize(("who", "grow", "then", "says"), [
    # bead 3's layer 2 h = 6.4e-4 m, beyond the reach, and no partner: the next step stops, naming bead 3
    (3, 1e-9, None, "liquid layer of atom 3 reaches"),
    # bead 2's layer 3.2e-5 m (within the reach), but its bridge with 1, forming at once (gap 16 um <= h_1 +
    # h_2), holds 0.067 (41 L0) = 2.7 L0 > 2 L0: the step in which it forms stops, naming the pair's lower tag
    (2, 40 * L0, None, "liquid layer of atom 1 reaches"),
    # the same liquid set between two runs, the second with pre no: no init, so the first run's cut-offs
    (2, 40 * L0, "set atom {who} d_liquid v_more\nrun 40 pre no", "liquid layer of atom 1 reaches"),
])
def test_a_bridge_or_layer_beyond_the_reach_stops_the_run(tmp_path, ranks, who, grow, then, says):
    done = lmp_tests._run_lmp(_reach_deck(who, grow) if then is None else _reach_deck(who, grow, then), tmp_path,
                              ranks)
    text = done.stdout + done.stderr
    errors = [ln for ln in text.splitlines() if ln.startswith("ERROR")]
    assert done.returncode != 0 and len(errors) == 1, text[-3000:]
    assert says in errors[0] and "beyond the neighbour cut-offs set at the start of the run" in errors[0], errors[0]
    steps = [int(ln.split()[0]) for ln in done.stdout.splitlines() if ln.split()[:1] and ln.split()[0].isdigit()]
    assert max(steps) >= 20  # the first run went through


def test_a_new_run_takes_the_cut_offs_from_the_grown_liquid(tmp_path):
    """The bridge case above, its liquid set between two runs instead: the second run's init takes the reach
    from it, the bridge of 2.7 L0 forms, and the liquid is kept."""
    done = lmp_tests._run_lmp(_reach_deck(2, 40 * L0, "set atom {who} d_liquid v_more\nrun 40"), tmp_path)
    assert done.returncode == 0, done.stdout[-3000:]
    rows = [ln.split() for ln in done.stdout.splitlines() if ln.split()[:1] == ["60"]]
    count, held, free = (float(w) for w in rows[-1][1:4])
    v = bridge.take_fraction(R, R) * 41 * L0
    assert count == 1 and held == pytest.approx(v, rel=1e-15)
    assert bridge.rupture_distance(v, 0.0) > bridge.rupture_distance(2 * L0, 0.0)  # beyond the first run's reach
    assert free + held == pytest.approx(42 * L0, rel=1e-15)


def test_bridgelaw_names_its_bad_parameters():
    from ehdcollide.core.errors import InputError

    with pytest.raises(InputError, match="surface_tension"):
        bridge.BridgeLaw(0.0)
    with pytest.raises(InputError, match="contact_angle"):
        bridge.BridgeLaw(0.07, 90.0)


@pytest.mark.parametrize("wall", [True, False])
def test_the_first_wet_step_is_wetcontact_step_contacts(tmp_path, wall):
    """test_lammps_plugin's oblique, spinning first step in the film, the beads carrying liquid (layers of
    6e-6 m, so a bridge forms at the gap of 5e-6 m): forces, torques and liquid those of
    ``WetContact(bridge=...).step_contacts``, to the bit."""
    from ehdcollide.dem import Particles, WetContact

    Rb, Sc, dt, eta, gap = 1e-3, 20e-6, 1e-7, 0.0097, 5e-6
    E, nu, rho = 6.3e10, 0.2, 2500.0
    liq = 6e-6 * 4 * math.pi * Rb**2
    v = [[0.0, 0.0, 0.0], [0.03, -0.01, -0.2]]
    w = [[3.0, -2.0, 1.0], [0.0, 40.0, 5.0]]
    x = [[0.0, 0.0, 0.0], [1e-5, 2e-5, 2 * Rb + gap]]
    if wall:
        v, w, x = v[1:], w[1:], [[0.0, 0.0, Rb + gap]]
    dump = tmp_path / "step.dump"
    deck = "\n".join([
        "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        "region box block -0.01 0.01 -0.01 0.01 -0.001 0.01", "create_box 1 box",
        *(f"create_atoms 1 single {a!r} {b!r} {c!r}" for a, b, c in x),
        f"set type 1 diameter {2 * Rb!r}", f"set type 1 density {rho!r}",
        "fix liq all property/atom d_liquid", f"set type 1 d_liquid {liq!r}",
        *(f"set atom {k + 1} vx {a!r} vy {b!r} vz {c!r}" for k, (a, b, c) in enumerate(v)),
        *(f"set atom {k + 1} omega {a!r} {b!r} {c!r}" for k, (a, b, c) in enumerate(w)),
        "comm_modify vel yes", f"pair_style ehd/wet {eta!r} {Sc!r} bridge yes surface_tension {GAMMA} "
        "contact_angle 15",
        f"pair_coeff 1 1 {E!r} {nu!r} friction 0.3 rolling 0.02 twisting 0.01",
        *([f"fix wall all ehd/wall zplane 0 NULL {E!r} {nu!r}"] if wall else []),
        "fix nve all nve/sphere", f"timestep {dt!r}", "run 1",
        f"write_dump all custom {dump} id fx fy fz tqx tqy tqz d_liquid modify sort id format float %.17g"]) + "\n"
    done = lmp_tests._run_lmp(deck, tmp_path)  # a process of its own (see the error tests)
    assert done.returncode == 0, done.stdout[-2000:]
    got = np.atleast_2d(np.loadtxt(dump, skiprows=9))
    f, t, held = got[:, 1:4], got[:, 4:7], got[:, 7]
    v, w, x = np.array(v), np.array(w), np.array(x) + np.array(v) * dt
    law = WetContact(Particles(radius=[Rb] * len(x), E=E, nu=nu, density=rho), eta, Sc, wall=dict(E=E, nu=nu),
                     follow_gap=True, tangential=True, friction=0.3, rolling_friction=0.02, twisting_friction=0.01,
                     bridge=bridge.BridgeLaw(GAMMA, 15.0))
    if wall:
        i, j, n, g, u = [0], [-1], np.array([[0.0, 0.0, -1.0]]), x[0, 2] - Rb, -v[0, 2]
    else:
        d = x[1] - x[0]
        r = math.sqrt(d @ d)
        i, j, n = [0], [1], (d / r)[None]
        g, u = r - 2 * Rb, (v[0] - v[1]) @ n[0]
    liquid, vol = np.full(len(x), liq), np.zeros(1)
    F, Ti, Tj, _ = law.step_contacts(i, j, n, [g + 0.5 * u * dt], v, w, dt, law.new_state(1), law.new_history(1),
                                     liquid=liquid, bridges=vol)
    assert vol[0] > 0 and np.array_equal(held, liquid)
    assert np.array_equal(f[0], F[0]) and np.array_equal(t[0], Ti[0])
    if not wall:
        assert np.array_equal(f[1], -F[0]) and np.array_equal(t[1], Tj[0])
