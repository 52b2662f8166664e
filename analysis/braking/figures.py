"""Figures of the chapter-3 proofs: the friction curve and its chord slope, the envelope
certificate in the (lambda, V_x) plane, the controllability margin along straight braking
(sampled evidence) and the stabilizability-margin map of :mod:`analysis.braking.margin_map`.

Every figure is drawn in the house style of :mod:`analysis.figure_style` (at least 100
dpi, constrained layout, every reference line in a legend).  :func:`envelope_caption` says
what to read from :func:`envelope_figure`, with the numbers of the same certificates.
"""
from __future__ import annotations

import numpy as np

from vehicle_workbench.analysis.figure_style import figure, legend, vline
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols

__all__ = ["envelope_figure", "envelope_caption", "nominal_margins", "friction_figure",
           "margins_figure", "margin_map_figure"]


def _lambda_star() -> float:
    return float(braking_parameters()[braking_symbols()["lambda_star"]])


def envelope_figure(chord, secant):
    """The (lambda, V_x) picture of the slope certificates: where the factors are proved
    nonzero (green: > 0, blue: < 0), undecided boxes (red), the counterexample speeds."""
    from matplotlib.collections import PatchCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    lam_star = _lambda_star()
    fig, axes = figure(1, 2, figsize=(11, 4.6))
    colours = {1: "#9fd49f", -1: "#9fb8e0"}
    for ax, cert in zip(axes.flat, (chord, secant), strict=False):
        sc = cert.slope.certificate
        for sign in (1, -1):
            rects = [Rectangle((b.lows[0], b.lows[1]), b.highs[0] - b.lows[0],
                               b.highs[1] - b.lows[1]) for b, s in sc.proved_boxes if s == sign]
            ax.add_collection(PatchCollection(rects, facecolor=colours[sign],
                                              edgecolor="none"))
        rects = [Rectangle((b.lows[0], b.lows[1]), b.highs[0] - b.lows[0],
                           b.highs[1] - b.lows[1]) for b in sc.undecided]
        ax.add_collection(PatchCollection(rects, facecolor="red", edgecolor="red", lw=0.6))
        for r in cert.slope.roots:
            ax.plot(r.mid, r.speed, "k.", ms=5)
        for c in cert.counterexamples:
            ax.plot(c.roots[0].mid, float(c.state["V_x"]), "kx", ms=8)
        vline(ax, lam_star, rf"target slip $\lambda^* = {lam_star:g}$")
        ax.set_xlim(0, 1)
        ax.set_ylim(0.5, 35)
        ax.set_xlabel(r"slip ratio $\lambda$ [-]")
        ax.set_ylabel(r"$V_x$ [m/s]")
        ax.set_title(f"{cert.sdc_force} slope: certified share {cert.fraction:.7f}, "
                     f"{len(cert.counterexamples)} uncontrollable states", fontsize=9)
        handles = [Patch(color=colours[1], label=r"slope proved $> 0$"),
                   Patch(color=colours[-1], label=r"slope proved $< 0$"),
                   Patch(color="red", label="undecided box"),
                   Line2D([], [], color="k", marker=".", ls="", label=r"zero $\lambda_0(V)$ "
                          "(interval Newton)"),
                   Line2D([], [], color="k", marker="x", ls="",
                          label="uncontrollable state (PBH)")]
        handles += [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")]
        ax.legend(handles=handles, fontsize=7, loc="upper right")
    fig.suptitle(f"Sign certificate of the slope $E_\\alpha/F_{{z\\alpha}}$ over the "
                 f"envelope (friction option {chord.friction})", fontsize=10)
    return fig


def _slope_words(cert, lam_star: float) -> str:
    """What one panel of :func:`envelope_figure` shows, for :func:`envelope_caption`."""
    sc = cert.slope.certificate
    name = f"the {cert.sdc_force} slope"
    if sc.sign is not None:
        words = f"{name} is proved {'> 0' if sc.sign > 0 else '< 0'} on the whole panel"
    else:
        roots = sorted(cert.slope.roots, key=lambda r: r.speed)
        words = f"{name} is not proved of one sign"
        if roots:
            first, last = roots[0], roots[-1]
            words = (f"{name} changes sign along its zero λ_0(V) (dots), from λ = "
                     f"{first.mid:.3g} at {first.speed:.3g} m/s to {last.mid:.3g} at "
                     f"{last.speed:.3g} m/s")
            if cert.slope.v_critical is not None:  # the zero passes lambda* at V_c
                v_c = sum(cert.slope.v_critical) / 2
                words += f", through the target slip λ* = {lam_star:g} at V_c = {v_c:.3f} m/s"
        words += (f"; {len(sc.undecided)} undecided boxes (red) cover a share "
                  f"{1 - sc.certified_fraction:.2g} of the panel")
    n = len(cert.counterexamples)
    if n:
        speeds = sorted({round(float(c.state["V_x"]), 3) for c in cert.counterexamples})
        words += (f", and {n} certified uncontrollable state{'s lie' if n > 1 else ' lies'} "
                  "(crosses) at V_x = " + ", ".join(f"{v:g}" for v in speeds) + " m/s")
    else:
        words += ", with no uncontrollable state"
    return words + f" (share of the 5-D envelope certified controllable: {cert.fraction:.7f})"


def envelope_caption(chord, secant) -> str:
    """What :func:`envelope_figure` shows, with the numbers of the same certificates: per
    factorisation, where the slope is proved of one sign, its zero and the uncontrollable
    states.

    Parameters
    ----------
    chord, secant : EnvelopeCertificate
        The certificates of :func:`proofs.braking.envelope.envelope_certificate` the
        figure draws (left and right panel).

    Returns
    -------
    str
        Two or three sentences of markdown, no line breaks.
    """
    lam_star = _lambda_star()
    text = ("Where the SDC slope E_α/F_zα is proved > 0 (green) or < 0 (blue) over slip λ "
            f"and speed V_x (friction option {chord.friction}), for the {chord.sdc_force} "
            f"factorisation (left) and the {secant.sdc_force} one (right).")
    for cert in (chord, secant):
        words = _slope_words(cert, lam_star)
        text += f" {words[0].upper()}{words[1:]}."
    return text


def nominal_margins(friction: str, speeds=None) -> dict[str, np.ndarray]:
    """Sampled evidence for the notebook: the smallest singular value of A1[0:3, 3:7]
    along straight braking at lambda* (delta = gamma = 0), for both factorisations."""
    from vehicle_workbench.sim.braking.functions import braking_functions

    speeds = np.linspace(0.5, 35, 300) if speeds is None else np.asarray(speeds, float)
    out = {"V_x": speeds}
    for force in ("chord", "secant"):
        fn = braking_functions(friction, force)
        out[force] = np.array([np.linalg.svd(fn.A1([v, 0, 0, 0, 0, 0, 0])[0:3, 3:7],
                                             compute_uv=False)[-1] for v in speeds])
    return out


def friction_figure(friction: str, speeds=(0.5, 13.725, 30.0)):
    r"""(a) :math:`\mu(\lambda, V)` and (b) the chord slope :math:`E_\alpha/F_{z\alpha}` at
    a few speeds, with :math:`\lambda^*`."""
    import sympy as sp

    from vehicle_workbench.proofs.braking.chord_slope import slip_symbol, slope_function
    from vehicle_workbench.proofs.braking.friction import NUMPY_FUNCTIONS, mu
    from vehicle_workbench.proofs.braking.model import state_symbols

    P = braking_parameters()
    V, lam_sym = state_symbols()[0], slip_symbol()
    mu_num = sp.lambdify((lam_sym, V), mu(lam_sym, V, friction).xreplace(P), "numpy")
    chord_num = sp.lambdify((lam_sym, V), slope_function(friction, "chord"),
                            [NUMPY_FUNCTIONS, "numpy"])
    lam = np.linspace(0, 0.5, 801)
    lam_star = _lambda_star()
    fig, axes = figure(1, 2, figsize=(11, 3.8))
    ax1, ax2 = axes.flat
    for speed, ls in zip(speeds, ("-", "--", "-.", ":"), strict=False):
        ax1.plot(lam, mu_num(lam, speed) * np.ones_like(lam), ls=ls, label=f"V = {speed:g} m/s")
        ax2.plot(lam, chord_num(lam, speed) * np.ones_like(lam), ls=ls,
                 label=f"V = {speed:g} m/s")
    for ax in (ax1, ax2):
        vline(ax, lam_star, rf"target slip $\lambda^* = {lam_star:g}$")
        ax.set_xlabel(r"slip ratio $\lambda$ [-]")
    ax2.axhline(0.0, color="grey", lw=0.6, label="zero slope")
    ax1.set_ylabel(r"friction coefficient $\mu(\lambda, V)$ [-]")
    ax2.set_ylabel(r"chord slope $E_\alpha/F_{z\alpha}$ [-]")
    ax1.set_title(f"friction curve (option {friction})", fontsize=9)
    ax2.set_title(r"chord slope $[\mu(\lambda) - \mu(\lambda^*)]/(\lambda - \lambda^*)$",
                  fontsize=9)
    legend(ax1)
    legend(ax2)
    return fig


def margins_figure(margins: dict[str, np.ndarray], v_c: float):
    r"""The sampled controllability margin :math:`\sigma_{min}(A_1[0{:}3, 3{:}7])` of
    :func:`nominal_margins` against :math:`V_x`, both factorisations, with :math:`V_c`."""
    fig, axes = figure(1, 1, figsize=(8, 3.6))
    ax = axes[0, 0]
    for force, ls in (("chord", "-"), ("secant", "--")):
        ax.semilogy(margins["V_x"], margins[force], ls=ls, label=f"{force} SDC")
    vline(ax, v_c, f"$V_c$ = {v_c:.3f} m/s: chord slope zero at $\\lambda^*$", color="grey")
    ax.set_xlabel(r"$V_x$ [m/s]")
    ax.set_ylabel(r"$\sigma_{min}(A_1[0{:}3, 3{:}7])$ [SI]")
    ax.set_title(r"straight braking, every wheel at $\lambda^*$ (sampled)", fontsize=9)
    legend(ax)
    return fig


def margin_map_figure(mm, roots=None, v_crit: float | None = None, title: str | None = None):
    r"""The margin map :math:`\alpha^*(\lambda, V_x)` on a symmetric-log colour scale
    (linear within :math:`\pm 10^{-3}` 1/s), so neither the thin valley near 0 nor the
    deep negative values above the critical speed are clipped; optionally the proved zero
    set :math:`\lambda_0(V)` and the critical speed."""
    from matplotlib.colors import SymLogNorm

    fig, axes = figure(1, 1, figsize=(8.5, 4.4))
    ax = axes[0, 0]
    reach = float(np.nanmax(np.abs(mm.alpha)))
    norm = SymLogNorm(linthresh=1e-3, linscale=1.0, vmin=-reach, vmax=reach, base=10)
    im = ax.pcolormesh(mm.speeds, mm.slips, mm.alpha, shading="nearest", cmap="RdBu",
                       norm=norm)
    fig.colorbar(im, ax=ax, label=r"$\alpha^*$ [1/s] (symmetric log, linear within "
                 r"$\pm 10^{-3}$)")
    if roots is not None:
        ax.plot(mm.speeds, roots, "k--", lw=0.8, label=r"$E = 0$: $\lambda_0(V)$ (proved)")
    if v_crit is not None:
        vline(ax, v_crit, f"$V_{{crit}}$ = {v_crit:.2f} m/s (proved)", lw=0.8)
    ax.set_xlabel(r"$V_x$ [m/s]")
    ax.set_ylabel(r"slip ratio $\lambda$ of every wheel [-]")
    ax.set_title(title or f"stabilizability margin of the {mm.sdc_force} SDC pair, straight "
                 f"braking (range {np.nanmin(mm.alpha):.3g} to {np.nanmax(mm.alpha):.3g} 1/s)",
                 fontsize=9)
    if roots is not None or v_crit is not None:
        legend(ax, loc="upper left", fontsize=8)
    return fig
