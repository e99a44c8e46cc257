"""Pictures of ICEDEM lattices and fragment statistics (matplotlib, Agg).

* ``plot_lattice``: discs and beams from arrays.
* ``plot_frame``: one dump frame, discs coloured by fragment, speed, damage
  or any column (``frame_colors``); the snapshot images of the CLI
  (``icedem plot``) and of the examples.
* ``animate``: the frames of a dump as a GIF (or MP4 when ffmpeg is
  installed), each frame drawn by ``plot_frame``.
* ``plot_size_distribution``: log-binned n(s) with the power-law fit.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, Callable, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402

from numpy.typing import ArrayLike  # noqa: E402

from .lattice import index_pairs  # noqa: E402

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .fragments import CutoffFit, PowerLawFit
    from .io import DumpFrame

__all__ = ["plot_lattice", "plot_frame", "frame_colors", "FragmentColors", "animate",
           "plot_size_distribution"]


def plot_lattice(x: ArrayLike, radius: ArrayLike, beams: ArrayLike | None = None,
                 ids: ArrayLike | None = None, beam_values: ArrayLike | None = None,
                 disc_values: ArrayLike | None = None, out: str | os.PathLike | None = None,
                 ax: Axes | None = None, beam_cmap: str = "coolwarm", disc_cmap: str = "tab20",
                 beam_label: str | None = None, disc_label: str | None = None,
                 box: Sequence[float] | None = None, dpi: int = 150, title: str | None = None,
                 disc_colors: ArrayLike | None = None, clim: Sequence[float] | None = None,
                 linewidth: float = 0.3) -> Figure:
    """Draw discs as circles and beams as lines.

    Parameters
    ----------
    x : array_like
        (N, 2) disc centres.
    radius : array_like
        (N,) disc radii.
    beams : array_like, optional
        (M, 2) beams as atom IDs (with ``ids``) or 0-based indices.
    ids : array_like, optional
        Atom IDs in the order of ``x``.
    beam_values : array_like, optional
        Per-beam values (strain, energy ...) colouring the beams; default black.
    disc_values : array_like, optional
        Per-disc values (fragment ID, speed ...) colouring the discs.
    out : str or os.PathLike, optional
        PNG file to save to.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default a new figure.
    beam_cmap, disc_cmap : str, optional
        Colour maps of beams and discs.
    beam_label, disc_label : str, optional
        Colour-bar labels.
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi) axis limits.
    dpi : int, optional
        Resolution of the saved image.
    title : str, optional
        Axes title.
    disc_colors : array_like, optional
        Explicit (N, 4) RGBA colours of the discs (instead of values).
    clim : sequence of float, optional
        Colour limits of ``disc_values`` (default: their range).
    linewidth : float, optional
        Line width of the beams.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    x = np.asarray(x, float)[:, :2]
    r = np.asarray(radius, float)
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 7))
    else:
        fig = ax.figure
    d = 2 * r
    kw = dict(offsets=x, units="xy", offset_transform=ax.transData, linewidths=linewidth,
              edgecolors="k")
    circ = EllipseCollection(d, d, np.zeros_like(d), **kw)
    if disc_colors is not None:
        circ.set_facecolor(disc_colors)
    elif disc_values is not None:
        vals = np.asarray(disc_values, float)
        cmap = disc_cmap
        if disc_cmap == "tab20":  # categorical labels: spread ids over the colour cycle
            vals = np.unique(vals, return_inverse=True)[1].ravel() % 20
            circ.set_clim(0, 19)
        circ.set_array(vals)
        circ.set_cmap(cmap)
        if clim is not None and disc_cmap != "tab20":
            circ.set_clim(*clim)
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


