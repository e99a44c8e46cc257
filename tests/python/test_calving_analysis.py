# SPDX-License-Identifier: GPL-2.0-or-later
"""icedem.calving (issue 15, items 5 and 6): front position, calving events
grouped by a time window, waiting times, power-law and exponential fits
with bootstrap errors, and the ``icedem calving`` command, on synthetic
frames with known events (no LAMMPS)."""

import json

import numpy as np
import pytest
from scipy import stats

from icedem import calving, cli, fragments, io

DT = 0.01          # time step (s)
EVERY = 100        # steps between frames: dump interval 1 s


def _frames(labels, x=None, y=None, r=None, nb=None):
    """DumpFrames from per-frame label lists (frame k at step EVERY k)."""
    out = []
    for k, lab in enumerate(labels):
        n = len(lab)
        data = {"id": np.arange(1, n + 1, dtype=float), "c_frag": np.array(lab, float),
                "x": np.arange(n, dtype=float) if x is None else np.asarray(x[k], float),
                "y": np.zeros(n) if y is None else np.asarray(y[k], float),
                "radius": np.full(n, 0.5) if r is None else np.asarray(r, float)}
        if nb is not None:
            data["c_nb"] = np.asarray(nb[k], float)
        out.append(io.DumpFrame(EVERY * k, np.zeros((3, 2)), list(data), data))
    return out


# 30 discs, one frame per second.  Body label 1; disc 30 is loose (label 0)
# from the start and never counts.
def _history():
    n = 30
    lab = np.ones(n, int)
    lab[29] = 0
    frames = [lab.copy()]
    for k in range(1, 14):
        lab = lab.copy()
        if k == 2:
            lab[0:5] = 7         # piece A: discs 1-5 leave (t = 2)
        if k == 3:
            lab[5:8] = 9         # piece B: discs 6-8 leave 1 s later (same event, window 1.5)
        if k == 6:
            lab[9] = 0           # disc 10 loses all its beams: a one-disc piece (t = 6)
        if k == 7:
            lab[0:5] = 1         # piece A re-joins the body (beams re-created)
        if k == 9:
            lab[0:5] = 7         # A leaves again with 4 new discs 11-14: only those count
            lab[10:14] = 7
        if k == 12:
            lab[14:20] = 3       # piece C: discs 15-20 (t = 12)
        frames.append(lab.copy())
    return frames


R = 0.4 + 0.02 * np.arange(30)          # radii, to check the areas


def test_event_detection_on_a_synthetic_series():
    fr = _frames(_history(), r=R)
    pieces = calving.detachments(fr, DT)
    # every detachment, at the frame it is first seen; A's return at t = 9 is
    # its 4 new discs only; the loose disc 30 never counts
    assert pieces["time"].tolist() == [2.0, 3.0, 6.0, 9.0, 12.0]
    assert pieces["size"].tolist() == [5, 3, 1, 4, 6]
    assert pieces["key"][2] == -11                 # disc 10 without beams: key -1 - id
    area = np.pi * R ** 2
    np.testing.assert_allclose(pieces["weight"], [area[0:5].sum(), area[5:8].sum(), area[9],
                                                  area[10:14].sum(), area[14:20].sum()])

    ev = calving.group_events(pieces, window=1.5)
    # A and B, 1 s apart, are one event of 8 discs in 2 pieces
    assert ev["time"].tolist() == [2.0, 6.0, 9.0, 12.0]
    assert ev["t_end"].tolist() == [3.0, 6.0, 9.0, 12.0]
    assert ev["size"].tolist() == [8, 1, 4, 6]
    assert ev["n_pieces"].tolist() == [2, 1, 1, 1]
    assert ev["largest_piece"].tolist() == [5, 1, 4, 6]
    np.testing.assert_allclose(ev["area"][0], area[0:8].sum())
    assert ev["step"].tolist() == [200, 600, 900, 1200]
    np.testing.assert_allclose(calving.waiting_times(ev), [4.0, 3.0, 3.0])

    # the minimum event size drops the one-disc event after grouping
    ev2 = calving.group_events(pieces, window=1.5, min_size=2)
    assert ev2["size"].tolist() == [8, 4, 6]
    np.testing.assert_allclose(calving.waiting_times(ev2), [7.0, 3.0])


