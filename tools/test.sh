#!/usr/bin/env bash
# ICEDEM: run all tests (installs into ./.venv first if needed).
#   C++ unit tests of the force kernel (GoogleTest, ctest) and the pytest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

tools/install.sh --no-example

# GoogleTest from Debian if it is missing (needs root, as on CI)
if [ ! -e /usr/include/gtest/gtest.h ] && [ ! -e /usr/local/include/gtest/gtest.h ]; then
  if [ "$(id -u)" = 0 ]; then
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libgtest-dev) >/dev/null
  else
    echo "GoogleTest missing: sudo apt-get install libgtest-dev" >&2; exit 1
  fi
fi

cmake -S . -B build/unit -DICEDEM_BUILD_PLUGIN=OFF -DICEDEM_BUILD_TESTS=ON \
  -DPython3_EXECUTABLE="$ROOT/.venv/bin/python" >/dev/null
cmake --build build/unit -j 2 >/dev/null
(cd build/unit && ctest --output-on-failure)

# the plugin with the test-only switches (a few tests load it; never installed)
cmake -S . -B build/knobs -DICEDEM_TEST_KNOBS=ON -DCMAKE_BUILD_TYPE=Release \
  -DPython3_EXECUTABLE="$ROOT/.venv/bin/python" >/dev/null
cmake --build build/knobs -j 2 --target icedemplugin >/dev/null

.venv/bin/python -m pytest -q tests/python "$@"
