"""Ledger checks of the chapter-3 proofs: the SDC identity (3.4), M, M21, det(M12), the
δ = 0 construction, the slopes E_alpha, controllability over the envelope and
stabilizability (seed §3.3.2, Assumption 3.4).

Each check is four parts: a ``*_facts`` function computing a frozen dataclass of what
the workbench found (no text), a ``*_status`` verdict on those facts, a ``*_reason``
sentence saying why the verdict is what it is, and a ``*_detail`` formatter producing the
ledger's detail text from them.  The expensive
certificates (:func:`chapter3_symbolic`, :func:`envelope_certificate`, :func:`zero_set`)
are cached where they are computed, so checks that share one share its cache entry.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from vehicle_workbench.analysis.braking.figures import envelope_caption, envelope_figure
from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.proofs.braking.chord_slope import RootEnclosure, ZeroSet, zero_set
from vehicle_workbench.proofs.braking.controllability import (
    StabilizabilityStructure,
    chapter3_symbolic,
    seed_bracket_delta0,
)
from vehicle_workbench.proofs.braking.envelope import (
    Counterexample,
    EnvelopeCertificate,
    envelope_certificate,
    replay_counterexample,
)
from vehicle_workbench.proofs.braking.friction import lambda_peak_v
from vehicle_workbench.proofs.braking.model import WHEELS, braking_model
from vehicle_workbench.proofs.braking.parameters import (
    braking_parameters,
    braking_symbols,
    initial_state,
)

OTHER_FORCE = {"chord": "secant", "secant": "chord"}
OTHER_FRICTION = {"lambda_v": "v", "v": "lambda_v"}

METHOD_IDENTITY = ("symbolic identity (sympy): A1 e1 + b - f1 with abstract forces F0 + E e, "
                   "cancel; per-wheel force identity F0 + E e = mu Fz (exp_moment rewritten, "
                   "cancel); augmented pair A[e1; e8] = [f1; -k1 e8]")
METHOD_ZERO_BLOCK = "symbolic (sympy): M = [G1, (A1 G1)[:, T_f, T_rr, T_rl]] on abstract slopes"
METHOD_M21 = "symbolic (sympy): M[3:7, 0:4] = G1[3:7, :]"
METHOD_DET_M12 = "symbolic (sympy): Berkowitz determinant of M12, factor"
METHOD_DET_DELTA0 = ("symbolic (sympy): column 5 of M <- (A1^2 G1)[:, 0], delta = 0, Berkowitz, "
                     "factor; arb branch and bound for the sign of the speed factor and of the "
                     "slope at lambda = 1")
METHOD_E_NONZERO = ("arb branch and bound (rigorous sign certificate of the slope over "
                    "(lambda, V_x)) + interval Newton root enclosures + derivative sign for "
                    "uniqueness")
METHOD_CONTROLLABLE = ("arb branch and bound per factor of the factored det(M12) of four "
                       "block-triangular M-constructions (rigorous; volume of the certified set "
                       "computed exactly from the proved boxes); PBH families solved "
                       "symbolically, counterexample states with interval-Newton slope zeros, "
                       "replayed at 50 digits")
METHOD_STABILIZABLE = ("symbolic block structure (PBH) + arb sign certificate of b_1; "
                       "stabilizability at the certified uncontrollable states of "
                       "C3.controllable from their exact eigenvalue")


def _options(ctx: CheckContext) -> tuple[str, str]:
    b = ctx.interpretation["braking"]
    return b["friction_velocity"], b["sdc_force"]


def _parse(text: str, model) -> sp.Basic:
    names = {str(s): s for s in (*model.states, *model.E, *braking_symbols().values())}
    names["diag"] = sp.diag
    return sp.parse_expr(text, local_dict=names)


def _lambda_star() -> float:
    return float(braking_parameters()[braking_symbols()["lambda_star"]])


# --- C3.identity ------------------------------------------------------------------------

@dataclass(frozen=True)
class IdentityFacts:
    r"""The SDC identity :math:`A_1(e_1)e_1 + b(e_1) = f_1(e_1)` (3.4).

    Attributes
    ----------
    friction, force :
        The interpretation's friction law and SDC factorisation.
    structural :
        :math:`A_1e_1 + b - f_1` with abstract forces :math:`F^0_\alpha + E_\alpha e_{4+\alpha}`.
    force_residuals :
        :math:`F^0_\alpha + E_\alpha e_{4+\alpha} - \mu(\lambda_\alpha)F_{z\alpha}` per wheel.
    augmented :
        :math:`A[e_1; e_8] - [f_1; -k_1e_8]`.
    residual :
        The combined residual of ``force`` (0 when proved).
    other_residual :
        The same for the other factorisation.
    """

    friction: str
    force: str
    structural: tuple
    force_residuals: tuple
    augmented: tuple
    residual: sp.Expr
    other_residual: sp.Expr

    @property
    def value(self) -> str:
        return str(self.residual)


def identity_facts(friction: str = "lambda_v", force: str = "chord") -> IdentityFacts:
    """The residuals of (3.4) under both factorisations."""
    proofs = {f: chapter3_symbolic(friction, f).identity for f in ("chord", "secant")}
    mine = proofs[force]
    return IdentityFacts(friction, force, tuple(mine.structural), tuple(mine.force),
                         tuple(mine.augmented), mine.residual,
                         proofs[OTHER_FORCE[force]].residual)


def identity_status(facts: IdentityFacts) -> str:
    """``reproduced`` when the residual is exactly 0."""
    return "reproduced" if facts.residual == 0 else "differs"


def identity_reason(facts: IdentityFacts) -> str:
    """Why C3.identity has its status: the residuals of (3.4) under the interpretation."""
    return (f"{facts.force} factorisation, friction {facts.friction}: structural residual "
            f"{list(facts.structural)}, force residuals {list(facts.force_residuals)}, "
            f"augmented residual {list(facts.augmented)}.")


def identity_detail(facts: IdentityFacts) -> str:
    """The ledger's detail text of C3.identity."""
    return (f"{identity_reason(facts)} The other factorisation "
            f"({OTHER_FORCE[facts.force]}) gives residual {facts.other_residual}. The chord "
            f"slope is entire (written with phi_0(x) = (e^x - 1)/x), so the identity holds on "
            f"all of V_x > 0 including e_alpha = 0.")


