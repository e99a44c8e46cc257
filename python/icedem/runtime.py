"""Run LAMMPS with ICEDEM from Python.

``icedem.runtime.lammps(...)`` returns a ``lammps.lammps`` instance with the
ICEDEM plugin available.  The PyPI ``lammps`` wheel links MPICH from the
``mpich`` wheel, which is not on the loader path of a plain Python process;
this module loads it first (the ``lmp`` wrapper does the same with
LD_LIBRARY_PATH).

``run_deck(deck, workdir, nprocs=..., inprocess=...)`` is the one way the
package, the examples, the benchmarks and the tests run a deck: in this
process, or as ``lmp`` (under ``mpirun -np N`` for N > 1).
"""

from __future__ import annotations

import ctypes
import os
import shutil
import sys
from importlib import metadata
from pathlib import Path
from typing import Mapping, Sequence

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


def lammps(cmdargs: Sequence[str] | None = None, **kwargs: object) -> object:
    """A LAMMPS instance (in this process, one MPI rank) with ICEDEM loaded.

    Parameters
    ----------
    cmdargs : sequence of str, optional
        LAMMPS command-line arguments (default: no log, no screen, no citation file).
    **kwargs
        Passed to ``lammps.lammps``.

    Returns
    -------
    lammps.lammps
        The instance (close it with ``close()``).
    """
    _add_plugin_path()
    load_mpi()
    from lammps import lammps as _lammps

    if cmdargs is None:
        cmdargs = ["-log", "none", "-screen", "none", "-nocite"]
    return _lammps(cmdargs=list(cmdargs), **kwargs)


def lmp_command() -> str:
    """Path of the ``lmp`` console script of this Python environment.

    Returns
    -------
    str
        The executable (this environment's, else the first on PATH).
    """
    exe = Path(sys.executable).parent / "lmp"
    if exe.exists():
        return str(exe)
    found = shutil.which("lmp")
    if not found:
        raise FileNotFoundError("lmp not found: pip install 'lammps[mpi]'")
    return found


def mpirun_command() -> str:
    """Path of ``mpirun`` of this environment (PyPI mpich), else from PATH.

    Returns
    -------
    str
        The executable.
    """
    exe = Path(sys.executable).parent / "mpirun"
    if exe.exists():
        return str(exe)
    found = shutil.which("mpirun")
    if not found:
        raise FileNotFoundError("mpirun not found: pip install mpich")
    return found


# ---------------------------------------------------------------------------
# the one runner
# ---------------------------------------------------------------------------

class RunResult:
    """What ``run_deck`` returns.

    Attributes
    ----------
    returncode : int
        Exit status of lmp (0 in process unless LAMMPS raised).
    output : str
        Screen output (subprocess: stdout + stderr) or, in process, the log text.
    workdir : pathlib.Path
        Folder the deck ran in.
    cmd : list of str
        The command line (in process: the LAMMPS command-line arguments).
    """

    def __init__(self, returncode: int, output: str, workdir: str | os.PathLike,
                 cmd: Sequence[str]) -> None:
        """Store one run's result.

        Parameters
        ----------
        returncode : int
            Exit status.
        output : str
            Output text.
        workdir : str or os.PathLike
            Folder of the run.
        cmd : sequence of str
            Command line.
        """
        self.returncode = returncode
        self.output = output
        self.workdir = Path(workdir)
        self.cmd = list(cmd)

    @property
    def log(self):
        """The output parsed by ``icedem.io.read_log`` (thermo blocks, loop times)."""
        from .io import read_log
        return read_log(self.output)

    def __iter__(self):
        # ``rc, out = run_deck(...)`` like the old run_lmp helpers
        return iter((self.returncode, self.output))

    def __repr__(self):
        return f"RunResult(returncode={self.returncode}, workdir={str(self.workdir)!r})"


def _var_args(variables):
    out = []
    for k, v in (variables or {}).items():
        out += ["-var", str(k)] + ([str(x) for x in v] if isinstance(v, (list, tuple))
                                  else [str(v)])
    return out


