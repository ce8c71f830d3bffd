"""The built-in UR5 through the Python API against Pinocchio 4.1.0's values (no peer needed)."""

import numpy as np

TOL = 1e-9


def test_dynamics_match_reference(ur5, reference):
    for s in reference["states"]:
        q, qd, tau = (np.array(s[k]) for k in ("q", "qd", "tau"))
        np.testing.assert_allclose(ur5.mass_matrix(q), s["M"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.coriolis(q, qd), s["C"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.coriolis(q, qd) @ qd, s["C_qd"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.gravity(q), s["G"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.nle(q, qd), s["nle"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.aba(q, qd, tau), s["qdd_aba"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.mass_matrix_inverse(q), s["Minv"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.rnea(q, qd, np.array(s["qdd_aba"])), tau, rtol=0, atol=1e-8)
        pose = ur5.fk(q, "tool0")
        np.testing.assert_allclose(pose[:3, :3], s["tool0_oMf_R"], rtol=0, atol=TOL)
        np.testing.assert_allclose(pose[:3, 3], s["tool0_oMf_p"], rtol=0, atol=TOL)
        np.testing.assert_allclose(ur5.jacobian(q, "tool0"), s["J_tool0_LWA"], rtol=0, atol=TOL)