@check("C3.identity")
def identity(ctx: CheckContext) -> Finding:
    facts = identity_facts(*_options(ctx))
    return Finding(facts.value, identity_status(facts), METHOD_IDENTITY, identity_detail(facts),
                   evidence="proved", reason=identity_reason(facts))


# --- C3.M.zero_block --------------------------------------------------------------------

@dataclass(frozen=True)
class ZeroBlockFacts:
    r"""The zero block :math:`M[0:3, 0:4] = G_1[0:3, :]` of
    :math:`M = [G_1, (A_1G_1)[:, T_f, T_{rr}, T_{rl}]]`.

    Attributes
    ----------
    block :
        The derived block.
    delta0_zero :
        Whether the δ = 0 variant's block is zero too.
    """

    block: sp.Matrix
    delta0_zero: bool

    @property
    def zero(self) -> bool:
        return self.block.is_zero_matrix

    @property
    def value(self) -> str:
        return "0" if self.zero else str(self.block)


def zero_block_facts(friction: str = "lambda_v", force: str = "chord") -> ZeroBlockFacts:
    """The upper-left block of M and of its δ = 0 variant."""
    sym = chapter3_symbolic(friction, force)
    return ZeroBlockFacts(sym.structure.zero_block, sym.delta0.zero_block.is_zero_matrix)


def zero_block_status(facts: ZeroBlockFacts) -> str:
    """``reproduced`` when the block is identically zero."""
    return "reproduced" if facts.zero else "differs"


def _zero_block_text(facts: ZeroBlockFacts) -> str:
    return f"M[0:3, 0:4] = G1[0:3, :] = {facts.block.tolist()}"


def zero_block_reason(facts: ZeroBlockFacts) -> str:
    """Why C3.M.zero_block has its status: the derived block, zero or not."""
    return (f"{_zero_block_text(facts)}: "
            + ("G1 acts only on the delta and slip rows." if facts.zero else
               "not zero, so G1 acts on the V_x, V_y and gamma rows too."))


def zero_block_detail(facts: ZeroBlockFacts) -> str:
    """The ledger's detail text of C3.M.zero_block."""
    return (f"{_zero_block_text(facts)}: G1 acts only on the delta and "
            f"slip rows. The same holds for the delta = 0 variant "
            f"({'zero' if facts.delta0_zero else 'NOT zero'}), which only changes column 5.")


@check("C3.M.zero_block")
def zero_block(ctx: CheckContext) -> Finding:
    facts = zero_block_facts(*_options(ctx))
    return Finding(facts.value, zero_block_status(facts), METHOD_ZERO_BLOCK,
                   zero_block_detail(facts), evidence="proved", reason=zero_block_reason(facts))


# --- C3.M21 -----------------------------------------------------------------------------

@dataclass(frozen=True)
class M21Facts:
    r"""The block :math:`M_{21} = M[3:7, 0:4] = G_1[3:7, :]`.

    Attributes
    ----------
    derived :
        The derived block.
    printed :
        The seed's form, as printed.
    identical :
        Derived minus printed cancels to the zero matrix.
    """

    derived: sp.Matrix
    printed: str
    identical: bool

    @property
    def value(self) -> str:
        """``diag(...)`` of the derived block, or the whole matrix."""
        d = self.derived
        return (f"diag({', '.join(str(d[i, i]) for i in range(4))})"
                if d.is_diagonal() else str(d))


def m21_facts(friction: str = "lambda_v", force: str = "chord") -> M21Facts:
    """Derive M21 and compare it with the printed form."""
    model = braking_model(friction, force)
    derived = chapter3_symbolic(friction, force).structure.M21
    printed = CLAIMS["C3.M21"].printed
    identical = (derived - _parse(printed, model)).applyfunc(sp.cancel).is_zero_matrix
    return M21Facts(derived, printed, identical)


def m21_status(facts: M21Facts) -> str:
    """``reproduced`` when derived and printed M21 are identical."""
    return "reproduced" if facts.identical else "differs"


def m21_reason(facts: M21Facts) -> str:
    """Why C3.M21 has its status: derived against printed M21."""
    return (f"derived M21 = {facts.value}; printed {facts.printed} "
            f"({'identical' if facts.identical else 'different'}).")


def m21_detail(facts: M21Facts) -> str:
    """The ledger's detail text of C3.M21."""
    return f"{m21_reason(facts)} Nonsingular for V_x > 0 (the seed's 'e1 != 0')."


