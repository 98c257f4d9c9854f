"""Maps of the (St, eps) plane: grid specs, a journal, the dataset, parallel runs.

A map is a grid of collisions ``St[i] x eps[j]`` of one model with fixed
options. :func:`run_map` computes the points that are not yet done, appends
every finished point to a *journal* (one JSON line each, flushed as it
arrives) and assembles the dataset from the journal. The journal is the
single source of truth: an interrupted sweep continues with ``resume=True``
and recomputes none of the finished points.

Execution
---------
* ``lat`` with no option but ``ck`` (the fast path): the compiled batch kernel
  :func:`ehdcollide.batch.collide_many` on chunks of points (numba threads
  locally; one chunk per task on a dask cluster). It gives the restitution,
  rebound and maximum deformation; the minimum film and the escape back to
  ``S0`` are not computed there (``min_film`` NaN, ``escaped`` -1). Ask for
  ``exact=True`` to run :func:`ehdcollide.collide` per point instead.
* Any other model: one :func:`ehdcollide.collide` per point, in a pool of
  spawned worker processes (one BLAS thread each), or on a dask.distributed
  cluster (``scheduler=ADDRESS``; ``"local"`` starts a ``LocalCluster``).
  ``workers=1`` runs in this process.

Every point is computed alone from ``(St, eps)`` and the options, so the
result does not depend on the number of workers or on the order of
completion.

Failures
--------
A point whose solve raises is recorded with ``status = "failed: ..."`` and
the sweep goes on. A worker process that dies (killed, out of memory) breaks
the local pool: the pool is restarted, the points that were in flight are run
again one at a time, and a point that kills its worker when alone is recorded
as failed.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import os
import shlex
import sys
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ehdcollide import __version__
from ehdcollide.io.params import InputError
from ehdcollide.core.result import REBOUND_THRESHOLD

#: Journal format identifier (first line of every journal).
JOURNAL_FORMAT = "ehdcollide-map-journal"
JOURNAL_VERSION = 1
#: Points per task of the lat fast path.
BATCH_CHUNK = 500
#: Outcome codes of the ``outcome`` variable.
OUTCOMES = {-2: "not_computed", -1: "failed", 0: "stick", 1: "rebound", 2: "escape"}
#: Seconds between progress lines when stderr is not a terminal.
PROGRESS_INTERVAL = 30.0

_BATCH_STATUS = {0: "ok", 1: "not relaxed by t_max (batch kernel)", 2: "step limit (batch kernel)"}


# --------------------------------------------------------------------------
# grid specs
# --------------------------------------------------------------------------
def parse_grid(text: str, name: str = "grid") -> np.ndarray:
    """Values of a grid spec.

    ``"a:b:n:log"`` (``n`` log-spaced values from ``a`` to ``b``, ends
    included), ``"a:b:n:lin"`` (linear), ``"a:b:n"`` (log), a list
    ``"1,2,5"`` or a single number. Every value must be finite and > 0.
    Raises :class:`InputError` naming ``name``.
    """
    text = str(text).strip()
    if not text:
        raise InputError(f"{name}: empty grid spec")
    if ":" in text:
        parts = text.split(":")
        if len(parts) not in (3, 4):
            raise InputError(f"{name}: expected 'a:b:n:log' or 'a:b:n:lin', got '{text}'")
        scale = parts[3].strip().lower() if len(parts) == 4 else "log"
        if scale not in ("log", "lin"):
            raise InputError(f"{name}: spacing must be 'log' or 'lin', got '{parts[3]}'")
        a, b = (_value(p, name, text) for p in parts[:2])
        try:
            n = int(parts[2])
        except ValueError:
            raise InputError(f"{name}: the number of points must be an integer, got '{parts[2]}'") from None
        if n < 1:
            raise InputError(f"{name}: the number of points must be >= 1, got {n}")
        if n == 1:
            if a != b:
                raise InputError(f"{name}: one point needs a == b, got '{text}'")
            return np.array([a])
        if not a < b:
            raise InputError(f"{name}: need a < b in 'a:b:n', got '{text}'")
        values = np.geomspace(a, b, n) if scale == "log" else np.linspace(a, b, n)
        values[0], values[-1] = a, b
        return values
    values = np.array([_value(p, name, text) for p in text.split(",")])
    if len(set(values.tolist())) != values.size:
        raise InputError(f"{name}: repeated values in '{text}'")
    return np.sort(values)


def _value(part: str, name: str, text: str) -> float:
    try:
        v = float(part)
    except ValueError:
        raise InputError(f"{name}: not a number: '{part}' in '{text}'") from None
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{name}: values must be finite and > 0, got '{part}'")
    return v


# --------------------------------------------------------------------------
# the sweep's identity
# --------------------------------------------------------------------------
@dataclass
class SweepSpec:
    """What a map computes: model, options and the grid."""

    model: str
    St: np.ndarray
    eps: np.ndarray
    options: dict = field(default_factory=dict)
    exact: bool = False
    St_spec: str = ""
    eps_spec: str = ""

    def __post_init__(self):
        from ehdcollide.api import MODELS

        if self.model not in MODELS:
            raise InputError(f"model: unknown '{self.model}' (known: {', '.join(MODELS)})")
        self.St = np.asarray(self.St, dtype=float).ravel()
        self.eps = np.asarray(self.eps, dtype=float).ravel()
        for name, v in (("St", self.St), ("eps", self.eps)):
            if v.size == 0 or not np.all(np.isfinite(v)) or not np.all(v > 0):
                raise InputError(f"{name}: the grid needs finite values > 0")
            if np.unique(v).size != v.size:
                raise InputError(f"{name}: repeated grid values")
        self.options = dict(self.options)
        _check_options(self.model, self.options)
        self.St_spec = self.St_spec or ",".join(repr(float(x)) for x in self.St)
        self.eps_spec = self.eps_spec or ",".join(repr(float(x)) for x in self.eps)

    @property
    def fast(self) -> bool:
        """Whether the lat batch kernel computes this map."""
        return self.model == "lat" and not self.exact and set(self.options) <= {"ck"}

    @property
    def method(self) -> str:
        return "batch" if self.fast else "collide"

    @property
    def shape(self) -> tuple[int, int]:
        return (self.St.size, self.eps.size)

    def identity(self) -> dict:
        """The JSON-ready description a journal must match to be resumed."""
        return {
            "model": self.model,
            "options": {k: self.options[k] for k in sorted(self.options)},
            "method": self.method,
            "St": [float(x) for x in self.St],
            "eps": [float(x) for x in self.eps],
            "version": __version__,
        }


def _check_options(model: str, options: dict) -> None:
    """The checks of :func:`ehdcollide.collide`, once, before any point runs."""
    from ehdcollide.api import _check_options as check
    from ehdcollide.api import _solver

    opts = dict(options)
    if opts.get("ck") == "auto":
        if model != "lat":
            raise InputError(f"ck: 'auto' is calibrated for the lat model, not '{model}'")
        opts["ck"] = 0.25
    check(model, _solver(model), opts)
    if "ck" in options and options["ck"] != "auto":
        options["ck"] = opts["ck"]
    for k, v in options.items():
        if not isinstance(v, (str, int, float)):
            raise InputError(f"{k}: option values must be numbers or strings, got {v!r}")


# --------------------------------------------------------------------------
# one point, one chunk (run in workers)
# --------------------------------------------------------------------------
_CONTROLLER = None


def _one_blas_thread():
    global _CONTROLLER
    if _CONTROLLER is None:
        from threadpoolctl import ThreadpoolController

        _CONTROLLER = ThreadpoolController()
    return _CONTROLLER.limit(limits=1)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def solve_point(model: str, options: dict, St: float, eps: float) -> dict:
    """One collision as a journal record (without the grid indices).

    Never raises for a failed solve: the record then has ``failed = True`` and
    the reason in ``status``. Warnings (``RuntimeWarning`` of the ehd model)
    are captured into ``warnings``.
    """
    from ehdcollide.api import collide

    t0 = time.perf_counter()
    rec = {"St": float(St), "eps": float(eps)}
    try:
        with warnings.catch_warnings(record=True) as caught, _one_blas_thread():
            warnings.simplefilter("always")
            c = collide(float(St), float(eps), model=model, **options)  # resolves ck="auto" itself
        s = c.summary()
        notes = list(s["warnings"])
        for w in caught:
            msg = str(w.message).splitlines()[0]
            if msg not in notes and not msg.endswith(str(s["status"])):
                notes.append(msg)
        rec.update(
            failed=False,
            restitution=float(s["restitution"]),
            restitution_at_S0=None if s["restitution_at_S0"] is None else float(s["restitution_at_S0"]),
            rebound=bool(s["rebound"]),
            escaped=bool(s["escaped"]),
            max_deformation=float(s["max_deformation"]),
            min_film=float(s["min_gap"]),
            status=str(s["status"]),
            warnings=notes,
        )
        if "ck" in c.options:  # the value used (ck="auto" resolved)
            rec["ck"] = float(c.options["ck"])
    except Exception as exc:  # recorded, the sweep goes on
        rec.update(failed=True, restitution=None, restitution_at_S0=None, rebound=None,
                   escaped=None, max_deformation=None, min_film=None,
                   status=f"failed: {_first_line(exc)}", warnings=[])
    rec["time"] = time.perf_counter() - t0
    return rec


def solve_chunk(St, eps, ck, threads: int | None = None) -> list[dict]:
    """Journal records of the lat batch kernel for the points ``(St, eps, ck)``.

    ``threads``: numba threads for this call (default: as set).
    """
    from ehdcollide.dem.batch import collide_many

    t0 = time.perf_counter()
    St, eps, ck = (np.array(a, dtype=float) for a in (St, eps, ck))
    try:
        if threads is not None:
            import numba

            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        r = collide_many(St, eps, ck, max_deformation=True)
    except Exception as exc:
        return _chunk_failed(("chunk", St, eps), _first_line(exc))
    dt = (time.perf_counter() - t0) / max(1, St.size)
    return [
        dict(St=float(St[n]), eps=float(eps[n]), failed=False,
             restitution=float(r.restitution[n]), restitution_at_S0=None,
             rebound=bool(r.rebound[n]), escaped=None,
             max_deformation=float(r.max_deformation[n]), min_film=None,
             status=_BATCH_STATUS.get(int(r.status[n]), f"batch status {int(r.status[n])}"),
             warnings=[], ck=float(ck[n]), time=dt)
        for n in range(St.size)
    ]


def _run_task(task):
    """Worker entry point: ``("point", model, options, St, eps, solver)`` or ``("chunk", St, eps, ck)``."""
    if task[0] == "chunk":
        return solve_chunk(*task[1:])
    _, model, options, St, eps, solver = task
    if solver is None:
        return [solve_point(model, options, St, eps)]
    try:
        return [solver(model, options, St, eps)]
    except Exception as exc:
        return [dict(St=float(St), eps=float(eps), failed=True, restitution=None,
                     restitution_at_S0=None, rebound=None, escaped=None, max_deformation=None,
                     min_film=None, status=f"failed: {_first_line(exc)}", warnings=[], time=None)]


def _worker_init():
    """Spawned pool workers: one BLAS/OpenMP thread, Ctrl-C left to the parent."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    # numba is imported with the package already: its thread count is set at
    # run time (changing NUMBA_NUM_THREADS now would be refused).
    import numba
    from threadpoolctl import threadpool_limits

    numba.set_num_threads(1)

    global _LIMITS
    _LIMITS = threadpool_limits(limits=1)


