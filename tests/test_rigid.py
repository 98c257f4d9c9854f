"""The rigid model (eq. 7) against a direct integration of its ODE."""

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from ehdcollide import collide
from ehdcollide.models import rigid


@pytest.mark.parametrize("St", [0.5, 5.0, 30.0])
def test_closed_form_matches_integration(St):
    c = collide(St=St, eps=0.01, model="rigid")
    # V(S) from eq. (7) integrated as an ODE in S, then T(S) = int_S^1 dS'/V by quadrature.
    sol = solve_ivp(lambda s, v: 1.0 / (s * St), (1.0, c.S[-1]), [1.0], method="DOP853",
                    rtol=1e-13, atol=1e-14, dense_output=True)
    np.testing.assert_allclose(sol.sol(c.S)[0], c.v, rtol=1e-9, atol=1e-12)
    for i in (10, 100, 200, 300):
        T, _ = quad(lambda lnS: np.exp(lnS) / (1 + lnS / St), np.log(c.S[i]), 0.0,
                    epsabs=0, epsrel=1e-12, limit=200)
        assert c.t[i] == pytest.approx(T, rel=1e-9)


def test_rigid_sticks_at_exp_minus_St():
    c = collide(St=3.0, eps=0.01, model="rigid")
    assert not c.rebound and not c.escaped and c.restitution == 0.0
    assert c.min_gap == pytest.approx(np.exp(-3.0), rel=1e-5)
    np.testing.assert_allclose(c.force, c.v / c.S)


def test_separating_segment_stops_by_suction():
    # From S1 = 0.1 separating at V1 = -0.2 with St = 5: stops at S1 exp(-St V1) = 0.1 e.
    T, S, V, F = rigid.segment(5.0, 0.1, -0.2, 0.0, 0.0)
    assert S[-1] == pytest.approx(0.1 * np.e, rel=1e-12)
    assert np.all(np.diff(T) >= 0) and np.all(F[:-1] < 0)
