#!/usr/bin/env python3
"""Whole-run speed and memory of ICEDEM against LAMMPS BPM at several sizes.

For each lattice size (make_lattice.py: nx*ny discs, 3 beams per disc) and
rank count, runs in.icedem (icedem/beam + icedem/nve), in.bpm
(bpm/rotational + nve/bpm/sphere) and in.bpmspring (bpm/spring +
nve/bpm/sphere) on the same data file with the same pair style, neighbour
and comm settings.  Reports disc-steps/s, ns per beam-step, the LAMMPS timer
rows, LAMMPS' own memory estimate and the measured peak resident memory
(sum over ranks), and the parallel efficiency 1 -> 2 ranks.

    .venv/bin/python bench/run_scaling.py [--sizes 100 316 1000] [--ranks 1 2]
                                          [--disc-steps 4e8] [--repeats 1]

--sizes are nx = ny (rounded to even): 100 -> 1e4, 316 -> 1e5, 1000 -> 1e6
discs.  Steps per run = disc-steps / discs (at least 20, rounded to 10).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import make_lattice  # noqa: E402
from run_bench import parse_log, cpu_model  # noqa: E402

DECKS = {"icedem": "in.icedem", "bpm/rotational": "in.bpm", "bpm/spring": "in.bpmspring"}

# run a command and report the peak RSS of its process tree (sum of ranks)
WRAP = r"""
import os, subprocess, sys, threading, time
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
peak = [0]
def tree(root):
    # PIDs of root and all its descendants (from /proc/*/stat)
    parent = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                f = open(f"/proc/{d}/stat").read()
                parent[int(d)] = int(f[f.rindex(")") + 2:].split()[1])
            except (OSError, ValueError):
                pass
    out, todo = set(), [root]
    while todo:
        q = todo.pop()
        out.add(q)
        todo += [c for c, pp in parent.items() if pp == q and c not in out]
    return out
def watch():
    while p.poll() is None:
        tot = 0
        for pid in tree(p.pid):
            try:
                for line in open(f"/proc/{pid}/status"):
                    if line.startswith("VmRSS:"):
                        tot += int(line.split()[1])
            except OSError:
                pass
        peak[0] = max(peak[0], tot)
        time.sleep(0.2)
