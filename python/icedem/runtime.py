"""Run LAMMPS with ICEDEM from Python.

``icedem.runtime.lammps(...)`` returns a ``lammps.lammps`` instance with the
ICEDEM plugin available.  The PyPI ``lammps`` wheel links MPICH from the
``mpich`` wheel, which is not on the loader path of a plain Python process;
this module loads it first (the ``lmp`` wrapper does the same with
LD_LIBRARY_PATH).
"""

import ctypes
import os
import shutil
import sys
from importlib import metadata
from pathlib import Path

from . import plugin_dir

_mpi_loaded = False


def mpi_library_dir():
    """Folder of libmpi.so from the ``mpich`` wheel, or None."""
    try:
        files = metadata.files("mpich") or []
    except metadata.PackageNotFoundError:
        return None
    for f in files:
        if "libmpi.so" in str(f):
            return Path(f.locate()).resolve().parent
    return None


def load_mpi():
    """Load the wheel's MPI library globally (once) so liblammps.so resolves."""
    global _mpi_loaded
    if _mpi_loaded:
        return
    d = mpi_library_dir()
    if d is not None:
        for name in sorted(d.glob("libmpi.so.[0-9]*")):
            ctypes.CDLL(str(name), mode=ctypes.RTLD_GLOBAL)
            break
    _mpi_loaded = True


def _add_plugin_path():
    path = os.environ.get("LAMMPS_PLUGIN_PATH", "")
    parts = [p for p in path.split(":") if p]
    if plugin_dir() not in parts:
        os.environ["LAMMPS_PLUGIN_PATH"] = ":".join([plugin_dir()] + parts)


def lammps(cmdargs=None, **kwargs):
    """A LAMMPS instance (in this process, one MPI rank) with ICEDEM loaded."""
    _add_plugin_path()
    load_mpi()
    from lammps import lammps as _lammps

    if cmdargs is None:
        cmdargs = ["-log", "none", "-screen", "none", "-nocite"]
    return _lammps(cmdargs=cmdargs, **kwargs)


def lmp_command():
    """Path of the ``lmp`` console script of this Python environment."""
    exe = Path(sys.executable).parent / "lmp"
    if exe.exists():
        return str(exe)
    found = shutil.which("lmp")
    if not found:
        raise FileNotFoundError("lmp not found: pip install 'lammps[mpi]'")
    return found


def mpirun_command():
    """Path of ``mpirun`` of this environment (PyPI mpich), else from PATH."""
    exe = Path(sys.executable).parent / "mpirun"
    if exe.exists():
        return str(exe)
    found = shutil.which("mpirun")
    if not found:
        raise FileNotFoundError("mpirun not found: pip install mpich")
    return found