_LIMITS = None


# --------------------------------------------------------------------------
# journal
# --------------------------------------------------------------------------
def journal_path(out: str) -> str:
    """The journal beside the output: ``OUT.journal.jsonl``."""
    return os.fspath(out) + ".journal.jsonl"


def read_journal(path: str, *, repair: bool = False):
    """``(header, records)`` of a journal.

    A last line without its newline (the process was killed while writing
    it) is ignored, and with ``repair=True`` cut off the file. Any other bad
    line is an :class:`InputError`.
    """
    with open(path, "rb") as f:
        data = f.read()
    cut = data.rfind(b"\n") + 1  # everything after the last newline is incomplete
    header = None
    records = []
    for n, raw in enumerate(data[:cut].split(b"\n")[:-1]):
        if not raw.strip():
            continue
        try:
            obj = json.loads(raw)
        except ValueError:
            raise InputError(f"journal {path}: line {n + 1} is not JSON (corrupt journal)") from None
        if header is None:
            if not isinstance(obj, dict) or obj.get("journal") != JOURNAL_FORMAT:
                raise InputError(f"journal {path}: not an ehdcollide map journal")
            if obj.get("format") != JOURNAL_VERSION:
                raise InputError(f"journal {path}: format {obj.get('format')} not supported")
            header = obj
        else:
            records.append(obj)
    if header is None:
        raise InputError(f"journal {path}: no header line")
    if repair and cut < len(data):
        with open(path, "r+b") as f:
            f.truncate(cut)
    return header, records


