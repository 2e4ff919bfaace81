"""flemc.simulate against `flemc simulate` on the demo config: the same logs, bit for bit."""

import threading
import time

import numpy as np
import pytest

import flemc
from conftest import read_csv_columns

LOG_COLUMNS = ("t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,m1,m2,m3,m4,rpm1,rpm2,rpm3,"
               "rpm4,px_ref,py_ref,pz_ref,yaw_ref,dist_x,dist_y,dist_z,dist_psi").split(",")


def read_metrics_yaml(path):
    """metrics.yaml of `flemc simulate`: {scenario: {controller: {key: text}}}."""
    out, scenario, controller = {}, None, None
    for line in path.read_text().splitlines():
        if not line.strip() or line.startswith("#") or line == "scenarios:":
            continue
        indent = len(line) - len(line.lstrip())
        key, _, value = line.strip().partition(":")
        key = key.strip('"')
        if indent == 2:
            scenario = out.setdefault(key, {})
        elif indent == 4:
            controller = scenario.setdefault(key, {})
        else:
            controller[key] = value.strip()
    return out


@pytest.fixture(scope="module")
def demo_config(demo_config_path):
    return flemc.load_config(demo_config_path)


@pytest.fixture(scope="module")
def python_logs(demo_config):
    return flemc.simulate(demo_config)


@pytest.fixture(scope="module")
def cli_dir(tmp_path_factory, demo_config_path, run_cli):
    out = tmp_path_factory.mktemp("cli-sim")
    run_cli("simulate", demo_config_path, "-o", out)
    return out


# The demo config's simulation.controllers, in order.
DEMO_CONTROLLERS = ["fl_emc", "se3", "indi"]


def test_logs_equal_the_cli_logs_bit_for_bit(python_logs, cli_dir):
    assert list(python_logs) == ["windy_mismatch", "gusty_heavy"]
    for scenario, controllers in python_logs.items():
        assert list(controllers) == DEMO_CONTROLLERS
        for controller, log in controllers.items():
            cli = read_csv_columns(cli_dir / scenario / controller / "log.csv")
            assert list(cli) == LOG_COLUMNS
            for name in LOG_COLUMNS:
                np.testing.assert_array_equal(log[name], cli[name], err_msg=name)


def test_metrics_equal_metrics_yaml(python_logs, cli_dir):
    expected = read_metrics_yaml(cli_dir / "metrics.yaml")
    for scenario, controllers in python_logs.items():
        for controller, log in controllers.items():
            metrics, cli = log["metrics"], expected[scenario][controller]
            for key in ("rms_position_error_m", "max_position_error_m", "rms_yaw_error_rad",
                        "max_tilt_rad", "saturation_fraction", "rms_torque_Nm", "simulated_s"):
                assert metrics[key] == float(cli[key]), key
            assert metrics["diverged"] == (cli["diverged"] == "true")
    # The demo's headline: FL-EMC well below SE(3).
    windy = python_logs["windy_mismatch"]
    assert (windy["fl_emc"]["metrics"]["rms_position_error_m"]
            < 0.5 * windy["se3"]["metrics"]["rms_position_error_m"])


def test_columns_are_views_of_the_simulators_rows(python_logs):
    log = python_logs["windy_mismatch"]["fl_emc"]
    # Strided views of one row-major (rows, 33) block, kept alive by one owner.
    assert log["t"].base is log["dist_psi"].base
    assert np.may_share_memory(log["t"], log["dist_psi"])
    assert log["px"].strides == (33 * 8,)
    assert not log["px"].flags.writeable


def test_gains_as_text_or_file_and_trajectory_object(tmp_path, demo_config, python_logs):
    gains_text = "fl_emc: {}\nse3: {}\n"  # the defaults, as the demo config uses
    by_text = flemc.simulate(demo_config, gains=gains_text)
    (tmp_path / "gains.yaml").write_text(gains_text)
    by_file = flemc.simulate(demo_config, gains=tmp_path / "gains.yaml")
    by_trajectory = flemc.simulate(demo_config, trajectory=flemc.plan(demo_config))
    reference = python_logs["gusty_heavy"]["se3"]["px"]
    for logs in (by_text, by_file, by_trajectory):
        np.testing.assert_array_equal(logs["gusty_heavy"]["se3"]["px"], reference)


def test_other_gains_change_the_flight(demo_config, python_logs):
    softer = flemc.simulate(demo_config, gains="se3:\n  kx: 9.0\n")
    assert not np.array_equal(softer["windy_mismatch"]["se3"]["px"],
                              python_logs["windy_mismatch"]["se3"]["px"])
    one_line = flemc.simulate(demo_config, gains="se3: {kx: 9.0}")
    np.testing.assert_array_equal(one_line["windy_mismatch"]["se3"]["px"],
                                  softer["windy_mismatch"]["se3"]["px"])


def test_progress_is_called_after_each_flight(demo_config):
    calls = []
    flemc.simulate(demo_config, progress=lambda *args: calls.append(args))
    flights = [(s, c) for s in ["windy_mismatch", "gusty_heavy"] for c in DEMO_CONTROLLERS]
    total = len(flights)
    assert calls == [(s, c, k + 1, total) for k, (s, c) in enumerate(flights)]


def test_an_exception_in_progress_stops_the_run(demo_config):
    def fail(*_):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        flemc.simulate(demo_config, progress=fail)


def test_the_gil_is_released_while_flying(demo_config):
    # The main thread counts loop turns while another thread flies; the progress callback marks
    # the end of the first flight and of the last. Between those marks the C++ loop flies three
    # flights: held, the GIL would stop this loop for all of that time (a C++ call never hands
    # it over), so no turn would fall between the marks.
    marks, turns = [], []
    done = threading.Event()

    def fly():
        flemc.simulate(demo_config, progress=lambda *_: marks.append(time.perf_counter()))
        done.set()

    thread = threading.Thread(target=fly)
    thread.start()
    while not done.is_set():
        turns.append(time.perf_counter())
    thread.join()
    assert len(marks) == 2 * len(DEMO_CONTROLLERS)
    during = sum(1 for t in turns if marks[0] < t < marks[-1])
    assert during > 100


def test_errors(demo_config):
    with pytest.raises(flemc.ConfigError) as caught:
        flemc.simulate(demo_config, gains="se3:\n  kx: -3\n")
    assert caught.value.key == "se3.kx"
    assert caught.value.line == 2
    with pytest.raises(ValueError, match="no reference"):
        flemc.simulate(flemc.load_config_string("vehicle: hummingbird\n"))
    with pytest.raises(flemc.ConfigError, match="missing-gains.yaml"):
        flemc.simulate(demo_config, gains="missing-gains.yaml")
    with pytest.raises(ValueError, match="trajectory"):
        flemc.simulate(demo_config, trajectory="trajectory.csv")
