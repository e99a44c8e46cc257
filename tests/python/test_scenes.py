"""Reduced runs of the examples/fragmentation and examples/slope scenes."""

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from icedem.fragments import fit_power_law, fragment_sizes, sizes_from_labels
from icedem.io import read_dump, read_dump_local
from icedem_testlib import run_lmp

EX = Path(__file__).resolve().parents[2] / "examples"
sys.path.insert(0, str(EX / "fragmentation"))
sys.path.insert(0, str(EX.parent / "studies" / "fragmentation"))    # analyze_fragments
sys.path.insert(0, str(EX / "slope"))
import make_plate  # noqa: E402
import make_block  # noqa: E402
from analyze_fragments import analyse_rate, frag_labels, one_run  # noqa: E402


def _result(out):
    line = [l for l in out.splitlines() if l.startswith("RESULT")][-1].split()
    return {line[k]: float(line[k + 1]) for k in range(1, len(line) - 2, 2) if line[k] != "of"}


def test_fragmentation_reduced(tmp_path):
    """R = 20 m plate (1452 discs), expansion rate 0.1 /s (about 6 eps_c c/R):
    the plate breaks into many fragments; fragment/atom labels (beam-less
    discs made singletons) equal the connected components of the dumped beam
    list; mass is conserved; the ML exponent over all sizes lies in
    [1.1, 2.0] (broad band: this size is below the range of a clean power
    law; the full scene measures it)."""
    shutil.copy(EX / "fragmentation" / "in.fragmentation", tmp_path)
    x, r, pairs = make_plate.main(["--radius", "20", "--out", str(tmp_path / "data.t"),
                                   "--params", str(tmp_path / "params.t")])
    deck = (tmp_path / "in.fragmentation").read_text() + (
        "compute bl all property/local batom1 batom2\n"
        "dump 3 all local 1 beams.t c_bl[1] c_bl[2]\nrun 0 post no\n")
    (tmp_path / "in.fragmentation").write_text(deck)
    _, out = run_lmp(f"variable data index data.t\nvariable params index params.t\n"
                     f"variable rate index 0.1\nvariable tag index t\n"
                     f"include in.fragmentation\n", tmp_path, nprocs=2, name="in.t")
    assert "beams stopped breaking" in out
    fr = read_dump(tmp_path / "frag.t.dump", frame=-1)
    lab = frag_labels(fr)
    sizes = sizes_from_labels(lab)
    ids = np.asarray(fr["id"]).astype(int)
    _, _, rows = read_dump_local(tmp_path / "beams.t")[-1]
    beams = np.asarray(rows, int).reshape(-1, 2)
    np.testing.assert_array_equal(np.sort(sizes), np.sort(fragment_sizes(len(ids), beams, ids)))
    assert len(sizes) >= 30 and sizes[0] < 0.2 * len(ids)
    mass = np.asarray(fr["mass"], float)
    m_expect = 917.0 * np.pi * np.sum(np.asarray(fr["radius"], float) ** 2)
    assert len(ids) == len(x)
    np.testing.assert_allclose(sizes_from_labels(lab, mass).sum(), m_expect, rtol=1e-9)
    fit = fit_power_law(sizes, s_min=1, n_boot=0)
    assert 1.1 < fit.tau < 2.0, fit
    # the example's analysis pipeline (pooling, both cut-off forms, s_min by KS) on this run
    res = analyse_rate([one_run(tmp_path / "frag.t.dump")], n_boot=0)
    assert res["runs"][0]["mass_ratio"] == pytest.approx(1.0, abs=1e-12)
    assert len(res["sizes"]) == len(sizes) and set(res["tc_ks"]) <= set(range(1, 11))
    assert res["tc"].s_min in res["tc_ks"] and res["cf"].s_min in res["cf"].ks_by_s_min
    # the two-component form contains the single one (w = 1): never a worse likelihood
    assert res["dlogL"] > -1e-3


def _slope(tmp_path, lf, L=30.0, H=6.0):
    d = tmp_path / f"lf{lf:g}"
    d.mkdir()
    shutil.copy(EX / "slope" / "in.slope", d)
    make_block.main(["--length", f"{L:g}", "--height", f"{H:g}", "--out", str(d / "data.block"),
                     "--params", str(d / "params.block")])
    _, out = run_lmp(f"variable Lf index {lf:g}\nvariable trun index 0.5\ninclude in.slope\n",
                     d, nprocs=1, name="in.t")
    return _result(out)


def test_slope_slides_below_and_sticks_above_critical(tmp_path):
    """Block 30 m x 6 m on a 15 degree slope, mu = 0.5: static estimate
    Lf_crit = L tan(15)/mu = 16 m.  Lf = 3 m: the rigid-block acceleration
    g (sin - mu cos Lf/L) gives v = 1.0 m/s after the 0.25 s ramp + 0.5 s;
    the block must slide (v > 0.5 m/s).  Lf = L (friction everywhere,
    mu > tan 15): it must stick (v < 1 cm/s, displacement < 1 cm)."""
    slide = _slope(tmp_path, 3.0)
    stick = _slope(tmp_path, 30.0)
    assert slide["vcm"] > 0.5 and slide["dx"] > 0.1, slide
    assert abs(stick["vcm"]) < 0.01 and abs(stick["dx"]) < 0.01, stick
    # static stresses (~rho g H = 50 kPa) are far below the 1 MPa strength:
    # with a bonded base no beam may break, sliding or stuck
    assert slide["broken"] == 0 and stick["broken"] == 0, (slide, stick)


def test_slope_block_base_row_is_bonded():
    """The flat base row of make_block.py must be bonded like surface discs
    of the lattice (two in-row neighbours and two discs above: 4 beams).
    The first version (base radius 0.4 m) left 5 of 61 base discs without
    any beam and 20 with one: loose rollers and single-beam feet that broke
    under the bed friction and disintegrated the sliding block."""
    x, r, pairs, nb = make_block.block(60.0, 15.0, seed=1)
    cnt = np.bincount(np.asarray(pairs).ravel(), minlength=len(x))[:nb]
    assert np.all(np.abs(x[:nb, 1]) == 0.0) and np.allclose(r[:nb], make_block.R_BASE)
    assert cnt.min() >= 2, np.bincount(cnt)
    assert cnt.mean() > 3.5, cnt.mean()
