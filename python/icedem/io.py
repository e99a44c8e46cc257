"""Readers for the output of ICEDEM runs.

* ``read_dump`` / ``iter_dump``: LAMMPS text ``dump custom`` files (for
  example ``dump 1 all custom 100 ice.dump id type x y z radius vx vy c_frag
  f_nve``), every column as a float64 numpy array sorted by atom ID.
* ``universe``: the same dump as an MDAnalysis ``Universe`` read with
  MDAnalysis' own ``LAMMPSDUMP`` reader.  MDAnalysis 2.11 keeps the per-atom
  columns it does not parse itself only when they are asked for
  (``additional_columns``); we always ask for all of them, so each frame's
  ``u.trajectory.ts.data`` holds ``radius``, ``c_frag``, ``f_nve`` ... as
  float64 arrays in atom-ID order.  Two gaps of that reader are filled here:
  it needs all three of ``x y z`` (a 2D dump ``id type x y radius`` is read
  with our parser and loaded through a ``MemoryReader``, z = 0) and it reads
  velocities only when ``vx vy vz`` are all present (``vx vy`` alone are then
  kept as ``ts.data['vx']``, ``ts.data['vy']``).  MDAnalysis stores positions
  in float32; use ``read_dump`` when full precision matters.  The number of
  atoms must not change between frames (an MDAnalysis restriction).
  The static radius of frame 0 is also set as the topology attribute
  ``u.atoms.radii``.  Positions are the dump's own coordinates in both
  cases (MDAnalysis' reader moves the box origin to 0; a transformation
  adds the box lower bounds back), so plain ``MDAnalysis.Universe(path,
  format="LAMMPSDUMP")`` positions equal ``universe(path)`` positions minus
  the box lower bounds.
* ``read_dump_local``: LAMMPS ``dump local`` files (one table per frame).
* ``read_break_events``: the break-event table written by
  ``compute icedem/breaks`` through ``dump local`` (columns
  ``step id1 id2 x y energy mode``), all frames concatenated.
* ``read_log``: a LAMMPS log or screen output: thermo blocks
  (``read_thermo``), "Loop time of" lines (``loop_times``), the CPU use and
  ERROR/WARNING lines (``lammps.formats.LogFile`` of the wheel reads only
  files, records no loop time, drops a run cut off by an error and rows
  holding nan).
* ``read_beams``: a ``dump local`` of beams (``compute property/local batom1
  batom2`` and ``compute bond/local engpot force b1 b2 b3 b4``).

Missing files raise ``FileNotFoundError``; missing columns raise
``ColumnError`` (a ``KeyError``/``ValueError``) naming the column and listing
the columns present.
"""

from __future__ import annotations

import functools
import os
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Iterator, Sequence

import numpy as np

if TYPE_CHECKING:
    import MDAnalysis as mda

__all__ = ["ColumnError", "DumpFrame", "iter_dump", "read_dump", "read_thermo", "universe",
           "read_dump_local", "read_break_events", "read_beams", "read_log", "loop_times",
           "LammpsLog", "LoopTime",
           "BREAK_EVENT_COLUMNS", "BEAM_COLUMNS"]

#: column names of the break-event table of compute icedem/breaks, in order
BREAK_EVENT_COLUMNS = ("step", "id1", "id2", "x", "y", "energy", "mode")
#: names given to the columns of a beam dump local
#: (property/local batom1 batom2 + bond/local engpot force b1 b2 b3 b4)
BEAM_COLUMNS = ("atom1", "atom2", "engpot", "force", "l0", "strain", "theta1", "theta2")

_INT_FIELDS = {"step", "id1", "id2", "mode", "atom1", "atom2", "id", "type", "timestep"}


class ColumnError(KeyError, ValueError):
    """A column asked for is not in a dump file."""

    def __init__(self, column, present, path=None):
        self.column = column
        self.present = list(present)
        where = f" of {path}" if path else ""
        super().__init__(f"column '{column}' is not in the dump{where}; "
                         f"columns present: {' '.join(self.present) or '(none)'}")

    def __str__(self):
        return self.args[0]


