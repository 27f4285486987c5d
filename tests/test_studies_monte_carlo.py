"""A Monte Carlo of computed torque under mass error against the steady state of (7.65).

With M^ = s M and g^ = s g (every mass scaled by s), at rest (7.65) reads
0 = s tau' + (s - 1) M^-1 g with tau' = -k'_p e: the steady error solves
e = (s - 1) / (s k'_p) M(q)^-1 g(q) at q = q_d + e, computed here from the hand-derived
two-link terms (7.53) by fixed-point iteration, for each run's own sample s.
"""

import numpy as np
import pytest

from drake_manip.studies import Study
from plants import two_link_hand_terms

OMEGA = 10.0


def predicted_error(s, q_d=np.zeros(2)):
    kp = OMEGA**2
    e = np.zeros(2)
    for _ in range(200):
        M, _, g = two_link_hand_terms(q_d + e, np.zeros(2), 2.0, 1.0)
        e = (s - 1.0) / (s * kp) * np.linalg.solve(M, g)
    return e


def test_each_run_steady_state_error_is_its_own_sample_prediction():
    study = Study("computed_torque", {"mass_scale": "uniform(0.8,1.2)", "omega": OMEGA,
                                     "initial_error": 0.0}, samples=4, seed=7, duration=1.5)
    table = study.run()
    scales = table["mass_scale"].to_numpy()
    assert len(set(scales)) == 4 and scales.min() >= 0.8 and scales.max() < 1.2
    for _, row in table.iterrows():
        e = predicted_error(row["mass_scale"])
        assert abs(e).max() > 1e-3  # a visible error for every sample away from s = 1
        measured = [row["steady_state_error_q1"], row["steady_state_error_q2"]]
        np.testing.assert_allclose(measured, e, rtol=1e-4, atol=1e-9)
        assert row["steady_state_error"] == pytest.approx(np.linalg.norm(e), rel=1e-4)
