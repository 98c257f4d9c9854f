"""examples/lammps/in.pendular_column (issue 22 part 5): the wet column and its bridge-no twin run, form bridges
(the wet one only) and keep their liquid; run_examples.deposit measures a pile it is given.

Needs the plugin: skipped without it, saying why, unless the environment variable ``CI`` is set (then a failure).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from plugin_guard import require_plugin

require_plugin(load_mpi=False)

RUNNER = Path(__file__).resolve().parents[1] / "examples" / "lammps" / "run_examples.py"
_spec = importlib.util.spec_from_file_location("run_examples", RUNNER)
run_examples = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(run_examples)


def _short(tmp_path, ranks):
    """2,500 steps of settling (the lower beads reach the floor and the wall, bridges form) and 100 of collapse."""
    return run_examples.pendular(tmp_path, ranks, steps=100, settle=2500)


def _check(runs):
    wet, dry = runs["wet"]["rows"], runs["dry"]["rows"]
    assert wet.shape == dry.shape == (1, 10)  # one row (at the gate's removal) of the 10 columns
    assert wet[0, 4] > 10 and wet[0, 5] > 0  # pair bridges and wall bridges formed
    assert dry[0, 4] == 0 and dry[0, 5] == 0 and dry[0, 7] == 0 and dry[0, 8] == 0
    for name, run in runs.items():
        total = run["rows"][0, 6:9].sum()
        assert total == pytest.approx(run["rows"][0, 9], rel=1e-15)
        assert run["liquid_change"] <= 1e-14, name  # from the run's start (the deck) and over the rows
        assert len(run["x"]) == 640  # the moving beads only
    assert wet[0, 7] > 0 and wet[0, 6] < dry[0, 6]  # the wet beads' liquid partly in their bridges


def test_the_short_column_wet_and_dry(tmp_path):
    line, runs = _short(tmp_path, 1)
    _check(runs)
    assert line.startswith("pendular column: wet run-out")
    run_examples.plot_pendular({1e-3: runs}, tmp_path / "pendular.png")
    assert (tmp_path / "pendular.png").stat().st_size > 0


@pytest.mark.slow
def test_the_short_column_on_two_ranks(tmp_path):
    _, runs = _short(tmp_path, 2)
    _check(runs)


def _pile(slope, runout, rng):
    """Beads (R 1 mm) filling the triangle under the line z = slope (runout - x) above the floor's top."""
    x = rng.uniform(0, runout, 20000)
    z = rng.uniform(0, slope * runout, x.size)
    keep = z + 1e-3 <= slope * (runout - x)
    n = keep.sum()
    return np.column_stack([np.arange(n), np.ones(n), np.full(n, 1e-3), x[keep], np.zeros(n),
                            z[keep] + 2.1e-3])  # the floor's top at 2.1 R


@pytest.mark.parametrize("degrees", [20.0, 35.0])
def test_deposit_measures_a_pile_it_is_given(degrees):
    slope = np.tan(np.radians(degrees))
    d = run_examples.deposit(_pile(slope, 0.06, np.random.default_rng(1)), 1e-3)
    assert d["angle"] == pytest.approx(degrees, abs=1.5)
    assert d["runout"] == pytest.approx(0.06, abs=4e-3)  # two bins of 2 R
    assert d["height"] == pytest.approx(slope * 0.06, rel=0.1)
