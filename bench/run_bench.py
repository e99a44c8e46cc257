#!/usr/bin/env python3
"""Benchmark bond_style icedem/beam against LAMMPS bond_style bpm/rotational.

Both decks (in.icedem, in.bpm) run the same lattice (make_lattice.py), the same
pair style, neighbour settings (a fixed rebuild every 10 steps, so both do the
same number of builds), communication, timestep and number of steps.  Each
(style, ranks) case runs --repeats times; the minimum of every timer is kept.

    .venv/bin/python bench/run_bench.py [--steps 1000] [--nx 200 --ny 200]
                                        [--ranks 1 2] [--repeats 3] [--json out.json]

Prints a markdown table: loop time, disc-steps/s, the LAMMPS timer rows
(Bond, Pair, Neigh, Comm, Modify; average over ranks), ns per beam-step
(Bond time / (beams * steps)), the same times the number of ranks (core-ns,
comparable between rank counts), the CPU-time version of core-ns (Bond wall
time * the timer's %CPU: less sensitive to other jobs on the cores) and the
bpm/icedem ratios.
"""

import argparse
import json
import math
import os
import platform
import re
import sys
import tempfile
import time
from pathlib import Path

from icedem.io import read_log
from icedem.runtime import run_deck

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
STYLES = {"icedem": "in.icedem", "bpm": "in.bpm"}
ROWS = ("Pair", "Bond", "Neigh", "Comm", "Modify", "Output", "Sync", "Other")


def parse_log(text):
    """Loop time, steps, atoms, the timer rows (avg column) and checks of a LAMMPS log."""
    log = read_log(text)
    if not log.loops:
        raise ValueError("no 'Loop time' line in the LAMMPS output:\n" + text[-3000:])
    lp = log.loops[0]
    out = {"loop": lp.seconds, "procs": lp.procs, "steps": lp.steps, "atoms": lp.atoms}
    for row in ROWS:
        r = re.search(rf"^{row}\s+\|([^\n]*)$", text, re.M)
        if r:
            cols = [c.strip() for c in r.group(1).split("|")]
            out[row] = float(cols[1])      # avg over ranks (Other: only avg exists)
            if row == "Bond" and len(cols) > 4 and cols[4]:
                # %CPU = CPU time / wall time of the section: CPU seconds are less
                # sensitive to other jobs taking the cores than wall seconds
                out["Bond_cpu"] = out[row] * float(cols[4]) / 100.0
    out["cpu_pct"] = log.cpu_use[0] if log.cpu_use else float("nan")
    b = re.search(r"^Neighbor list builds = (\d+)", text, re.M)
    out["builds"] = int(b.group(1)) if b else None
    nb = re.search(r"^\s*(\d+) bonds\s*$", text, re.M)
    out["bonds"] = int(nb.group(1)) if nb else None
    # last thermo line: step ke ebond press
    th = re.findall(r"^\s+%d\s+(\S+)\s+(\S+)\s+(\S+)\s*$" % out["steps"], text, re.M)
    out["ke_end"] = float(th[-1][0]) if th else float("nan")
    return out


def run_case(style, nprocs, data, steps, workdir, lmp, mpirun):
    res = run_deck(HERE / STYLES[style], workdir, nprocs=nprocs, log="none", check=False,
                   timeout=None, variables={"data": data, "steps": steps}, lmp=lmp, mpirun=mpirun)
    text = res.output
    if res.returncode != 0 or re.search(r"^ERROR", text, re.M):
        raise RuntimeError(f"{' '.join(res.cmd)} failed (rc={res.returncode}):\n{text[-3000:]}")
    return parse_log(text)


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def fmt_row(style, n, r, nbeams, steps):
    ns = r["Bond"] / (nbeams * steps) * 1e9
    return {"style": style, "ranks": n, "loop": r["loop"],
            "disc_steps_per_s": r["atoms"] * steps / r["loop"],
            "Bond": r["Bond"], "Pair": r["Pair"], "Neigh": r["Neigh"], "Comm": r["Comm"],
            "Modify": r.get("Modify", float("nan")), "ns_beam_step": ns,
            "core_ns_beam_step": ns * n,
            "cpu_ns_beam_step": r.get("Bond_cpu", float("nan")) / (nbeams * steps) * 1e9 * n,
            "cpu_pct": r["cpu_pct"], "builds": r["builds"], "ke_end": r["ke_end"]}


