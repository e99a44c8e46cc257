#!/usr/bin/env bash
# Developer shortcut: rebuild the plugin in build/dev and copy it into the
# installed icedem package of ./.venv (what lmp and the tests load).
# With ICEDEM_PLUGIN_DIR set (e.g. to $PWD/build/dev) the plugin is only
# built there and nothing is copied: icedem.plugin_dir() then points lmp and
# the tests at that folder (one checkout per developer, no shared install).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
[ -f build/dev/build.ninja ] || [ -f build/dev/Makefile ] || \
  cmake -S . -B build/dev -DPython3_EXECUTABLE="$ROOT/.venv/bin/python" >/dev/null
cmake --build build/dev -j 2 2>&1 | grep -E "error|warning" || true
if [ -n "${ICEDEM_PLUGIN_DIR:-}" ]; then
  echo "plugin built in build/dev (ICEDEM_PLUGIN_DIR=$ICEDEM_PLUGIN_DIR, not copied)"
  exit 0
fi
dest=$(.venv/bin/python -c "import icedem; print(icedem.plugin_dir())")
cp build/dev/icedemplugin.so "$dest/icedemplugin.so.tmp" && mv "$dest/icedemplugin.so.tmp" "$dest/icedemplugin.so"
echo "plugin installed to $dest"
