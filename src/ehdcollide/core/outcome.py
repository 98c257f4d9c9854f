"""Outcomes: every run ends ``ok``, ``warning`` or ``failed``.

``ok``
    A result with nothing to add.
``warning``
    A result with a caveat the user must see (the sentences in ``warnings``).
``failed``
    No result: the restitution, the rebound flag and every other output are
    ``None`` (``null`` in JSON, NaN in arrays); ``failure`` says why.

Compiled kernels (``collide_many``, the contact law, tables, maps) cannot
carry sentences, so they return a status code per case: a sum of the bit
flags below. ``0`` is a clean result; any ``FAILED_*`` bit means no result.
:func:`describe` turns a code into its sentences.
"""

from __future__ import annotations

import numpy as np

OK, WARNING, FAILED = "ok", "warning", "failed"
STATUSES = (OK, WARNING, FAILED)

# -- per-case codes (bit flags) ---------------------------------------------------
CLEAN = 0
#: The paper's start (``F_e(alpha0) = 1``) stores more than 10 % of ``St/2`` as elastic energy.
WARN_START_ENERGY = 1 << 0
#: The restitution exceeds 1: energy stored by the start, not physics.
WARN_RESTITUTION_ABOVE_ONE = 1 << 1
#: The film closes as the deformation relaxes (``min_gap`` is an upper bound).
WARN_FILM_CLOSES = 1 << 2
#: ``(St, eps)`` outside the range where the model was checked.
WARN_OUTSIDE_CHECKED = 1 << 3
#: The integration was stopped by its time bound before the deformation relaxed.
FAILED_NOT_RELAXED = 1 << 8
#: The integration hit its step limit.
FAILED_STEP_LIMIT = 1 << 9
#: The integration produced a non-finite state.
FAILED_NONFINITE = 1 << 10
#: The solver failed to converge (Newton, step size).
FAILED_SOLVER = 1 << 11
#: Mask of the failure bits.
FAILED_MASK = 0xFF00

CODES = {
    WARN_START_ENERGY: "the paper's start stores more than 10% of the impact kinetic energy as "
                       "elastic energy: the outcome reflects that start",
    WARN_RESTITUTION_ABOVE_ONE: "restitution above 1: the elastic energy of the paper's start, "
                                "not a physical rebound",
    WARN_FILM_CLOSES: "the film closes as the deformation relaxes: min_gap is an upper bound",
    WARN_OUTSIDE_CHECKED: "(St, eps) outside the range where the model was checked",
    FAILED_NOT_RELAXED: "failed: the deformation had not relaxed by the time bound",
    FAILED_STEP_LIMIT: "failed: step limit reached",
    FAILED_NONFINITE: "failed: the integration produced a non-finite state",
    FAILED_SOLVER: "failed: the solver did not converge",
}


def is_failed(code):
    """Whether a code (or an array of codes) carries a failure bit."""
    return (np.asarray(code) & FAILED_MASK) != 0


def word(code) -> str:
    """``"ok"``, ``"warning"`` or ``"failed"`` for one per-case code."""
    code = int(code)
    if code & FAILED_MASK:
        return FAILED
    return WARNING if code else OK


def describe(code) -> list[str]:
    """The sentences of one per-case code, failures first."""
    code = int(code)
    bits = sorted(CODES, key=lambda b: -b)
    return [CODES[b] for b in bits if code & b]


def words(codes) -> np.ndarray:
    """:func:`word` over an array of codes (an array of strings)."""
    codes = np.asarray(codes)
    out = np.where(codes != 0, WARNING, OK).astype(object)
    out[is_failed(codes)] = FAILED
    return out
