"""C4.lmi.beta_peak: an input-independent side-slip bound for (4.26) by LMI (cvxpy).

The check is three parts: :func:`beta_peak_facts` computes the bounds and the replayed
input (no text), :func:`beta_peak_status` is the verdict, :func:`beta_peak_reason` states
why, :func:`beta_peak_detail` is the ledger's detail text.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.analysis.lmi import peak_bound
from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    gamma_ss_at,
    side_slip_system,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.side_slip import simulate_constant_steering

SPEED = 30

METHOD = "invariant-ellipsoid LMI (cvxpy, Clarabel; numerical) + a replayed worst-case input"


@dataclass(frozen=True)
class BetaPeakFacts:
    r"""Invariant-ellipsoid bounds of :math:`|\beta|` for (4.26) under any
    :math:`|\delta| \le \delta_{max}`.

    With :math:`\gamma_d = \gamma_{ss}\delta` (4.9), (4.26) reads
    :math:`\dot\beta = a\beta + b\delta`, :math:`a = a_\beta`,
    :math:`b = a_\gamma\gamma_{ss} + a_\delta`; its smallest invariant bound is
    :math:`|b|\delta_{max}/(-a)` (closed form), which the scalar LMI reproduces.

    Attributes
    ----------
    which :
        The (4.26) coefficients (``printed`` or ``physical``).
    delta_max :
        The steering amplitude :math:`\delta_0`.
    lmi_bound :
        The scalar LMI's bound of :math:`|\beta|`.
    closed_form :
        :math:`|b|\delta_{max}/(-a)` (exact).
    lmi_bound_filtered :
        The bound with the reference filter (4.8) as a second state.
    constant_input_reaches :
        :math:`\max|\beta|` within 10 s under the constant input
        :math:`\delta = -\delta_{max}`.
    seed_signal_max :
        The certified maximum under the seed's lane change (C4.beta_bound).
    printed :
        The seed's bound 0.3678.
    holds :
        Whether ``lmi_bound <= printed``: the printed bound covers every input.
    """

    which: str
    delta_max: float
    lmi_bound: float
    closed_form: sp.Expr
    lmi_bound_filtered: float | None
    constant_input_reaches: float
    seed_signal_max: float
    printed: str
    holds: bool

    @property
    def value(self) -> dict:
        return {"lmi_bound": self.lmi_bound, "lmi_bound_filtered": self.lmi_bound_filtered,
                "seed_signal_max": self.seed_signal_max,
                "constant_input_reaches": self.constant_input_reaches}


def beta_peak_facts(which: str = "printed", speed: float = SPEED) -> BetaPeakFacts:
    """Solve both peak LMIs and replay the constant worst-case steering input.

    Raises ``ArithmeticError`` when the scalar LMI fails.
    """
    printed = CLAIMS["C4.lmi.beta_peak"].printed
    delta_max = float(yaw_parameters()[yaw_symbols()["delta_amp"]])
    c = beta_coefficients(which, speed)
    # gamma_d = gamma_ss delta: beta_dot = a_beta beta + (a_gamma gamma_ss + a_delta) delta
    a = float(c.a_beta)
    b = float(c.a_gamma * gamma_ss_at(speed) + c.a_delta)
    static = peak_bound(np.array([[a]]), np.array([[b]]), np.array([[1.0]]), delta_max)
    A, Bv, _ = side_slip_system(which, speed)
    filtered = peak_bound(np.array(A, dtype=float), np.array(Bv, dtype=float),
                          np.array([[1.0, 0.0]]), delta_max)
    if static.bound is None:
        raise ArithmeticError(f"peak LMI failed: {static.detail}")
    # a concrete input that comes close to the bound: the constant delta = -delta_max
    worst = simulate_constant_steering(which, -delta_max, t_end=10.0, speed=speed)
    return BetaPeakFacts(which, delta_max, static.bound, sp.Abs(b) * delta_max / -a,
                         filtered.bound, float(np.abs(worst.beta).max()),
                         beta_bound(which, speed).value, printed,
                         static.bound <= float(printed))


def beta_peak_status(facts: BetaPeakFacts) -> str:
    """``reproduced`` when the printed bound covers every input of that size."""
    return "reproduced" if facts.holds else "differs"


def _input_sentence(facts: BetaPeakFacts) -> str:
    """The detail's sentence on the constant input and what the printed bound covers."""
    return (f"The constant input delta = -{facts.delta_max} drives |beta| to "
            f"{facts.constant_input_reaches:.6f} within 10 s, so {facts.printed} bounds the "
            f"seed's one lane-change signal ({facts.seed_signal_max:.6f}) but "
            f"{'also' if facts.holds else 'not'} every steering input of that size.")


def beta_peak_reason(facts: BetaPeakFacts) -> str:
    """Why the verdict: the input that exceeds the printed bound, or the bound that covers it."""
    if facts.holds:
        return (f"The smallest invariant bound of |beta| for |delta| <= {facts.delta_max} is "
                f"{facts.lmi_bound:.6f}, within the printed {facts.printed}, so "
                f"{facts.printed} bounds every steering input of that size.")
    return _input_sentence(facts)


def beta_peak_detail(facts: BetaPeakFacts) -> str:
    """The ledger's detail text of C4.lmi.beta_peak."""
    return (f"{facts.which} coefficients, |delta| <= {facts.delta_max}: the smallest invariant "
            f"bound of |beta| is {facts.lmi_bound:.6f} (closed form |b| w/a = "
            f"{float(facts.closed_form):.6f}; with the reference filter as a second state the "
            f"ellipsoid gives {facts.lmi_bound_filtered:.6f}). {_input_sentence(facts)}")


@check("C4.lmi.beta_peak")
def beta_peak(ctx: CheckContext) -> Finding:
    facts = beta_peak_facts(ctx.interpretation["yaw"]["beta_coeffs"])
    return Finding(facts.value, beta_peak_status(facts), METHOD, beta_peak_detail(facts),
                   evidence="computed", reason=beta_peak_reason(facts))
