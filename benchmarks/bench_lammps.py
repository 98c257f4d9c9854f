"""LAMMPS steps per second: pair_style ehd/wet against native pair_style granular, one packing, one process.

    python benchmarks/bench_lammps.py --json                 # 10,000 beads, 1 rank, then the same on 2 ranks
    python benchmarks/bench_lammps.py --json --ranks 1       # 1 rank only
    mpiexec -n 2 python benchmarks/bench_lammps.py --json --ranks 0   # one measurement on the ranks it runs on

The same system in two LAMMPS instances of this process (the lammps module), built alike: 10,000 glass
beads (radius 0.5 mm) in 10 cSt silicone oil on a jittered lattice (gap ``--gap`` between neighbours),
in a box periodic in x and y, falling at their Stokes settling speed with random velocity jitter onto
the wall ``z = 0`` and onto each other, gravity minus buoyancy and Stokes drag (``fix viscous``), the
same ``dt`` (a twentieth of the Hertz time, which the dry step needs). The contact:

* native: ``pair_style granular`` with ``hertz/material`` (``damping coeff_restitution``, e = 0.5),
  ``tangential mindlin NULL`` with Coulomb friction 0.3, ``rolling sds``, ``twisting marshall``, and
  ``fix wall/gran`` with the same model for the wall;
* ehd: ``pair_style ehd/wet`` (the wet law, tangential parts on, friction 0.3, rolling and twisting
  0.01) and ``fix ehd/wall`` for the wall;
* ehd film no: the same with ``film no``, the dry limit.

Three packings: ``suspension`` (lattice gap 0.2 mm: the beads apart, no pair in the film), ``bed`` (gap
10 um: every neighbour in the film) and ``contact`` (gap -5 nm: every neighbour in solid contact, about the
overlap the weight of the beads above gives). In the first two no bead touches another, so native computes
no force and ``film no`` none either: its steps per second are the coupling's own cost (the loop over the
neighbour list, the contacts' records, the force scatter, the wall), a floor under the wet step's; in
``contact`` all three compute every pair's contact. After ``--warm`` steps each, the three instances run
``--chunk`` steps in turn, ``--repeat`` times, so that all see the same load of a shared machine; the
steps per second of each are the median over the chunks, ``ratio`` = native / ehd steps per second
(the wet step's cost in native steps), ``ratio_film_no`` = native / ehd film no (the floor of ``ratio``).
With ``--ranks 2`` (default) the script also runs itself under
``mpiexec -n 2`` (the mpich wheel's) and prints the 2-rank ratios and their ratio to the 1-rank ones.
Keys ``steps_per_s_native`` and ``steps_per_s_ehd``: the bed, 1 rank.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from ehdcollide.dem import lammps_plugin
from ehdcollide.io.params import fluid, material

R, CUTOFF = 0.5e-3, 20e-6
GAPS = {"suspension": 0.2e-3, "bed": 10e-6, "contact": -5e-9}
MU, MU_R, MU_T = 0.3, 0.01, 0.01


def build(lmp, n, gap, seed, wet, film=True):
    """The settling packing in ``lmp`` (the same atoms, velocities and dt for every contact); ``film=False``:
    ehd/wet's ``film no``."""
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
    lmp.commands_list(["units si", "atom_style sphere", "boundary p p f", "atom_modify map array",
                       f"region box block 0 {L} 0 {L} {-R} {H}", "create_box 1 box"])
    lmp.create_atoms(n, list(range(1, n + 1)), [1] * n, x.ravel().tolist(), v.ravel().tolist())
    lmp.commands_list([
        f"set type 1 diameter {2 * R}", f"set type 1 density {glass.density}", "comm_modify vel yes",
        f"neighbor {0.1 * R} bin", "neigh_modify every 1 delay 0 check yes",
        "fix nve all nve/sphere", f"fix grav all gravity {g_eff} vector 0 0 -1",
        f"fix drag all viscous {6 * math.pi * oil.viscosity * R}", f"timestep {dt}",
    ])
    if wet:
        lmp.commands_list([f"pair_style ehd/wet {oil.viscosity} {CUTOFF}" + ("" if film else " film no"),
                           f"pair_coeff * * {glass.E} {glass.nu} friction {MU} rolling {MU_R} twisting {MU_T}",
                           f"fix wall all ehd/wall zplane 0 NULL {glass.E} {glass.nu} friction {MU}"])
    else:
        model = (f"hertz/material {glass.E} 0.5 {glass.nu} damping coeff_restitution tangential mindlin NULL 0 {MU} "
                 f"rolling sds 1e3 0 {MU_R} twisting marshall")
        lmp.commands_list(["pair_style granular", f"pair_coeff * * {model}",
                           f"fix wall all wall/gran granular {model} zplane 0.0 NULL"])