def test_window_grouping_bins():
    """grouping='bins': consecutive windows from the first frame, pieces at
    2, 3, 6, 9, 12 s (sizes 5, 3, 1, 4, 6)."""
    pieces = calving.detachments(_frames(_history()), DT)
    # windows of 3 s: [0, 3) holds 2 s; [3, 6) holds 3 s; [6, 9): 6 s; [9, 12): 9 s; [12, 15): 12 s
    ev = calving.group_events(pieces, 3.0, grouping="bins")
    assert ev["time"].tolist() == [2.0, 3.0, 6.0, 9.0, 12.0]
    # windows of 4 s: [0, 4) = 2 + 3 s, [4, 8) = 6 s, [8, 12) = 9 s, [12, 16) = 12 s
    ev = calving.group_events(pieces, 4.0, grouping="bins")
    assert ev["size"].tolist() == [8, 1, 4, 6] and ev["n_pieces"].tolist() == [2, 1, 1, 1]
    # a chain of 4 s joins everything; bins do not
    assert len(calving.group_events(pieces, 4.0)) == 1
    # a window of 10 s: [0, 10) and [10, 20)
    assert calving.group_events(pieces, 10.0, grouping="bins")["size"].tolist() == [13, 6]
    with pytest.raises(ValueError, match="grouping"):
        calving.group_events(pieces, 1.0, grouping="windows")


def test_window_grouping_single_linkage():
    pieces = calving.detachments(_frames(_history()), DT)
    # a window shorter than the dump interval: every frame its own event
    assert calving.group_events(pieces, 0.5)["size"].tolist() == [5, 3, 1, 4, 6]
    # a gap equal to the window joins (2 -> 3 -> ... 6 is 3 s): one chain 2 .. 12 s
    one = calving.group_events(pieces, 3.0)
    assert len(one) == 1 and one["size"][0] == 19 and one["t_end"][0] == 12.0
    # 2.5 s: 2 and 3 join, 6 | 9 | 12 stay apart
    assert calving.group_events(pieces, 2.5)["time"].tolist() == [2.0, 6.0, 9.0, 12.0]
    # debris (pieces below min_piece) is left out before grouping: without the
    # one-disc piece at 6 s the 3 s chain breaks between 3 and 9 s
    no_debris = calving.group_events(pieces, 3.0, min_piece=2)
    assert no_debris["time"].tolist() == [2.0, 9.0]
    assert no_debris["size"].tolist() == [8, 10]
    with pytest.raises(ValueError, match="window"):
        calving.group_events(pieces, -1.0)


def _block(nx=20, ny=10, x0=0.0, r=0.5):
    x, y = np.meshgrid(np.arange(nx) * 2 * r + x0, np.arange(ny) * 2 * r)
    return x.ravel(), y.ravel()


