"""flemc.FlatMap against closed-form cases of the flat map and against Trajectory.sample."""

import math

import numpy as np
import pytest

import flemc

G = 9.81


@pytest.fixture(scope="module")
def vehicle():
    return flemc.load_config_string("vehicle: hummingbird\n").vehicle


def test_hover_needs_the_weight_and_no_tilt(vehicle):
    f = flemc.FlatMap(vehicle).evaluate(np.array([[1.0, 2.0, 3.0]]), psi=0.3)
    assert f["inside"][0]
    assert f["zeta"][0] == pytest.approx(G, rel=1e-15)
    assert f["thrust"][0] == pytest.approx(vehicle.mass_kg * G, rel=1e-15)
    assert f["roll"][0] == pytest.approx(0.0, abs=1e-15)
    assert f["pitch"][0] == pytest.approx(0.0, abs=1e-15)
    assert f["yaw"][0] == pytest.approx(0.3, abs=1e-15)
    for name in ("wx", "wy", "wz", "tau_x", "tau_y", "tau_z"):
        assert f[name][0] == pytest.approx(0.0, abs=1e-12)


def test_constant_acceleration_tilts_by_its_angle(vehicle):
    # a = [g, 0, 0]: thrust direction [1, 0, 1] / sqrt 2, so theta = asin(n_x) = pi/4, phi = 0;
    # a = [0, g, 0]: n = [0, 1, 1] / sqrt 2, phi = atan2(-n_y, n_z) = -pi/4.
    a = np.array([[G, 0.0, 0.0], [0.0, G, 0.0]])
    f = flemc.FlatMap(vehicle).evaluate(np.zeros(3), a_W=a)
    np.testing.assert_allclose(f["pitch"], [math.pi / 4, 0.0], atol=1e-15)
    np.testing.assert_allclose(f["roll"], [0.0, -math.pi / 4], atol=1e-15)
    np.testing.assert_allclose(f["zeta"], [G * math.sqrt(2)] * 2, rtol=1e-15)
    np.testing.assert_allclose(f["cos_tilt"], [1 / math.sqrt(2)] * 2, rtol=1e-14)


def test_free_fall_is_outside_the_domain(vehicle):
    f = flemc.FlatMap(vehicle).evaluate(np.zeros((2, 3)), a_W=np.array([[0.0, 0.0, -G],
                                                                           [0.0, 0.0, 0.0]]))
    np.testing.assert_array_equal(f["inside"], [False, True])
    assert "zeta" in flemc.domain_status_names[f["status"][0]]
    assert flemc.domain_status_names[f["status"][1]] == flemc.domain_status_names[0]
    assert np.isfinite(f["roll"]).all()


def test_matches_the_feed_forward_of_a_planned_trajectory(demo_config_path):
    config = flemc.load_config(demo_config_path)
    trajectory = flemc.plan(config)
    s = trajectory.sample(np.linspace(0.0, trajectory.duration, 200))
    stack = lambda *names: np.stack([s[n] for n in names], axis=1)  # noqa: E731
    f = flemc.FlatMap(config.vehicle).evaluate(
        stack("x", "y", "z"), stack("vx", "vy", "vz"), stack("ax", "ay", "az"),
        stack("jx", "jy", "jz"), stack("sx", "sy", "sz"), s["yaw"], s["yaw_rate"], s["yaw_acc"])
    assert f["inside"].all()
    for name in ("roll", "pitch", "wx", "wy", "wz", "zeta", "chi", "u1_ddot", "ux", "uy", "uz",
                 "thrust", "tau_x", "tau_y", "tau_z"):
        np.testing.assert_array_equal(f[name], s[name])


def test_vectorised_equals_one_by_one(vehicle):
    rng = np.random.default_rng(3)
    a, j, snap = (rng.normal(0.0, 2.0, (20, 3)) for _ in range(3))
    psi = rng.uniform(-3.0, 3.0, 20)
    fm = flemc.FlatMap(vehicle)
    together = fm.evaluate(np.zeros((20, 3)), a_W=a, jerk_W=j, snap_W=snap, psi=psi)
    for i in range(20):
        one = fm.evaluate(np.zeros(3), a_W=a[i], jerk_W=j[i], snap_W=snap[i], psi=psi[i])
        for name in ("roll", "wx", "uz", "tau_y"):
            assert one[name][0] == together[name][i]


def test_bad_shapes_raise_value_error(vehicle):
    fm = flemc.FlatMap(vehicle)
    with pytest.raises(ValueError, match="r_W"):
        fm.evaluate(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="lengths"):
        fm.evaluate(np.zeros((4, 3)), a_W=np.zeros((5, 3)))
