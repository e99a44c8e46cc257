# SPDX-License-Identifier: GPL-2.0-or-later
"""icedem.analysis classes take an MDAnalysis AtomGroup (issue 13), and a
Universe as before: a synthetic 3-frame dump of 12 discs of two types
(with and without z), the results for ``u.select_atoms("type 2")`` against
the same quantities computed by hand from icedem.io.read_dump."""

import numpy as np
import pytest

N, NFR = 12, 3


def write_dump(path, with_z):
    rng = np.random.default_rng(7)
    out = []
    for k in range(NFR):
        x = rng.uniform(0, 10, N)
        y = rng.uniform(-5, 5, N)
        vx = 2.0 * y + k
        r = np.full(N, 0.5) + 0.01 * np.arange(N)
        frag = np.where(np.arange(N) < 4, 1, np.where(np.arange(N) < 9, 5, 0))
        if k == 2:
            frag[4:6] = 20        # fragment 5 splits
        types = 1 + (np.arange(N) % 2)
        cols = "id type x y z radius vx c_frag" if with_z else "id type x y radius vx c_frag"
        out.append(f"ITEM: TIMESTEP\n{10 * k}\nITEM: NUMBER OF ATOMS\n{N}\n"
                   f"ITEM: BOX BOUNDS pp pp pp\n0 10\n-5 5\n-0.5 0.5\nITEM: ATOMS {cols}\n")
        for i in range(N):
            z = " 0" if with_z else ""
            out.append(f"{i + 1} {types[i]} {float(x[i])!r} {float(y[i])!r}{z} {float(r[i])!r} {float(vx[i])!r} "
                       f"{frag[i]}\n")
    path.write_text("".join(out))
    return path


@pytest.mark.parametrize("with_z", [True, False], ids=["xyz", "xy"])
def test_atomgroup_and_universe(tmp_path, with_z):
    from icedem import io
    from icedem.analysis import FragmentAnalysis, PackingAnalysis, ProfileAnalysis
    from icedem.fragments import sizes_from_labels
    from icedem.lattice import packing_fraction

    p = write_dump(tmp_path / "d.dump", with_z)
    frames = io.read_dump(p)
    u = io.universe(p)
    ag = u.select_atoms("type 2")
    sel = frames[0]["type"] == 2
    assert ag.n_atoms == int(sel.sum()) == N // 2

    fa = FragmentAnalysis(ag).run()
    for k, fr in enumerate(frames):
        np.testing.assert_array_equal(fa.results.sizes[k], sizes_from_labels(fr["c_frag"][sel]))
    fu = FragmentAnalysis(u).run()
    fall = FragmentAnalysis(u.atoms).run()
    for a, b, fr in zip(fu.results.sizes, fall.results.sizes, frames):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, sizes_from_labels(fr["c_frag"]))
    assert list(fu.results.steps) == [0, 10, 20]

    pa = PackingAnalysis(ag, area=50.0).run()
    np.testing.assert_allclose(pa.results.packing_fraction,
                               [packing_fraction(fr["radius"][sel], 50.0) for fr in frames],
                               rtol=1e-12)
    pu = PackingAnalysis(u).run()
    np.testing.assert_allclose(pu.results.packing_fraction,
                               [packing_fraction(fr["radius"], 100.0) for fr in frames],
                               rtol=1e-6)

    edges = np.linspace(-5, 5, 3)
    pr = ProfileAnalysis(ag, value="vx", coordinate="y", bins=edges).run()
    yy = np.concatenate([fr["y"][sel] for fr in frames])
    vv = np.concatenate([fr["vx"][sel] for fr in frames])
    k = np.clip(np.searchsorted(edges, yy, side="right") - 1, 0, 1)
    want = [vv[k == b].mean() for b in range(2)]
    np.testing.assert_allclose(pr.results.mean, want, rtol=1e-5)
    assert pr.results.count.sum() == len(yy)
    # a mask over the group's atoms
    mask = np.arange(ag.n_atoms) < 3
    pm = ProfileAnalysis(ag, value="vx", coordinate="y", bins=edges, select=mask).run()
    assert pm.results.count.sum() == 3 * NFR


def test_bad_argument():
    from icedem.analysis import FragmentAnalysis

    with pytest.raises(TypeError, match="AtomGroup or Universe"):
        FragmentAnalysis("dump.glacier")