def test_front_position_on_a_synthetic_body():
    x, y = _block()                      # body: x = 0 .. 19, y = 0 .. 9, r = 0.5
    # a single disc sticking out at x = 25 in one row, still part of the body
    x = np.append(x, 25.0)
    y = np.append(y, 5.0)
    # a berg further out (its own fragment) and a loose disc (label 0)
    bx, by = _block(4, 4, x0=40.0)
    x = np.concatenate([x, bx, [60.0]])
    y = np.concatenate([y, by, [1.0]])
    lab = np.concatenate([np.ones(201), np.full(16, 5), [0]])
    fr = _frames([lab], x=[x], y=[y], r=np.full(len(x), 0.5))[0]
    assert calving.body_mask(fr).sum() == 201
    # median of the band fronts: the face at 19 + r, not the protruding disc
    assert calving.front_position(fr) == pytest.approx(19.5)
    assert calving.front_position(fr, band=1.0) == pytest.approx(19.5)
    # an overhang above the water line (rows y >= 6 reach x = 23)
    ox, oy = np.meshgrid(np.arange(20, 24.0), np.arange(6, 10.0))
    x2 = np.concatenate([x, ox.ravel()])
    y2 = np.concatenate([y, oy.ravel()])
    lab2 = np.concatenate([lab, np.ones(16)])
    fr2 = _frames([lab2], x=[x2], y=[y2], r=np.full(len(x2), 0.5))[0]
    assert calving.front_position(fr2, water=5.5, band=1.0) == pytest.approx(23.5)
    assert calving.front_position(fr2, water=100.0) != calving.front_position(fr2, water=100.0)
    with pytest.raises(ValueError, match="band"):
        calving.front_position(fr, band=0.0)
    with pytest.raises(ValueError, match="reach"):
        calving.front_position(fr, reach=-1.0)
    # a glacier thicker upstream: its top rows (y >= 10) end at x = 40 of a
    # 200-long body whose cliff (y < 10) is at x = 199.5; above the water at
    # y = 5.5 the three upper bands of height 2 would put the median at 40.5
    gx, gy = _block(200, 10)
    ux, uy = _block(41, 6)
    x3 = np.concatenate([gx, ux])
    y3 = np.concatenate([gy, uy + 10.0])
    fr3 = _frames([np.ones(len(x3))], x=[x3], y=[y3], r=np.full(len(x3), 0.5))[0]
    assert calving.front_position(fr3, water=5.5, band=2.0) == pytest.approx(199.5)
    assert calving.front_position(fr3, water=5.5, band=2.0, reach=np.inf) == pytest.approx(40.5)

    # a body advancing at 0.3 per s with a calving at t = 5 s that cuts 3
    # columns off the front: the series follows both
    frames = []
    for k in range(10):
        bx, by = _block()
        bx = bx + 0.3 * k
        lab = np.ones(len(bx))
        if k >= 5:
            lab[(np.arange(len(bx)) % 20) >= 17] = 2
        frames.append((lab, bx, by))
    fr = _frames([f[0] for f in frames], x=[f[1] for f in frames], y=[f[2] for f in frames])
    s = calving.front_series(fr, DT)
    expect = 19.5 + 0.3 * np.arange(10) - 3.0 * (np.arange(10) >= 5)
    np.testing.assert_allclose(s["front"], expect)
    np.testing.assert_allclose(s["time"], np.arange(10.0))
    assert s["body"].tolist() == [200] * 5 + [170] * 5
    # the event's front drop: 3 columns less the 0.3 advance of the interval
    res = calving.analyze_calving(fr, DT, window=0.5, n_boot=0)
    assert res.events["size"].tolist() == [30]
    assert res.events["front_drop"][0] == pytest.approx(2.7)


def test_size_bootstrap_on_a_known_power_law():
    rng = np.random.default_rng(5)
    tau, n = 2.5, 400
    s = (1 - rng.random(n)) ** (-1 / (tau - 1))          # continuous power law, s_min = 1
    f = calving.bootstrap_power_law(s, s_min=1.0, n_boot=1000, seed=1)
    assert f.s_min_rule == "fixed" and f.n_tail == n and not f.discrete
    # the MLE is the closed form; the truth within 3 bootstrap errors
    assert f.tau == pytest.approx(1 + n / np.log(s).sum())
    assert abs(f.tau - tau) < 3 * f.tau_se
    # the bootstrap error is the analytic MLE error (tau - 1)/sqrt(n)
    assert f.tau_se_mle == pytest.approx((f.tau - 1) / np.sqrt(n))
    assert 0.85 < f.tau_se / f.tau_se_mle < 1.15
    assert f.tau_se == pytest.approx(f.tau_se_fixed)
    # the 90 % percentile interval is about +- 1.645 standard errors
    assert f.tau_lo < f.tau < f.tau_hi
    assert (f.tau_hi - f.tau_lo) / (2 * 1.645 * f.tau_se) == pytest.approx(1.0, abs=0.15)

    # discrete sizes (Zipf, s_min = 1) with s_min chosen by KS each resample
    z = stats.zipf.rvs(2.2, size=300, random_state=3).astype(float)
    g = calving.bootstrap_power_law(z, n_boot=200, seed=2)
    assert g.discrete and g.s_min_rule == "ks"
    assert abs(g.tau - 2.2) < 3 * g.tau_se
    # the likelihood ratio favours the power law over an exponential, significantly
    assert f.lr_exp > 0 and f.lr_exp_p < 0.01
    assert g.lr_exp > 0 and g.lr_exp_p < 0.01
    # and the exponential for exponential sizes (discrete: geometric)
    e = calving.bootstrap_power_law(1 + rng.geometric(0.1, 300) - 1.0, s_min=1, n_boot=0)
    assert e.lr_exp < 0 and e.lr_exp_p < 0.01
    ec = calving.bootstrap_power_law(1 + rng.exponential(5.0, 300), s_min=1.0, n_boot=0)
    assert ec.lr_exp < 0 and ec.lr_exp_p < 0.01
    # a resampled tail all at s_min (no finite MLE) is left out, not an infinite error
    deg = np.r_[np.ones(16), [1.5, 2.0, 4.0, 9.0]]
    with np.errstate(all="raise"):
        d = calving.bootstrap_power_law(deg, s_min=1.0, discrete=False, n_boot=1000, seed=3)
    assert np.isfinite(d.tau_se) and d.n_boot < 1000
    # re-choosing s_min can only add spread (tolerance for the resampling noise)
    assert g.tau_se >= 0.8 * g.tau_se_fixed
    assert g.s_min_lo <= g.s_min <= g.s_min_hi


