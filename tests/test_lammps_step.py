"""The coupling's compiled passes without LAMMPS (ehdcollide.dem.lammps_step): keys, faces, one step."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ehdcollide.dem import lammps_step
from ehdcollide.dem.lammps import WetLaw
from ehdcollide.dem.law import WetContact
from ehdcollide.dem.pairs import NCOL, PairState
from ehdcollide.dem.particles import Particles


def test_pair_keys_name_the_two_tags_and_which_is_owned():
    tag = np.array([5, 9, 7, 9], np.int32)  # 2 owned (5, 9), then ghosts 7 and an image of 9
    ci = np.array([0, 0, 1, 0, 1])
    cj = np.array([1, 2, 2, -1, -1])
    keys = lammps_step.pair_keys(tag, 2, ci, cj)
    lo, hi, kind = keys >> 33, (keys >> 2) & ((1 << 31) - 1), keys & 3
    assert lo.tolist() == [5, 5, 7, 5, 9]
    assert hi.tolist() == [9, 7, 9, 0, 0]
    assert kind.tolist() == [2, 1, 0, 3, 3]  # both owned; lo owned; hi owned; the wall
    assert len(set(keys.tolist())) == len(keys)


def test_near_faces_marks_owned_atoms_near_an_interior_face_and_ghosts_just_outside():
    lo, hi = np.zeros(3), np.ones(3)
    x = np.array([[0.5, 0.5, 0.5],   # owned, deep inside
                  [0.05, 0.5, 0.5],  # owned, near the x face
                  [0.5, 0.5, 0.02],  # owned, near a z face that is not interior
                  [1.03, 0.5, 0.5],  # owned, already outside (before LAMMPS re-images it)
                  [-0.05, 0.5, 0.5],  # ghost just outside
                  [-0.5, 0.5, 0.5],  # ghost far outside
                  [0.98, 0.5, 0.5]])  # ghost inside (the image of an atom that left across the far face)
    near = lammps_step.near_faces(x, 4, 7, lo, hi, np.array([True, True, False]), 0.1)
    assert near.tolist() == [False, True, False, True, True, False, True]


def _law(n=2):
    return WetContact(Particles(radius=np.full(n, 0.5e-3), E=63e9, nu=0.2, density=2500.0), 0.01, 20e-6,
                      wall=dict(E=63e9, nu=0.2))


def _advance(law, x, v, tag, ci, cj, rows, last, fresh, dt=1e-7, replay=False, store=None):
    m = len(ci)
    out = dict(gap=np.empty(m), vn=np.empty(m), nrm=np.empty((m, 3)), force=np.empty(m),
               status=np.empty(m, np.int64), entered=np.empty(m, np.bool_))
    store = np.zeros((len(tag), lammps_step.slot_columns(4, NCOL))) if store is None else store
    radius = np.full(len(tag), 0.5e-3)
    out["recovered"], out["bad"] = lammps_step.advance(
        x, v, radius, tag, store, 4, len(tag), ci, cj, 0.0, 1.05 * law.cutoff, dt, replay, -1.0,
        *WetLaw(law).kernel_args(), rows, last, fresh, out["gap"], out["vn"], out["nrm"], out["force"],
        out["status"], out["entered"])
    return out


def test_advance_steps_a_pair_as_the_law_does():
    law = _law()
    x = np.array([[0.0, 0.0, 1e-2], [1e-3 + 10e-6, 0.0, 1e-2]])
    v = np.array([[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]])
    tag = np.array([1, 2], np.int32)
    ci, cj = np.array([0]), np.array([1])
    rows, last, fresh = np.zeros((1, NCOL)), np.zeros(1), np.ones(1, np.bool_)
    dt = 1e-7
    out = _advance(law, x, v, tag, ci, cj, rows, last, fresh, dt)
    state = PairState.empty(1, 0.0)
    force, status = law.step([0], [1], out["gap"], out["vn"], dt, state)  # the same pair through WetContact
    assert out["gap"][0] == pytest.approx(10e-6 + 0.1 * dt, rel=1e-12)
    assert out["vn"][0] == pytest.approx(0.2, rel=1e-12)
    assert out["nrm"][0] == pytest.approx([1.0, 0.0, 0.0])
    assert out["force"][0] == force[0] and out["status"][0] == status[0] and out["force"][0] > 0.0
    assert np.array_equal(rows, state.rows()) and out["entered"][0] and not fresh[0]


def test_advance_drops_a_film_state_beyond_reach_and_flags_a_pair_it_cannot_step():
    law = _law()
    x = np.array([[0.0, 0.0, 1e-2], [1e-3 + 10e-6, 0.0, 1e-2]])
    v = np.zeros((2, 3))
    tag = np.array([1, 2], np.int32)
    rows, last, fresh = np.zeros((1, NCOL)), np.zeros(1), np.ones(1, np.bool_)
    _advance(law, x, v, tag, np.array([0]), np.array([1]), rows, last, fresh)
    assert rows[0, 0] != 0  # in the film
    x[1, 0] += 1e-3  # far beyond the reach
    out = _advance(law, x, v, tag, np.array([0]), np.array([1]), rows, last, fresh)
    assert out["status"][0] == lammps_step.DROPPED and rows[0, 0] == 0
    out = _advance(law, x, v, np.array([1, 3], np.int32), np.array([0]), np.array([1]), rows, last, fresh)
    assert out["status"][0] == lammps_step.BEYOND
    x[1, 0] -= 1e-3
    out = _advance(law, x, v, np.array([1, 3], np.int32), np.array([0]), np.array([1]), rows, last, fresh)
    assert out["status"][0] == lammps_step.BAD_PAIR and out["bad"] == 1  # atom id 3: the law has 2 particles


def test_store_back_adds_equal_and_opposite_forces_and_writes_slots_only_near_a_face():
    law = _law(3)
    x = np.array([[0.0, 0.0, 1e-2], [1e-3 + 10e-6, 0.0, 1e-2], [0.0, 0.0, 0.5e-3 + 5e-6]])
    v = np.array([[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0], [0.0, 0.0, -0.05]])
    tag = np.array([1, 2, 3], np.int32)
    ci, cj = np.array([0, 2]), np.array([1, -1])
    rows, last, fresh = np.zeros((2, NCOL)), np.zeros(2), np.ones(2, np.bool_)
    store = np.zeros((3, lammps_step.slot_columns(4, NCOL)))
    out = _advance(law, x, v, tag, ci, cj, rows, last, fresh, store=store)
    f = np.zeros((3, 3))
    near = np.array([False, False, True])
    stepped, full, dropped, flagged = lammps_step.store_back(
        store, 4, tag, 3, ci, cj, rows, last, out["nrm"], out["force"], out["status"], near, f, 7.0, False)
    assert (stepped, full, dropped, flagged) == (2, 0, 0, 0)
    F = out["force"]
    assert f[0] == pytest.approx([-F[0], 0, 0]) and f[1] == pytest.approx([F[0], 0, 0])
    assert f[2] == pytest.approx([0, 0, F[1]]) and F[1] > 0.0  # the wall pushes the bead up
    assert np.array_equal(last, F)
    # only the bead near a face (atom 2, on the wall) has its pair in its slots, stamped 7
    assert store[0, 0] == 0 and store[1, 0] == 0 and store[2, 0] == 1 and store[2, 1] == 7.0
    assert store[2, 2] == lammps_step.WALL_TAG
    # a table that lost the wall pair finds it there under the stamp of the step before
    rows2, last2, fresh2 = np.zeros((1, NCOL)), np.zeros(1), np.ones(1, np.bool_)
    m = 1
    buf = [np.empty(m), np.empty(m), np.empty((m, 3)), np.empty(m), np.empty(m, np.int64), np.empty(m, np.bool_)]
    recovered, bad = lammps_step.advance(x, v, np.full(3, 0.5e-3), tag, store, 4, 3, np.array([2]), np.array([-1]),
                                    0.0, 1.05 * law.cutoff, 1e-7, True, 7.0, *WetLaw(law).kernel_args(),
                                    rows2, last2, fresh2, *buf)
    assert (recovered, bad) == (1, 0) and np.array_equal(rows2[0], rows[1]) and last2[0] == F[1]
    assert buf[3][0] == F[1]  # replay: the last force again
    assert math.isfinite(buf[0][0])


def test_scan_finds_the_largest_speed_and_a_stale_list():
    from ehdcollide.dem.lammps_pairs import scan

    x = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    v = np.array([[0.0, 3.0, 4.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    tag = np.array([4, 5, 6], np.int32)
    assert scan(x, v, tag, 3, tag.copy(), x.copy(), 0.1) == (5.0, False)
    assert scan(x, v, tag, 3, tag[:2].copy(), x[:2].copy(), 0.1)[1]  # a list of other atoms
    assert scan(x, v, tag, 3, tag[::-1].copy(), x.copy(), 0.1)[1]  # reordered
    moved = x.copy()
    moved[2, 1] += 0.06
    assert scan(moved, v, tag, 3, tag.copy(), x, 0.05) == (5.0, True)  # moved by more than half the skin
    v[1, 0] = math.nan
    assert scan(x, v, tag, 3, tag.copy(), x.copy(), 0.1)[0] == -1.0


def test_restamp_keeps_the_last_steps_slots_and_retires_older_ones():
    store = np.zeros((4, 6))
    store[:, 1] = [800.0, 312.0, 800.0, 5.0]
    lammps_step.restamp(store, 3, 800, 0)  # (atom 3 is not owned: left alone)
    assert store[:, 1].tolist() == [0.0, lammps_step.NO_STAMP, 0.0, 5.0]
    assert lammps_step.NO_STAMP != -1.0  # (the stamp the first call looks up)