def table(rows):
    head = ("| style | ranks | loop (s) | disc-steps/s | Bond (s) | Pair (s) | Neigh (s) | "
            "Comm (s) | Modify (s) | ns/beam-step | core-ns/beam-step | CPU-ns/beam-step |")
    lines = [head, "|" + "---|" * 12]
    for r in rows:
        lines.append(f"| {r['style']} | {r['ranks']} | {r['loop']:.3f} | "
                     f"{r['disc_steps_per_s']:.3e} | {r['Bond']:.3f} | {r['Pair']:.3f} | "
                     f"{r['Neigh']:.3f} | {r['Comm']:.3f} | {r['Modify']:.3f} | "
                     f"{r['ns_beam_step']:.1f} | {r['core_ns_beam_step']:.1f} | "
                     f"{r['cpu_ns_beam_step']:.1f} |")
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--nx", type=int, default=200)
    p.add_argument("--ny", type=int, default=200)
    p.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--styles", nargs="+", default=["icedem", "bpm"], choices=list(STYLES))
    p.add_argument("--lmp", default=str(ROOT / ".venv/bin/lmp"))
    p.add_argument("--mpirun", default=str(ROOT / ".venv/bin/mpirun"))
    p.add_argument("--workdir", default=None, help="where the data file goes (default: a temp dir)")
    p.add_argument("--json", default=None, help="also write all results here")
    a = p.parse_args(argv)

    sys.dont_write_bytecode = True
    sys.path.insert(0, str(HERE))
    import make_lattice

    tmp = None
    if a.workdir:
        work = Path(a.workdir)
        work.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="icedem-bench-")
        work = Path(tmp.name)
    data = work / "data.lattice"
    L = make_lattice.build(a.nx, a.ny)
    make_lattice.write(data, L)
    ndisc, nbeams = len(L["x"]), len(L["bonds"])

    load0 = os.getloadavg()
    t0 = time.time()
    best, allruns = {}, []
    for rep in range(a.repeats):          # interleave styles so drifting load hits both
        for n in a.ranks:
            for style in a.styles:
                r = run_case(style, n, data, a.steps, work, a.lmp, a.mpirun)
                if r["bonds"] is not None and r["bonds"] != nbeams:
                    raise RuntimeError(f"{style}: {r['bonds']} bonds read, expected {nbeams}")
                if not math.isfinite(r["ke_end"]) or r["ke_end"] > 1e-3:
                    raise RuntimeError(f"{style} n={n}: final KE {r['ke_end']} (blew up?)")
                r.update(style=style, ranks=n, repeat=rep)
                allruns.append(r)
                print(f"# {style:6s} np={n} rep={rep}: loop {r['loop']:.3f} s, "
                      f"Bond {r['Bond']:.3f} s, {r['cpu_pct']:.1f}% CPU, "
                      f"builds {r['builds']}", file=sys.stderr)
                key = (style, n)
                if key not in best:
                    best[key] = dict(r)
                else:
                    for k in ("loop", "Bond_cpu") + ROWS:
                        if k in r:
                            best[key][k] = min(best[key][k], r[k])
    wall = time.time() - t0

    rows = [fmt_row(s, n, best[(s, n)], nbeams, a.steps) for n in a.ranks for s in a.styles]
    builds = {(r["style"], r["ranks"]): r["builds"] for r in rows}
    for n in a.ranks:
        if len({builds[(s, n)] for s in a.styles}) != 1:
            raise RuntimeError(f"neighbour builds differ between styles at {n} ranks: {builds}")

    print(f"## icedem/beam vs bpm/rotational: {ndisc} discs, {nbeams} beams, {a.steps} steps, "
          f"min of {a.repeats} runs\n")
    print(f"machine: {os.cpu_count()} CPUs, {cpu_model()}; benchmark wall time {wall:.0f} s; "
          f"load average (1/5/15 min) before {' '.join(f'{x:.2f}' for x in load0)}, "
          f"after {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    print(table(rows))
    print()
    if "icedem" in a.styles and "bpm" in a.styles:
        print("| ranks | Bond time bpm / icedem | Bond CPU time bpm / icedem | "
              "loop time bpm / icedem |")
        print("|---|---|---|---|")
        for n in a.ranks:
            i, b = best[("icedem", n)], best[("bpm", n)]
            cpu = b.get("Bond_cpu", math.nan) / i.get("Bond_cpu", math.nan)
            print(f"| {n} | {b['Bond'] / i['Bond']:.2f} | {cpu:.2f} | "
                  f"{b['loop'] / i['loop']:.2f} |")
        print()
    print(f"neighbour builds per run: {sorted(set(builds.values()))}")
    if a.json:
        Path(a.json).write_text(json.dumps({"ndisc": ndisc, "nbeams": nbeams, "steps": a.steps,
                                            "rows": rows, "runs": allruns, "wall_s": wall},
                                           indent=1))


if __name__ == "__main__":
    main()