def test_waiting_time_fit():
    rng = np.random.default_rng(11)
    w, mean_ex, n = 0.5, 2.0, 500
    waits = w + rng.exponential(mean_ex, n)
    f = calving.fit_waiting_times(waits, shift=w, n_boot=1000, seed=4)
    assert f.rate == pytest.approx(1 / (waits.mean() - w))
    assert abs(f.rate - 1 / mean_ex) < 3 * f.rate_se
    # bootstrap error of the mean = std/sqrt(n)
    assert f.mean_se == pytest.approx(waits.std() / np.sqrt(n), rel=0.12)
    assert f.mean_lo < f.mean < f.mean_hi
    assert f.cv_excess == pytest.approx(1.0, abs=0.12)        # Poisson
    assert f.cv < f.cv_excess
    assert f.ks < 1.36 / np.sqrt(n)
    # nearly periodic calving: CV ~ 0, far from exponential
    per = calving.fit_waiting_times(3.0 + 0.05 * rng.standard_normal(50), n_boot=100)
    assert per.cv < 0.03 and per.ks > 0.4
    with pytest.raises(ValueError, match="at least 2"):
        calving.fit_waiting_times([1.0])


def test_poisson_pieces_grouped():
    """Pieces from a Poisson stream grouped by a window: every waiting time
    exceeds the window, and the mean excess above the window is the
    stream's mean gap (memoryless)."""
    rng = np.random.default_rng(2)
    t = np.cumsum(rng.exponential(1.0, 3000))
    pieces = np.zeros(len(t), calving.PIECE_DTYPE)
    pieces["time"] = t
    pieces["size"] = 1
    ev = calving.group_events(pieces, 0.3)
    wt = calving.waiting_times(ev)
    assert wt.min() > 0.3
    # an event lasts over its chain of gaps <= 0.3, so wait - 0.3 - duration ~ Exp(1)
    excess = wt - 0.3 - (ev["t_end"] - ev["time"])[:-1]
    assert excess.mean() == pytest.approx(1.0, abs=3 / np.sqrt(len(excess)))
    assert ev["size"].sum() == len(t)


# ---------------------------------------------------------------------------
# the CLI end to end on a synthetic dump

HEADER = ("ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff pp\n"
          "0 120\n0 20\n-0.5 0.5\nITEM: ATOMS id type x y z radius vx vy c_frag c_nb\n")


def _synthetic_run(tmp_path, n_events=24, seed=9):
    """A 60 x 15 block; at known frames a known number of discs leaves the
    front (the discs of largest x first) and drifts away as one fragment."""
    rng = np.random.default_rng(seed)
    nx, ny = 60, 15
    x, y = np.meshgrid(np.arange(nx) + 0.5, np.arange(ny) + 0.5)
    x, y = x.ravel(), y.ravel()
    n = len(x)
    order = np.lexsort((y, -x))                 # front column first
    sizes = np.minimum(stats.zipf.rvs(1.8, size=n_events, random_state=seed), 25)
    gaps = 1 + rng.geometric(0.4, n_events)     # frames between events (>= 2)
    ev_frames = np.cumsum(gaps)
    n_frames = int(ev_frames[-1]) + 3
    lab = np.ones(n, int)
    gone = np.zeros(n, int) - 1                # frame a disc left
    nb0 = np.full(n, 6)
    used = 0
    text = []
    for k in range(n_frames):
        hit = np.nonzero(ev_frames == k)[0]
        for e in hit:
            d = order[used:used + sizes[e]]
            used += sizes[e]
            lab[d] = 100 + e
            gone[d] = k
        xs = x + np.where(gone >= 0, 3.0 * (k - gone + 1), 0.0)
        nb = np.where(gone >= 0, 2, nb0)
        rows = [HEADER.format(step=EVERY * k, n=n)]
        for i in range(n):
            rows.append(f"{i + 1} 1 {xs[i]:.4f} {y[i]:.4f} 0 0.5 0 0 {lab[i]} {nb[i]}\n")
        text.append("".join(rows))
    dump = tmp_path / "dump.synth"
    dump.write_text("".join(text))
    brk = tmp_path / "breaks.synth"
    brk.write_text("ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS ff ff pp\n"
                   "0 120\n0 20\n-0.5 0.5\nITEM: ENTRIES step id1 id2 x y energy mode\n"
                   "95 1 2 59 1 0.1 1\n99 3 4 59 2 0.2 3\n")
    return dump, brk, sizes, ev_frames


