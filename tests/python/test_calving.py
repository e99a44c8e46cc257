"""icedem.fragments.calving_events: pieces detached from the body, each
counted once, on synthetic fragment labels with a known history."""

import numpy as np
import pytest

from icedem import fragments, io


def _frames(labels, area=None):
    out = []
    for k, lab in enumerate(labels):
        n = len(lab)
        data = {"id": np.arange(1, n + 1, dtype=float), "c_frag": np.array(lab, float)}
        if area is not None:
            data["area"] = np.array(area, float)
        out.append(io.DumpFrame(10 * k, np.zeros((3, 2)), list(data), data))
    return out


# 10 discs; disc 10 is loose from the start (label 0) and later joins the body
HISTORY = [
    [1, 1, 1, 1, 1, 1, 1, 1, 1, 0],
    [1, 1, 1, 1, 1, 1, 6, 6, 6, 0],      # event: piece of 3 (discs 7-9)
    [1, 1, 1, 1, 0, 0, 6, 6, 0, 0],      # two single discs (5, 6) calve; 9 leaves the berg: no event
    [1, 1, 1, 1, 0, 0, 1, 1, 0, 1],      # berg 7-8 and disc 10 re-joined the body
    [1, 1, 1, 4, 0, 0, 6, 6, 0, 6],      # 4 calves (1); 7-8 again and 10: not new (first_only)
]


def test_calving_events_first_only():
    ev = fragments.calving_events(_frames(HISTORY))
    assert ev["step"].tolist() == [10, 20, 20, 40]
    assert ev["size"].tolist() == [3, 1, 1, 1]
    assert ev["key"].tolist() == [6, -7, -6, 4]     # a single disc i has key -1 - i
    assert ev["fragment"].tolist() == [3, 1, 1, 1]
    # every disc that ever left the body counted once: 4, 5, 6, 7, 8, 9 (not 10)
    assert ev["size"].sum() == 6


def test_calving_events_repeats_and_weights():
    area = np.arange(1, 11) * 0.5
    ev = fragments.calving_events(_frames(HISTORY, area), weights="area", first_only=False)
    # re-detachment of the re-joined berg (7, 8) at step 40 counts again; disc 10 too
    # (it was in the body at step 30), in the same fragment 6
    assert ev["step"].tolist() == [10, 20, 20, 40, 40]
    assert ev["size"].tolist() == [3, 1, 1, 1, 3]
    np.testing.assert_allclose(ev["weight"], [0.5 * (7 + 8 + 9), 0.5 * 6, 0.5 * 5, 0.5 * 4,
                                              0.5 * (7 + 8 + 10)])


def test_calving_events_changing_atoms():
    """Discs followed by ID: deleted discs drop out, inserted discs count
    only once they were in the body; the order of the rows does not matter."""
    fr = _frames(HISTORY)
    # step 20: the berg 7-9 (by then 7, 8 and the single 9) deleted, two discs
    # 11 (in the body) and 12 (outside it) inserted
    keep = np.array([0, 1, 2, 3, 4, 5, 9])
    for k in range(2, 5):
        d = {c: v[keep] for c, v in fr[k].data.items()}
        d["id"] = np.append(d["id"], [11.0, 12.0])
        d["c_frag"] = np.append(d["c_frag"], [1.0, 0.0])
        if k == 4:                       # 11 calves with disc 4; 12 never counts
            d["c_frag"][-2] = 4.0
        fr[k] = io.DumpFrame(fr[k].step, fr[k].box, list(d), d)
    ev = fragments.calving_events(fr)
    assert ev["step"].tolist() == [10, 20, 20, 40]
    assert ev["size"].tolist() == [3, 1, 1, 2]
    assert ev["key"].tolist() == [6, -7, -6, 4]
    # rows in another order give the same events
    rev = [io.DumpFrame(f.step, f.box, f.columns, {c: v[::-1] for c, v in f.data.items()})
           for f in fr]
    ev2 = fragments.calving_events(rev)
    assert ev2["size"].tolist() == ev["size"].tolist()


def test_calving_events_errors():
    fr = _frames(HISTORY[:2])
    fr[1].data["id"][1] = fr[1].data["id"][0]
    with pytest.raises(ValueError, match="duplicate atom IDs at step 10"):
        fragments.calving_events(fr)
    with pytest.raises(io.ColumnError, match="'c_cluster'"):
        fragments.calving_events(_frames(HISTORY), column="c_cluster")