def plot_size_distribution(sizes: ArrayLike, fit: PowerLawFit | None = None,
                           cutoff: CutoffFit | None = None,
                           out: str | os.PathLike | None = None, bins_per_decade: int = 5,
                           discrete: bool | None = None, ax: Axes | None = None, dpi: int = 150,
                           title: str | None = None) -> Figure:
    """Log-binned n(s) with an optional power-law or cut-off fit overlay.

    Parameters
    ----------
    sizes : array_like
        Fragment sizes.
    fit : icedem.fragments.PowerLawFit, optional
        Power-law fit drawn above its s_min.
    cutoff : icedem.fragments.CutoffFit, optional
        Power law with cut-off drawn above its s_min.
    out : str or os.PathLike, optional
        Image file to save to.
    bins_per_decade : int, optional
        Bins per factor 10 of size.
    discrete : bool, optional
        None: discrete if all sizes are integers.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.
    dpi : int, optional
        Resolution of the saved image.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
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


def plot_profile(results: Any, value: str = "vx", along: str = "y",
                 out: str | os.PathLike | None = None, ax: Axes | None = None, dpi: int = 120,
                 title: str | None = None) -> Figure:
    """Draw a profile of ``ProfileAnalysis(...).results``.

    The bin means (with their standard errors) against the bin centres, the
    coordinate upwards.

    Parameters
    ----------
    results : MDAnalysis.analysis.results.Results
        ``ProfileAnalysis(...).run().results``.
    value : str, optional
        Name of the averaged quantity (axis label).
    along : str, optional
        Name of the coordinate (axis label).
    out : str or os.PathLike, optional
        Image file to save to.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.
    dpi : int, optional
        Resolution of the saved image.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(4.5, 4))
    else:
        fig = ax.figure
    r = results
    ok = np.isfinite(r.mean)
    err = np.where(np.isfinite(r.sem), r.sem, 0.0)
    ax.errorbar(r.mean[ok], r.centers[ok], xerr=err[ok], fmt="o-", ms=3)
    ax.set_xlabel(value)
    ax.set_ylabel(along)
    if title:
        ax.set_title(title, fontsize=8)
    if out is not None:
        fig.tight_layout()
        fig.savefig(out, dpi=dpi)
        plt.close(fig)
    return fig


# ---------------------------------------------------------------------------
# dump frames: colours, snapshots, animations

#: the built-in colourings of ``frame_colors`` (anything else is a column name)
COLOR_BY = ("fragment", "speed", "damage", "none")

# categorical palette for fragments: tab20 without its two greys (grey is the
# glacier body), dark shades first so that few fragments get strong colours
_TAB20 = matplotlib.colormaps["tab20"].colors
FRAGMENT_PALETTE = tuple(_TAB20[k] for k in list(range(0, 20, 2)) + list(range(1, 20, 2))
                         if k not in (14, 15))
BODY_COLOR = (0.80, 0.80, 0.80)


class FragmentColors:
    """Colours of fragment labels that stay the same from frame to frame.

    A label keeps the colour it got when first seen.  A new label gets the
    palette colour least used by the other labels present in the same frame,
    so the colours of one frame are all different as long as it has no more
    labels than the palette has colours (18).  Label 0 (a disc without
    beams, compute icedem/fragments) is a fragment of its own per disc.

    Parameters
    ----------
    palette : sequence of colour, optional
        The colours handed out to labels (default 18 tab20 colours).
    body : bool, optional
        Draw the largest fragment of each frame (the glacier) in
        ``body_color``.
    body_color : colour, optional
        Colour of the body (default light grey).
    """

    def __init__(self, palette: Sequence[Any] = FRAGMENT_PALETTE, body: bool = True,
                 body_color: Any = BODY_COLOR) -> None:
        self.palette = [matplotlib.colors.to_rgba(c) for c in palette]
        self.body = body
        self.body_color = matplotlib.colors.to_rgba(body_color)
        self.index = {}          # label -> palette index

    def keys(self, labels, ids=None):
        """Labels with each 0 replaced by a distinct negative key (-1 - id)."""
        lab = np.asarray(labels).astype(np.int64).ravel()
        if np.any(lab == 0):
            other = np.arange(len(lab)) if ids is None else np.asarray(ids).astype(np.int64)
            lab = np.where(lab == 0, -1 - other, lab)
        return lab

    def __call__(self, labels, ids=None):
        """(N, 4) RGBA colours of one frame's per-disc labels."""
        lab = self.keys(labels, ids)
        uniq, inv, counts = np.unique(lab, return_inverse=True, return_counts=True)
        inv = inv.ravel()
        body = uniq[np.argmax(counts)] if (self.body and len(uniq)) else None
        used = np.zeros(len(self.palette), int)
        present = [u for u in uniq if u != body]
        for u in present:
            if u in self.index:
                used[self.index[u]] += 1
        for u in present:
            if u not in self.index:
                k = int(np.argmin(used))
                self.index[u] = k
                used[k] += 1
        cols = np.array([self.body_color if u == body else self.palette[self.index[u]]
                         for u in uniq])
        return cols[inv]


