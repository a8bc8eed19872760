"""The one damped-Newton shooting (flapgym.sim.shooting.shoot) on maps with known fixed points."""

import numpy as np

from flapgym.sim.shooting import shoot

# F(z) = A z + b: fixed point z* = (I - A)^-1 b; G = F(z) - z, dG/dz = A - I
A = np.array([[0.6, 0.2], [-0.1, 0.3]])
B = np.array([1.0, -0.5])
Z_STAR = np.linalg.solve(np.eye(2) - A, B)


def linear(z):
    return A @ z + B - z, A - np.eye(2), {"z": z.copy()}


def test_exact_jacobian_solves_a_linear_map_in_one_step():
    r = shoot(linear, np.zeros(2), tol=1e-12, max_iter=5)
    assert r.status == 0 and r.converged and r.iterations == 1 and r.reason == "converged"
    np.testing.assert_allclose(r.z, Z_STAR, rtol=1e-14)
    assert len(r.history) == 2 and r.history[0] == np.linalg.norm(B) and r.history[1] < 1e-12
    assert r.point.data["z"].tolist() == r.z.tolist()


def test_broyden_with_differences_converges_without_the_maps_jacobian():
    def fd_only(z):
        return A @ z + B - z, None, None

    r = shoot(fd_only, np.zeros(2), tol=1e-11, max_iter=10, broyden=True, fd_step=1e-7)
    assert r.status == 0
    np.testing.assert_allclose(r.z, Z_STAR, rtol=1e-9)
    # the returned Broyden matrix is the map's Jacobian A - I (exact for a linear map up to differencing)
    np.testing.assert_allclose(r.jacobian, A - np.eye(2), atol=1e-6)


def test_max_step_limits_each_newton_step():
    r = shoot(linear, np.zeros(2), tol=1e-12, max_iter=50, max_step=0.1, decrease=1e-4)
    assert r.status == 0 and r.iterations >= int(np.linalg.norm(Z_STAR) / 0.1)
    np.testing.assert_allclose(r.z, Z_STAR, rtol=1e-12)


def test_singular_jacobian_and_iteration_limit_are_reported_not_raised():
    def singular(z):
        return z - 1.0, np.zeros((2, 2)), None

    r = shoot(singular, np.zeros(2), tol=1e-12, max_iter=5)
    assert r.status == -2 and r.reason == "singular" and r.iterations == 0
    r = shoot(linear, np.zeros(2), tol=1e-12, max_iter=0, messages={"max_iter": "stopped at |G| = {r:.3g}"})
    assert r.status == -2 and r.message == f"stopped at |G| = {np.linalg.norm(B):.3g}"


def test_map_failure_and_size_limit():
    def fails(z):
        return None, None, "run", "boom"

    r = shoot(fails, np.zeros(2), tol=1e-12, max_iter=5)
    assert r.status == -1 and r.message.endswith("boom") and r.point.data == "run"
    r = shoot(linear, np.zeros(2), tol=1e-12, max_iter=5, limit=0.5, limit_fails=True)
    assert r.status == -2 and r.reason == "limit" and r.z.tolist() == [0.0, 0.0]


def test_fallback_is_taken_when_no_halved_step_helps():
    # the Jacobian has the wrong sign: every Newton trial grows |G|; the fallback iterates the map
    def wrong_sign(z):
        return A @ z + B - z, np.eye(2) - A, None

    used = []

    def fly(p):
        used.append(p.z.copy())
        return A @ p.z + B

    r = shoot(wrong_sign, np.zeros(2), tol=1e-10, max_iter=200, max_halvings=3, fallback=fly)
    assert r.status == 0 and len(used) == r.iterations
    np.testing.assert_allclose(r.z, Z_STAR, rtol=1e-9)


def test_accept_returns_the_best_iterate():
    # a map with noise of 1e-7 cannot reach tol 1e-12: the best iterate is accepted below accept
    rng = np.random.default_rng(0)

    def noisy(z):
        return A @ z + B - z + 1e-7 * rng.standard_normal(2), A - np.eye(2), None

    r = shoot(noisy, np.zeros(2), tol=1e-12, max_iter=4, accept=1e-5)
    assert r.status == 1 and r.success and not r.converged and r.residual == min(r.history)
    r = shoot(noisy, np.zeros(2), tol=1e-12, max_iter=4, accept=1e-12)
    assert r.status == -2 and r.residual == min(r.history)