class _Journal:
    """Append-only, flushed, exclusively locked journal file."""

    def __init__(self, path: str, header: dict | None):
        import fcntl

        self.path = path
        self.f = open(path, "a", encoding="utf-8")
        try:
            fcntl.flock(self.f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.f.close()
            raise InputError(f"--out: another process is writing {path}") from None
        self.last_sync = time.monotonic()
        if header is not None:
            self.write([header], sync=True)

    def write(self, objs, sync=False):
        self.f.write("".join(json.dumps(o, allow_nan=False) + "\n" for o in objs))
        self.f.flush()
        now = time.monotonic()
        if sync or now - self.last_sync > 2.0:
            os.fsync(self.f.fileno())
            self.last_sync = now

    def close(self):
        if not self.f.closed:
            self.f.flush()
            os.fsync(self.f.fileno())
            self.f.close()


def _mismatch(a: dict, b: dict) -> str | None:
    for key in ("model", "method", "options", "St", "eps", "version"):
        if a.get(key) != b.get(key):
            if key in ("St", "eps"):
                return f"{key} grid differs"
            return f"{key}: {a.get(key)!r} in the journal, {b.get(key)!r} now"
    return None


# --------------------------------------------------------------------------
# dataset
# --------------------------------------------------------------------------
def assemble(header: dict, records: list, *, command: str | None = None):
    """The labelled dataset of a journal (points not in it are ``not_computed``)."""
    import xarray as xr

    ident = header["sweep"]
    St = np.array(ident["St"], dtype=float)
    eps = np.array(ident["eps"], dtype=float)
    shape = (St.size, eps.size)
    f = {k: np.full(shape, np.nan) for k in
         ("restitution", "restitution_at_S0", "max_deformation", "min_film", "ck", "solve_time")}
    outcome = np.full(shape, -2, dtype=np.int8)
    escaped = np.full(shape, -1, dtype=np.int8)
    status = np.full(shape, "not computed", dtype=object)
    warn = np.full(shape, "", dtype=object)
    for r in records:
        i, j = r["i"], r["j"]
        status[i, j] = r["status"]
        warn[i, j] = "; ".join(r.get("warnings") or [])
        if r.get("time") is not None:
            f["solve_time"][i, j] = r["time"]
        if r["failed"]:
            outcome[i, j] = -1
            continue
        for k in ("restitution", "restitution_at_S0", "max_deformation", "min_film", "ck"):
            if r.get(k) is not None:
                f[k][i, j] = r[k]
        if r["escaped"] is not None:
            escaped[i, j] = int(r["escaped"])
        outcome[i, j] = 2 if r["escaped"] else (1 if r["rebound"] else 0)
    dims = ("St", "eps")
    ds = xr.Dataset(
        {
            "restitution": (dims, f["restitution"], {
                "long_name": "restitution coefficient: largest separating velocity / v0",
                "units": "1", "missing": "NaN where failed or not computed"}),
            "restitution_at_S0": (dims, f["restitution_at_S0"], {
                "long_name": "separating velocity on getting back to S0 / v0",
                "units": "1", "missing": "NaN where the spheres do not get back to S0 or it is not computed"}),
            "outcome": (dims, outcome, {
                "long_name": "outcome of the collision",
                "flag_values": np.array(sorted(OUTCOMES), dtype=np.int8),
                "flag_meanings": " ".join(OUTCOMES[k] for k in sorted(OUTCOMES)),
                "comment": (f"stick: restitution <= {REBOUND_THRESHOLD:g}; rebound: restitution > "
                            f"{REBOUND_THRESHOLD:g} without (or with undetermined) escape to S0; "
                            "escape: back at S0")}),
            "escaped": (dims, escaped, {
                "long_name": "the spheres get back to S0", "flag_values": np.array([-1, 0, 1], dtype=np.int8),
                "flag_meanings": "not_determined no yes"}),
            "max_deformation": (dims, f["max_deformation"], {
                "long_name": "largest centre-line deformation alpha / S0", "units": "1"}),
            "min_film": (dims, f["min_film"], {
                "long_name": "smallest film thickness anywhere, at any time / S0", "units": "1",
                "missing": "NaN where failed, not computed or not given by the lat batch kernel"}),
            "status": (dims, status.astype(str), {
                "long_name": "solver status: 'ok', a model's reason, 'failed: ...' or 'not computed'"}),
            "warnings": (dims, warn.astype(str), {"long_name": "warnings of the solve, '; '-separated"}),
            "solve_time": (dims, f["solve_time"], {"long_name": "wall time of the solve", "units": "s"}),
        },
        coords={
            "St": ("St", St, {"long_name": "Stokes number St = m* v0 / (6 pi eta R*^2), eq. (28)", "units": "1"}),
            "eps": ("eps", eps, {"long_name": "elasticity parameter eps = 4 eta v0 R*^1.5 / (pi E* S0^2.5), eq. (29)",
                                 "units": "1"}),
        },
    )
    if "ck" in ident["options"] or ident["model"] == "lat":
        ds["ck"] = (dims, f["ck"], {"long_name": "LAT outer-deformation coefficient used", "units": "1"})
    n_done = int(np.sum(outcome != -2))
    n_failed = int(np.sum(outcome == -1))
    attrs = {
        "title": f"ehdcollide map, model {ident['model']}",
        "model": ident["model"],
        "method": ("batch kernel ehdcollide.batch.collide_many" if ident["method"] == "batch"
                   else "ehdcollide.collide per point"),
        "options_json": json.dumps(ident["options"], sort_keys=True),
        "St_spec": header.get("St_spec", ""),
        "eps_spec": header.get("eps_spec", ""),
        "rebound_threshold": REBOUND_THRESHOLD,
        "ehdcollide_version": ident["version"],
        "command": command if command is not None else header.get("command", ""),
        "journal_command": header.get("command", ""),
        "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "journal_created": header.get("created", ""),
        "n_points": int(St.size * eps.size),
        "n_done": n_done,
        "n_failed": n_failed,
        "complete": int(n_done == St.size * eps.size),
        "reference": "Lian, Adams & Thornton, J. Fluid Mech. 311 (1996) 141-152",
        "conventions_note": "dimensionless: lengths in S0, velocities in v0",
    }
    for k, v in ident["options"].items():
        attrs[f"option_{k}"] = v
    ds.attrs.update(attrs)
    return ds


def write_dataset(ds, out: str) -> None:
    """Write ``ds`` to ``out`` (``.zarr``: Zarr, else NetCDF-4 via h5netcdf), atomically."""
    out = os.fspath(out)
    if out.rstrip("/").endswith(".zarr"):
        try:
            import zarr  # noqa: F401
        except ImportError:
            raise InputError("--out: writing .zarr needs the zarr package (not installed); use .nc") from None
        import shutil

        tmp = out.rstrip("/") + ".tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        ds.to_zarr(tmp, mode="w")
        shutil.rmtree(out, ignore_errors=True)
        os.replace(tmp, out)
        return
    tmp = out + ".tmp"
    ds.to_netcdf(tmp, engine="h5netcdf")
    os.replace(tmp, out)


def open_map(path: str):
    """Read a map written by :func:`run_map` (loaded into memory)."""
    import xarray as xr

    if os.fspath(path).rstrip("/").endswith(".zarr"):
        return xr.open_zarr(path).load()
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


# --------------------------------------------------------------------------
# progress
# --------------------------------------------------------------------------
class Progress:
    """tqdm bar on a terminal; else a line every :data:`PROGRESS_INTERVAL` s; or nothing."""

    def __init__(self, total: int, initial: int, mode: str = "auto", stream=None, desc="map"):
        self.stream = stream if stream is not None else sys.stderr
        self.total, self.done, self.start_done = total, initial, initial
        self.t0 = self.last = time.monotonic()
        self.desc = desc
        self.bar = None
        if mode == "auto":
            mode = "bar" if getattr(self.stream, "isatty", lambda: False)() else "lines"
        self.mode = mode
        if mode == "bar":
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, file=self.stream, desc=desc, unit="pt",
                            smoothing=0.1, dynamic_ncols=True)

    def update(self, n: int) -> None:
        self.done += n
        if self.bar is not None:
            self.bar.update(n)
        elif self.mode == "lines":
            now = time.monotonic()
            if now - self.last >= PROGRESS_INTERVAL:
                self.last = now
                print(self.line(), file=self.stream, flush=True)

    def line(self) -> str:
        el = time.monotonic() - self.t0
        new = self.done - self.start_done
        rate = new / el if el > 0 else 0.0
        left = self.total - self.done
        eta = f"{_hms(left / rate)} left" if rate > 0 else "time left unknown"
        return f"{self.desc}: {self.done}/{self.total} points, {rate * 60:.4g} points/min, {eta}"

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.mode == "lines" and time.monotonic() - self.t0 >= PROGRESS_INTERVAL:
            print(self.line(), file=self.stream, flush=True)


