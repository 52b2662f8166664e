"""Figures of the chapter-3 proofs: the envelope certificate in the (lambda, V_x) plane,
and the controllability margin along straight braking (sampled evidence)."""
from __future__ import annotations

import numpy as np

from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols

__all__ = ["envelope_figure", "nominal_margins"]


def envelope_figure(chord, secant):
    """The (lambda, V_x) picture of the slope certificates: where the factors are proved
    nonzero (green: > 0, blue: < 0), undecided boxes (red), the counterexample speeds."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, cert in zip(axes, (chord, secant)):
        sc = cert.slope.certificate
        colours = {1: "#9fd49f", -1: "#9fb8e0"}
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
        ax.axvline(lam_star, color="k", lw=0.6, ls=":")
        ax.set_xlim(0, 1)
        ax.set_ylim(0.5, 35)
        ax.set_xlabel("lambda")
        ax.set_title(f"{cert.sdc_force}: certified share {cert.fraction:.7f}, "
                     f"{len(cert.counterexamples)} counterexamples", fontsize=9)
    axes[0].set_ylabel("V_x [m/s]")
    fig.suptitle(f"slope sign certificate ({chord.friction}); green > 0, blue < 0, red "
                 f"undecided, x = uncontrollable states", fontsize=10)
    return fig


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