def test_cli_end_to_end(tmp_path, capsys):
    dump, brk, sizes, ev_frames = _synthetic_run(tmp_path)
    out = tmp_path / "out"
    rc = cli.main(["calving", str(dump), "--events", str(brk), "--dt", str(DT), "--window",
                   "0.5", "--out", str(out), "--bootstrap", "100", "--frames", "0", "-1",
                   "--every", "4"])
    text = capsys.readouterr().out
    assert rc == 0
    for name in ("front.png", "events.png", "sizes.png", "waiting_times.png",
                 "snapshots_fragment.png", "snapshots_damage.png", "calving.gif",
                 "results.json"):
        assert (out / name).stat().st_size > 1000, name
    res = json.loads((out / "results.json").read_text())
    # the known events: times, sizes, waiting times
    assert res["events"]["size"] == sizes.tolist()
    np.testing.assert_allclose(res["events"]["time"], ev_frames * EVERY * DT)
    np.testing.assert_allclose(res["waiting_times"], np.diff(ev_frames) * EVERY * DT)
    assert res["numbers"]["events"] == len(sizes)
    assert res["numbers"]["calved_discs"] == int(sizes.sum())
    np.testing.assert_allclose(res["numbers"]["calved_area"], sizes.sum() * np.pi * 0.25)
    assert res["numbers"]["breaks"] == 2
    assert res["numbers"]["breaks_by_mode"] == {"tension": 1, "compression": 0, "bending": 1}
    # the fit is fragments.fit_power_law of the true sizes
    fit = fragments.fit_power_law(sizes, discrete=True, n_boot=0, min_tail=10)
    assert res["size_fit"]["tau"] == pytest.approx(fit.tau)
    assert res["size_fit"]["s_min"] == fit.s_min
    assert res["size_fit"]["tau_se"] > 0
    w = np.diff(ev_frames) * EVERY * DT
    assert res["wait_fit"]["mean"] == pytest.approx(w.mean())
    assert res["wait_fit"]["cv"] == pytest.approx(w.std(ddof=1) / w.mean())
    # front: the face at 60 until the first event, then it recedes
    assert res["front"]["front"][0] == pytest.approx(60.0)
    assert res["front"]["front"][-1] < 60.0
    assert res["snapshot_frames"] == [0, -1]
    assert "calving events (window 0.5 s" in text and "tau = " in text

    # errors: one line, status 2
    rc = cli.main(["calving", str(dump), "--dt", "0.01", "--window", "1", "--out", str(out),
                   "--column", "c_cluster"])
    assert rc == 2 and "c_cluster" in capsys.readouterr().err
    rc = cli.main(["calving", str(dump), "--dt", "0.01", "--window", "1", "--out", str(out),
                   "--frames", "500"])
    assert rc == 2 and "--frames 500" in capsys.readouterr().err
    rc = cli.main(["calving", str(dump), "--dt", "0.01", "--window", "1", "--out", str(out),
                   "--melt-residue", "-1"])
    assert rc == 2 and "--melt-residue -1: must be >= 0" in capsys.readouterr().err