def _hms(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


# --------------------------------------------------------------------------
# execution
# --------------------------------------------------------------------------
@dataclass
class MapResult:
    """What :func:`run_map` did."""

    dataset: object
    out: str
    journal: str
    n_points: int
    n_skipped: int  #: done before (journal) and not recomputed
    n_computed: int  #: computed by this call
    n_failed: int  #: failed points in the whole map
    interrupted: bool
    wall_s: float


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover
        return max(1, os.cpu_count() or 1)


def _tasks(spec: SweepSpec, todo, solver):
    """``(indices, task)`` pairs for the points ``todo`` (list of (i, j))."""
    if spec.fast:
        ck = spec.options.get("ck", 0.25)
        for lo in range(0, len(todo), BATCH_CHUNK):
            idx = todo[lo:lo + BATCH_CHUNK]
            St = np.array([spec.St[i] for i, _ in idx])
            eps = np.array([spec.eps[j] for _, j in idx])
            if ck == "auto":
                from ehdcollide.studies.calibration import auto_ck

                cks = np.array([auto_ck(s, e) for s, e in zip(St, eps)])
            else:
                cks = np.full(St.size, float(ck))
            yield idx, ("chunk", St, eps, cks)
    else:
        for i, j in todo:
            yield [(i, j)], ("point", spec.model, spec.options, float(spec.St[i]), float(spec.eps[j]), solver)


def run_map(spec: SweepSpec, out: str, *, workers: int | None = None, scheduler: str | None = None,
            resume: bool = False, overwrite: bool = False, retry_failed: bool = False,
            progress: str = "auto", command: str | None = None, solver=None,
            max_points: int | None = None) -> MapResult:
    """Compute the map ``spec`` into ``out`` (NetCDF, or ``.zarr``).

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: the cores available); 1 runs in this
        process. For the lat fast path, numba threads.
    scheduler : str, optional
        A dask.distributed scheduler address, or ``"local"`` for a
        ``LocalCluster`` of ``workers`` single-threaded processes.
    resume : bool
        Continue the sweep of ``out``'s journal (it must be the same sweep);
        without a journal, start one.
    overwrite : bool
        Discard an existing journal and output.
    retry_failed : bool
        With ``resume``, compute failed points again.
    progress : {"auto", "bar", "lines", "none"}
    command : str
        Recorded in the attributes (default: this process's command line).
    solver : callable, optional
        ``solver(model, options, St, eps) -> record`` instead of
        :func:`solve_point` (tests; must be picklable for worker processes).
    max_points : int, optional
        Stop after this many new points (as if interrupted; tests).

    Returns a :class:`MapResult`. Ctrl-C stops the sweep cleanly: finished
    points stay in the journal, the dataset is written with what is done, and
    ``interrupted`` is True.
    """
    t_start = time.monotonic()
    out = os.fspath(out)
    jpath = journal_path(out)
    if command is None:
        command = shlex.join(["ehd"] + sys.argv[1:]) if sys.argv and sys.argv[0].endswith("ehd") \
            else shlex.join(sys.argv)
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise InputError(f"--workers must be a positive integer, got {workers!r}")
    workers = workers or default_workers()
    if out.endswith(".zarr"):
        try:
            import zarr  # noqa: F401
        except ImportError:
            raise InputError("--out: writing .zarr needs the zarr package (not installed); use .nc") from None
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise InputError(f"--out: directory {parent} does not exist")

    ident = spec.identity()
    client = cluster = None
    if scheduler:  # connect before touching the journal
        client, cluster = _connect(scheduler, workers)
    try:
        return _run_map(spec, out, jpath, ident, workers, client, resume, overwrite, retry_failed,
                        progress, command, solver, max_points, t_start)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _run_map(spec, out, jpath, ident, workers, client, resume, overwrite, retry_failed, progress,
             command, solver, max_points, t_start):
    records: list = []
    header = None
    if os.path.exists(jpath) and not overwrite:
        if not resume:
            raise InputError(f"--out: {jpath} exists (an earlier sweep): continue it with --resume "
                             "or start over with --overwrite")
        header, records = read_journal(jpath, repair=True)
        why = _mismatch(header["sweep"], ident)
        if why:
            raise InputError(f"--resume: {jpath} is a different sweep ({why}); use another --out or --overwrite")
    elif os.path.exists(out) and not (overwrite or resume):
        raise InputError(f"--out: {out} exists; use --overwrite to replace it")
    if header is None:
        if os.path.exists(jpath):
            os.remove(jpath)
        header = {"journal": JOURNAL_FORMAT, "format": JOURNAL_VERSION, "sweep": ident,
                  "St_spec": spec.St_spec, "eps_spec": spec.eps_spec, "command": command,
                  "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        journal = _Journal(jpath, header)
    else:
        journal = _Journal(jpath, None)

    done = {}
    for r in records:
        done[(r["i"], r["j"])] = r
    if retry_failed:
        keep = {k: r for k, r in done.items() if not r["failed"]}
        if len(keep) != len(done):
            records = [r for r in records if not r["failed"]]
            done = keep
    n_points = spec.St.size * spec.eps.size
    todo = [(i, j) for i in range(spec.St.size) for j in range(spec.eps.size) if (i, j) not in done]
    n_skipped = n_points - len(todo)
    if max_points is not None:
        todo_run = todo[:max_points]
    else:
        todo_run = todo
    prog = Progress(n_points, n_skipped, progress if progress != "none" else "none", desc=f"map {spec.model}")
    computed = 0
    interrupted = max_points is not None and len(todo_run) < len(todo)

    def on_result(idx, recs):
        nonlocal computed
        objs = []
        for (i, j), r in zip(idx, recs):
            r = dict(r)
            r["i"], r["j"] = int(i), int(j)
            objs.append(r)
        journal.write(objs)
        records.extend(objs)
        computed += len(objs)
        prog.update(len(objs))

    try:
        tasks = list(_tasks(spec, todo_run, solver))
        if client is not None:
            _run_dask(tasks, on_result, client)
        elif spec.fast:
            _run_batch_local(tasks, on_result, workers)
        elif workers == 1 or len(tasks) <= 1:
            for idx, task in tasks:
                on_result(idx, _run_task(task))
        else:
            _run_pool(tasks, on_result, workers)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        prog.close()
        journal.close()
    ds = assemble(header, records, command=command)
    write_dataset(ds, out)
    return MapResult(dataset=ds, out=out, journal=jpath, n_points=n_points, n_skipped=n_skipped,
                     n_computed=computed, n_failed=int(ds.attrs["n_failed"]), interrupted=interrupted,
                     wall_s=time.monotonic() - t_start)


def _run_batch_local(tasks, on_result, workers):
    import numba

    before = numba.get_num_threads()
    numba.set_num_threads(min(workers, numba.config.NUMBA_NUM_THREADS))
    try:
        for idx, task in tasks:
            on_result(idx, _run_task(task))
    finally:
        numba.set_num_threads(before)


def _failed_record(task, reason):
    return [dict(St=float(task[3]), eps=float(task[4]), failed=True, restitution=None,
                 restitution_at_S0=None, rebound=None, escaped=None, max_deformation=None,
                 min_film=None, status=f"failed: {reason}", warnings=[], time=None)]


def _run_pool(tasks, on_result, workers):
    """Spawned process pool; a pool broken by a dying worker is restarted.

    The points in flight when a worker died are run again one at a time; one
    that breaks the pool while alone is recorded as failed.
    """
    import multiprocessing as mp
    from concurrent.futures.process import BrokenProcessPool

    ctx = mp.get_context("spawn")
    queue = list(reversed(tasks))  # pop() from the end keeps the order
    suspects: list = []
    running: dict = {}
    pool = None

    def new_pool():
        return cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_worker_init)

    try:
        pool = new_pool()
        while queue or suspects or running:
            limit = 1 if suspects else 2 * workers
            while len(running) < limit and (suspects or queue):
                alone = limit == 1 and not running
                item = suspects.pop() if suspects else queue.pop()
                running[pool.submit(_run_task, item[1])] = (item, alone)
            finished, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            broken = False
            for fut in finished:
                if isinstance(fut.exception(), BrokenProcessPool):
                    broken = True
            if not broken:
                for fut in finished:
                    item, _ = running.pop(fut)
                    on_result(item[0], fut.result())
                continue
            # a worker died: every future of this pool ends now
            cf.wait(running)
            lost = []
            for fut, (item, alone) in list(running.items()):
                exc = fut.exception()
                if exc is None:
                    on_result(item[0], fut.result())
                else:
                    lost.append((item, alone))
            running.clear()
            pool.shutdown(wait=True, cancel_futures=True)
            for item, alone in lost:
                if alone and len(lost) == 1:
                    on_result(item[0], _failed_record(item[1], "the worker process died solving this point"))
                else:
                    suspects.append(item)
            pool = new_pool()
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)


