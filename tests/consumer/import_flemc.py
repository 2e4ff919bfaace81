"""`import flemc` from an installed prefix: run by tests/consumer/run.sh with PYTHONPATH at the
prefix's dist-packages folder and the working directory outside the source tree."""

import pathlib
import sys

import flemc

prefix = pathlib.Path(sys.argv[1]).resolve()
module = pathlib.Path(flemc.__file__).resolve()
if prefix not in module.parents:
    sys.exit(f"flemc was imported from {module}, not from the installed {prefix}")
config = flemc.load_config(prefix / "share" / "flemc" / "data" / "configs" / "demo.yaml")
trajectory = flemc.plan(config)
logs = flemc.simulate(config, trajectory=trajectory)
errors = ", ".join(f"{scenario}/{controller} {1e3 * log['metrics']['rms_position_error_m']:.2f} mm"
                   for scenario, controllers in logs.items()
                   for controller, log in controllers.items())
print(f"import flemc from {module.parent}: planned {trajectory.segments} segments, "
      f"{trajectory.duration:.2f} s; rms position error {errors}")