def test_changing_atoms(tmp_path):
    """A berg deleted and discs inserted upstream (an inflow): events by atom
    ID, damage against each disc's first beam count."""
    n = 12
    lab = [np.ones(n), np.r_[np.ones(9), [5, 5, 5]], np.r_[np.ones(9), [5, 5, 5]]]
    nb = [np.full(n, 4.0), np.r_[np.full(9, 4.0), [1, 1, 1]], np.r_[np.full(9, 4.0), [1, 1, 1]]]
    fr = _frames(lab, x=[np.arange(n) + 2.0 * k * (np.arange(n) >= 9) for k in range(3)],
                 nb=nb)
    # frame 3: the berg (ids 10-12) deleted, ids 13, 14 inserted at the back
    # (2 and 3 beams); disc 9 has lost 2 of its 4 beams and leaves with 13
    d = {"id": np.r_[np.arange(1, 10), [13, 14]].astype(float),
         "c_frag": np.r_[np.ones(8), [7], [7], [1]], "x": np.r_[np.arange(9), [-1, -2]],
         "y": np.zeros(11), "radius": np.full(11, 0.5), "c_nb": np.r_[np.full(8, 4.0), [2, 2, 3]]}
    fr.append(io.DumpFrame(3 * EVERY, np.zeros((3, 2)), list(d), d))
    res = calving.analyze_calving(fr, DT, window=0.5, n_boot=10)
    assert res.pieces["time"].tolist() == [1.0, 3.0]
    assert res.pieces["size"].tolist() == [3, 1]      # 13 was never in the body: not counted
    ref = calving._damage_references(fr, [3], "c_nb")[3]
    from icedem import plot
    dmg = plot.frame_colors(fr[3], "damage", reference=ref)[0]
    np.testing.assert_allclose(dmg, np.r_[np.zeros(8), [0.5], [0.0, 0.0]])
    files = calving.write_report(res, fr, tmp_path / "o", animation=False)
    assert (tmp_path / "o" / "snapshots_damage.png").stat().st_size > 1000
    assert set(files) >= {"front", "events", "sizes", "waiting_times", "results"}


def _melt_frames():
    """20 discs in a row (radius 0.5, spacing 1: neighbours touch), body label 1.
    Frame 1: disc 20 melts (deleted), disc 19 (its neighbour) and disc 5 (far from
    any melt) leave alone.  Frame 2: disc 18 melts, discs 16-17 leave as a pair.
    Frame 3: disc 15 melts, discs 11-14 leave as a block of 4."""
    alive = np.ones(21, bool)
    alive[0] = False
    lab = np.ones(21, int)
    steps = []
    for k in range(4):
        if k == 1:
            alive[20] = False
            lab[19] = 0
            lab[5] = 0
        if k == 2:
            alive[18] = False
            lab[16:18] = 9
        if k == 3:
            alive[15] = False
            lab[11:15] = 7
        ids = np.nonzero(alive)[0]
        data = {"id": ids.astype(float), "c_frag": lab[ids].astype(float),
                "x": ids.astype(float), "y": np.zeros(len(ids)),
                "radius": np.full(len(ids), 0.5)}
        steps.append(io.DumpFrame(EVERY * k, np.zeros((3, 2)), list(data), data))
    return steps


def test_melt_residue():
    """Pieces of at most max_size discs next to a disc melted in the same
    interval are melt residue; a lone disc far from the melt, and a larger
    block even next to it, are calving; max_size 0 turns it off."""
    frames = _melt_frames()
    pieces = calving.detachments(frames, DT)
    order = np.argsort(pieces["time"] * 100 + pieces["size"], kind="stable")
    assert list(pieces["size"][order]) == [1, 1, 2, 4]
    res = calving.melt_residue(frames, pieces, max_size=2)
    by = {(round(float(p["time"]), 6), int(p["size"]), int(p["key"])): bool(f)
          for p, f in zip(pieces, res)}
    assert by[(1.0, 1, -1 - 19)] is True       # disc 19, next to the melted disc 20
    assert by[(1.0, 1, -1 - 5)] is False       # disc 5: fracture, far from any melt
    assert by[(2.0, 2, 9)] is True             # the pair next to the melted disc 18
    assert by[(3.0, 4, 7)] is False            # a block of 4 calves even next to the melt
    assert not calving.melt_residue(frames, pieces, max_size=0).any()
    res1 = calving.melt_residue(frames, pieces, max_size=1)
    assert int(res1.sum()) == 1 and int(pieces["size"][res1].sum()) == 1
    # a smaller reach (0.9 (r_i + r_j) < the spacing) finds no melted neighbour
    assert not calving.melt_residue(frames, pieces, max_size=2, reach=0.9).any()
    with pytest.raises(ValueError, match="reach must be > 0"):
        calving.melt_residue(frames, pieces, reach=0.0)
    r = calving.analyze_calving(frames, DT, window=0.5, grouping="bins", melt_residue_max=2,
                                n_boot=10)
    assert r.numbers["melt_residue_pieces"] == 2 and r.numbers["melt_residue_discs"] == 3
    assert sorted(r.events["size"]) == [1, 4]  # disc 5 at t = 1, the block at t = 3
    r0 = calving.analyze_calving(frames, DT, window=0.5, grouping="bins", n_boot=10)
    assert sorted(r0.events["size"]) == [2, 2, 4] and r0.numbers["melt_residue_pieces"] == 0