def _damage(frame, reference, column):
    nb = frame.column(column)
    if reference is None:
        raise ValueError("damage colouring needs a reference frame (the beams per disc "
                         "before breaking)")
    nb0 = reference.column(column)
    if len(nb0) != len(nb):
        raise ValueError(f"damage: the reference frame has {len(nb0)} discs, this one "
                         f"{len(nb)}")
    with np.errstate(divide="ignore", invalid="ignore"):
        dmg = np.where(nb0 > 0, 1.0 - nb / nb0, 0.0)
    return np.clip(dmg, 0.0, 1.0)


def frame_colors(frame: DumpFrame, color_by: str = "fragment", column: str = "c_frag",
                 damage_column: str = "c_nb", reference: DumpFrame | None = None,
                 categorical: bool | None = None
                 ) -> tuple[np.ndarray | None, str, str | None]:
    """Disc colouring of one dump frame.

    Parameters
    ----------
    frame : icedem.io.DumpFrame
        The frame.
    color_by : str, optional
        ``fragment`` (the fragment-ID ``column``; kind 'labels'), ``speed``
        (|(vx, vy)|), ``damage`` (1 - nb/nb0 clipped to [0, 1]: the fraction
        of its beams a disc has lost since ``reference``), ``none``, or any
        column name (kind 'values'; 'labels' when ``categorical`` or the
        name starts with c_frag).
    column : str, optional
        The fragment-ID column.
    damage_column : str, optional
        Beams-per-disc column for ``damage``, e.g. ``compute nb all
        nbond/atom`` dumped as c_nb (beams re-created by creep count back).
    reference : icedem.io.DumpFrame, optional
        Frame of nb0 for ``damage`` (default ``frame`` itself).
    categorical : bool, optional
        Draw a column as labels.

    Returns
    -------
    values : numpy.ndarray or None
        Per-disc values or labels (None for ``none``).
    kind : str
        'labels', 'values' or 'none'.
    label : str or None
        Colour-bar label.

    Raises
    ------
    icedem.io.ColumnError
        A column needed is missing.
    """
    if color_by == "none":
        return None, "none", None
    if color_by == "fragment":
        return frame.column(column), "labels", "fragment"
    if color_by == "speed":
        frame.require("vx", "vy")
        return np.hypot(frame["vx"], frame["vy"]), "values", "speed"
    if color_by == "damage":
        frame.column(damage_column)
        if reference is not None:
            reference.column(damage_column)
        return _damage(frame, reference, damage_column), "values", "damage"
    vals = frame.column(color_by)
    if categorical is None:
        categorical = color_by.startswith("c_frag")
    return vals, "labels" if categorical else "values", color_by


