"""Pictures of ICEDEM lattices and fragment statistics (matplotlib, Agg)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402

from .lattice import index_pairs  # noqa: E402

__all__ = ["plot_lattice", "plot_size_distribution"]


def plot_lattice(x, radius, beams=None, ids=None, beam_values=None, disc_values=None,
                 out=None, ax=None, beam_cmap="coolwarm", disc_cmap="tab20",
                 beam_label=None, disc_label=None, box=None, dpi=150, title=None):
    """Discs as circles (coloured by ``disc_values``: fragment ID, speed ...,
    or plain grey) and beams as lines (coloured by ``beam_values``: strain,
    energy ..., or black).  beams: (M, 2) atom IDs (with ``ids``) or 0-based
    indices.  Saves a PNG to ``out`` if given; returns the figure."""
    x = np.asarray(x, float)[:, :2]
    r = np.asarray(radius, float)
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 7))
    else:
        fig = ax.figure
    d = 2 * r
    kw = dict(offsets=x, units="xy", offset_transform=ax.transData, linewidths=0.3,
              edgecolors="k")
    circ = EllipseCollection(d, d, np.zeros_like(d), **kw)
    if disc_values is not None:
        vals = np.asarray(disc_values, float)
        cmap = disc_cmap
        if disc_cmap == "tab20":  # categorical labels: spread ids over the colour cycle
            vals = np.unique(vals, return_inverse=True)[1].ravel() % 20
            circ.set_clim(0, 19)
        circ.set_array(vals)
        circ.set_cmap(cmap)
        circ.set_alpha(0.8)
        if disc_label:
            fig.colorbar(circ, ax=ax, label=disc_label, shrink=0.7)
    else:
        circ.set_facecolor("0.85")
    ax.add_collection(circ)
    if beams is not None and len(beams):
        idx = index_pairs(beams, ids)
        segs = np.stack([x[idx[:, 0]], x[idx[:, 1]]], axis=1)
        lc = LineCollection(segs, linewidths=0.8)
        if beam_values is not None:
            v = np.asarray(beam_values, float)
            lim = np.max(np.abs(v)) or 1.0
            lc.set_array(v)
            lc.set_cmap(beam_cmap)
            lc.set_clim(-lim if v.min() < 0 else 0, lim)
            fig.colorbar(lc, ax=ax, label=beam_label or "beam value", shrink=0.7)
        else:
            lc.set_color("k")
        ax.add_collection(lc)
    if box is not None:
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
    else:
        m = r.max() if len(r) else 1.0
        ax.set_xlim(x[:, 0].min() - m, x[:, 0].max() + m)
        ax.set_ylim(x[:, 1].min() - m, x[:, 1].max() + m)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title:
        ax.set_title(title)
    if out is not None:
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
    return fig


def plot_size_distribution(sizes, fit=None, cutoff=None, out=None, bins_per_decade=5,
                           discrete=None, ax=None, dpi=150, title=None):
    """Log-binned n(s) with an optional PowerLawFit / CutoffFit overlay."""
    from .fragments import log_binned_distribution

    s = np.asarray(sizes, float)
    if discrete is None:
        discrete = bool(np.all(s == np.round(s)))
    c, dens, counts, _ = log_binned_distribution(s, bins_per_decade, discrete=discrete)
    if ax is None:
        fig, ax = plt.subplots(figsize=(5, 4))
    else:
        fig = ax.figure
    ok = counts > 0
    ax.loglog(c[ok], dens[ok], "o", label=f"data (N = {len(s)})")
    if fit is not None:
        from scipy import special
        ss = np.geomspace(fit.s_min, s.max(), 100)
        frac = fit.n_tail / len(s)
        if fit.discrete:
            p = ss ** -fit.tau / special.zeta(fit.tau, fit.s_min)
        else:
            p = (fit.tau - 1) / fit.s_min * (ss / fit.s_min) ** -fit.tau
        err = "" if np.isnan(fit.tau_err) else f" ± {fit.tau_err:.3f}"
        ax.loglog(ss, frac * p, "-", label=f"τ = {fit.tau:.3f}{err}, s ≥ {fit.s_min:g}")
    if cutoff is not None:
        ss = np.geomspace(cutoff.s_min, s.max(), 100)
        shape = ss ** -cutoff.tau * np.exp(-ss / cutoff.s_c)
        # match the data normalisation at the first populated bin above s_min
        sel = ok & (c >= cutoff.s_min)
        if sel.any():
            k = np.argmax(sel)
            shape *= dens[k] / (c[k] ** -cutoff.tau * np.exp(-c[k] / cutoff.s_c))
        ax.loglog(ss, shape, "--", label=f"τ = {cutoff.tau:.3f}, s_c = {cutoff.s_c:.3g}")
    ax.set_xlabel("fragment size s")
    ax.set_ylabel("n(s)")
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    if out is not None:
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
    return fig