@check("C3.M21")
def m21(ctx: CheckContext) -> Finding:
    facts = m21_facts(*_options(ctx))
    return Finding(facts.value, m21_status(facts), METHOD_M21, m21_detail(facts), evidence="proved",
                   reason=m21_reason(facts))


# --- C3.detM12 --------------------------------------------------------------------------

@dataclass(frozen=True)
class DetM12Facts:
    r""":math:`\det M_{12}` of the seed's M, against its printed form.

    Attributes
    ----------
    force :
        The factorisation (its slopes are E1, E2, E3).
    derived :
        The Berkowitz determinant, factored.
    sign :
        ``1`` when derived = printed, ``-1`` when derived = -printed, else ``None``.
    ratio :
        derived / printed, cancelled, when ``sign`` is ``None`` (else ``None``).
    determinants :
        :math:`\det M_{12}` of every choice of three columns of :math:`A_1G_1`, keyed by
        the column left out.
    """

    force: str
    derived: sp.Expr
    sign: int | None
    ratio: sp.Expr | None
    determinants: dict

    @property
    def value(self) -> str:
        return str(self.derived)


def det_m12_facts(friction: str = "lambda_v", force: str = "chord") -> DetM12Facts:
    """Derive det(M12) and relate it to the printed form (equal, opposite, or a ratio)."""
    model = braking_model(friction, force)
    sym = chapter3_symbolic(friction, force)
    derived = sym.structure.det_M12
    printed = _parse(CLAIMS["C3.detM12"].printed, model)
    sign, ratio = None, None
    if sp.cancel(derived - printed) == 0:
        sign = 1
    elif sp.cancel(derived + printed) == 0:
        sign = -1
    else:
        ratio = sp.cancel(derived / printed)
    return DetM12Facts(force, derived, sign, ratio, sym.determinants)


def det_m12_status(facts: DetM12Facts) -> str:
    """``reproduced`` only when identical, sign included."""
    return "reproduced" if facts.sign == 1 else "differs"


def det_m12_reason(facts: DetM12Facts) -> str:
    """Why C3.detM12 has its status: the derived det(M12) against the printed one."""
    how = {1: "identical, sign included", -1: "opposite sign"}.get(facts.sign,
                                                                   f"ratio {facts.ratio}")
    slope = ("chord slopes E_alpha" if facts.force == "chord"
             else "secant slopes S_alpha = mu Fz/lambda")
    return (f"det(M12) = {facts.derived} ({how} to the seed's readable form), with E1, E2, E3 "
            f"the {slope}.")


def det_m12_detail(facts: DetM12Facts) -> str:
    """The ledger's detail text of C3.detM12."""
    dets = "; ".join(f"without the {k} column of A1 G1: {v}"
                     for k, v in facts.determinants.items())
    return (f"{det_m12_reason(facts)} It vanishes at delta = 0 and wherever one slope vanishes "
            f"(C3.E_nonzero). The same block argument works for every choice of three "
            f"columns of A1 G1 (each M is block triangular): {dets}. The T_f-less choice "
            f"needs only E2 E3 cos(delta) != 0, so delta = 0 is not special.")


@check("C3.detM12")
def det_m12(ctx: CheckContext) -> Finding:
    facts = det_m12_facts(*_options(ctx))
    return Finding(facts.value, det_m12_status(facts), METHOD_DET_M12, det_m12_detail(facts),
                   evidence="proved", reason=det_m12_reason(facts))


# --- C3.detM12.delta0 -------------------------------------------------------------------

@dataclass(frozen=True)
class DetDelta0Facts:
    r"""The seed's δ = 0 construction (column 5 of M ← first column of :math:`A_1^2G_1`).

    The seed argues from the bracket
    :math:`(1-\lambda_f)(1+R_w^2/J_w)E_1^2 + (1-\lambda_{rr})E_1E_2 + (1-\lambda_{rl})E_1E_3`
    that the determinant is nonzero unless all wheels lock.

    Attributes
    ----------
    derived :
        :math:`\det M_{12}` at δ = 0, factored.
    det_general :
        The same construction for any δ.
    speed_factor :
        The factor of ``derived`` that is a polynomial in :math:`V_x`.
    speed_proved :
        The sign of ``speed_factor`` is proved on :math:`0.5 \le V_x \le 35`.
    slopes :
        Names of the slopes ``derived`` contains.
    proportional :
        Whether derived / bracket is free of slopes and slip errors.
    ratio_depends_on :
        The slopes and slip errors that ratio depends on (sorted names).
    bracket_at_lock :
        The seed's bracket with every wheel locked (:math:`\lambda = 1`).
    locked_nonzero :
        The slope at :math:`\lambda = 1` is proved of one sign for every speed.
    slope_has_zeros :
        The slope vanishes somewhere on the envelope (C3.E_nonzero).
    """

    derived: sp.Expr
    det_general: sp.Expr
    speed_factor: sp.Expr
    speed_proved: bool
    slopes: tuple[str, ...]
    proportional: bool
    ratio_depends_on: tuple[str, ...]
    bracket_at_lock: sp.Expr
    locked_nonzero: bool
    slope_has_zeros: bool

    @property
    def value(self) -> str:
        return str(self.derived)


