"""Whether two builds of the LAMMPS plugin give bit-identical trajectories: positions, velocities, angular velocities.

    python benchmarks/plugin_identity.py --reference /tmp/ref_build            # this tree's plugin against it
    python benchmarks/plugin_identity.py --reference A --candidate B --ranks 1 2 --steps 300

Each case runs in its own process (``mpiexec -n RANKS`` of the mpich wheel for more than one rank), once with
each plugin folder (a folder holding ``ehdplugin.so``; default candidate: the package's plugin folder), and
writes the tag, x, v and omega of every atom in tag order; the two runs must agree to the bit. Cases: the
2,000-bead ``bed`` of benchmarks/bench_lammps.py (every neighbour in the film) with a skin of 2 um
(re-neighbouring every few steps), run in two halves (a second setup: the forces of the last step replayed);
``commands``: that bed with what reads or changes the records within and between runs (compute pair/local
every 10 steps, restart files, delete_atoms, run 0, create_atoms); the example decks
examples/lammps/in.settling_bed (``pitch 2.05``: neighbours start within the film), in.shear (wet) and
in.two_spheres; ``--steps`` each. Prints one JSON line (per case and rank count: identical or the largest
difference) and exits 1 when any differs.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DECKS = HERE.parent / "examples" / "lammps"
CASES = ("bed", "commands", "settling_bed", "shear", "two_spheres")


def child(case, plugin_dir, steps, out):
    """One run of ``case`` with the plugin of ``plugin_dir`` on the ranks this process runs on; rank 0 saves
    (x, v, omega) in tag order to ``out`` (.npy)."""
    os.environ.pop("LAMMPS_PLUGIN_PATH", None)
    from ehdcollide.dem import lammps_plugin

    lammps_plugin.PLUGIN_DIR = Path(plugin_dir).resolve()
    with tempfile.TemporaryDirectory() as work:
        os.chdir(work)  # the decks write their outputs here
        if case in ("bed", "commands"):
            sys.path.insert(0, str(HERE))
            import bench_lammps

            lmp = lammps_plugin.lammps(cmdargs=["-log", "none", "-screen", "none"])
            bench_lammps.build(lmp, 2000, bench_lammps.GAPS["bed"], 3, wet=True)
            lmp.command("neighbor 2e-6 bin")  # a thin skin: re-neighbourings (and migrations) within the run
            if case == "commands":  # what reads or changes the records between and within runs
                lmp.commands_list(["compute pl all pair/local p1 p2 p3 p4",
                                   "compute fsum all reduce sum c_pl[1] inputs local",
                                   "thermo_style custom step c_fsum", "thermo 10", f"restart {steps // 4} r.*.bin"])
            lmp.command(f"run {steps // 2}")
            if case == "commands":
                lmp.commands_list(["region gone block 0 3e-3 0 3e-3 INF INF units box",
                                   "delete_atoms region gone compress no", "run 0 post no",
                                   "create_atoms 1 single 1.5e-3 1.5e-3 5e-3 units box",
                                   "set atom 2001 diameter 1e-3", "set atom 2001 density 2500"])
            lmp.command(f"run {steps - steps // 2}")
        else:
            deck = {"settling_bed": ["-var", "pitch", "2.05", "-var", "stir", "0.01"],
                    "shear": ["-var", "wet", "1"], "two_spheres": []}[case]
            lmp = lammps_plugin.lammps(cmdargs=["-log", "none", "-screen", "none", "-var", "steps", str(steps),
                                                *deck])
            lmp.file(str(DECKS / f"in.{case}"))
        n = lmp.get_natoms()
        ids = np.ctypeslib.as_array(lmp.gather_atoms_concat("id", 0, 1)).reshape(n).copy()
        state = [np.ctypeslib.as_array(lmp.gather_atoms_concat(name, 1, 3)).reshape(n, 3).copy()
                 for name in ("x", "v", "omega")]
        if lmp.extract_setting("world_rank") == 0:
            order = np.argsort(ids)
            np.save(out, np.concatenate([ids[order, None].astype(float), *(s[order] for s in state)], axis=1))
        lmp.close()


def run_case(case, plugin_dir, ranks, steps, out):
    cmd = [sys.executable, __file__, "--child", case, "--plugin-dir", str(plugin_dir), "--steps", str(steps),
           "--out", str(out)]
    if ranks > 1:
        cmd = [str(Path(sys.executable).parent / "mpiexec"), "-n", str(ranks), *cmd]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0 or not out.is_file():
        raise SystemExit(f"plugin_identity: {case} on {ranks} rank(s) with {plugin_dir} failed "
                         f"(exit {done.returncode}):\n{(done.stdout + done.stderr)[-2000:]}")
    return np.load(out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reference", type=Path, help="folder with the reference ehdplugin.so")
    p.add_argument("--candidate", type=Path, help="folder with the plugin to check (default: the package's)")
    p.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--cases", nargs="+", choices=CASES, default=list(CASES))
    p.add_argument("--child", choices=CASES, help=argparse.SUPPRESS)
    p.add_argument("--plugin-dir", help=argparse.SUPPRESS)
    p.add_argument("--out", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.child:
        child(args.child, args.plugin_dir, args.steps, args.out)
        return 0
    if args.reference is None:
        p.error("--reference is required")
    if args.candidate is None:
        from ehdcollide.dem import lammps_plugin

        args.candidate = lammps_plugin.PLUGIN_DIR
    result, same = {}, True
    with tempfile.TemporaryDirectory() as tmp:
        for case in args.cases:
            for ranks in args.ranks:
                ref = run_case(case, args.reference, ranks, args.steps, Path(tmp) / f"{case}_{ranks}_ref.npy")
                new = run_case(case, args.candidate, ranks, args.steps, Path(tmp) / f"{case}_{ranks}_new.npy")
                equal = ref.shape == new.shape and ref.tobytes() == new.tobytes()
                same &= equal
                result[f"{case}_{ranks}"] = "identical" if equal else float(np.max(np.abs(ref - new)))
    print(json.dumps({"identical": same, "steps": args.steps, **result}))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
