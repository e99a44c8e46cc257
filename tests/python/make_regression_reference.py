#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Make the reference data of tests/python/test_regression_styles.py.

    .venv/bin/python tests/python/make_regression_reference.py [--force] [VARIANT ...]

Runs every style variant of regression_lib.VARIANTS (or the ones named) with
the installed plugin on one MPI rank and writes
tests/python/reference_data/<variant>.yaml.  An existing file is kept unless
--force is given: the numbers are the reference, and making them again
only belongs in a commit that says why the numbers changed.

Before writing, the runs are checked to be worth a reference: no beam broke
(every section lists all beams), beams are stretched, compressed and bent
(some end rotations beyond the small-angle series), discs overlap, and the
numbers restart gives equal the numbers the run ended with.
"""

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import regression_lib as R  # noqa: E402


def _nbonds(data):
    for line in data.splitlines():
        if line.strip().endswith(" bonds"):
            return int(line.split()[0])
    raise ValueError("no bond count in the data file")


def check(name, kind, data, res):
    """Assert that the runs test something; raise AssertionError if not."""
    g0 = R.to_array(res["init_global"])[0]
    assert g0[0] > 0.0, f"{name}: no energy at init"
    if kind == "bond":
        nb = _nbonds(data)
        for s in ("init_local", "run_local", "restart_local"):
            assert len(res[s]) == nb, f"{name}: {s} has {len(res[s])} beams of {nb}: broken?"
        loc = R.to_array(res["init_local"])
        c = {n: k for k, n in enumerate(R.BOND_LOCAL)}
        assert loc[:, c["strain"]].max() > 0.01 and loc[:, c["strain"]].min() < -0.01
        th = np.abs(loc[:, [c["theta1"], c["theta2"]]])
        assert th.max() > np.arcsin(1.0 / 8.0), "no end rotation beyond the series range"
        assert (th < np.arcsin(1.0 / 8.0)).sum() > len(loc), "few small end rotations"
    else:
        atoms = R.to_array(res["init_atoms"])
        assert (atoms[:, R.ATOM_INIT.index("c_eatom")] > 0).sum() > 10, "few contacts"
        if res["init_local"]:
            loc = R.to_array(res["init_local"])
            assert (loc[:, R.PAIR_LOCAL.index("eng")] > 0).sum() > 10
    # restart: run 0 after read_restart gives the forces the run ended with
    run = R.to_array(res["run_atoms"])
    rst = R.to_array(res["restart_atoms"])
    cols = [R.ATOM_RUN.index(n) for n in R.ATOM_INIT]
    assert np.array_equal(run[:, cols], rst), f"{name}: restart forces differ from the run's"
    assert res["run_global"] == res["restart_global"], f"{name}: restart globals differ"


def lammps_version():
    from icedem.runtime import lammps
    lmp = lammps()
    try:
        return int(lmp.version())
    finally:
        lmp.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("variants", nargs="*", help="variants to make (default: all)")
    ap.add_argument("--force", action="store_true", help="overwrite existing files")
    args = ap.parse_args(argv)
    names = args.variants or list(R.VARIANTS)
    R.REFDIR.mkdir(exist_ok=True)
    version = lammps_version()
    with tempfile.TemporaryDirectory(prefix="icedem_ref_") as tmp:
        for name in names:
            kind, styles = R.VARIANTS[name]
            path = R.ref_path(name)
            if path.exists() and not args.force:
                print(f"{path.name}: exists, kept (--force to overwrite)")
                continue
            data, deform = R.make_system(kind)
            res = R.run_variant(kind, styles, data, deform, Path(tmp) / name,
                                local=name not in R.LOCAL_OFF)
            check(name, kind, data, res)
            R.write_reference(path, name, kind, styles, data, deform, res, version)
            print(f"{path.name}: written")


if __name__ == "__main__":
    main()
