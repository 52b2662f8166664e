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
           "symlog_y", "transient_inset", "figure_legend"]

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


def transient_inset(ax, t_end: float, ylabel: str, note: str = "before the tail", *,
                    ratio: float = 2.0, t_start: float | None = None):
    """An inset repeating the data lines of ``ax`` on ``t <= t_end`` at their own scale.

    Drawn only where the part after ``t_end`` (a chattering tail, say) sets the scale of
    ``ax``: when the full range is more than ``ratio`` times that of the transient.  The
    inset sits in the larger empty band above or below the transient.  Returns the inset
    axes or ``None``.
    """
    import numpy as np

    lines = [ln for ln in ax.get_lines() if ln.get_transform() == ax.transData]
    parts, full = [], []
    for ln in lines:
        t, y = (np.asarray(v, dtype=float) for v in ln.get_data())
        keep = (t < t_end) & ((t >= t_start) if t_start is not None else True)
        if keep.any():
            parts.append((ln, t[keep], y[keep]))
        full.append(y[np.isfinite(y)])
    if not parts:
        return None
    lo = min(float(np.nanmin(y)) for _, _, y in parts)
    hi = max(float(np.nanmax(y)) for _, _, y in parts)
    everything = np.concatenate(full)
    if (everything.max() - everything.min()) <= ratio * max(hi - lo, 1e-300):
        return None
    y0, y1 = ax.get_ylim()
    f_lo, f_hi = (lo - y0) / (y1 - y0), (hi - y0) / (y1 - y0)
    if f_lo > 1 - f_hi:
        box = [0.1, 0.1, 0.5, max(f_lo - 0.22, 0.2)]
    else:
        box = [0.1, f_hi + 0.1, 0.5, max(0.84 - f_hi - 0.1, 0.2)]
    ins = ax.inset_axes(box)
    for ln, t, y in parts:
        ins.plot(t, y, color=ln.get_color(), ls=ln.get_linestyle(), lw=ln.get_linewidth())
    ins.set_title(f"zoom: t < {t_end:.3f} s ({note})", fontsize=6, pad=2)
    ins.set_xlabel("t [s]", fontsize=6, labelpad=1)
    ins.set_ylabel(ylabel, fontsize=6, labelpad=1)
    ins.tick_params(labelsize=6)
    ax.indicate_inset_zoom(ins, edgecolor="0.5")
    return ins