@dataclass
class DumpFrame:
    """One frame of a dump custom file; ``data[name]`` sorted by atom ID."""

    step: int
    box: np.ndarray  # (3, 2) lo/hi of x, y, z (orthogonal boxes; triclinic: bounds)
    columns: list
    data: dict = field(repr=False)
    path: str = None

    @property
    def n_atoms(self):
        return len(next(iter(self.data.values()))) if self.data else 0

    def __getitem__(self, name):
        return self.column(name)

    def column(self, name):
        if name not in self.data:
            raise ColumnError(name, self.columns, self.path)
        return self.data[name]

    def require(self, *names):
        for n in names:
            self.column(n)

    @property
    def positions(self):
        """(N, 2) x y positions."""
        return np.column_stack([self.column("x"), self.column("y")])

    @property
    def area(self):
        """Area of the box in the x-y plane."""
        return float((self.box[0, 1] - self.box[0, 0]) * (self.box[1, 1] - self.box[1, 0]))


def _check_file(path):
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no such file: {path}")
    return path


def _iter_tables(path, entries_word):
    """Yield (step, box, names, rows) for each frame of a LAMMPS text dump.
    entries_word: 'ATOMS' (dump custom) or 'ENTRIES' (dump local)."""
    path = _check_file(path)
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                if line.strip():
                    raise ValueError(f"{path}: not a LAMMPS text dump (expected 'ITEM: "
                                     f"TIMESTEP', got {line.strip()[:60]!r})")
                continue
            step = int(f.readline().split()[0])
            hdr = f.readline()
            if not hdr.startswith("ITEM: NUMBER OF"):
                raise ValueError(f"{path}: malformed dump near step {step}")
            n = int(f.readline())
            hdr = f.readline()
            box = np.zeros((3, 2))
            if hdr.startswith("ITEM: BOX BOUNDS"):
                for k in range(3):
                    box[k] = [float(v) for v in f.readline().split()[:2]]
                hdr = f.readline()
            want = f"ITEM: {entries_word}"
            if not hdr.startswith(want):
                other = "ENTRIES" if entries_word == "ATOMS" else "ATOMS"
                if hdr.startswith(f"ITEM: {other}"):
                    kind = "dump local" if other == "ENTRIES" else "dump custom/atom"
                    raise ValueError(f"{path}: this is a {kind} file (header "
                                     f"'{hdr.strip()[:40]}'), not the expected kind")
                raise ValueError(f"{path}: malformed dump near step {step}")
            names = hdr.split()[2:]
            lines = [f.readline() for _ in range(n)]
            if n and not lines[-1]:
                raise ValueError(f"{path}: truncated frame at step {step}")
            vals = np.array(" ".join(lines).split(), dtype=float) if n else np.zeros(0)
            if vals.size != n * len(names):
                raise ValueError(f"{path}: frame at step {step} has {vals.size} values, "
                                 f"expected {n} rows x {len(names)} columns")
            yield step, box, names, vals.reshape(n, len(names))


def iter_dump(path: str | os.PathLike) -> Iterator[DumpFrame]:
    """Iterate over the frames of a LAMMPS text ``dump custom`` file.

    Columns are found by name (any order); rows are sorted by atom ID.

    Parameters
    ----------
    path : str or os.PathLike
        The dump file.

    Yields
    ------
    DumpFrame
        One frame: ``step``, ``box``, ``columns``, ``data[name]`` (float64).
    """
    for step, box, names, rows in _iter_tables(path, "ATOMS"):
        if "id" in names and len(rows):
            rows = rows[np.argsort(rows[:, names.index("id")], kind="stable")]
        data = {nm: rows[:, k].copy() for k, nm in enumerate(names)}
        yield DumpFrame(step, box, list(names), data, os.fspath(path))


def read_dump(path: str | os.PathLike, frame: int | None = None
              ) -> list[DumpFrame] | DumpFrame:
    """Read all frames, or one frame, of a LAMMPS text ``dump custom`` file.

    Parameters
    ----------
    path : str or os.PathLike
        The dump file.
    frame : int, optional
        Index of the one frame to return (-1 = the last); default all.

    Returns
    -------
    list of DumpFrame or DumpFrame
        All frames, or the frame asked for.

    Raises
    ------
    FileNotFoundError, ValueError, IndexError
        Missing file, a file without frames, a frame out of range.
    """
    frames = list(iter_dump(path))
    if not frames:
        raise ValueError(f"{path}: no frames in dump")
    if frame is None:
        return frames
    try:
        return frames[frame]
    except IndexError:
        raise IndexError(f"{path}: frame {frame} out of range ({len(frames)} frames)") from None


