"""The cost of liquid bridges: the pendular bed of benchmarks/in.bridge_bed with ``bridge yes`` against ``bridge no``.

    python benchmarks/bench_bridges.py            # 1,000 beads, 2,900 bridges; the ratio and the goal (<= 1.3)
    python benchmarks/bench_bridges.py --json --repeat 9 --chunk 300

The bed (1,000 beads of R 0.5 mm on a simple cubic lattice with 5e-8 m gaps, each with 1.25e-13 m^3 of liquid,
``pair_style ehd/wet`` with the film law of 1e-3 Pa s and a cut-off of 2e-6 m, friction 0.3, gravity; periodic in
x and y) in three LAMMPS instances of this one process (the lammps module, the plugin loaded): ``bridge no``;
``bridge yes`` with water's surface tension 0.072 N/m; and ``bridge yes`` with 1e-9 N/m (the bridges, their
liquid moves, the forward communication of ``d_liquid`` and the longer neighbour cut-offs, but no pull: the
motion of the bed without bridges). After ``--warm`` steps each, the three run ``--chunk`` steps in turn,
``--repeat`` times, so that they see the same load of a shared machine; steps per second are the median over the
chunks, ``ratio`` = steps/s of ``bridge no`` over those of ``bridge yes`` (the issue's goal: at most 1.3).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bench_lammps import alternate

from ehdcollide.dem import lammps_plugin

DECK = Path(__file__).resolve().parent / "in.bridge_bed"
GOAL = 1.3
RUNS = {"no": ("no", 0.072), "yes": ("yes", 0.072), "yes_no_pull": ("yes", 1e-9)}


def build(bridge, gamma):
    """The bed in a LAMMPS instance of this process, set up (``run 0``)."""
    lmp = lammps_plugin.lammps(cmdargs=["-log", "none", "-screen", "none", "-var", "bridge", bridge,
                                        "-var", "gamma", repr(gamma), "-var", "steps", "0"])
    lmp.file(str(DECK))
    return lmp


def measure(warm, chunk, repeat):
    runs = {name: build(*args) for name, args in RUNS.items()}
    try:
        for lmp in runs.values():
            lmp.command(f"run {warm}")
        rate, spread = alternate(runs, chunk, repeat)
        bridges = {name: lmp.extract_compute("br", 0, 1)[0] for name, lmp in runs.items()}
    finally:
        for lmp in runs.values():
            lmp.close()
    return {
        "steps_per_s": {name: round(r, 1) for name, r in rate.items()},
        "spread": spread,
        "bridges_at_end": bridges,
        "ratio": round(rate["no"] / rate["yes"], 3),
        "ratio_no_pull": round(rate["no"] / rate["yes_no_pull"], 3),
        "goal": GOAL,
        "warm": warm, "chunk": chunk, "repeat": repeat,
    }


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--warm", type=int, default=100, help="steps of each bed before the clock")
    p.add_argument("--chunk", type=int, default=200, help="steps of each timed run")
    p.add_argument("--repeat", type=int, default=7, help="timed runs of each bed, alternating")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    if min(args.warm, args.chunk, args.repeat) < 1:
        print("bench_bridges: --warm, --chunk and --repeat must be >= 1", file=sys.stderr)
        return 2
    out = measure(args.warm, args.chunk, args.repeat)
    if args.json:
        print(json.dumps(out))
    else:
        for name, r in out["steps_per_s"].items():
            print(f"bridge {name:>11}: {r:8.1f} steps/s (chunks: {out['spread'][name]}), "
                  f"{out['bridges_at_end'][name]:g} bridges")
        print(f"ratio bridge no / bridge yes: {out['ratio']} (goal <= {GOAL}); "
              f"without the pull: {out['ratio_no_pull']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
