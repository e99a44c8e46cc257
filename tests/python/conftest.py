import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import os
import subprocess

import pytest

ROOT = Path(__file__).resolve().parents[2]
KNOBS = ROOT / "build" / "knobs"


@pytest.fixture(scope="session")
def knobs_plugin_dir():
    """Folder of a plugin built with the test-only switches (cmake -DICEDEM_TEST_KNOBS=ON).

    tools/test.sh builds it before the suite; built here if missing.  Tests that need
    the switches set ICEDEM_PLUGIN_DIR to it (the installed plugin has none)."""
    so = KNOBS / "icedemplugin.so"
    if not so.exists():
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(KNOBS), "-DICEDEM_TEST_KNOBS=ON",
                        "-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={sys.executable}"],
                       check=True, capture_output=True)
        subprocess.run(["cmake", "--build", str(KNOBS), "-j", "2", "--target", "icedemplugin"],
                       check=True, capture_output=True)
    return str(KNOBS)
