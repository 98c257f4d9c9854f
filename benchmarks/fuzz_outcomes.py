"""Fuzz the outcome rules: no input gives an exception, a traceback, a NaN, an
unflagged e > 1 or a failed run reported as a result.

Inputs, random with a fixed seed, valid and invalid:

* ``collide_many``: N_BATCH cases over St in [0.05, 1e4], eps in [1e-10, 10];
* ``collide``: dimensionless cases for rigid, lat, wells and profile (St, eps
  and options drawn from valid and invalid values: negative, zero, NaN, inf,
  strings, out-of-range ck and rtol, unknown options), ehd on a small sample;
* the ``ehd collide`` command in this process: physical inputs with and
  without units (forgotten units, negative values, unknown materials,
  nonsense moduli and gaps), and bad flags.

Counted as defects:

* exception: anything but ``InputError`` raised by ``collide``; an exit code
  of the command outside {0, 1, 2};
* traceback: "Traceback" or "internal error" on the command's stderr;
* NaN: a non-finite number in a summary that is not failed, or in a
  ``collide_many`` restitution that is not flagged failed;
* e > 1 unflagged: restitution > 1 with status ``ok`` (or a batch code
  without ``WARN_RESTITUTION_ABOVE_ONE``);
* failed as result: status ``failed`` with a restitution or rebound flag, a
  batch case flagged failed with a finite restitution, or a command exit code
  0 with status ``failed`` (or 1 without).

Usage: python benchmarks/fuzz_outcomes.py [N_BATCH] [N_COLLIDE] [N_CLI]
(defaults 10000, 600, 3000; about five minutes on 2 cores). Prints the counts
as JSON and exits 1 if any defect is found.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import sys
import time
from collections import Counter

import numpy as np

from ehdcollide import collide, collide_many
from ehdcollide.cli import main
from ehdcollide.core import outcome
from ehdcollide.core.errors import InputError
from ehdcollide.io.params import FLUIDS, MATERIALS

RNG = np.random.default_rng(20261214)
DEFECTS = ("exception", "traceback", "nan", "e_above_one_unflagged", "failed_as_result")


def log_uniform(lo, hi):
    return float(math.exp(RNG.uniform(math.log(lo), math.log(hi))))


def maybe_bad(value, p=0.15):
    """``value``, or with probability ``p`` one of the values a careless caller passes."""
    if RNG.random() < p:
        return [-value, 0.0, float("nan"), float("inf"), "five", None][RNG.integers(6)]
    return value


def check_summary(s: dict, counts: Counter, where: str, examples: list) -> None:
    def defect(kind):
        counts[kind] += 1
        if len(examples) < 20:
            examples.append((kind, where))

    if s["status"] not in outcome.STATUSES:
        defect("exception")
    if s["status"] == outcome.FAILED:
        if s["restitution"] is not None or s["rebound"] is not None:
            defect("failed_as_result")
        return
    numbers = [v for v in s.values() if isinstance(v, float)]
    if not all(math.isfinite(v) for v in numbers):
        defect("nan")
    if s["restitution"] is None or s["rebound"] is None:
        defect("failed_as_result")
    elif s["restitution"] > 1.0 and s["status"] == outcome.OK:
        defect("e_above_one_unflagged")


def fuzz_batch(n, counts, examples):
    St = np.exp(RNG.uniform(math.log(0.05), math.log(1e4), n))
    eps = np.exp(RNG.uniform(math.log(1e-10), math.log(10.0), n))
    r = collide_many(St, eps)
    failed = outcome.is_failed(r.status)
    finite = np.isfinite(r.restitution)
    bad_nan = ~finite & ~failed
    bad_failed = failed & (finite | r.rebound)
    above = finite & (r.restitution > 1.0)
    unflagged = above & ((r.status & outcome.WARN_RESTITUTION_ABOVE_ONE) == 0)
    counts["nan"] += int(bad_nan.sum())
    counts["failed_as_result"] += int(bad_failed.sum())
    counts["e_above_one_unflagged"] += int(unflagged.sum())
    for mask, kind in ((bad_nan, "nan"), (bad_failed, "failed_as_result"), (unflagged, "e_above_one_unflagged")):
        for i in np.flatnonzero(mask)[:3]:
            examples.append((kind, f"collide_many St={St[i]:.4g} eps={eps[i]:.4g}"))
    return {"cases": n, "failed": int(failed.sum()), "e_above_one_flagged": int(above.sum()),
            "warnings": int(((r.status != 0) & ~failed).sum())}


def fuzz_collide(n, counts, examples):
    models = ["rigid"] * 10 + ["lat"] * 6 + ["wells", "profile"]
    tally = Counter()
    for i in range(n):
        model = models[RNG.integers(len(models))] if i < n - 8 else "ehd"
        St = maybe_bad(log_uniform(0.05, 1e4) if model != "ehd" else log_uniform(0.5, 100))
        eps = maybe_bad(log_uniform(1e-10, 10.0) if model != "ehd" else log_uniform(1e-5, 0.1))
        options = {}
        if model in ("lat", "profile") and RNG.random() < 0.5:
            options["ck"] = maybe_bad(RNG.uniform(0.0, 0.6), p=0.3)
        if RNG.random() < 0.05:
            options["bogus"] = 1
        if model == "profile":
            options["shape"] = ["hertz", "taylor", "lat-exact", "lat-paper", "round"][RNG.integers(5)]
        if model == "ehd" and RNG.random() < 0.5:
            options["max_steps"] = int(RNG.integers(5, 50))  # forces failures
        where = f"collide({St!r}, {eps!r}, model={model!r}, {options})"
        try:
            c = collide(St, eps, model=model, **options)
        except InputError:
            tally["refused"] += 1
            continue
        except Exception as exc:  # noqa: BLE001 - the defect this script counts
            counts["exception"] += 1
            examples.append(("exception", f"{where}: {type(exc).__name__}: {exc}"))
            continue
        tally[c.status] += 1
        check_summary(c.summary(), counts, where, examples)
    return dict(tally)


def _quantity(lo, hi, unit, p_bare=0.1):
    x = log_uniform(lo, hi)
    if RNG.random() < p_bare:  # a forgotten unit: the number of the unit, read as SI
        return f"{x:.3g}"
    if RNG.random() < 0.05:
        return f"-{x:.3g}{unit}"
    return f"{x:.3g}{unit}"


def random_command():
    if RNG.random() < 0.1:  # bad flags and values
        return [["collide", "--St"], ["collide", "--St", "5"], ["collide", "--St", "x", "--eps", "1"],
                ["collide", "--model", "nope", "--St", "1", "--eps", "1"], ["nope"],
                ["collide", "--St", "5", "--eps", "0.01", "--set", "rtol"],
                ["collide", "--St", "5", "--eps", "0.01", "--plot", "x.jpg2"]][RNG.integers(7)]
    args = ["collide", "--json", "--model", ["lat", "rigid"][RNG.integers(2)]]
    args += ["--material", list(MATERIALS)[RNG.integers(len(MATERIALS))] if RNG.random() > 0.03 else "cheese"]
    args += ["--fluid", list(FLUIDS)[RNG.integers(len(FLUIDS))]]
    args += ["--radius", _quantity(0.1, 10, "mm"), "--velocity", _quantity(0.01, 5, "m/s"),
             "--gap", _quantity(1, 1000, "um")]
    if RNG.random() < 0.1:
        args += ["--E", _quantity(1, 500, "GPa", p_bare=0.5)]
    if RNG.random() < 0.5:
        args.append("--wall")
    return args


def fuzz_cli(n, counts, examples):
    tally = Counter()
    for _ in range(n):
        args = random_command()
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(args)
            except SystemExit as exc:  # --help/--version only
                code = exc.code
        where = "ehd " + " ".join(args)
        tally[f"exit {code}"] += 1
        if code not in (0, 1, 2):
            counts["exception"] += 1
            examples.append(("exception", f"{where}: exit {code}"))
        if "Traceback" in err.getvalue() or "internal error" in err.getvalue():
            counts["traceback"] += 1
            examples.append(("traceback", f"{where}: {err.getvalue().strip()[:200]}"))
        if code in (0, 1) and "--json" in args:
            try:
                s = json.loads(out.getvalue())
            except json.JSONDecodeError:
                counts["exception"] += 1
                examples.append(("exception", f"{where}: exit {code} without a JSON object"))
                continue
            check_summary(s, counts, where, examples)
            if (code == 1) != (s["status"] == outcome.FAILED):
                counts["failed_as_result"] += 1
                examples.append(("failed_as_result", f"{where}: exit {code}, status {s['status']}"))
    return dict(tally)


def run(n_batch=10_000, n_collide=600, n_cli=3000) -> dict:
    counts, examples = Counter({k: 0 for k in DEFECTS}), []
    t0 = time.perf_counter()
    report = {"batch": fuzz_batch(n_batch, counts, examples)}
    report["collide"] = fuzz_collide(n_collide, counts, examples)
    report["cli"] = fuzz_cli(n_cli, counts, examples)
    report["inputs"] = n_batch + n_collide + n_cli
    report["defects"] = dict(counts)
    report["examples"] = examples[:20]
    report["seconds"] = round(time.perf_counter() - t0, 1)
    return report


if __name__ == "__main__":
    sizes = [int(a) for a in sys.argv[1:4]]
    r = run(*sizes)
    print(json.dumps(r, indent=1))
    sys.exit(1 if any(r["defects"].values()) else 0)