def universe(path: str | os.PathLike, radius_column: str = "radius") -> "mda.Universe":
    """An MDAnalysis Universe of a dump custom file with all per-atom columns.

    Per frame, ``u.trajectory.ts.data[name]`` holds every column that
    MDAnalysis does not map to positions/velocities/forces, in atom-ID order
    (``radius``, ``c_frag``, ``f_nve`` (phi), ``vx``/``vy`` of a 2D dump ...),
    plus ``ts.data['step']``.  Time is counted in steps (dt = 1:
    ``ts.time`` equals the step).  Positions are the dump's coordinates.

    Parameters
    ----------
    path : str or os.PathLike
        The dump file (``id``, ``x``, ``y`` required; ``z`` optional).
    radius_column : str, optional
        Column set as the topology attribute ``u.atoms.radii`` (its values in
        frame 0), when present.

    Returns
    -------
    MDAnalysis.Universe
        The universe; ``u.atoms`` in atom-ID order.
    """
    import MDAnalysis as mda

    path = _check_file(path)
    first = next(iter_dump(path), None)
    if first is None:
        raise ValueError(f"{path}: no frames in dump")
    names = first.columns
    if "id" not in names:
        raise ColumnError("id", names, path)
    for c in ("x", "y"):
        if c not in names:
            raise ColumnError(c, names, path)
    handled = {"id", "x", "y", "z"}
    if all(c in names for c in ("vx", "vy", "vz")):
        handled |= {"vx", "vy", "vz"}
    if all(c in names for c in ("fx", "fy", "fz")):
        handled |= {"fx", "fy", "fz"}
    extra = [c for c in names if c not in handled]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "Guessed all Masses to 1.0" etc.
        if "z" in names:
            u = mda.Universe(path, format="LAMMPSDUMP", additional_columns=extra, dt=1.0)
            # MDAnalysis moves the box origin to 0 (positions - lo); put the
            # dump's own coordinates back, as in the memory reader below
            u.trajectory.add_transformations(_BoxOrigin(_box_origins(path)))
        else:
            u = _memory_universe(path, extra)
    if radius_column in names:
        u.add_TopologyAttr("radii", first.data[radius_column].astype(float))
    return u


def _box_origins(path):
    """Per frame, the box origin (xlo, ylo, zlo) that MDAnalysis' LAMMPSDUMP
    reader subtracts from the positions (for a triclinic box, the lower
    bounds less the tilts, as that reader computes them)."""
    out = []
    with open(path) as f:
        for line in f:
            if not line.startswith("ITEM: NUMBER OF ATOMS"):
                continue
            n = int(f.readline())
            hdr = f.readline()
            b = [[float(v) for v in f.readline().split()] for _ in range(3)]
            if len(hdr.split()) == 9:          # ITEM: BOX BOUNDS xy xz yz ...
                xy, xz, yz = b[0][2], b[1][2], b[2][2]
                lo = (b[0][0] - min(0.0, xy, xz, xy + xz), b[1][0] - min(0.0, yz), b[2][0])
            else:
                lo = (b[0][0], b[1][0], b[2][0])
            out.append(lo)
            f.readline()                       # ITEM: ATOMS ...
            for _ in range(n):
                f.readline()
    return np.array(out, dtype=np.float64).reshape(-1, 3)


class _BoxOrigin:
    """MDAnalysis transformation: add the frame's box origin back to the
    positions (undoes the shift of the LAMMPSDUMP reader)."""

    def __init__(self, origins):
        self._origins = origins
        self.parallelizable = True

    def __call__(self, ts):
        ts.positions += self._origins[ts.frame].astype(ts.positions.dtype)
        return ts


def _memory_universe(path, extra):
    """Universe for a dump without z (MDAnalysis' reader needs x y z)."""
    import MDAnalysis as mda

    frames = read_dump(path)
    n = frames[0].n_atoms
    if any(fr.n_atoms != n for fr in frames):
        raise ValueError(f"{path}: the number of atoms changes between frames "
                         "(not supported by MDAnalysis)")
    coords = np.zeros((len(frames), n, 3), np.float32)
    dims = np.zeros((len(frames), 6), np.float32)
    for k, fr in enumerate(frames):
        coords[k, :, 0] = fr.data["x"]
        coords[k, :, 1] = fr.data["y"]
        if "z" in fr.data:
            coords[k, :, 2] = fr.data["z"]
        L = fr.box[:, 1] - fr.box[:, 0]
        dims[k] = [L[0], L[1], L[2] if L[2] > 0 else 1.0, 90, 90, 90]
    u = mda.Universe.empty(n, trajectory=False, atom_resindex=np.zeros(n, int))
    if "type" in frames[0].data:
        u.add_TopologyAttr("types", [str(int(t)) for t in frames[0].data["type"]])
    u.add_TopologyAttr("ids", frames[0].data["id"].astype(int))
    data = [{c: fr.data[c] for c in extra} | {"step": fr.step} for fr in frames]
    u.load_new(coords, format=_data_memory_reader(), dimensions=dims, frame_data=data)
    return u


