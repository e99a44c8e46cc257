"""Shared helpers of the accuracy-against-cost benchmarks (bench/accuracy_*.py):
critical time step of a periodic lattice from compute icedem/dtcrit, and CPU
timing of lmp subprocesses.

Speed is measured as CPU time, so that other jobs on the machine change it
little: the CPU time (user + sys) of each lmp child process from
getrusage(RUSAGE_CHILDREN), times the fraction of its wall time spent in the
LAMMPS run loops ("Loop time of" lines).  disc-steps/s = discs x steps / loop
CPU seconds."""

import re
import resource
import time
from pathlib import Path

from icedem import elastic as E
from icedem.io import read_log
from icedem.runtime import run_deck
from icedem.scene import deck_header


class CPUTimer:
    """Wraps icedem.elastic._run_lmp: records per call the child CPU time,
    wall time and the summed LAMMPS loop time."""

    def __init__(self):
        self.calls = []
        self._orig = E._run_lmp

    def __enter__(self):
        def wrapped(*a, **k):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            out = self._orig(*a, **k)
            wall = time.perf_counter() - t0
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
            self.calls.append(dict(cpu=cpu, wall=wall, loop=loop_seconds(out),
                                   steps=loop_steps(out)))
            return out
        E._run_lmp = wrapped
        return self

    def __exit__(self, *exc):
        E._run_lmp = self._orig

    def reset(self):
        self.calls = []

    def loop_cpu(self):
        """Loop wall time x (process CPU / process wall), summed over the calls."""
        return sum(c["loop"] * min(1.0, c["cpu"] / c["wall"]) for c in self.calls)

    def pct_cpu(self):
        w = sum(c["wall"] for c in self.calls)
        return 100.0 * sum(c["cpu"] for c in self.calls) / w if w > 0 else float("nan")

    def steps(self):
        return sum(c["steps"] for c in self.calls)


def loop_seconds(out):
    """Seconds of all run loops of an output (icedem.io.read_log)."""
    return read_log(out).total_loop_time


def loop_steps(out):
    """Steps of all run loops of an output."""
    return read_log(out).total_steps


def cpu_pct(out):
    """The %CPU of the LAMMPS timer summary of the last run ('NN.N% CPU use')."""
    c = read_log(out).cpu_use
    return c[-1] if c else float("nan")


def run_lmp(deck, workdir, timeout=600):
    """Run a deck text in workdir (1 rank); returns (output, child CPU s, wall s)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = run_deck(deck, workdir, name="in.run", log="none", timeout=timeout).output
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return out, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), wall


# a template: .format(cut=..., rho=...)
LATTICE_HEADER = deck_header(boundary="p p p", cutoff="{cut!r}") + """read_data data.lattice
set group all density/disc {rho!r}
"""


def lattice_dtcrit(lat, ks, kb, rho, workdir, smu=0.0, bmu=0.0, allow_isolated=False):
    """compute icedem/dtcrit of the periodic lattice (beams only, no contacts);
    allow_isolated: accept discs without a beam (icedem.scene.write_data)."""
    E.write_lattice_data(Path(workdir) / "data.lattice", lat, rho, allow_isolated=allow_isolated)
    deck = LATTICE_HEADER.format(cut=1.6 * lat.longest_beam(), rho=float(rho)) + f"""
bond_style icedem/beam break no
bond_coeff 1 {ks!r} {kb!r} {smu!r} {bmu!r} 1.0
fix 1 all icedem/nve
compute dtc all icedem/dtcrit
thermo_style custom step c_dtc
thermo_modify format float %.16g
run 0
print "DTCRIT $(c_dtc:%.16g)"
"""
    out, _, _ = run_lmp(deck, workdir)
    m = re.search(r"^DTCRIT (\S+)", out, re.M)
    return float(m.group(1))
