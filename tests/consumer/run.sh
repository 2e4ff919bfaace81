#!/usr/bin/env bash
# Installs a built flemc into BUILD_DIR/install, then configures, builds and runs this consumer
# project against the installed package (find_package(flemc)); when the build has the Python
# module, imports it from the installed prefix and plans and flies the demo with it.
#   tests/consumer/run.sh [BUILD_DIR]     (default build; build it first: scripts/dev build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build_dir="$(cd "${1:-$root/build}" && pwd)"
prefix="$build_dir/install"
rm -rf "$prefix" "$build_dir/consumer"
cmake --install "$build_dir" --prefix "$prefix" > /dev/null
cmake -S "$here" -B "$build_dir/consumer" -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$build_dir/consumer" -j "${FLEMC_JOBS:-$(nproc)}"
# The presets come from the installed copy, not from this checkout.
FLEMC_DATA_DIR="$prefix/share/flemc/data" "$build_dir/consumer/plan_square"
"$prefix/bin/flemc" --version
# The Python package, when the build made it: from the prefix only (outside the checkout).
python_package=("$prefix"/lib/python3*/dist-packages/flemc)
if [ -d "${python_package[0]}" ]; then
  (cd "$prefix" && FLEMC_DATA_DIR="$prefix/share/flemc/data" \
     PYTHONPATH="$(dirname "${python_package[0]}")" PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg \
     /usr/bin/python3 "$here/import_flemc.py" "$prefix")
fi