def det_delta0_facts(friction: str = "lambda_v", force: str = "chord") -> DetDelta0Facts:
    """Derive the δ = 0 determinant and test the seed's bracket argument against it."""
    model = braking_model(friction, force)
    d0 = chapter3_symbolic(friction, force).delta0
    derived = d0.det_at_zero
    bracket = seed_bracket_delta0(friction, force)
    ratio = sp.cancel(derived / bracket)
    cert = envelope_certificate(friction, force)
    slope = zero_set(friction, force)
    lam_star = braking_symbols()["lambda_star"]
    at_lock = sp.simplify(bracket.xreplace({model.states[4 + a]: 1 - lam_star
                                            for a in range(3)}))
    depends = ratio.free_symbols & set((*model.E, *model.states[4:]))
    return DetDelta0Facts(
        derived, d0.det_general, d0.speed_factor,
        cert.delta0_speed_factor.certificate.sign is not None,
        tuple(str(e) for e in model.E if derived.has(e)),
        not ratio.has(*model.E, *model.states[4:]), tuple(sorted(map(str, depends))), at_lock,
        slope.edges[1].sign is not None,  # slope at lambda = 1, all speeds
        slope.has_zeros)


def det_delta0_status(facts: DetDelta0Facts) -> str:
    """``reproduced`` when the seed's bracket is proportional to the derived determinant."""
    return "reproduced" if facts.proportional else "differs"


def _bracket_text(facts: DetDelta0Facts, derived: str) -> str:
    return (f"The seed's bracket (1-lambda_f)(1+Rw^2/Jw)E1^2 + (1-lambda_rr)E1E2 + "
            f"(1-lambda_rl)E1E3 is {'proportional' if facts.proportional else 'not proportional'}"
            f" to {derived} (their ratio depends on {list(facts.ratio_depends_on)}).")


def det_delta0_reason(facts: DetDelta0Facts) -> str:
    """Why C3.detM12.delta0 has its status: the seed's bracket against the derived det."""
    return _bracket_text(facts, "the derived det(M12) at delta = 0")


def det_delta0_detail(facts: DetDelta0Facts) -> str:
    """The ledger's detail text of C3.detM12.delta0."""
    vanish = facts.slopes
    zero_text = (f"{' or '.join(vanish)} vanishes, i.e. where lambda_rr or lambda_rl equals "
                 f"the slope zero lambda_0(V_x) of C3.E_nonzero (no wheel locked)"
                 if facts.slope_has_zeros else f"never on the envelope ({' '.join(vanish)} > 0)")
    return (
        f"derived det(M12) at delta = 0: {facts.derived}. It contains only {', '.join(vanish)} "
        f"and a speed polynomial {facts.speed_factor} "
        f"({'proved > 0' if facts.speed_proved else 'sign NOT proved'} on 0.5 <= V_x <= 35): "
        f"no (1 - lambda_alpha) terms and no E1. {_bracket_text(facts, 'it')} The seed's "
        f"argument 'nonzero unless all wheels lock' fails both ways: with every wheel locked "
        f"(lambda = 1) the bracket is "
        f"{facts.bracket_at_lock} while the derived det is nonzero (slope at lambda = 1 "
        f"{'proved < 0' if facts.locked_nonzero else 'not proved'} for every speed); and the "
        f"derived det is zero where {zero_text}. For delta != 0 the same construction gives "
        f"{facts.det_general}.")


@check("C3.detM12.delta0")
def det_delta0(ctx: CheckContext) -> Finding:
    facts = det_delta0_facts(*_options(ctx))
    return Finding(facts.value, det_delta0_status(facts), METHOD_DET_DELTA0,
                   det_delta0_detail(facts), evidence="proved", reason=det_delta0_reason(facts))


# --- C3.E_nonzero -----------------------------------------------------------------------

@dataclass(frozen=True)
class ENonzeroFacts:
    r"""Where the slopes :math:`E_\alpha = F_{z\alpha}D(\lambda_\alpha, V_x)` vanish on
    :math:`[0, 1] \times [0.5, 35]`.

    Attributes
    ----------
    friction, force :
        The interpretation's options.
    zeros :
        The zero set of D under them (sign certificate, uniqueness, root enclosures,
        :math:`V_c`).
    other_friction :
        The zero set under the other friction law.
    other_force :
        The zero set under the other factorisation.
    friction_peak :
        :math:`\ln(c_1c_2/c_3)/c_2`, the peak slip of the friction curve under ``v``.
    """

    friction: str
    force: str
    zeros: ZeroSet
    other_friction: ZeroSet
    other_force: ZeroSet
    friction_peak: float

    @property
    def value(self) -> dict:
        """The zero :math:`\\lambda_0` at 30 m/s, 0.5 and 35 m/s, and :math:`V_c`."""
        z = self.zeros
        if not z.has_zeros:
            return {"lambda_zero": None}
        at30 = next(r for r in z.roots if abs(r.speed - 30) < 1e-12)
        by_speed = {r.speed: r.mid for r in z.roots}
        value = {"lambda_zero": at30.mid, "lambda_zero_at_v_min": by_speed[0.5],
                 "lambda_zero_at_v_max": by_speed[35.0]}
        if z.v_critical is not None:
            value["v_critical"] = sum(z.v_critical) / 2
        return value


