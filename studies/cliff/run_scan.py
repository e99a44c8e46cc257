#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Full cliff-stability scan (studies/cliff/README.md): examples/cliff/cliff_scan.py
for two tensile strengths (0.5 MPa on 24 disc rows across H, 1 MPa on 48 rows,
i.e. the same disc size of 5-7 m at the critical height), dry and wet
(D = sigma / (rho_i g)), two lattice seeds each, with the lattices' measured
tensile and compressive strengths; writes results.txt next to this script."""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
EXAMPLE = HERE.parents[1] / "examples" / "cliff"
sys.path.insert(0, str(EXAMPLE))

import cliff_scan  # noqa: E402

if __name__ == "__main__":
    sys.exit(cliff_scan.main(["--sigma", "5e5", "1e6", "--rows", "24", "48", "--water", "0", "1",
                              "--seeds", "1712", "1713", "--rtol", "0.02", "--strength",
                              "--out", str(HERE / "results.txt")] + sys.argv[1:]))