def timed(lmp, steps):
    """Seconds of ``run steps`` (``pre no post no``: the step loop), the slowest rank's."""
    lmp.command("run 0 post no")  # (a barrier of sorts: every rank has set up)
    t = time.perf_counter()
    lmp.command(f"run {steps} pre no post no")
    return time.perf_counter() - t


def alternate(runs, chunk, repeat):
    """Steps per second of each LAMMPS instance of ``runs`` (name: instance), ``repeat`` timed runs of ``chunk``
    steps each in turn (so that all see the same load): the medians, and each one's rates sorted."""
    seconds = {name: [] for name in runs}
    for _ in range(repeat):
        for name, lmp in runs.items():
            seconds[name].append(timed(lmp, chunk))
    rate = {name: chunk / float(np.median(s)) for name, s in seconds.items()}
    return rate, {name: [round(chunk / x, 1) for x in sorted(s)] for name, s in seconds.items()}


def measure(packing, n, seed, warm, chunk, repeat):
    """Median steps per second of native and ehd, alternating chunks in this process."""
    runs = {}
    for name, wet, film in (("native", False, True), ("ehd", True, True), ("ehd_film_no", True, False)):
        lmp = lammps_plugin.lammps(cmdargs=["-log", "none", "-screen", "none"])
        build(lmp, n, GAPS[packing], seed, wet, film)
        lmp.command(f"run {warm}")
        runs[name] = lmp
    out, spread = alternate(runs, chunk, repeat)
    out["spread"] = spread
    for lmp in runs.values():
        lmp.close()
    return out


def one_count(args):
    """Both packings on the ranks this process runs on; the dict of results."""
    result = {}
    for packing in GAPS:
        m = measure(packing, args.n, args.seed, args.warm, args.chunk, args.repeat)
        result[packing] = {"steps_per_s_native": round(m["native"], 2), "steps_per_s_ehd": round(m["ehd"], 2),
                           "steps_per_s_ehd_film_no": round(m["ehd_film_no"], 2),
                           "ratio": round(m["native"] / m["ehd"], 3),
                           "ratio_film_no": round(m["native"] / m["ehd_film_no"], 3), "spread": m["spread"]}
    return result


def on_ranks(ranks, argv):
    """This script under ``mpiexec -n ranks`` with ``--ranks 0``: its JSON."""
    cmd = [str(Path(sys.executable).parent / "mpiexec"), "-n", str(ranks), sys.executable, __file__,
           "--json", "--ranks", "0", *argv]
    done = subprocess.run(cmd, capture_output=True, text=True)
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("{")]
    if done.returncode != 0 or not lines:
        raise SystemExit(f"bench_lammps: the {ranks}-rank run failed (exit {done.returncode}):\n"
                         f"{(done.stdout + done.stderr)[-2000:]}")
    return json.loads(lines[0])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=10_000)
    p.add_argument("--warm", type=int, default=20)
    p.add_argument("--chunk", type=int, default=50, help="steps of each timed run")
    p.add_argument("--repeat", type=int, default=5, help="timed runs of each contact, alternating")
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--ranks", type=int, default=2, help="also measure on this many ranks (mpiexec); 1: only one "
                   "rank; 0: measure once on the ranks this process runs on")
    p.add_argument("--json", action="store_true")
    argv = sys.argv[1:] if argv is None else argv
    args = p.parse_args(argv)
    passed = [a for a in argv if a not in ("--json",)]
    passed = [a for k, a in enumerate(passed) if a != "--ranks" and (k == 0 or passed[k - 1] != "--ranks")]
    if args.ranks == 0:
        lmp_rank = _world_rank()
        result = one_count(args)
        if lmp_rank == 0:
            print(json.dumps(result))
        return
    one = one_count(args)
    out = {"steps_per_s_native": one["bed"]["steps_per_s_native"], "steps_per_s_ehd": one["bed"]["steps_per_s_ehd"]}
    for packing in GAPS:
        out[f"ratio_{packing}"] = one[packing]["ratio"]
        out[f"ratio_{packing}_film_no"] = one[packing]["ratio_film_no"]
    out.update({"n": args.n, "one_rank": one})
    if args.ranks > 1:
        more = on_ranks(args.ranks, passed)
        for packing in GAPS:
            out[f"ratio_{packing}_{args.ranks}_ranks"] = more[packing]["ratio"]
            out[f"{args.ranks}_ranks_over_one_{packing}"] = round(more[packing]["ratio"] / one[packing]["ratio"], 3)
        out[f"{args.ranks}_ranks"] = more
    print(json.dumps(out) if args.json else "\n".join(f"{k:>28}: {v}" for k, v in out.items()))


def _world_rank():
    lmp = lammps_plugin.lammps(cmdargs=["-log", "none", "-screen", "none"])
    rank = lmp.extract_setting("world_rank")
    lmp.close()
    return rank


if __name__ == "__main__":
    main()
