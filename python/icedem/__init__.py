"""ICEDEM: discrete-element glacial ice for LAMMPS.

Installing this package installs the LAMMPS plugin ``icedemplugin.so`` and
declares it through the ``lammps.plugins`` entry point, so the ``lmp``
command of the PyPI ``lammps`` package loads the ICEDEM styles by itself.
"""

from pathlib import Path

__version__ = "0.1.0"

_LIB = Path(__file__).resolve().parent / "lib"


def plugin_dir() -> str:
    """Folder holding icedemplugin.so (the ``lammps.plugins`` entry point)."""
    return str(_LIB)


def plugin_path() -> str:
    """Full path of the plugin library."""
    return str(_LIB / "icedemplugin.so")
