"""The journal of a map: one JSON line per finished point, appended, flushed, locked.

``OUT.journal.jsonl``: a header line (:func:`new_header`: the sweep's identity,
the grid specs, the command, the date), then one record per finished point
(:mod:`ehdcollide.studies.points`). The journal is the single source of truth
of a map: the dataset is assembled from it, and an interrupted sweep resumes
from it. A last line without its newline (a process killed while writing it)
is ignored and, with ``repair=True``, cut off the file.
"""

from __future__ import annotations

import json
import os
import time

from ehdcollide.core.errors import InputError

#: Journal format identifier (first line of every journal).
JOURNAL_FORMAT = "ehdcollide-map-journal"
#: 2: records carry the outcome word (``status``), ``failure`` and ``code``.
JOURNAL_VERSION = 2
#: At most this many seconds between ``fsync`` calls.
SYNC_INTERVAL = 2.0


def journal_path(out: str) -> str:
    """The journal beside the output: ``OUT.journal.jsonl``."""
    return os.fspath(out) + ".journal.jsonl"


def new_header(identity: dict, *, St_spec: str, eps_spec: str, command: str) -> dict:
    """The first line of a new journal."""
    return {"journal": JOURNAL_FORMAT, "format": JOURNAL_VERSION, "sweep": identity,
            "St_spec": St_spec, "eps_spec": eps_spec, "command": command,
            "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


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
                raise InputError(f"journal {path}: format {obj.get('format')} not supported "
                                 f"(this version writes {JOURNAL_VERSION}); start over with --overwrite")
            header = obj
        else:
            records.append(obj)
    if header is None:
        raise InputError(f"journal {path}: no header line")
    if repair and cut < len(data):
        with open(path, "r+b") as f:
            f.truncate(cut)
    return header, records


class Journal:
    """Append-only, flushed, exclusively locked journal file.

    ``header`` is written first for a new journal; ``None`` appends to an
    existing one. Another process holding the lock is an :class:`InputError`.
    """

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

    def write(self, objs, sync: bool = False) -> None:
        """Append ``objs`` (one line each, one ``write``) and flush."""
        self.f.write("".join(json.dumps(o, allow_nan=False) + "\n" for o in objs))
        self.f.flush()
        now = time.monotonic()
        if sync or now - self.last_sync > SYNC_INTERVAL:
            os.fsync(self.f.fileno())
            self.last_sync = now

    def close(self) -> None:
        if not self.f.closed:
            self.f.flush()
            os.fsync(self.f.fileno())
            self.f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