def e_nonzero_facts(friction: str = "lambda_v", force: str = "chord") -> ENonzeroFacts:
    """Zero sets of the slope under the interpretation and both alternatives.

    Examples
    --------
    >>> f = e_nonzero_facts()
    >>> round(f.friction_peak, 6), round(f.value["lambda_zero"], 6)
    (0.170008, 0.120996)
    """
    peak = lambda_peak_v().xreplace(braking_parameters())
    return ENonzeroFacts(friction, force, zero_set(friction, force),
                         zero_set(OTHER_FRICTION[friction], force),
                         zero_set(friction, OTHER_FORCE[force]), float(peak))


def e_nonzero_status(facts: ENonzeroFacts) -> str:
    """``reproduced`` when the slope is proved of one sign, else ``gap``."""
    return "reproduced" if not facts.zeros.has_zeros else "gap"


def e_nonzero_reason(facts: ENonzeroFacts) -> str:
    """Why C3.E_nonzero has its status: the sign certificate of the slope over the envelope."""
    z, force = facts.zeros, facts.force
    if not z.has_zeros:
        return (f"The {force} slope per unit load is proved "
                f"{'positive' if z.certificate.sign > 0 else 'negative'} on all of "
                f"[0, 1] x [0.5, 35] ({z.certificate.boxes} boxes), so no wheel's slope "
                f"vanishes on the envelope.")
    return (f"The {force} slope E_alpha = F_z,alpha D(lambda_alpha, V_x) vanishes on the "
            f"envelope: D is not of one sign on [0, 1] x [0.5, 35], its zero lambda_0(V_x) lies "
            f"in [{z.lambda_hull[0]:.6f}, {z.lambda_hull[1]:.6f}], and interval Newton encloses "
            f"lambda_0 = {facts.value['lambda_zero']:.6f} at V_x = 30 m/s.")


def _root_text(z) -> str:
    return "; ".join(f"V_x = {r.speed:.6g}: lambda_0 in [{r.lo:.15f}, {r.hi:.15f}]"
                     f"{' (isolated in [0, 1])' if r.isolated else ''}" for r in z.roots)


def e_nonzero_detail(facts: ENonzeroFacts) -> str:
    """The ledger's detail text of C3.E_nonzero."""
    z, force, friction = facts.zeros, facts.force, facts.friction
    if not z.has_zeros:
        what = (f"the {force} slope per unit load is proved "
                f"{'positive' if z.certificate.sign > 0 else 'negative'} "
                f"on all of [0, 1] x [0.5, 35] ({z.certificate.boxes} boxes)")
    else:
        cert = z.certificate
        unique = ("exactly one zero lambda_0(V_x) per speed" if z.one_root_per_speed
                  else "uniqueness not proved")
        what = (f"(lambda_zero is the zero at V_x = 30 m/s, the seed's initial speed.) "
                f"E_alpha = F_z,alpha D(lambda_alpha, V_x) and D vanishes: sign certificate over "
                f"[0, 1] x [0.5, 35] proves D > 0 / < 0 on {cert.certified_fraction:.6f} of the "
                f"box ({cert.boxes} boxes), D(0, V) > 0 > D(1, V) for every speed, and "
                f"dD/dlambda < 0 on every undecided box "
                f"({'proved' if z.decreasing else 'NOT proved'}), so "
                f"{unique}, "
                f"inside lambda in [{z.lambda_hull[0]:.6f}, {z.lambda_hull[1]:.6f}]. "
                f"Interval-Newton enclosures (50 digits): {_root_text(z)}. "
                + ("The zero set does not depend on the speed (e^(-c4 V) splits off). "
                   if z.v_independent else
                   f"The zero moves with speed and crosses lambda* = 0.15 at V_c in "
                   f"[{z.v_critical[0]:.12f}, {z.v_critical[1]:.12f}] m/s, where "
                   f"E_alpha(lambda*) = F_z dmu/dlambda(lambda*, V_c) = 0 exactly: the SDRE's "
                   f"target slip itself. ")
                + f"Cause: the friction peak is not lambda* (under v it is ln(c1c2/c3)/c2 = "
                f"{facts.friction_peak:.6f}), so mu(lambda) = mu(lambda*) again on the far side "
                f"of it.")
    other, alt = facts.other_friction, facts.other_force
    other_text = (f"friction {OTHER_FRICTION[friction]}: " + (_root_text(other) if other.has_zeros
                  else "no zero"))
    alt_text = (f"{OTHER_FORCE[force]} factorisation: "
                + ("no zero: the slope is proved of one sign on the envelope"
                   if not alt.has_zeros else _root_text(alt)))
    return (f"{force} factorisation, friction {friction}: {what} Other options: {other_text}; "
            f"{alt_text}.")


@check("C3.E_nonzero")
def e_nonzero(ctx: CheckContext) -> Finding:
    facts = e_nonzero_facts(*_options(ctx))
    return Finding(facts.value, e_nonzero_status(facts), METHOD_E_NONZERO,
                   e_nonzero_detail(facts), evidence="proved", reason=e_nonzero_reason(facts))


# --- C3.controllable --------------------------------------------------------------------

