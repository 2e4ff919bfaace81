"""flemc.identify against `flemc identify` on the demo's simulated flight."""

import pytest

import flemc


@pytest.fixture(scope="module")
def flight_log(tmp_path_factory, demo_config_path, run_cli):
    out = tmp_path_factory.mktemp("sim")
    run_cli("simulate", demo_config_path, "-o", out)
    return out / "windy_mismatch" / "fl_emc" / "log.csv"


@pytest.fixture(scope="module")
def identified(demo_config_path, flight_log):
    return flemc.identify(flemc.load_config(demo_config_path), log=flight_log)


def test_vehicle_equals_the_cli_vehicle(tmp_path, demo_config_path, flight_log, identified,
                                        run_cli):
    run_cli("identify", demo_config_path, "--log", flight_log, "-o", tmp_path)
    assert identified["vehicle_yaml"] == (tmp_path / "vehicle.yaml").read_text()


def test_summary(identified, flight_log):
    assert identified["source"] == str(flight_log)
    assert identified["fit_samples"] > 0 and identified["validation_samples"] > 0
    thrust = identified["parameters"]["thrust_c2_mps2"]  # specific force per Omega^2
    assert thrust["identifiable"] and 0 < thrust["std_dev"] < 0.01 * abs(thrust["value"])
    for axis in ("x", "y", "z"):
        fit = identified["validation"]["specific_force"][axis]
        assert fit["r2"] > identified["validation"]["specific_force_baseline"][axis]["r2"]
    assert identified["vehicle"].mass_kg == 0.68
    residuals = identified["residuals"]
    assert len(residuals) > 1
    lengths = {len(column) for column in residuals.values()}
    assert len(lengths) == 1
    # The identified vehicle is a valid vehicle: section.
    flemc.load_config_string("vehicle:\n" + "".join(
        "  " + line + "\n" for line in identified["vehicle_yaml"].splitlines()))


def test_progress_reports_every_stage(demo_config_path, flight_log):
    calls = []
    flemc.identify(flemc.load_config(demo_config_path), log=flight_log,
                   progress=lambda *args: calls.append(args))
    assert calls == [("read log", 1, 6), ("motor lag", 2, 6), ("translational fit", 3, 6),
                     ("validation", 4, 6), ("rotational fit", 5, 6), ("disturbance", 6, 6)]

    def fail(stage, *_):
        if stage == "validation":
            raise KeyError("stop the fit")

    with pytest.raises(KeyError, match="stop the fit"):
        flemc.identify(flemc.load_config(demo_config_path), log=flight_log, progress=fail)


def test_errors(demo_config_path, tmp_path):
    config = flemc.load_config(demo_config_path)
    with pytest.raises(ValueError, match="no flight log"):
        flemc.identify(config)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,px\n0,1\n1,2\n")
    with pytest.raises(flemc.LogError, match="py"):
        flemc.identify(config, log=bad)


def test_several_logs_are_refused_with_the_way_out(tmp_path, flight_log):
    config_file = tmp_path / "two.yaml"
    config_file.write_text(f"vehicle: hummingbird\nidentify:\n  logs: ['{flight_log}', '{flight_log}']\n")
    config = flemc.load_config(config_file)
    with pytest.raises(ValueError, match="identify.logs"):
        flemc.identify(config)
    # One of them given as log= replaces the list, as `flemc identify --log` does.
    assert flemc.identify(config, log=flight_log)["source"] == str(flight_log)