t = threading.Thread(target=watch, daemon=True); t.start()
out = p.communicate()[0]
t.join(timeout=1)
sys.stdout.write(out)
sys.stdout.write(f"\nPEAK_RSS_KB {peak[0]}\n")
sys.exit(p.returncode)
"""


def run(deck, nprocs, data, steps, work, lmp, mpirun):
    cmd = [lmp, "-in", str(HERE / DECKS[deck]), "-var", "data", str(data), "-var", "steps",
           str(steps), "-nocite", "-log", "none"]
    if nprocs > 1:
        cmd = [mpirun, "-np", str(nprocs)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run([sys.executable, "-c", WRAP] + cmd, cwd=work, capture_output=True,
                       text=True, env=env)
    text = p.stdout + p.stderr
    if p.returncode != 0 or re.search(r"^ERROR", text, re.M):
        raise RuntimeError(f"{deck} np={nprocs} failed:\n{text[-3000:]}")
    r = parse_log(text)
    m = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| (\S+) \| (\S+) Mbytes",
                  text)
    r["lammps_mb_per_rank"] = float(m.group(1)) if m else float("nan")
    r["peak_rss_mb"] = int(re.search(r"PEAK_RSS_KB (\d+)", text).group(1)) / 1024.0
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 316, 1000])
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--decks", nargs="+", default=list(DECKS), choices=list(DECKS))
    ap.add_argument("--disc-steps", type=float, default=4e8)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--lmp", default=str(ROOT / ".venv/bin/lmp"))
    ap.add_argument("--mpirun", default=str(ROOT / ".venv/bin/mpirun"))
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)

    tmp = tempfile.TemporaryDirectory(prefix="icedem-scaling-")
    work = Path(tmp.name)
    rows = []
    t0 = time.time()
    load0 = os.getloadavg()
    for n in a.sizes:
        n += n % 2
        data = work / f"data.{n}"
        L = make_lattice.build(n, n)
        make_lattice.write(data, L)
        ndisc, nbeam = len(L["x"]), len(L["bonds"])
        del L
        steps = max(20, int(round(a.disc_steps / ndisc / 10.0)) * 10)
        for nprocs in a.ranks:
            for deck in a.decks:
                best = None
                for _ in range(a.repeats):
                    r = run(deck, nprocs, data, steps, work, a.lmp, a.mpirun)
                    if best is None or r["loop"] < best["loop"]:
                        best = r
                r = best
                row = {"deck": deck, "discs": ndisc, "beams": nbeam, "ranks": nprocs,
                       "steps": steps, "loop": r["loop"],
                       "disc_steps_s": ndisc * steps / r["loop"],
                       "ns_beam_step": r["Bond"] / (nbeam * steps) * 1e9,
                       "Bond": r["Bond"], "Pair": r["Pair"], "Neigh": r["Neigh"],
                       "Comm": r["Comm"], "Modify": r.get("Modify", float("nan")),
                       "Other": r.get("Other", float("nan")),
                       "cpu_pct": r.get("cpu_pct", float("nan")),
                       "lammps_mb": r["lammps_mb_per_rank"] * nprocs,
                       "peak_rss_mb": r["peak_rss_mb"]}
                rows.append(row)
                print(f"# {deck:15s} {ndisc:8d} discs np={nprocs}: {row['loop']:.2f} s, "
                      f"{row['disc_steps_s']:.3e} disc-steps/s, RSS {row['peak_rss_mb']:.0f} MB",
                      file=sys.stderr)
        data.unlink()

    print(f"machine: {os.cpu_count()} CPUs, {cpu_model()}; wall {time.time() - t0:.0f} s; "
          f"load before {load0[0]:.2f}, after {os.getloadavg()[0]:.2f}\n")
    print("| discs | ranks | deck | steps | loop (s) | %CPU | disc-steps/s | ns/beam-step (Bond) | "
          "Bond | Pair | Neigh | Comm | Modify | LAMMPS mem (MB, all ranks) | peak RSS (MB, all ranks) |")
    print("|" + "---|" * 15)
    for r in rows:
        print(f"| {r['discs']} | {r['ranks']} | {r['deck']} | {r['steps']} | {r['loop']:.2f} | "
              f"{r['cpu_pct']:.0f} | "
              f"{r['disc_steps_s']:.3e} | {r['ns_beam_step']:.1f} | {r['Bond']:.2f} | "
              f"{r['Pair']:.2f} | {r['Neigh']:.2f} | {r['Comm']:.2f} | {r['Modify']:.2f} | "
              f"{r['lammps_mb']:.0f} | {r['peak_rss_mb']:.0f} |")
    print()
    print("| discs | ranks | icedem disc-steps/s | vs bpm/rotational | vs bpm/spring | "
          "parallel efficiency 1->2 (icedem) | %CPU (icedem) | same from CPU time |")
    print("|---|---|---|---|---|---|---|---|")
    by = {(r["deck"], r["discs"], r["ranks"]): r for r in rows}
    for r in rows:
        if r["deck"] != "icedem":
            continue
        k = (r["discs"], r["ranks"])
        rot = by.get(("bpm/rotational",) + k)
        spr = by.get(("bpm/spring",) + k)
        one = by.get(("icedem", r["discs"], 1))
        eff = (one["loop"] / (r["loop"] * r["ranks"])) if one else float("nan")
        # the same with loop CPU time (loop x %CPU): less sensitive to other jobs
        effc = (one["loop"] * one["cpu_pct"] / (r["loop"] * r["cpu_pct"] * r["ranks"])
                if one else float("nan"))
        print(f"| {r['discs']} | {r['ranks']} | {r['disc_steps_s']:.3e} | "
              f"{(rot['loop'] / r['loop']) if rot else float('nan'):.2f}x | "
              f"{(spr['loop'] / r['loop']) if spr else float('nan'):.2f}x | {eff:.2f} | "
              f"{r['cpu_pct']:.0f} | {effc:.2f} |")
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