@dataclass(frozen=True)
class ControllabilityFacts:
    r"""Controllability of :math:`(A_1, G_1)` over the envelope, certified per factor of
    the four block-triangular M-constructions, with the certified uncontrollable states.

    Attributes
    ----------
    friction, force :
        The interpretation's options.
    certificate :
        The envelope certificate of ``force`` (certified shares, factor requirements,
        counterexamples, slope range).
    other :
        The certificate of the other factorisation.
    lambda_star :
        The SDRE's target slip :math:`\lambda^*`.
    initial_speed, initial_slips :
        :math:`V_x(0)` and the slips :math:`\lambda^* + e_{5..7}(0)` of the seed's run.
    start_root :
        The slope zero :math:`\lambda_0` at the initial speed (``None`` if not enclosed).
    """

    friction: str
    force: str
    certificate: EnvelopeCertificate
    other: EnvelopeCertificate
    lambda_star: float
    initial_speed: float
    initial_slips: tuple[float, ...]
    start_root: RootEnclosure | None

    @property
    def chord(self) -> EnvelopeCertificate:
        return self.certificate if self.force == "chord" else self.other

    @property
    def secant(self) -> EnvelopeCertificate:
        return self.certificate if self.force == "secant" else self.other

    @property
    def counterexamples(self) -> int:
        return len(self.certificate.counterexamples)

    @property
    def transient_crosses_zero(self) -> bool:
        """Each initial slip and :math:`\\lambda^*` lie on opposite sides of :math:`\\lambda_0`."""
        start, lam_star = self.start_root, self.lambda_star
        return start is not None and all(min(l0, lam_star) < start.mid < max(l0, lam_star)
                                         for l0 in self.initial_slips)

    @property
    def value(self) -> dict:
        cert = self.certificate
        return {"fraction_certified": cert.fraction, "counterexamples": self.counterexamples,
                "fraction_certified_seed_M": cert.fraction_seed}


def controllable_facts(friction: str = "lambda_v", force: str = "chord"
                       ) -> ControllabilityFacts:
    """Envelope certificates of both factorisations and the seed's initial slips."""
    cert = envelope_certificate(friction, force)
    alt = envelope_certificate(friction, OTHER_FORCE[force])
    e0 = initial_state()
    lam_star = _lambda_star()
    start = next((r for r in cert.slope.roots if r.speed == float(e0[0])), None)
    return ControllabilityFacts(friction, force, cert, alt, lam_star, float(e0[0]),
                                tuple(lam_star + float(e) for e in e0[4:]), start)


def controllable_status(facts: ControllabilityFacts) -> str:
    """``gap`` with certified counterexamples; ``reproduced`` when the whole envelope is
    certified; else ``not-checkable``."""
    if facts.counterexamples:
        return "gap"
    if facts.certificate.fraction == 1.0:
        return "reproduced"
    return "not-checkable"


def controllable_reason(facts: ControllabilityFacts) -> str:
    """Why C3.controllable has its status: the certified counterexamples, else the certified
    share of the envelope."""
    cert, n = facts.certificate, facts.counterexamples
    where = f"Under the {facts.force} factorisation (friction {facts.friction})"
    if n:
        families = ", ".join(dict.fromkeys(c.family for c in cert.counterexamples))
        singular = sum(not c.stabilizable for c in cert.counterexamples)
        return (f"{where}, (A1, G1) is uncontrollable at {n} certified states of the envelope "
                f"({families}; {singular} with the eigenvalue 0), each replayed at 50 digits "
                f"(max|w[A1 - sI, G1]| <= {max(c.residual for c in cert.counterexamples):.2e}); "
                f"the four M-constructions certify share {cert.fraction:.9f}.")
    if cert.fraction == 1.0:
        return (f"{where}, the four M-constructions certify (A1, G1) controllable on the whole "
                f"envelope (share {cert.fraction}), with no counterexample.")
    return (f"{where}, (A1, G1) has no certified counterexample, but the four M-constructions "
            f"certify only share {cert.fraction:.9f} of the envelope; the rest is undecided.")


def _cex_text(cert) -> str:
    out = []
    for c in cert.counterexamples:
        st = ", ".join(f"{k}={v:.10g}" for k, v in c.as_floats().items())
        yaw = abs(float(c.state["gamma"]))
        odd = f" (a yaw rate of {yaw:.3g} rad/s: outside any physical manoeuvre)" if yaw > 1 else ""
        out.append(f"[{c.family}{odd}: {st}; uncontrollable eigenvalue {c.eigenvalue:.6g} "
                   f"({'stable: still stabilizable' if c.stabilizable else 'NOT stabilizable'}); "
                   f"replay max|w[A1 - sI, G1]| <= {c.residual:.2e} at 50 digits; {c.note}]")
    return " ".join(out)


