"""The batch kernel against lat.solve, its broadcasting and its input checks."""

import math

import numpy as np
import pytest

from ehdcollide.dem.batch import collide_many, jacobian
from ehdcollide.models import lat
from ehdcollide.core.result import REBOUND_THRESHOLD

# corners and the middle of St in [0.5, 100], eps in [1e-5, 0.1], and the paper's case
CASES = [(0.5, 1e-1), (100.0, 1e-5), (100.0, 1e-1), (5.0, 1e-2), (2.0, 1e-3), (20.0, 3e-4)]


@pytest.fixture(scope="module")
def reference():
    return {c: lat.solve(*c) for c in CASES}


def test_restitution_matches_lat_solve(reference):
    St, eps = np.array(CASES).T
    r = collide_many(St, eps, max_deformation=True)
    for i, c in enumerate(CASES):
        ref = reference[c]
        assert abs(r.restitution[i] - ref.restitution) < 1e-6, c
        assert r.rebound[i] == ref.rebound
        # lat.solve's maximum is over its steps; it is below the true one
        assert r.max_deformation[i] == pytest.approx(ref.max_deformation, rel=1e-4)
        assert r.status[i] == 0


def test_stick_case_gives_the_creep_speed():
    # St = 0.5, eps = 1e-5 sticks: the deformation relaxes with a separating
    # speed ~1e-8 (lat.solve reports max(that, rigid.REST_SPEED)).
    c = lat.solve(0.5, 1e-5)
    creep = -c.v[c.alpha > 0].min()
    r = collide_many(0.5, 1e-5)
    assert not r.rebound
    assert abs(r.restitution - creep) < 1e-9


def test_broadcasting_and_shapes():
    St = np.array([[1.0], [10.0], [50.0]])
    eps = np.array([1e-4, 1e-3, 1e-2, 5e-2])
    r = collide_many(St, eps, ck=0.25, max_deformation=True)
    assert r.restitution.shape == r.rebound.shape == r.max_deformation.shape == (3, 4)
    assert r.rebound.dtype == bool
    np.testing.assert_array_equal(r.rebound, r.restitution > REBOUND_THRESHOLD)
    for i in range(3):
        for j in range(4):
            one = collide_many(St[i, 0], eps[j])
            assert one.restitution.shape == ()
            assert one.max_deformation is None
            assert one.restitution == r.restitution[i, j]  # lanes do not interact
    ck = collide_many(10.0, 1e-2, ck=[0.1, 0.25, 0.5]).restitution
    assert ck.shape == (3,)
    assert ck[0] < ck[1] < ck[2]  # smaller ck damps more (paper, fig. 5)
    assert collide_many([], []).restitution.shape == (0,)


@pytest.mark.parametrize("name", ["St", "eps", "ck"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_input_errors_name_the_parameter(name, bad):
    args = {"St": [1.0, 2.0], "eps": 1e-3, "ck": 0.25}
    args[name] = [1.0, bad] if name != "ck" else bad
    with pytest.raises(ValueError, match=name):
        collide_many(args["St"], args["eps"], args["ck"])


def test_ck_above_half_is_refused():
    with pytest.raises(ValueError, match="ck"):
        collide_many(1.0, 1e-3, ck=0.6)


def test_jacobian_is_the_derivative_of_rates():
    rng = np.random.default_rng(3)
    for _ in range(20):
        A, V, y = rng.uniform(0.01, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-20.0, 0.0)
        k, ck, St = 10 ** rng.uniform(0, 4), rng.uniform(0.1, 0.5), 10 ** rng.uniform(-0.3, 2)
        J = jacobian(A, V, y, k, ck, St)
        full = np.array(lat._jac(0.0, [A, V, y, 0.0], k, ck, St))[:3, :3]
        np.testing.assert_allclose(
            [J[0], J[1], J[2], J[3], J[4], J[5], J[6]],
            [full[0, 0], full[0, 1], full[0, 2], full[1, 0], full[2, 0], full[2, 1], full[2, 2]],
            rtol=1e-12, atol=1e-12 * np.abs(full).max())
        # and against central differences of lat.rates itself
        x = np.array([A, V, y])
        fd = np.empty((3, 3))
        for m in range(3):
            d = 1e-6 * max(1.0, abs(x[m]))
            xp, xm = x.copy(), x.copy()
            xp[m] += d
            xm[m] -= d
            fd[:, m] = (np.array(lat.rates(*xp, k, ck, St)[:3]) - np.array(lat.rates(*xm, k, ck, St)[:3])) / (2 * d)
        np.testing.assert_allclose(fd, full, rtol=1e-5, atol=1e-6 * np.abs(full).max())
