#!/usr/bin/env bash
# Developer shortcut: rebuild the plugin in build/dev and copy it into the
# installed icedem package of ./.venv (what lmp and the tests load).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
[ -f build/dev/build.ninja ] || [ -f build/dev/Makefile ] || \
  cmake -S . -B build/dev -DPython3_EXECUTABLE="$ROOT/.venv/bin/python" >/dev/null
cmake --build build/dev -j 2 2>&1 | grep -E "error|warning" || true
dest=$(.venv/bin/python -c "import icedem; print(icedem.plugin_dir())")
cp build/dev/icedemplugin.so "$dest/icedemplugin.so.tmp" && mv "$dest/icedemplugin.so.tmp" "$dest/icedemplugin.so"
echo "plugin installed to $dest"