def controllable_detail(facts: ControllabilityFacts) -> str:
    """The ledger's detail text of C3.controllable."""
    cert, n = facts.certificate, facts.counterexamples
    req = "; ".join(f"M without the {k} column needs {', '.join(f'E{i + 1}' for i in sorted(v))} "
                    f"!= 0" for k, v in cert.requirements.items() if v is not None)
    sec, cho = facts.secant, facts.chord
    transient = ""
    if facts.transient_crosses_zero:
        v0, lam_star, start = facts.initial_speed, facts.lambda_star, facts.start_root
        transient = (f" The seed's own run starts at V_x = {v0:g} with every slip at "
                     f"{facts.initial_slips[0]:g} and drives it to lambda* = {lam_star:g}: on "
                     f"the way each slip crosses the slope zero lambda_0(V_x) ({start.mid:.6f} "
                     f"at {v0:g} m/s), and the three start equal, so the transient "
                     f"passes near the E1=E2=E3=0 family.")
    verdict = (
        f"Deploy the secant factorisation: its slope S/F_z = mu/lambda is proved in "
        f"[{sec.slope_range[0]:.4g}, {sec.slope_range[1]:.4g}] > 0 on the whole envelope, so "
        f"(A1, G1) is certified controllable everywhere (share {sec.fraction}, "
        f"{len(sec.counterexamples)} counterexamples), whereas the chord slope ranges over "
        f"[{cho.slope_range[0]:.4g}, {cho.slope_range[1]:.4g}] through 0 and leaves "
        f"{len(cho.counterexamples)} certified uncontrollable states"
        + (", one of them the braking target itself (all wheels at lambda*, straight, at V_c)"
           if any("V_c" in c.note for c in cho.counterexamples) else "") + ".")
    speed = cert.delta0_speed_factor
    speed_sign = ("> 0" if speed.certificate.sign == 1 else "of one sign"
                  if speed.proved_nonzero else "NOT of one sign")
    det_zero = [{k: round(v, 9) if isinstance(v, float) else v for k, v in s.items()}
                for s in cert.det_zero_states]
    return (
        f"{facts.force} factorisation, friction {facts.friction}, envelope V_x in [0.5, 35], "
        f"|delta| <= 0.2, lambda_alpha in [0, 1] (any V_y, gamma). Factors: {req}; sin(delta) "
        f"= delta sinc(delta) with sinc > 0 proved, so the seed's M certifies share "
        f"{cert.fraction_seed:.7f} (all three slopes nonzero, delta != 0; delta = 0 by the "
        f"delta = 0 construction, which needs E2 E3 != 0 and a speed polynomial proved "
        f"{speed_sign}); all four constructions certify {cert.fraction:.9f}. Slope "
        # the run time is the row's own ``seconds``: a detail holds only what every
        # machine computes alike
        f"certificate: {cert.slope.certificate.boxes} boxes; total {cert.boxes} boxes. "
        f"States where the seed's det(M12) = 0 but another M proves "
        f"controllability: {det_zero}. Certified counterexamples ({n}): "
        f"{_cex_text(cert) or 'none'}.{transient} {verdict}")


@check("C3.controllable")
def controllable(ctx: CheckContext) -> Finding:
    facts = controllable_facts(*_options(ctx))
    figures = []
    if ctx.report_dir is not None:
        import matplotlib
        matplotlib.use("Agg")
        path = ctx.save_figure(envelope_figure(facts.chord, facts.secant), "c3_envelope")
        figures = [(path, envelope_caption(facts.chord, facts.secant))] if path else []
    return Finding(facts.value, controllable_status(facts), METHOD_CONTROLLABLE,
                   controllable_detail(facts), figures, evidence="proved",
                   reason=controllable_reason(facts))


# --- C3.stabilizable --------------------------------------------------------------------

@dataclass(frozen=True)
class StabilizabilityFacts:
    r"""Stabilizability of (A, B) and observability of :math:`(A, Q^{1/2})` (Assumption 3.4).

    ``bias = augment``: the last rows of A and B are :math:`[0, -k_1]` and 0, so for
    :math:`\mathrm{Re}\,s \ge 0`, :math:`\mathrm{rank}[A - sI, B] = 1 +
    \mathrm{rank}[A_1 - sI, G_1]`; ``cancel``: :math:`(A, B) = (A_1, G_1)`.

    Attributes
    ----------
    friction, force, bias :
        The interpretation's options.
    structure :
        The block structure (last rows of A and B, :math:`k_1 > 0`, :math:`Q \succ 0`).
    block_ok :
        The block structure is as claimed.
    b_first_negative :
        :math:`b_1 < 0` (the :math:`V_x` row) is proved on the envelope.
    counterexamples :
        The certified uncontrollable states of C3.controllable.
    failing :
        Those with the eigenvalue 0 (not stabilizable), smallest yaw rate first, then
        the SDRE's target.
    lambda_star :
        :math:`\lambda^*`.
    augmented_replay :
        For ``failing`` states: the largest 50-digit replay residual of the left vector
        :math:`[w, wb/(e_8(k_1 + s))]` on the augmented pair (else ``None``).
    """

    friction: str
    force: str
    bias: str
    structure: StabilizabilityStructure
    block_ok: bool
    b_first_negative: bool
    counterexamples: tuple[Counterexample, ...]
    failing: tuple[Counterexample, ...]
    lambda_star: float
    augmented_replay: float | None

    @property
    def observable(self) -> bool:
        r""":math:`(A, Q^{1/2})` is observable: :math:`Q \succ 0` (cancel) or :math:`b_1 < 0`."""
        return self.structure.q_positive if self.bias == "cancel" else self.b_first_negative

    @property
    def stabilizable_counterexamples(self) -> tuple[Counterexample, ...]:
        return tuple(c for c in self.counterexamples if c.stabilizable)


