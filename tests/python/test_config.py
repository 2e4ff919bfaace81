"""flemc.load_config / load_config_string / default_config and the strict reader's errors."""

import numpy as np
import pytest

import flemc


def test_demo_config_loads_with_its_vehicle(demo_config_path):
    config = flemc.load_config(demo_config_path)
    assert config.file == demo_config_path
    assert config.base_dir == demo_config_path.parent
    vehicle = config.vehicle
    # data/vehicles/hummingbird.yaml: 0.68 kg, diagonal inertia 0.007, 0.007, 0.012 kg m^2.
    assert vehicle.name == "hummingbird"
    assert vehicle.mass_kg == 0.68
    np.testing.assert_array_equal(vehicle.inertia_kgm2, np.diag([0.007, 0.007, 0.012]))
    assert vehicle.zeta_min_m_s2 < 9.81 < vehicle.zeta_max_m_s2


def test_string_config_equals_file_config(demo_config_path):
    text = demo_config_path.read_text()
    from_file = flemc.load_config(demo_config_path)
    from_string = flemc.load_config_string(text, base_dir=demo_config_path.parent)
    assert from_string.file is None
    assert from_string.to_yaml() == from_file.to_yaml()


def test_to_yaml_loads_back_to_the_same_config(demo_config_path):
    config = flemc.load_config(demo_config_path)
    again = flemc.load_config_string(config.to_yaml())
    assert again.to_yaml() == config.to_yaml()


def test_default_config_is_a_loadable_config_with_every_section():
    text = flemc.default_config()
    for section in ("vehicle:", "plan:", "controller:", "simulation:", "tune:", "identify:"):
        assert section in text
    flemc.load_config_string(text)


def test_unknown_key_raises_config_error_with_file_line_and_key(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("vehicle: hummingbird\nplan:\n  sample_rate_hz: 100\n  wayponts: []\n")
    with pytest.raises(flemc.ConfigError) as caught:
        flemc.load_config(path)
    error = caught.value
    assert isinstance(error, ValueError)
    assert error.file == str(path)
    assert error.line == 4
    assert error.column == 3
    assert error.key == "plan.wayponts"
    assert "waypoints" in str(error)  # the closest key is suggested
    assert str(path) + ":4:3" in str(error)


def test_bad_value_in_a_string_names_the_pseudo_file_and_key():
    with pytest.raises(flemc.ConfigError) as caught:
        flemc.load_config_string("vehicle: {preset: hummingbird, mass: -1}\n", name="inline.yaml")
    error = caught.value
    assert error.file == "inline.yaml"
    assert error.line == 1
    assert error.key == "vehicle.mass"
    assert error.reason


def test_wrong_type_raises_config_error():
    with pytest.raises(flemc.ConfigError) as caught:
        flemc.load_config_string("vehicle: hummingbird\nplan: {sample_rate_hz: fast}\n")
    assert caught.value.key == "plan.sample_rate_hz"
    assert caught.value.line == 2


def test_missing_file_raises_config_error(tmp_path):
    with pytest.raises(flemc.ConfigError) as caught:
        flemc.load_config(tmp_path / "missing.yaml")
    assert "missing.yaml" in str(caught.value)