@functools.lru_cache(maxsize=None)
def _data_memory_reader():
    from MDAnalysis.coordinates.memory import MemoryReader

    class DataMemoryReader(MemoryReader):
        """MemoryReader that also sets per-frame ``ts.data`` entries.
        (Transformations cannot do it: a MemoryReader applies them once to
        the whole array at load time.)"""

        def __init__(self, coordinate_array, frame_data=None, **kwargs):
            self._frame_data = frame_data or []
            super().__init__(coordinate_array, **kwargs)

        def _read_next_timestep(self, ts=None):
            ts = super()._read_next_timestep(ts)
            if self._frame_data:
                ts.data.update(self._frame_data[ts.frame])
            return ts

    return DataMemoryReader


def read_dump_local(path: str | os.PathLike) -> list[tuple[int, list[str], np.ndarray]]:
    """Read the frames of a LAMMPS ``dump local`` file.

    Parameters
    ----------
    path : str or os.PathLike
        The dump local file.

    Returns
    -------
    list of (int, list of str, numpy.ndarray)
        Per frame: the step, the column headers and the (n, ncol) float rows.
    """
    return [(s, names, rows) for s, _box, names, rows in _iter_tables(path, "ENTRIES")]


def _structured(names, rows, step=None):
    fields = []
    for nm in names:
        fields.append((nm, np.int64 if nm in _INT_FIELDS else np.float64))
    if step is not None:
        fields.append(("timestep", np.int64))
    out = np.zeros(len(rows), dtype=fields)
    for k, nm in enumerate(names):
        out[nm] = np.rint(rows[:, k]) if nm in _INT_FIELDS else rows[:, k]
    if step is not None:
        out["timestep"] = step
    return out


def _rename(header, names, path, what):
    if names is None:
        return list(header)
    names = list(names)
    if len(names) != len(header):
        raise ValueError(f"{path}: {what} has {len(header)} columns "
                         f"({' '.join(header)}), {len(names)} names given "
                         f"({' '.join(names)})")
    return names


def read_break_events(path: str | os.PathLike,
                      names: Sequence[str] | None = BREAK_EVENT_COLUMNS) -> np.ndarray:
    """Break events of compute icedem/breaks (written by dump local).

    Parameters
    ----------
    path : str or os.PathLike
        The dump local file.
    names : sequence of str or None, optional
        Names replacing the dump's column headers (``c_brk[1]`` ...) position
        by position (default ``step id1 id2 x y energy mode``); None keeps
        the headers.

    Returns
    -------
    numpy.ndarray
        One structured array over all frames, fields ``names`` plus
        ``timestep`` (the dump frame the event was written in).
    """
    parts = []
    for step, header, rows in read_dump_local(path):
        cols = _rename(header, names, path, "the break-event dump")
        parts.append(_structured(cols, rows, step))
    if not parts:
        raise ValueError(f"{path}: no frames in dump local")
    return np.concatenate(parts)


def read_beams(path: str | os.PathLike, frame: int = -1,
               names: Sequence[str] | None = None) -> np.ndarray:
    """Beams of one frame of a dump local as a structured array.

    Parameters
    ----------
    path : str or os.PathLike
        The dump local file.
    frame : int, optional
        Frame index (default -1, the last).
    names : sequence of str, optional
        Field names, one per column.  None: if the headers contain
        ``batom1 batom2`` (or ``atom1 atom2``) they are used; otherwise the
        first two columns are taken as the two atom IDs (``atom1``,
        ``atom2``) and, when there are exactly 8 columns, the rest are named
        ``engpot force l0 strain theta1 theta2`` (bond/local engpot force b1
        b2 b3 b4 of icedem/beam); other columns keep their headers.

    Returns
    -------
    numpy.ndarray
        Structured array with fields ``atom1``, ``atom2``, the other columns
        and ``timestep``.
    """
    frames = read_dump_local(path)
    if not frames:
        raise ValueError(f"{path}: no frames in dump local")
    try:
        step, header, rows = frames[frame]
    except IndexError:
        raise IndexError(f"{path}: frame {frame} out of range ({len(frames)} frames)") from None
    if names is not None:
        cols = _rename(header, names, path, "the beam dump")
    else:
        cols = list(header)
        for a, b in (("batom1", "batom2"), ("atom1", "atom2")):
            if a in cols and b in cols:
                cols[cols.index(a)] = "atom1"
                cols[cols.index(b)] = "atom2"
                break
        else:
            if len(cols) < 2:
                raise ColumnError("atom1", header, path)
            cols = list(BEAM_COLUMNS) if len(cols) == len(BEAM_COLUMNS) else \
                ["atom1", "atom2"] + cols[2:]
    for c in ("atom1", "atom2"):
        if c not in cols:
            raise ColumnError(c, cols, path)
    return _structured(cols, rows, step)