def stabilizable_facts(friction: str = "lambda_v", force: str = "chord", bias: str = "cancel"
                       ) -> StabilizabilityFacts:
    """Block structure, sign of b_1, and the stabilizability of each uncontrollable state."""
    st = chapter3_symbolic(friction, force).stabilizability
    cert = envelope_certificate(friction, force)
    k1 = braking_symbols()["k_1"]
    block_ok = (st.last_row_B.is_zero_matrix and st.last_row_A[:, :7].is_zero_matrix
                and st.last_row_A[0, 7] == -k1 and st.k1_positive)
    # the most telling failing state first: smallest yaw rate, then the SDRE's target
    failing = sorted((c for c in cert.counterexamples if not c.stabilizable),
                     key=lambda c: (abs(float(c.state["gamma"])), "V_c" not in c.note))
    worst = (max(replay_counterexample(friction, force, c.family, c.state, bias="augment")
                 for c in failing) if failing else None)
    return StabilizabilityFacts(friction, force, bias, st, block_ok,
                                cert.bias_first_row.certificate.sign == -1,
                                cert.counterexamples, tuple(failing), _lambda_star(), worst)


def stabilizable_status(facts: StabilizabilityFacts) -> str:
    """``differs`` if the structure or observability fails; ``gap`` with a state of
    eigenvalue 0; else ``reproduced``."""
    if not (facts.block_ok and facts.observable):
        return "differs"
    if facts.failing:
        return "gap"
    return "reproduced"


def stabilizable_value(facts: StabilizabilityFacts) -> str:
    """The ledger's value of C3.stabilizable: what fails, the first failing state, or 0."""
    if not (facts.block_ok and facts.observable):
        return ("block structure of (A, B) not as claimed" if not facts.block_ok
                else "(A, Q^1/2) observability not proved")
    if facts.failing:
        c = facts.failing[0]
        lams = ", ".join(f"lambda_{w}={facts.lambda_star + float(c.state[f'e{5 + k}']):.12g}"
                         for k, w in enumerate(WHEELS))
        return (f"(A1, G1) has the uncontrollable eigenvalue {c.eigenvalue:g} at V_x="
                f"{float(c.state['V_x']):.12g}, V_y={float(c.state['V_y']):g}, gamma="
                f"{float(c.state['gamma']):.12g}, delta={float(c.state['delta']):g}, {lams} "
                f"({c.family}): not stabilizable")
    return "0"


def _premise_text(facts: StabilizabilityFacts) -> str:
    return (f"The implication holds, but its premise fails on the envelope "
            f"({len(facts.counterexamples)} uncontrollable states, C3.controllable): "
            f"{len(facts.stabilizable_counterexamples)} of them have a stable uncontrollable "
            f"mode (still stabilizable), {len(facts.failing)} have the eigenvalue 0 (not "
            f"stabilizable).")


def stabilizable_reason(facts: StabilizabilityFacts) -> str:
    """Why C3.stabilizable has its status: the structure, observability, or the
    uncontrollable states with the eigenvalue 0."""
    if not facts.block_ok:
        return (f"The block structure of the augmented (A, B) is not as claimed (last row of "
                f"A = {facts.structure.last_row_A.tolist()}, of B = "
                f"{facts.structure.last_row_B.tolist()}, k1 > 0 "
                f"{'proved' if facts.structure.k1_positive else 'NOT proved'}).")
    if not facts.observable:
        return ("Observability of (A, Q^1/2) is not proved: "
                + ("Q is not proved positive definite." if facts.bias == "cancel" else
                   "b_1 (V_x row) < 0 is not proved on the envelope."))
    if facts.failing:
        return _premise_text(facts)
    n = len(facts.counterexamples)
    return ("(A, B) is stabilizable iff (A1, G1) is, and "
            + (f"none of the {n} certified uncontrollable states of C3.controllable has the "
               f"eigenvalue 0 (each uncontrollable mode is stable)." if n else
               "C3.controllable certifies no uncontrollable state on the envelope."))


def stabilizable_detail(facts: StabilizabilityFacts) -> str:
    """The ledger's detail text of C3.stabilizable."""
    bias, st = facts.bias, facts.structure
    obs = ("Q = diag(1e-5, 1e-2 x3, 1e6 x3) > 0, so Q^1/2 is invertible and (A1, Q^1/2) is "
           "observable" if bias == "cancel" else
           f"Q_aug = diag(Q, 0) is singular (the seed's reason does not apply); the only "
           f"candidate unobservable mode is e8, observable iff b != 0, and b_1 (V_x row) "
           f"< 0 is {'proved' if facts.b_first_negative else 'NOT proved'} on the envelope")
    augmented = ""
    if facts.failing:
        augmented = (f"The augmented pair (bias = augment) keeps these modes: the left vector "
                     f"[w, w b/(e8 (k1 + s))] annihilates [A - sI, B] (replay <= "
                     f"{facts.augmented_replay:.1e} at 50 digits).")
    return (
        f"bias option {bias}: "
        + ("(A, B) = (A1, G1). " if bias == "cancel" else
           f"last row of A = {st.last_row_A.tolist()}, of B = {st.last_row_B.tolist()}, so "
           f"for Re s >= 0 rank[A - sI, B] = 1 + rank[A1 - sI, G1]: (A, B) is stabilizable "
           f"iff (A1, G1) is ({'proved' if facts.block_ok else 'NOT proved'}). ")
        + f"{obs}. {_premise_text(facts)} {augmented} Factorisation {facts.force}, friction "
        f"{facts.friction}.")


@check("C3.stabilizable")
def stabilizable(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    facts = stabilizable_facts(friction, force, ctx.interpretation["braking"]["bias"])
    return Finding(stabilizable_value(facts), stabilizable_status(facts), METHOD_STABILIZABLE,
                   stabilizable_detail(facts), evidence="proved",
                   reason=stabilizable_reason(facts))
