#!/usr/bin/env python
"""Write data.lat for in.creep_m1_tau0.125: the 24 x 16 jittered lattice of
creeplib.py (seed 1; frozen floor row type 2, loaded platen row type 3).

    python make_data.py            # -> data.lat
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from creeplib import Params, make_lattice, write_data  # noqa: E402

if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "data.lat"
    write_data(out, make_lattice(Params(m=1.0)))
    print(f"wrote {out}")