def read_thermo(text: str) -> list[tuple[list[str], np.ndarray]]:
    """Thermo blocks of a LAMMPS screen output or log.

    A block starts at a line beginning with ``Step`` and ends at the first
    line that is not a row of as many numbers.

    Parameters
    ----------
    text : str
        The output or log text (not a path).

    Returns
    -------
    list of (list of str, numpy.ndarray)
        Per run: the column names and the (rows, columns) float array.
    """
    blocks = []
    lines = text.splitlines()
    k = 0
    while k < len(lines):
        if lines[k].strip().startswith("Step "):
            cols = lines[k].split()
            rows = []
            k += 1
            while k < len(lines):
                parts = lines[k].split()
                if len(parts) != len(cols):
                    break
                try:
                    rows.append([float(p) for p in parts])
                except ValueError:
                    break
                k += 1
            blocks.append((cols, np.array(rows)))
        else:
            k += 1
    return blocks


@dataclass
class LoopTime:
    """One "Loop time of T on P procs for S steps with N atoms" line.

    Attributes
    ----------
    seconds : float
        Loop (wall) time T.
    procs : int
        MPI ranks P.
    steps : int
        Steps S.
    atoms : int
        Atoms N.
    """

    seconds: float
    procs: int
    steps: int
    atoms: int


@dataclass
class LammpsLog:
    """What ``read_log`` returns.

    Attributes
    ----------
    thermo : list of (list of str, numpy.ndarray)
        The thermo blocks, as ``read_thermo``.
    loops : list of LoopTime
        The "Loop time" lines in order.
    cpu_use : list of float
        The "NN.N% CPU use" percentages in order.
    errors, warnings : list of str
        The ERROR and WARNING lines.
    text : str
        The whole text.
    """

    thermo: list
    loops: list
    cpu_use: list
    errors: list
    warnings: list
    text: str = field(repr=False, default="")

    @property
    def loop_time(self) -> float:
        """Seconds of the last run loop (nan without any)."""
        return self.loops[-1].seconds if self.loops else float("nan")

    @property
    def total_loop_time(self) -> float:
        """Seconds of all run loops together."""
        return float(sum(lp.seconds for lp in self.loops))

    @property
    def total_steps(self) -> int:
        """Steps of all run loops together."""
        return int(sum(lp.steps for lp in self.loops))

    def last(self) -> dict:
        """The last thermo block as a dict column -> array."""
        if not self.thermo:
            raise ValueError("read_log: no thermo block in the output")
        cols, a = self.thermo[-1]
        return {c: a[:, i] for i, c in enumerate(cols)}


_LOOP_RE = None


def loop_times(text: str) -> list[LoopTime]:
    """The "Loop time of" lines of a LAMMPS output or log.

    Parameters
    ----------
    text : str
        Output or log text.

    Returns
    -------
    list of LoopTime
        seconds, procs, steps, atoms per run, in order.
    """
    import re
    global _LOOP_RE
    if _LOOP_RE is None:
        _LOOP_RE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with "
                              r"(\d+) atoms", re.M)
    return [LoopTime(float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4)))
            for m in _LOOP_RE.finditer(text)]


def read_log(source: str | os.PathLike) -> LammpsLog:
    """Read a LAMMPS log or screen output.

    Parameters
    ----------
    source : str or os.PathLike
        The text itself, or a path (a ``pathlib.Path``, or a str without a
        newline naming a file).

    Returns
    -------
    LammpsLog
        Thermo blocks, loop times, CPU use and ERROR/WARNING lines.
    """
    import re
    if isinstance(source, os.PathLike) or ("\n" not in source and os.path.isfile(source)):
        _check_file(source)
        with open(source) as fh:
            text = fh.read()
    else:
        text = source
    return LammpsLog(thermo=read_thermo(text), loops=loop_times(text),
                     cpu_use=[float(v) for v in re.findall(r"([0-9.]+)% CPU use", text)],
                     errors=re.findall(r"^ERROR.*$", text, re.M),
                     warnings=re.findall(r"^WARNING.*$", text, re.M), text=text)