def run_deck(deck: str | os.PathLike, workdir: str | os.PathLike = ".", *, nprocs: int = 1,
             inprocess: bool = False, name: str = "in.icedem", log: str | None = None,
             variables: Mapping[str, object] | None = None, timeout: float | None = 600,
             check: bool = True, args: Sequence[str] = (), env: Mapping[str, str] | None = None,
             lmp: str | None = None, mpirun: str | None = None) -> RunResult:
    """Run a LAMMPS deck with ICEDEM: in process, or as ``lmp`` (serial or under mpirun).

    Parameters
    ----------
    deck : str or os.PathLike
        Deck text (written to ``workdir/name``), or the path of an existing deck
        file (a ``pathlib.Path``, or a str without a newline that names a file).
    workdir : str or os.PathLike, optional
        Folder to run in (created if missing); data files are read relative to it.
    nprocs : int, optional
        MPI ranks (``mpirun -np nprocs lmp ...`` when > 1; subprocess only).
    inprocess : bool, optional
        Run in this Python process through ``icedem.runtime.lammps()``
        (one rank; the output is the log file's text).
    name : str, optional
        File name of the written deck.
    log : str, optional
        LAMMPS log file (``-log``; ``"none"``: no log).  Default: lmp's own
        (``log.lammps`` in ``workdir``).  A subprocess returns the screen
        output, an in-process run the log text.
    variables : dict, optional
        ``-var NAME VALUE`` index variables (a list/tuple value gives several words).
    timeout : float, optional
        Seconds before a subprocess is killed.
    check : bool, optional
        Raise ``RuntimeError`` (with the output's tail) if the run fails.
    args : sequence of str, optional
        Further lmp command-line arguments.
    env : dict, optional
        Environment of the subprocess (default: this one with OMP_NUM_THREADS=1).
    lmp : str, optional
        The lmp executable (default ``lmp_command()``, this environment's).
    mpirun : str, optional
        The mpirun executable (default ``mpirun_command()``).

    Returns
    -------
    RunResult
        ``returncode``, ``output``, ``workdir``, ``cmd`` and ``log`` (parsed);
        unpacks as ``rc, output``.

    Raises
    ------
    RuntimeError
        With ``check`` when lmp exits non-zero or LAMMPS raises in process.
    ValueError
        For ``inprocess`` with ``nprocs > 1``.
    """
    import subprocess

    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    if isinstance(deck, os.PathLike) or ("\n" not in deck and Path(deck).is_file()):
        path = Path(deck).resolve()
    else:
        path = (workdir / name).resolve()
        path.write_text(deck)
    extra = _var_args(variables) + [str(a) for a in args]
    if inprocess:
        if nprocs != 1:
            raise ValueError("run_deck: an in-process run has one rank; use inprocess=False")
        logname = log or "log.lammps"
        cmdargs = ["-log", logname, "-screen", "none", "-nocite"] + extra
        cwd = os.getcwd()
        rc, err = 0, ""
        os.chdir(workdir)
        try:
            lmp = lammps(cmdargs=cmdargs)
            try:
                lmp.file(str(path))
            except Exception as e:  # LAMMPS errors are exceptions of the Python module
                rc, err = 1, f"ERROR: {e}\n"
            finally:
                lmp.close()
        finally:
            os.chdir(cwd)
        logpath = workdir / logname
        out = (logpath.read_text() if logname != "none" and logpath.exists() else "") + err
        res = RunResult(rc, out, workdir, cmdargs)
    else:
        cmd = [lmp or lmp_command(), "-in", str(path), "-nocite"] + (["-log", log] if log else []) + extra
        if nprocs > 1:
            cmd = [mpirun or mpirun_command(), "-np", str(nprocs)] + cmd
        if env is None:
            env = dict(os.environ, OMP_NUM_THREADS="1")
        p = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout,
                           env=env)
        res = RunResult(p.returncode, p.stdout + p.stderr, workdir, cmd)
    if check and res.returncode != 0:
        raise RuntimeError(f"lmp failed in {workdir} (rc={res.returncode}):\n{res.output[-4000:]}")
    return res
