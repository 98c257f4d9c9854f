"""Speed of ``ehd map``: a 100 x 100 lat map, and the full-ehd map throughput.

Prints (measured, nothing asserted):

* the 100 x 100 lat map (St 0.5..100, eps 1e-5..1e-1, log; batch kernel,
  journal, NetCDF) through :func:`ehdcollide.studies.sweep.run_map` in this process,
  first call (numba cache load, xarray import) and again, and the same as a
  fresh command in a subprocess (``python -m ehdcollide.cli map``,
  Python start and imports included);
* the full-ehd map throughput in points per minute on ``--workers`` processes
  (default: all cores), pool start included, over a grid of St 1..100 x
  eps 1e-5..1e-1 (log), and the mean time of one point.

Usage: python benchmarks/bench_map.py [n_St_ehd n_eps_ehd [workers]]
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from ehdcollide.studies.sweep import SweepSpec, default_workers, parse_grid, run_map


def main(argv):
    n_st = int(argv[1]) if len(argv) > 1 else 6
    n_eps = int(argv[2]) if len(argv) > 2 else 4
    workers = int(argv[3]) if len(argv) > 3 else default_workers()
    print(f"machine: {os.cpu_count()} cores visible, {default_workers()} usable; python {sys.version.split()[0]}")
    with tempfile.TemporaryDirectory() as tmp:
        spec = SweepSpec("lat", parse_grid("0.5:100:100:log"), parse_grid("1e-5:1e-1:100:log"))
        for label in ("first call", "again"):
            out = os.path.join(tmp, f"lat_{label[0]}.nc")
            t0 = time.perf_counter()
            r = run_map(spec, out, progress="none", command="bench_map")
            dt = time.perf_counter() - t0
            print(f"lat 100 x 100 map in process ({label}): {dt:.2f} s "
                  f"({r.n_computed} points, {r.n_failed} failed, file {os.path.getsize(out) / 1e3:.0f} kB)")
        out = os.path.join(tmp, "lat_cli.nc")
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "ehdcollide.cli", "map", "--model", "lat",
                        "--St", "0.5:100:100:log", "--eps", "1e-5:1e-1:100:log", "--out", out, "--quiet"],
                       check=True, stdout=subprocess.DEVNULL)
        print(f"lat 100 x 100 map as a command (subprocess, imports included): {time.perf_counter() - t0:.2f} s")

        spec = SweepSpec("ehd", parse_grid(f"1:100:{n_st}:log"), parse_grid(f"1e-5:1e-1:{n_eps}:log"))
        out = os.path.join(tmp, "ehd.nc")
        t0 = time.perf_counter()
        r = run_map(spec, out, workers=workers, progress="none", command="bench_map")
        dt = time.perf_counter() - t0
        ds = r.dataset
        t_point = ds["solve_time"].values
        ok = int(ds.attrs["n_ok"])
        print(f"ehd {n_st} x {n_eps} map (St 1..100, eps 1e-5..1e-1) on {workers} workers: {dt:.1f} s, "
              f"{r.n_computed / dt * 60:.0f} points/min (pool start included); "
              f"one point {np.nanmean(t_point):.2f} s mean, {np.nanmax(t_point):.2f} s max; "
              f"{ok} of {r.n_points} ok, {r.n_warning} with warnings, {r.n_failed} failed")


if __name__ == "__main__":
    main(sys.argv)
