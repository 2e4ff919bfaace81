"""flemc.tune against `flemc tune` on the demo config with a small budget."""

import numpy as np
import pytest

import flemc
from conftest import read_csv_columns

EVALUATIONS = 8  # per controller: the initial design, 5 global (CRS2) and 2 local evaluations


@pytest.fixture(scope="module")
def small_config_path(tmp_path_factory, demo_config_path):
    text = demo_config_path.read_text()
    assert "max_evaluations: 150" in text
    path = tmp_path_factory.mktemp("tune") / "demo-small.yaml"
    path.write_text(text.replace("max_evaluations: 150", f"max_evaluations: {EVALUATIONS}"))
    return path


@pytest.fixture(scope="module")
def tuned(small_config_path):
    return flemc.tune(flemc.load_config(small_config_path))


@pytest.fixture(scope="module")
def cli_dir(tmp_path_factory, small_config_path, run_cli):
    out = tmp_path_factory.mktemp("cli-tune")
    run_cli("tune", small_config_path, "-o", out)
    return out


def test_gains_equal_the_cli_gains(cli_dir, tuned):
    assert tuned["gains_yaml"] == (cli_dir / "gains.yaml").read_text()
    for controller in ("fl_emc", "se3"):
        history = (cli_dir / f"history_{controller}.csv").read_text().splitlines()
        header = history[0].split(",")
        costs = [float(line.split(",")[header.index("cost")]) for line in history[1:]]
        np.testing.assert_array_equal(tuned["controllers"][controller]["history"]["cost"], costs)


# The small config's tune.controllers, in order.
TUNED_CONTROLLERS = ["fl_emc", "se3", "indi"]


def test_summary(tuned):
    assert list(tuned["controllers"]) == TUNED_CONTROLLERS
    for result in tuned["controllers"].values():
        assert result["evaluations"] == EVALUATIONS
        assert result["tuned_cost"] <= result["initial_cost"]
        history = result["history"]
        assert len(history["cost"]) == EVALUATIONS
        assert history["best_cost"][-1] == result["tuned_cost"]
        assert history["stage"][0] == "initial"
        assert result["validation_tuned_cost"] is not None
        for name, value in result["tuned_parameters"].items():
            assert history[name][np.argmin(history["cost"])] == value
    assert "fl_emc" in tuned["summary_yaml"] and "validation" in tuned["summary_yaml"]


def test_tuned_gains_fly_in_simulate_as_in_the_cli(tmp_path, small_config_path, cli_dir, tuned,
                                                   run_cli):
    config = flemc.load_config(small_config_path)
    default = flemc.simulate(config)
    retuned = flemc.simulate(config, gains=tuned["gains_yaml"])
    run_cli("simulate", small_config_path, "--gains", cli_dir / "gains.yaml", "-o", tmp_path)
    changed = 0
    for controller, result in tuned["controllers"].items():
        log = retuned["windy_mismatch"][controller]
        cli = read_csv_columns(tmp_path / "windy_mismatch" / controller / "log.csv")
        np.testing.assert_array_equal(log["px"], cli["px"])
        # A controller the search improved flies differently from its initial gains.
        if result["tuned_cost"] < result["initial_cost"]:
            changed += 1
            assert not np.array_equal(log["px"], default["windy_mismatch"][controller]["px"])
    assert changed > 0


def test_progress_and_its_exceptions(small_config_path):
    config = flemc.load_config(small_config_path)
    calls = []
    flemc.tune(config, max_evaluations=3, threads=1, progress=lambda *a: calls.append(a))
    assert [(c[0], c[1], c[2]) for c in calls] == [
        (controller, k, 3) for controller in TUNED_CONTROLLERS for k in (1, 2, 3)]
    assert all(c[3] > 0 and c[4] >= 0 for c in calls)

    def fail(*_):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        flemc.tune(config, max_evaluations=3, progress=fail)


def test_errors(small_config_path):
    config = flemc.load_config(small_config_path)
    with pytest.raises(flemc.ConfigError, match="max_evaluations"):
        flemc.tune(config, max_evaluations=1)
    with pytest.raises(ValueError, match="training"):
        flemc.tune(flemc.load_config_string("vehicle: hummingbird\n"))


GATED_CONFIG = """vehicle: hummingbird
simulation:
  hover: {position: [0, 0, 1], duration: 2}
tune:
  controllers: [se3]
  max_evaluations: 4
  training: [{name: base}]
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.9, upper: 1.1}
    wind_speed: {distribution: uniform, lower: 0, upper: 3}
  draws: 3
  gate_draws: 6
"""


def test_a_safety_gate_gives_the_kept_design_as_the_cli_does(tmp_path, run_cli):
    path = tmp_path / "gated.yaml"
    path.write_text(GATED_CONFIG)
    result = flemc.tune(flemc.load_config(path))
    se3 = result["controllers"]["se3"]
    assert 0.0 <= se3["gate_step"] <= 1.0
    if se3["gate_step"] == 1.0:
        assert se3["kept_parameters"] == se3["tuned_parameters"]
    assert "safety_gate" in result["summary_yaml"]
    out = tmp_path / "cli"
    run_cli("tune", path, "-o", out)
    assert result["gains_yaml"] == (out / "gains.yaml").read_text()
    # Without a gate there is no step, and the kept design is the search's best.
    plain = flemc.tune(flemc.load_config_string(GATED_CONFIG.replace("  gate_draws: 6\n", "")))
    assert plain["controllers"]["se3"]["gate_step"] is None
    assert plain["controllers"]["se3"]["kept_parameters"] == plain["controllers"]["se3"]["tuned_parameters"]
