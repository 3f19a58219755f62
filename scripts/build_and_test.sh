#!/bin/sh
# Command 2 of the README (and of .ci/run): install what is needed, build
# everything, run all the tests. Usage: scripts/build_and_test.sh [BUILD_DIR]
set -eu
HERE="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-$HERE/build}"
"$HERE/scripts/install_dependencies.sh"
cmake -S "$HERE" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON
cmake --build "$BUILD" -j"$(nproc)"
# the Python module whisker_weaving (built in $BUILD/python) for Debian's
# /usr/bin/python3, into /usr/local/lib/python3.11/dist-packages
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
$SUDO cmake --install "$BUILD" --component python
cd "$BUILD"
ctest --output-on-failure -j"$(nproc)"
