#!/usr/bin/env python
"""Write data.lat for in.slab_ny48: the slab of slablib.py with 48 rows
(frozen bed row + N = 47 mobile rows), 24 discs periodic in x, lattice seed 1.

    python make_data.py            # -> data.lat
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from slablib import Slab, params  # noqa: E402
from creeplib import make_lattice, write_data  # noqa: E402  (slablib puts examples/creep on the path)

if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "data.lat"
    write_data(out, make_lattice(params(Slab(ny=48))))
    print(f"wrote {out}")
