"""The house style of the workbench's figures: resolution, layout, reference lines, legends.

Every figure function of :mod:`analysis.braking` and :mod:`analysis.yaw` draws through
these helpers, so that each figure is at least :data:`DPI` dots per inch, laid out by
matplotlib's constrained layout (no overlapping labels), and every reference line (a
threshold, a bound, a layer edge) carries a label that appears in its axes' legend
(``tests/analysis/test_figures.py`` holds the figures to this).

Examples
--------
>>> fig, axes = figure(1, 2, figsize=(6, 2.5))
>>> ax = axes[0, 0]
>>> _ = ax.plot([0, 1], [0, 1], label="data")
>>> pm_lines(ax, 0.5, r"$\\pm\\varepsilon$")
>>> legend(ax).get_texts()[1].get_text()
'$\\\\pm\\\\varepsilon$'
>>> fig.dpi >= 100, fig.get_layout_engine() is not None
(True, True)
>>> import matplotlib.pyplot as plt; plt.close(fig)
"""
from __future__ import annotations

__all__ = ["DPI", "figure", "mosaic", "legend", "pm_lines", "hline", "vline", "tail_span",
           "symlog_y", "transient_zoom", "figure_legend"]

#: the resolution of every figure (dots per inch)
DPI = 110


def _plt():
    import matplotlib.pyplot as plt
    return plt


def figure(nrows: int = 1, ncols: int = 1, *, figsize, **kwargs):
    """``plt.subplots`` with constrained layout, :data:`DPI` and a 2-D axes array."""
    return _plt().subplots(nrows, ncols, figsize=figsize, layout="constrained", dpi=DPI,
                           squeeze=False, **kwargs)


def mosaic(layout, *, figsize, **kwargs):
    """``plt.subplot_mosaic`` with constrained layout and :data:`DPI`."""
    return _plt().subplot_mosaic(layout, figsize=figsize, layout="constrained", dpi=DPI,
                                 **kwargs)


def legend(ax, **kwargs):
    """A legend of the labelled artists of ``ax``, one entry per distinct label."""
    handles, labels = ax.get_legend_handles_labels()
    seen: dict[str, object] = {}
    for h, lab in zip(handles, labels, strict=False):
        seen.setdefault(lab, h)
    kwargs.setdefault("fontsize", 7)
    return ax.legend(list(seen.values()), list(seen), **kwargs)


def figure_legend(fig, *axes, ncol: int = 4, **kwargs):
    """One legend below the axes for the labelled artists of ``axes`` (deduplicated)."""
    seen: dict[str, object] = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=False):
            seen.setdefault(lab, h)
    kwargs.setdefault("fontsize", 8)
    return fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncol=ncol,
                      **kwargs)


def pm_lines(ax, value: float, label: str, **style) -> None:
    """Horizontal reference lines at ``±value`` sharing one legend entry."""
    style = {"color": "k", "lw": 0.7, "ls": ":"} | style
    for sign in (1, -1):
        ax.axhline(sign * value, label=label, **style)


def hline(ax, value: float, label: str, **style):
    """One labelled horizontal reference line."""
    return ax.axhline(value, label=label, **({"color": "k", "lw": 0.7, "ls": ":"} | style))


def vline(ax, value: float, label: str, **style):
    """One labelled vertical reference line."""
    return ax.axvline(value, label=label, **({"color": "k", "lw": 0.7, "ls": ":"} | style))


def tail_span(ax, t0: float, t1: float, label: str, **style):
    """Shade ``[t0, t1]`` on the time axis (a marked region, in the legend)."""
    return ax.axvspan(t0, t1, label=label, **({"color": "0.85", "alpha": 0.6, "lw": 0} | style))


def symlog_y(ax, linthresh: float, values) -> None:
    """A symmetric-log y axis, linear within ``±linthresh``, with readable ticks.

    Ticks at 0, ``±linthresh`` and the decades between ``3 linthresh`` and the largest
    ``|values|``; nothing is clipped (the limits stay automatic)."""
    import numpy as np
    from matplotlib.ticker import NullLocator

    finite = np.abs(np.asarray(values, dtype=float))
    finite = finite[np.isfinite(finite)]
    vmax = max(float(finite.max()) if finite.size else 0.0, linthresh)
    ax.set_yscale("symlog", linthresh=linthresh, linscale=1.5)
    k0 = int(np.floor(np.log10(linthresh))) + 1
    k1 = int(np.floor(np.log10(vmax)))
    pos = [linthresh] + [10.0 ** k for k in range(k0, k1 + 1) if 10.0 ** k >= 3 * linthresh]
    ticks = sorted([-p for p in pos] + [0.0] + pos)
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.yaxis.set_minor_locator(NullLocator())


def transient_zoom(ax_full, ax_zoom, t_end: float, ylabel: str,
                   note: str = "before the tail"):
    """Draw the data lines of ``ax_full`` on ``t < t_end`` into the panel ``ax_zoom``.

    The zoom panel of a panel whose last part (a chattering tail, say) sets its scale:
    the same lines (colour, style, width, label) cut to ``t < t_end``, the horizontal
    reference lines of ``ax_full`` (``axhline``, with their labels, so the legend that
    names them names these too), the x axis ending at ``t_end`` and the y axis fitted
    to what is shown.

    Parameters
    ----------
    ax_full : matplotlib.axes.Axes
        The panel of the whole run; its data lines are ``(t, y)`` lines in data
        coordinates.
    ax_zoom : matplotlib.axes.Axes
        The empty panel to draw the zoom into.
    t_end : float
        The end of the window shown (exclusive).
    ylabel : str
        The y label of the zoom panel.
    note : str
        Why the window ends there, in the title ``zoom: t < t_end s (note)``.

    Returns
    -------
    bool
        Whether any line has a point before ``t_end`` (else ``ax_zoom`` holds only the
        reference lines and the labels).

    Examples
    --------
    >>> fig, axes = figure(2, 1, figsize=(4, 4))
    >>> _ = axes[0, 0].plot([0, 1, 2, 3], [0, 1, 50, -50], label="data")
    >>> transient_zoom(axes[0, 0], axes[1, 0], 1.5, "y [-]", "inside the layer")
    True
    >>> float(axes[1, 0].get_xlim()[1]), axes[1, 0].get_title()
    (1.5, 'zoom: t < 1.500 s (inside the layer)')
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    import numpy as np

    drawn, t_lo = False, np.inf
    for ln in ax_full.get_lines():
        style = {"color": ln.get_color(), "ls": ln.get_linestyle(), "lw": ln.get_linewidth(),
                 "label": ln.get_label()}
        if ln.get_transform() == ax_full.get_yaxis_transform():  # an axhline
            ax_zoom.axhline(np.asarray(ln.get_ydata(), dtype=float)[0], **style)
            continue
        if ln.get_transform() != ax_full.transData:
            continue
        t, y = (np.asarray(v, dtype=float) for v in ln.get_data())
        keep = t < t_end
        if keep.any():
            ax_zoom.plot(t[keep], y[keep], **style)
            drawn, t_lo = True, min(t_lo, float(t[keep].min()))
    if drawn:
        ax_zoom.set_xlim(t_lo, t_end)
    ax_zoom.set_title(f"zoom: t < {t_end:.3f} s ({note})", fontsize=9)
    ax_zoom.set_xlabel("t [s]")
    ax_zoom.set_ylabel(ylabel)
    return drawn
