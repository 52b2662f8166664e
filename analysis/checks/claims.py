"""The claims of the seed: ids, sources, statements and printed values.

The ids and the ``thesis`` values are a fixed interface (outside tools read them):
add entries freely, never rename one.  ``printed`` keeps the seed's digits as
text, because the tolerance of "reproduced" is half a unit of the last printed digit.

Examples
--------
>>> claim = CLAIMS["C3.J"]
>>> claim.chapter, claim.printed["SDRE0"], claim.thesis["SDRE0"]
(3, '9.2265e5', 922650.0)
"""
from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from vehicle_workbench.analysis.ledger import Claim

__all__ = ["CLAIMS"]

_TABLE = [
    # Chapter 3: braking, SDRE + ISMC
    Claim("C3.identity", 3, "§3.3.2, eq. (3.4)",
          "A1(e1) e1 + b(e1) = f1(e1) for the SDC factorisation", "0", printed_by_seed=False),
    Claim("C3.M.zero_block", 3, "§3.3.2, Assumption 3.4",
          "the top-left 3x4 block of M is zero", "0", printed_by_seed=False),
    Claim("C3.M21", 3, "§3.3.2, Assumption 3.4",
          "M21 = diag[1/tau, Rw/(Jw e1), Rw/(Jw e1), Rw/(Jw e1)]",
          "diag(1/tau, R_w/(J_w*V_x), R_w/(J_w*V_x), R_w/(J_w*V_x))"),
    Claim("C3.detM12", 3, "§3.3.2, Assumption 3.4",
          "det(M12) = -2 E1 E2 E3 Rw^3 l3 sin(delta) / (Jw^3 Jv m^2 e1^3)",
          "-2*E1*E2*E3*R_w**3*l_3*sin(delta)/(J_w**3*J_v*m**2*V_x**3)"),
    Claim("C3.detM12.delta0", 3, "§3.3.2, Assumption 3.4",
          "for delta = 0 (5th column <- first column of A1^2 G1) det(M12) is a bracket "
          "(1-lf)(...)E1^2 + (1-lrr)E1E2 + (1-lrl)E1E3, nonzero unless all wheels lock"),
    Claim("C3.E_nonzero", 3, "§3.3.2, Appendix 3.A",
          "E1, E2, E3 are nonzero scalars (so controllable iff delta != 0)"),
    Claim("C3.controllable", 3, "§3.3.2, Assumption 3.4",
          "(A1, G1) is controllable before the vehicle is fully stopped"),
    Claim("C3.stabilizable", 3, "§3.3.2, Assumption 3.4",
          "(A, B) stabilizable if (A1, G1) controllable; (A, Q^1/2) observable as Q > 0"),
    Claim("C3.reaching", 3, "§3.2, eq. (3.12)",
          "ISMC reaching condition sigma' sigma_dot <= -rho_g ||(Ds G1)' sigma||"),
    Claim("C3.sim.vx_to_zero", 3, "§3.3.3, Fig. 3.2(a)",
          "Vx converges to zero in all three cases"),
    Claim("C3.sim.sdre1_lateral", 3, "§3.3.3, Figs. 3.2(b)-(d)",
          "SDRE1's Vy, gamma, delta are much larger than the other two cases'"),
    Claim("C3.sim.sdre1_lambda_rl", 3, "§3.3.3, Fig. 3.3(c)",
          "lambda_rl -> lambda* is not achieved for SDRE1"),
    Claim("C3.sim.in_layer", 3, "§3.3.3, Fig. 3.4",
          "all sliding variables stay within the boundary layer"),
    Claim("C3.sim.eps_trend", 3, "§3.3.3",
          "the smaller epsilon, the closer SDRE+ISMC is to SDRE0"),
    Claim("C3.sim.trl_actual", 3, "§3.3.3, Fig. 3.5(d)",
          "the actual Trl of SDRE+ISMC approximates SDRE0's"),
    Claim("C3.sim.deltaS", 3, "§3.3.3, Fig. 3.5(a)",
          "delta_S of SDRE+ISMC is much smaller than SDRE1's"),
    Claim("C3.J", 3, "§3.3.3",
          "J_SDRE1 = 9.2539e5, J_SDRE0 = 9.2265e5, J_SDRE+ISMC = 9.0261e5",
          {"SDRE1": "9.2539e5", "SDRE0": "9.2265e5", "SDRE+ISMC": "9.0261e5"}),
    Claim("C3.J.order", 3, "§3.3.3",
          "J_SDRE1 < J_SDRE0 < J_SDRE+ISMC, as printed",
          "J_SDRE1 < J_SDRE0 < J_SDRE+ISMC"),
    Claim("C3.coupled", 3, "§3.3.3, Figs. 3.6-3.9",
          "with coupled Ds, Tf and Trr help compensate Trl's degradation"),
    # Chapter 4: yaw, reliable SMC
    Claim("C4.reldeg", 4, "§4.2.1, eq. (4.10)",
          "y = gamma has relative degree 2", "0", printed_by_seed=False),
    Claim("C4.pinv", 4, "§4.2.1, eq. (4.24)",
          "G_H G_H^+ = 1 when rank G_H = 1", "0", printed_by_seed=False),
    Claim("C4.sliding", 4, "§4.2.1, eq. (4.25)",
          "sigma sigma_dot <= -eta |sigma| under Assumption 4.1"),
    Claim("C4.fdd", 4, "§4.2.3, eqs. (4.27)-(4.28)",
          "the residual's diagnosis error converges to zero exponentially at rate a_i"),
    Claim("C4.gamma_ss", 4, "§4.1, eq. (4.9)",
          "steady-state yaw-rate gain gamma_ss at V = 30 (not printed; implied by "
          "max l_t gamma_d/V = 0.016)"),
    Claim("C4.lt_ratio", 4, "§4.3.1",
          "max{l_t gamma_d / V} at V = 30 is 0.016", "0.016"),
    Claim("C4.beta_coeffs", 4, "§4.3.1, eq. (4.26)",
          "(4.26) at V = 30 is beta_dot = -0.90 beta - gamma_d + 0.90 delta",
          {"beta_coeff": "0.90", "delta_coeff": "0.90"}),
    Claim("C4.beta_bound", 4, "§4.3.1, eq. (4.26)",
          "max_t |beta| = 0.3678 at around t = 2.60",
          {"max_abs_beta": "0.3678", "t_peak": "2.60"}),
    Claim("C4.sim.beta_within", 4, "§4.3.1, Fig. 4.2(b)",
          "the simulated RSMC beta stays within the bound 0.3678", "0.3678"),
    Claim("C4.sim.detect", 4, "§4.3.1, Fig. 4.4(a)",
          "the fault is detected at about t = 2.506", "2.506"),
    Claim("C4.sim.speed", 4, "§4.3.1, Fig. 4.2(a)",
          "V falls from 30 to 24.48 (RSMC) and to 16.3 (SMC)",
          {"RSMC": "24.48", "SMC": "16.3"}),
    Claim("C4.sim.sigma", 4, "§4.3.1, Fig. 4.5",
          "RSMC's sigma returns to the boundary layer after the fault; SMC's does not, "
          "even for t >= 5"),
    Claim("C4.sim.residual", 4, "§4.3.1, Fig. 4.4(a)",
          "r4 quickly decreases to zero after the switch"),
    Claim("C4.sim.controls_after_5", 4, "§4.3.1, Fig. 4.4(c)",
          "RSMC's controls stay near zero for t >= 5"),
    Claim("C4.sim.multi_fault", 4, "§4.3",
          "RSMC still tracks with two and three actuator faults"),
    Claim("C4.tyre_consistency", 4, "§4.3",
          "Cf = Cr = 8741 N/rad is consistent with the Magic Formula data", "8741"),
    # Added by the workbench: findings beyond the seed's own statements, in a section
    # of their own; each statement says what the workbench tested.
    Claim("C3.lmi.common_lyapunov", 3, "§3.3.2, Assumption 3.4",
          "pointwise stabilizability (Assumption 3.4) is what the seed relies on for the "
          "SDRE loop; a common quadratic Lyapunov function of the frozen closed loops "
          "A1 - G1 R^-1 G1' P over the envelope would back that between samples",
          added=True),
    Claim("C4.lmi.beta_peak", 4, "§4.3.1, eq. (4.26)",
          "the bound max|beta| = 0.3678 read as a bound for every steering input with "
          "|delta| <= 0.05 (gamma_d = gamma_ss delta): the invariant-ellipsoid LMI bound",
          "0.3678", added=True),
    Claim("C3.critical_speed", 3, "§3.3.2, bicycle part of the braking model",
          "the seed's vehicle oversteers (Cf l1 > Cr l2): straight running is unstable "
          "above the critical speed, and the seed's runs start above it", added=True),
    Claim("C3.sim.actuators", 3, "§3.3.3, Figs. 3.5",
          "the three chapter-3 runs use only physical actuation: braking torques of one "
          "sign (no drive) and commanded steering within the steering envelope",
          added=True),
    Claim("C3.sim.saturated", 3, "§3.3.3",
          "the C3.sim claims re-run with saturated actuators "
          "(braking.actuators=saturated): which still hold", added=True),
    Claim("C4.scenario.adhesion", 4, "§4.3.1",
          "the demanded lane change is within the tyre-road adhesion limit: "
          "max V |gamma_d| <= mu_peak g", added=True),
    Claim("C4.beta_bound.assumptions", 4, "§4.3.1, eq. (4.26)",
          "along the simulated RSMC run the assumptions of (4.26) hold: small beta, "
          "slip angles inside the tyres' linear range", added=True),
    # the falsification campaigns (analysis/checks/falsify.py)
    Claim("C4.falsify.beta_bound", 4, "§4.3.1",
          "over the fault envelope (up to three faults, onsets in [1, 8] s, kappa in "
          "[0, 1.2]) no run exceeds max|beta| = 0.3678", added=True),
    Claim("C4.falsify.tracking", 4, "§4.3",
          "after any single fault RSMC keeps |gamma - gamma_d| within the "
          "C4.sim.multi_fault limit", added=True),
    Claim("C3.falsify.slip_tracking", 3, "§3.3",
          "SDRE+ISMC keeps every wheel's slip within 0.05 of its target until Vx < 5 m/s, "
          "adhesion scaled by [0.6, 1.0], initial speed in [20, 35] m/s", added=True),
]

CLAIMS: Mapping[str, Claim] = MappingProxyType({c.id: c for c in _TABLE})
assert len(CLAIMS) == len(_TABLE), "duplicate claim id"
