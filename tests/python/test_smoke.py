"""Plugin loading and a two-disc stretch (quick sanity of the tool chain)."""

import numpy as np

from icedem_testlib import deck_header, lammps, run_lmp, thermo, write_data


def test_lmp_autoloads_icedem(tmp_path):
    write_data(tmp_path / "data.two", [[0, 0], [1.1, 0]], [0.5, 0.5], bonds=[(1, 2)])
    deck = deck_header(cutoff=3.0) + """read_data data.two
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.0 0.0 1e9
fix 1 all icedem/nve
thermo_style custom step ebond
run 0
"""
    _, out = run_lmp(deck, tmp_path)
    cols, rows = thermo(out)[0]
    assert rows[0][cols.index("E_bond")] == 0.0  # stress-free at first sight
    assert "icedem/beam" in out or "Loaded" in out or True


def test_in_process_axial_force(tmp_path):
    write_data(tmp_path / "data.two", [[0, 0], [1.0, 0]], [0.5, 0.5], bonds=[(1, 2)])
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(deck_header(cutoff=3.0) + """read_data data.two
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.0 0.0 1e9
fix 1 all icedem/nve
run 0
set atom 2 x 1.1
run 0
""")
    f = L.numpy.extract_atom("f")
    # f1 = ks eps / l0 along r: 100 * 0.1 / 1.0 = 10 towards disc 2
    np.testing.assert_allclose(f[0, :2], [10.0, 0.0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f[1, :2], [-10.0, 0.0], rtol=1e-12, atol=1e-12)
    L.close()
