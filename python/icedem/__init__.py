"""ICEDEM: discrete-element glacial ice for LAMMPS.

Installing this package installs the LAMMPS plugin ``icedemplugin.so`` and
declares it through the ``lammps.plugins`` entry point, so the ``lmp``
command of the PyPI ``lammps`` package loads the ICEDEM styles by itself.
"""

import os
from pathlib import Path

__version__ = "0.3.0"

_LIB = Path(__file__).resolve().parent / "lib"


def plugin_dir() -> str:
    """Folder holding icedemplugin.so (the ``lammps.plugins`` entry point).

    The environment variable ICEDEM_PLUGIN_DIR overrides it (developers
    testing a plugin built elsewhere, e.g. ``build/dev``).
    """
    return os.environ.get("ICEDEM_PLUGIN_DIR") or str(_LIB)


def plugin_path() -> str:
    """Full path of the plugin library."""
    return str(Path(plugin_dir()) / "icedemplugin.so")


# Submodules as attributes (``import icedem; icedem.runtime.lammps()``), imported
# on first use so that ``import icedem`` stays cheap (no numpy/MDAnalysis/matplotlib).
_SUBMODULES = ("analysis", "calibrate", "calving", "cli", "cliff", "elastic", "fragments",
               "io", "lattice", "material", "moduli", "plan", "plot", "runtime", "scene")


def __getattr__(name):
    if name in _SUBMODULES:
        import importlib
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_SUBMODULES))
