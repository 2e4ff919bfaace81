#!/usr/bin/env bash
# Installs a built flemc into BUILD_DIR/install, then configures, builds and runs this consumer
# project against the installed package (find_package(flemc)).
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
