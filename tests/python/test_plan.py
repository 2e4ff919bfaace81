"""flemc.plan and flemc.Trajectory on the demo config, against its own polynomials, finite
differences, and the files of `flemc plan`."""

import numpy as np
import pytest

import flemc
from conftest import read_csv_columns


@pytest.fixture(scope="module")
def demo_config(demo_config_path):
    return flemc.load_config(demo_config_path)


@pytest.fixture(scope="module")
def trajectory(demo_config):
    return flemc.plan(demo_config)


def test_shape_and_summary(trajectory):
    assert trajectory.segments == 7  # 8 waypoints
    assert trajectory.durations.shape == (7,)
    assert trajectory.duration == pytest.approx(trajectory.durations.sum(), rel=1e-12)
    assert trajectory.coefficients.shape == (7, 3, 8)  # degree 7
    summary = trajectory.summary
    assert summary["feasible"]
    assert summary["time_allocation"] == "ipopt"
    np.testing.assert_array_equal(summary["durations_s"], trajectory.durations)
    for row in summary["feasibility"].values():
        assert row["satisfied"]
        assert row["margin"] >= -1e-6


def test_sample_passes_the_waypoints(demo_config_path, trajectory):
    waypoints = np.array([[0.0, 0.0, 1.0], [2.0, 1.0, 1.5], [4.0, 0.0, 1.2], [4.0, 3.0, 2.0],
                          [2.0, 2.0, 1.0], [0.0, 3.0, 1.5], [-1.0, 1.5, 1.2], [0.0, 0.0, 1.0]])
    starts = np.concatenate([[0.0], np.cumsum(trajectory.durations)])
    s = trajectory.sample(starts)
    np.testing.assert_allclose(np.stack([s["x"], s["y"], s["z"]], axis=1), waypoints, atol=1e-9)
    np.testing.assert_allclose(s["vx"][[0, -1]], 0.0, atol=1e-9)  # at rest at both ends


def test_sample_outside_the_duration_gives_the_end_states(trajectory):
    s = trajectory.sample(np.array([-1.0, 0.0, trajectory.duration, trajectory.duration + 1.0]))
    np.testing.assert_array_equal(s["t"], [-1.0, 0.0, trajectory.duration, trajectory.duration + 1])
    for name in ("x", "vy", "az", "yaw", "thrust"):
        assert s[name][0] == s[name][1] and s[name][2] == s[name][3], name


def test_sample_matches_the_coefficients(trajectory):
    c = trajectory.coefficients
    segment, tau = 3, 0.4 * trajectory.durations[3]
    t = trajectory.durations[:3].sum() + tau
    expected = c[segment] @ (tau ** np.arange(c.shape[2]))
    s = trajectory.sample(t)
    assert s["x"].shape == ()
    np.testing.assert_allclose([s["x"], s["y"], s["z"]], expected, rtol=1e-12)


def test_derivative_columns_are_consistent_with_finite_differences(trajectory):
    t = np.linspace(0.5, trajectory.duration - 0.5, 50)
    h = 1e-5  # central differences: error ~h^2 * |d^3 x| (~1e-10) + 1e-16 / h (~1e-11)
    plus, minus, s = trajectory.sample(t + h), trajectory.sample(t - h), trajectory.sample(t)
    for value, derivative in [("x", "vx"), ("vy", "ay"), ("az", "jz"), ("jx", "sx"),
                              ("yaw", "yaw_rate"), ("zeta", "chi")]:
        numeric = (plus[value] - minus[value]) / (2 * h)
        np.testing.assert_allclose(s[derivative], numeric, rtol=1e-5, atol=1e-5)
    # thrust = m zeta
    np.testing.assert_allclose(s["thrust"], 0.68 * s["zeta"], rtol=1e-12)


def test_sample_columns_are_views_of_one_block(trajectory):
    s = trajectory.sample(np.linspace(0.0, trajectory.duration, 11))
    # Rows of one (34, n) block: the views share its buffer as their base, not a copy each.
    assert s["x"].base is s["tau_z"].base
    assert s["x"].base.shape == (34, 11)
    assert list(s)[:4] == ["t", "x", "y", "z"]


def test_write_gives_the_files_of_flemc_plan(tmp_path, demo_config_path, trajectory, run_cli):
    paths = trajectory.write(tmp_path / "py")
    assert sorted(p.name for p in paths) == ["crazyswarm.csv", "summary.yaml", "trajectory.csv",
                                             "trajectory.yaml"]
    run_cli("plan", demo_config_path, "-o", tmp_path / "cli")
    for name in ("trajectory.csv", "trajectory.yaml", "crazyswarm.csv"):
        assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text()
    # The CSV holds 15 significant digits of sample()'s values. A value that crosses zero is
    # a sum of terms of the column's size: its round-off is relative to that size, not to it.
    csv = read_csv_columns(tmp_path / "py" / "trajectory.csv")
    s = trajectory.sample(csv["t"])
    for name, column in csv.items():
        np.testing.assert_allclose(s[name], column, rtol=1e-13,
                                   atol=1e-13 * (1.0 + np.max(np.abs(column))), err_msg=name)


def test_plan_errors():
    with pytest.raises(ValueError, match="waypoint"):
        flemc.plan(flemc.load_config_string("vehicle: hummingbird\nplan: {waypoints: [[0, 0, 1]]}\n"))
    with pytest.raises(ValueError, match="t:"):
        flemc.plan(flemc.load_config_string(
            "vehicle: hummingbird\nplan: {waypoints: [[0, 0, 1], [1, 0, 1]]}\n")).sample(
                np.zeros((2, 2)))