def _chunk_failed(task, reason):
    return [dict(St=float(s), eps=float(e), failed=True, restitution=None, restitution_at_S0=None,
                 rebound=None, escaped=None, max_deformation=None, min_film=None,
                 status=f"failed: {reason}", warnings=[], time=None)
            for s, e in zip(task[1], task[2])]


def _connect(scheduler: str, workers: int):
    """``(client, cluster)`` for ``scheduler`` (``"local"``: a new LocalCluster)."""
    try:
        import distributed
    except ImportError:
        raise InputError("--scheduler: needs dask.distributed (pip install 'dask[distributed]')") from None
    if scheduler == "local":
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
        return distributed.Client(cluster), cluster
    try:
        return distributed.Client(scheduler, timeout=20), None
    except Exception as exc:
        raise InputError(f"--scheduler: cannot connect to {scheduler}: {_first_line(exc)}") from None


def _run_dask(tasks, on_result, client):
    """The same tasks on a dask.distributed cluster."""
    import distributed

    running: dict = {}
    try:
        slots = max(1, sum(client.nthreads().values()))
        queue = list(reversed(tasks))
        while queue or running:
            while len(running) < 2 * slots and queue:
                item = queue.pop()
                task = item[1]
                if task[0] == "chunk":  # one numba thread per dask thread
                    task = task + (1,)
                running[client.submit(_run_task, task, pure=False)] = item
            try:
                res = distributed.wait(list(running), timeout=5, return_when="FIRST_COMPLETED")
            except Exception as exc:
                if "Timeout" in type(exc).__name__:
                    continue
                raise
            for fut in res.done:
                item = running.pop(fut)
                try:
                    recs = fut.result()
                except Exception as exc:  # KilledWorker, a lost worker
                    recs = (_chunk_failed(item[1], _first_line(exc)) if item[1][0] == "chunk"
                            else _failed_record(item[1], _first_line(exc)))
                on_result(item[0], recs)
    finally:
        for fut in running:
            fut.cancel()


