"""The thesis's claims ledger: the one :class:`~analysis.ledger.Ledger` the engine is
handed, with the claims table, the option table, the chapters and the notebooks.

Every module of this package registers its checks with ``@check(id)`` (the ledger's
:meth:`~analysis.ledger.Ledger.check`).

Examples
--------
>>> LEDGER.claims["C4.reldeg"].statement
'y = gamma has relative degree 2'
>>> LEDGER.default_interpretation()["braking"]["sdc_force"]
'chord'
"""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import Ledger
from vehicle_workbench.proofs.options import OPTIONS

__all__ = ["LEDGER", "NOTEBOOKS", "check"]

#: The notebooks (``notebooks/NAME.ipynb``): what each shows and the claims it covers.
NOTEBOOKS: Mapping[str, tuple[str, tuple[str, ...]]] = MappingProxyType({
    "braking_sdc": ("Chapter 3: the SDC factorisation, M and det(M12), where (A1, G1) is "
                    "controllable over the envelope (the controllability map), the "
                    "stabilizability margin map over (lambda, V_x), chord against secant",
                    ("C3.identity", "C3.M.zero_block", "C3.M21", "C3.detM12",
                     "C3.detM12.delta0", "C3.E_nonzero", "C3.controllable",
                     "C3.stabilizable", "C3.critical_speed")),
    "braking_sim": ("Chapter 3 re-simulated: SDRE0, SDRE1 and SDRE+ISMC under the degraded "
                    "rear-left brake, the reaching condition and the boundary layer, "
                    "convergence in the step, each claim's status under friction_velocity "
                    "x bias",
                    ("C3.reaching", "C3.sim.vx_to_zero", "C3.sim.sdre1_lateral",
                     "C3.sim.sdre1_lambda_rl", "C3.sim.in_layer", "C3.sim.eps_trend",
                     "C3.sim.trl_actual", "C3.sim.deltaS", "C3.J", "C3.J.order",
                     "C3.coupled")),
    "check_sdc": ("Tutorial of `workbench check-sdc`: checking an SDC factorisation before "
                  "it ships (proved / refuted / unknown / sampled), ending with the "
                  "chapter-3 braking factorisations",
                  ("C3.identity", "C3.controllable", "C3.stabilizable")),
    "yaw_rsmc": ("Chapter 4 by machine: the Magic Formula data against Cf = Cr, relative "
                 "degree 2 and where it is lost, the law (4.24), the sliding inequality "
                 "(4.25), the fault observer (4.27)-(4.28)",
                 ("C4.reldeg", "C4.pinv", "C4.sliding", "C4.fdd", "C4.tyre_consistency")),
    "beta_bound": ("The side-slip bound of section 4.3.1 re-derived: gamma_ss, the "
                   "coefficients of (4.26), its closed form and the certified maximum",
                   ("C4.gamma_ss", "C4.lt_ratio", "C4.beta_coeffs", "C4.beta_bound")),
    "yaw_sim": ("Chapter 4 simulated: SMC against reliable SMC with fault detection, the "
                "side slip against (4.26), the calibration of rho, two and three faults, "
                "which claims hold under which reading of the open options",
                ("C4.sim.beta_within", "C4.sim.detect", "C4.sim.speed", "C4.sim.sigma",
                 "C4.sim.residual", "C4.sim.controls_after_5", "C4.sim.multi_fault",
                 "C4.beta_bound.assumptions", "C4.scenario.adhesion")),
})

#: The alternative value of each numeric option in the option matrix: the coupled sliding
#: matrix of the seed's Figs. 3.6-3.9 (c = 0.5), a boundary layer twice as wide, and the
#: switching gain at about the disturbance bound (the rho of the chapter-4 sensitivity
#: study).
NUMERIC_ALTERNATIVES = MappingProxyType({"braking.ds_coupling": (0.5,), "braking.eps": (1e-2,),
                                         "yaw.rho": (2.0,)})

LEDGER = Ledger(
    name="the thesis",
    claims=CLAIMS,
    checks="vehicle_workbench.analysis.checks",
    options=OPTIONS,
    introduction=("The workbench re-derives, re-checks and re-simulates the claims of the "
                  "thesis (the seed) on its two controllers: the SDRE + integral sliding "
                  "mode braking controller (chapter 3) and the reliable sliding mode yaw "
                  "controller (chapter 4). Each claim below has a status computed by its "
                  "check; its section says what was found, why, and how."),
    chapters=MappingProxyType({3: "Braking, chapter 3 (SDRE + ISMC)",
                               4: "Yaw, chapter 4 (reliable SMC)"}),
    section_chapter=MappingProxyType({"braking": 3, "yaw": 4}),
    numeric_alternatives=NUMERIC_ALTERNATIVES,
    notebooks=NOTEBOOKS,
    notebook_dir=Path(__file__).resolve().parents[2] / "notebooks",
)

#: The decorator registering a check of :data:`LEDGER` (``@check("C4.reldeg")``).
check = LEDGER.check