def plot_frame(frame: DumpFrame, color_by: str = "fragment", ax: Axes | None = None,
               out: str | os.PathLike | None = None, column: str = "c_frag",
               damage_column: str = "c_nb", reference: DumpFrame | None = None,
               categorical: bool | None = None, colors: FragmentColors | None = None,
               clim: Sequence[float] | None = None, cmap: str = "viridis",
               colorbar: bool = True, radius: str = "radius",
               box: Sequence[float] | None = None, beams: ArrayLike | None = None,
               beam_values: ArrayLike | None = None, beam_label: str | None = None,
               title: str | None = None, dpi: int = 150, linewidth: float = 0.3) -> Figure:
    """Snapshot of one dump frame.

    The frame-drawing function of the ``icedem plot`` command and of
    ``animate``.

    Parameters
    ----------
    frame : icedem.io.DumpFrame
        The frame (columns ``x``, ``y``, ``radius`` and the colouring's).
    color_by : str, optional
        Colouring, as in ``frame_colors``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.
    out : str or os.PathLike, optional
        Image file to save to.
    column, damage_column, reference, categorical : optional
        As in ``frame_colors``.
    colors : FragmentColors, optional
        Keeps a label's colour over several frames (default a new one).
    clim : sequence of float, optional
        Colour range of continuous values.
    cmap : str, optional
        Colour map of continuous values.
    colorbar : bool, optional
        Draw a colour bar for continuous values.
    radius : str, optional
        Radius column.
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi) axis limits.
    beams : array_like, optional
        (M, 2) beam atom IDs to draw.
    beam_values : array_like, optional
        Per-beam values colouring the beams.
    beam_label : str, optional
        Colour-bar label of the beams.
    title : str, optional
        Axes title.
    dpi : int, optional
        Resolution of the saved image.
    linewidth : float, optional
        Line width of the beams.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    vals, kind, label = frame_colors(frame, color_by, column, damage_column, reference,
                                     categorical)
    r = frame.column(radius)
    rgba = None
    if kind == "labels":
        colors = colors if colors is not None else FragmentColors()
        rgba = colors(vals, frame.data.get("id"))
        vals = None
    if clim is None and kind == "values" and label == "damage":
        clim = (0.0, 1.0)
    fig = plot_lattice(frame.positions, r, beams=beams, ids=frame.data.get("id"),
                       beam_values=beam_values, beam_label=beam_label, disc_values=vals,
                       disc_colors=rgba, disc_cmap=cmap, clim=clim, ax=ax, box=box,
                       disc_label=label if (kind == "values" and colorbar) else None,
                       title=title, linewidth=linewidth)
    if out is not None:
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
    return fig


def _movie_writer(out, fps):
    import os

    from matplotlib import animation

    ext = os.path.splitext(os.fspath(out))[1].lower()
    if ext == ".gif":
        return animation.PillowWriter(fps=fps)
    if ext in (".mp4", ".m4v", ".mov"):
        if not animation.writers.is_available("ffmpeg"):
            raise ValueError(f"{out}: writing {ext} needs ffmpeg, which is not installed; "
                             "write a .gif instead")
        return animation.FFMpegWriter(fps=fps)
    raise ValueError(f"{out}: unknown movie format '{ext}' (use .gif, or .mp4 with ffmpeg)")


def animate(dump: str | os.PathLike | Sequence[DumpFrame], out: str | os.PathLike,
            color_by: str = "fragment", every: int = 1, fps: float = 5,
            column: str = "c_frag", damage_column: str = "c_nb",
            categorical: bool | None = None, box: Sequence[float] | None = None,
            dt: float | None = None, figsize: tuple[float, float] | None = None,
            dpi: int = 80, cmap: str = "viridis", clim: Sequence[float] | None = None,
            linewidth: float = 0.2, on_frame: Callable[[Axes, DumpFrame], Any] | None = None,
            title: str | None = None) -> int:
    """Write the frames of a dump custom file as an animation.

    Every ``every``-th frame is drawn by ``plot_frame`` with one colouring
    for the whole movie: fragment colours kept per label
    (``FragmentColors``), one colour range for continuous values, fixed axis
    limits.  Columns are checked on the first frame, before any drawing.

    Parameters
    ----------
    dump : str, os.PathLike or sequence of icedem.io.DumpFrame
        Path of a dump, or its frames.
    out : str or os.PathLike
        ``.gif`` (matplotlib's PillowWriter) or ``.mp4`` (only with ffmpeg
        installed).
    color_by : str, optional
        Colouring, as in ``frame_colors``.
    every : int, optional
        Draw every ``every``-th frame (>= 1).
    fps : float, optional
        Frames per second.
    column, damage_column, categorical : optional
        As in ``frame_colors``; the damage reference is the first frame.
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi); default the extent of all frames.
    dt : float, optional
        Time step: titles show t = (step - first step) dt.
    figsize : tuple of float, optional
        Figure size in inches.
    dpi : int, optional
        Resolution.
    cmap : str, optional
        Colour map of continuous values.
    clim : sequence of float, optional
        Colour range; default 0 .. the 99th percentile of all frames (0 .. 1
        for damage).
    linewidth : float, optional
        Line width of the beams.
    on_frame : callable, optional
        ``on_frame(ax, frame)`` draws extras (a water line).
    title : str, optional
        Format string with {step}, {time}, {index}.

    Returns
    -------
    int
        The number of frames written.
    """
    from .io import iter_dump

    if every < 1:
        raise ValueError(f"every must be >= 1 (got {every})")
    writer = _movie_writer(out, fps)
    src = iter_dump(dump) if not isinstance(dump, (list, tuple)) else iter(dump)
    frames = []
    reference = None
    for k, fr in enumerate(src):
        if k == 0:
            # check the columns before any drawing
            frame_colors(fr, color_by, column, damage_column, fr, categorical)
            fr.require("x", "y", "radius")
            reference = fr
        if k % every == 0:
            frames.append(fr)
    if not frames:
        raise ValueError(f"{dump}: no frames in dump")
    step0 = frames[0].step
    if box is None:
        m = max(float(fr["radius"].max()) for fr in frames)
        box = (min(fr["x"].min() for fr in frames) - m, max(fr["x"].max() for fr in frames) + m,
               min(fr["y"].min() for fr in frames) - m, max(fr["y"].max() for fr in frames) + m)
    vals0, kind, label = frame_colors(frames[0], color_by, column, damage_column, reference,
                                      categorical)
    if kind == "values" and clim is None:
        if label == "damage":
            clim = (0.0, 1.0)
        else:
            allv = np.concatenate([frame_colors(fr, color_by, column, damage_column, reference,
                                                categorical)[0] for fr in frames])
            lo = min(0.0, float(allv.min()))
            hi = float(np.percentile(allv, 99))
            clim = (lo, hi if hi > lo else lo + 1.0)
    # axes filling the figure at the box's aspect ratio (margins in inches)
    aspect = (box[3] - box[2]) / max(box[1] - box[0], 1e-300)
    w = 8.0 if figsize is None else figsize[0]
    left, right, bottom, top = 0.7, 0.2 + (1.2 if kind == "values" else 0.0), 0.5, 0.35
    h = (w - left - right) * aspect + bottom + top if figsize is None else figsize[1]
    h = min(max(h, 1.5), 12.0)
    fig, ax = plt.subplots(figsize=(w, h))
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h)
    if kind == "values":
        sm = matplotlib.cm.ScalarMappable(matplotlib.colors.Normalize(*clim), cmap=cmap)
        cax = fig.add_axes([1 - (right - 0.25) / w, bottom / h, 0.15 / w,
                            1 - (bottom + top) / h])
        fig.colorbar(sm, cax=cax, label=label)
    colors = FragmentColors()
    if title is None:
        title = "t = {time:.2f} s (step {step})" if dt else "step {step}"
    with writer.saving(fig, out, dpi):
        for k, fr in enumerate(frames):
            ax.cla()
            t = (fr.step - step0) * dt if dt else None
            plot_frame(fr, color_by, ax=ax, column=column, damage_column=damage_column,
                       reference=reference, categorical=categorical, colors=colors,
                       clim=clim, cmap=cmap, colorbar=False, box=box, linewidth=linewidth,
                       title=title.format(step=fr.step, time=t, index=k))
            if on_frame is not None:
                on_frame(ax, fr)
            writer.grab_frame()
    plt.close(fig)
    return len(frames)