# --------------------------------------------------------------------------
# plot
# --------------------------------------------------------------------------
def plot_map(ds, path: str) -> None:
    """Restitution over the plane (log axes), stick/rebound boundary, eq. (30)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    St, eps = ds["St"].values, ds["eps"].values
    e = ds["restitution"].values
    fig, ax = plt.subplots(figsize=(7, 5.2), constrained_layout=True)
    if St.size > 1 and eps.size > 1:
        m = ax.pcolormesh(eps, St, np.ma.masked_invalid(e), shading="nearest", cmap="viridis",
                          vmin=0.0, vmax=max(1e-3, float(np.nanmax(e)) if np.isfinite(e).any() else 1.0))
        fig.colorbar(m, ax=ax, label="restitution coefficient e (max separating velocity / v0)")
        # the threshold crossing interpolated in log10(e): sharp transitions
        ef = np.log10(np.clip(np.where(np.isfinite(e), e, 0.0), 1e-12, None))
        try:
            ax.contour(eps, St, ef, levels=[math.log10(REBOUND_THRESHOLD)], colors="w", linewidths=1.8)
        except ValueError:
            pass
        esc = ds["escaped"].values
        if (esc == 1).any() and (esc == 0).any():
            ax.contour(eps, St, (esc == 1).astype(float), levels=[0.5], colors="orange",
                       linewidths=1.2, linestyles="--")
    else:
        ax.scatter(np.broadcast_to(eps, e.shape).ravel(), np.broadcast_to(St[:, None], e.shape).ravel(),
                   c=e.ravel(), cmap="viridis")
    bad = ds["outcome"].values == -1
    if bad.any():
        ii, jj = np.nonzero(bad)
        ax.plot(eps[jj], St[ii], "rx", ms=5, label="failed")
    ee = np.geomspace(eps.min(), min(eps.max(), 0.04 / 1.0001), 200)
    stc = 0.518 * np.log(1.0 / (25.0 * ee))
    ok = (stc >= St.min()) & (stc <= St.max())
    if ok.any():
        ax.plot(ee[ok], stc[ok], color="tab:red", ls="--", lw=1.4, label="paper eq. (30): St_c = 0.518 ln(1/(25 eps))")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("elasticity parameter eps (eq. 29)")
    ax.set_ylabel("Stokes number St (eq. 28)")
    opts = ds.attrs.get("options_json", "{}")
    ax.set_title(f"model {ds.attrs.get('model')} {opts if opts != '{}' else ''}".strip())
    handles = list(ax.get_lines())
    from matplotlib.lines import Line2D

    extra = [Line2D([], [], color="w", lw=1.8, label=f"stick / rebound (e = {REBOUND_THRESHOLD:g})")]
    if (ds["escaped"].values == 1).any():
        extra.append(Line2D([], [], color="orange", ls="--", label="escape back to S0"))
    ax.legend(handles=handles + extra, loc="lower left", fontsize=8, facecolor="0.8")
    fig.savefig(path, dpi=120)
    plt.close(fig)
