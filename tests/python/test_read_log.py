"""flemc.read_log on the sample ULog and on a canonical CSV written by flemc simulate."""

import numpy as np
import pytest

import flemc
from conftest import read_csv_columns

QUATERNION = ("qw", "qx", "qy", "qz")
QUATERNION_ATOL = 4 * np.finfo(float).eps  # q / |q| of a unit quaternion written in round-trip digits


def test_ulog_gives_the_canonical_signals(root):
    log = flemc.read_log(root / "data" / "logs" / "cubeorange-mc-hop.ulg")
    t = log["t"]
    assert len(t) > 100 and np.all(np.diff(t) > 0)
    for name in ("px", "py", "pz", "vx", "qw", "qz", "wx", "ax", "az"):
        assert log[name].shape == t.shape
    q = np.stack([log["qw"], log["qx"], log["qy"], log["qz"]])
    np.testing.assert_allclose(np.linalg.norm(q, axis=0), 1.0, atol=1e-9)
    # On the ground or hovering the accelerometer reads about +g along z_B (z up).
    assert np.median(log["az"]) == pytest.approx(9.81, rel=0.1)
    assert log["source"].endswith("cubeorange-mc-hop.ulg")
    assert log["motor_command_unit"] in ("normalised 0..1", "PWM [us]")
    assert log["airborne"].dtype == bool and log["airborne"].any()


def test_csv_round_trip(tmp_path, demo_config_path, run_cli):
    run_cli("simulate", demo_config_path, "-o", tmp_path)
    path = tmp_path / "gusty_heavy" / "se3" / "log.csv"
    log, expected = flemc.read_log(path), read_csv_columns(path)
    for name, column in expected.items():
        if name in QUATERNION:
            continue
        np.testing.assert_array_equal(log[name], column, err_msg=name)
    # The reader divides each quaternion by its norm: a few ulp away from the file's digits.
    for name in QUATERNION:
        np.testing.assert_allclose(log[name], expected[name], rtol=0, atol=QUATERNION_ATOL)
    assert log["px"].base is log["pz"].base  # columns of one matrix, viewed


def test_unreadable_logs_raise_log_error(tmp_path):
    missing_column = tmp_path / "short.csv"
    missing_column.write_text("t,px,py\n0,0,0\n1,1,1\n")
    with pytest.raises(flemc.LogError, match="pz"):
        flemc.read_log(missing_column)
    garbage = tmp_path / "garbage.ulg"
    garbage.write_bytes(b"not a ulog at all")
    with pytest.raises(flemc.LogError):
        flemc.read_log(garbage)
    with pytest.raises(ValueError):
        flemc.read_log(tmp_path / "absent.csv")
