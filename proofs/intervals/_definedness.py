r"""Is a matrix of expressions real and finite on the whole box?  (Poles, sqrt, log, tan.)

An SDC matrix can fail to be defined at states of its domain: a denominator that
vanishes (a true pole, not a removable quotient -- those are regularised first by
:func:`proofs.intervals._removable.regularize`), ``sqrt`` or a fractional power of a negative
number, ``log`` of a non-positive one, ``tan`` where the cosine vanishes.  For each
such condition :func:`undefined_conditions` proves the needed sign over the box of the
condition's own variables with :func:`proofs.intervals._sign.certify_sign`; what it
cannot prove is returned, with a certified zero of the condition when one is found.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x", real=True)
>>> [c.kind for c in undefined_conditions([1 / x, sp.sin(x) / x], (x,), [(-1, 1)])]
['denominator']
>>> undefined_conditions([sp.sqrt(x + 2), sp.log(3 + x)], (x,), [(-1, 1)])
()
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.intervals._removable import RemovableQuotient, readable, regularize
from vehicle_workbench.proofs.intervals._sign import certify_sign

__all__ = ["Condition", "undefined_conditions"]


@dataclass(frozen=True)
class Condition:
    """``expr`` must be nonzero (``denominator``, ``tan``) or positive (``sqrt``, ``log``,
    ``power``) on the box and is not proved so; ``point`` is a certified zero of it, if
    one was found.

    A condition is reported only when :func:`certify_sign` could not prove the needed
    sign on the whole box of the condition's own variables: with ``point`` it is a
    definite failure (the matrix is undefined there), without it it is *not proved*.

    Attributes
    ----------
    kind : str
        ``"denominator"``, ``"tan"`` (``expr`` must be nonzero; for ``tan`` it is the
        cosine of its argument), ``"sqrt"``, ``"log"`` or ``"power"`` (``expr`` must
        be positive).
    expr : sympy.Expr
        The expression whose sign was not proved (a factor of a denominator, a
        radicand, a logarithm's argument).
    point : dict of str to float, or None
        A certified zero of ``expr`` in the box, or None when none was found.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> cond = Condition("denominator", x, {"x": 0.0})
    >>> cond.describe()
    'denominator: x ≠ 0 not proved on the domain (it is 0 at x=0)'
    >>> Condition("log", x + 1, None).describe()
    'log: x + 1 > 0 not proved on the domain'
    """

    kind: str
    expr: sp.Expr
    point: dict[str, float] | None

    def describe(self) -> str:
        """One line for a report: the condition, the sign needed, and the zero if any.

        Returns
        -------
        str
            For example ``'denominator: x ≠ 0 not proved on the domain (it is 0 at x=0)'``.
        """
        need = "≠ 0" if self.kind in ("denominator", "tan") else "> 0"
        where = (
            ""
            if self.point is None
            else " (it is 0 at " + ", ".join(f"{k}={v:.10g}" for k, v in self.point.items()) + ")"
        )
        return f"{self.kind}: {readable(self.expr)} {need} not proved on the domain{where}"


def _conditions(expr: sp.Expr) -> list[tuple[str, sp.Expr]]:
    out = []
    for node in sp.preorder_traversal(expr):
        if isinstance(node, RemovableQuotient):
            continue
        if node.is_Pow and node.exp.is_Number:
            if node.exp.is_Integer and node.exp < 0:
                out.append(("denominator", node.base))
            elif not node.exp.is_Integer:
                out.append(("sqrt" if node.exp in (sp.S.Half, -sp.S.Half) else "power", node.base))
        elif node.is_Pow:
            out.append(("power", node.base))
        elif isinstance(node, sp.log):
            out.append(("log", node.args[0]))
        elif isinstance(node, sp.tan):
            out.append(("tan", sp.cos(node.args[0])))
    return out


def undefined_conditions(
    exprs: Sequence[sp.Expr],
    symbols: Sequence[sp.Symbol],
    domain: Sequence[tuple[float, float]],
    max_boxes: int = 2000,
    budget: Budget | None = None,
) -> tuple[Condition, ...]:
    """The conditions for ``exprs`` to be real and finite on the box that are not proved.

    Each expression is first regularised (:func:`regularize`: removable quotients such
    as ``sin(x)/x`` are no conditions).  Then every denominator factor must be proved
    nonzero, every ``sqrt``/fractional-power base and ``log`` argument positive, every
    ``tan`` argument's cosine nonzero, each by :func:`certify_sign` over the box of
    the condition's own variables.  An empty result is a proof that every entry is
    real and finite on the whole closed box.

    Parameters
    ----------
    exprs : sequence of sympy.Expr
        The expressions, e.g. the entries of an SDC matrix :math:`A(x)`.
    symbols : sequence of sympy.Symbol
        The variables, in the order of ``domain``.
    domain : sequence of (float, float)
        ``[(low, high), ...]``, one per symbol.
    max_boxes : int
        Branch-and-bound budget of each sign proof.
    budget : Budget or None
        Its deadline bounds the sign proofs: each stops there, and a condition not
        started by then is returned as not proved.  None: no deadline.

    Returns
    -------
    tuple of Condition
        The conditions not proved, each with a certified zero when one was found
        (duplicates removed); ``()`` when everything is proved.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> undefined_conditions([sp.sin(x) / x, 1 / (x - 2)], (x,), [(-1, 1)])
    ()
    >>> (cond,) = undefined_conditions([1 / x], (x,), [(-1, 1)], max_boxes=200)
    >>> cond.kind, cond.expr, cond.point
    ('denominator', x, {'x': 0.0})
    """
    symbols = tuple(symbols)
    seen: dict[tuple[str, sp.Expr], None] = {}
    for e in exprs:
        for kind, cond in _conditions(regularize(e)):
            if cond.free_symbols & set(symbols):
                for factor in sp.Mul.make_args(sp.factor(cond) if kind == "denominator" else cond):
                    base = factor.as_base_exp()[0] if kind == "denominator" else factor
                    if base.free_symbols & set(symbols):
                        seen.setdefault((kind, base), None)
    failed = []
    for kind, cond in seen:
        if budget is not None and budget.out_of_time():
            failed.append(Condition(kind, cond, None))
            continue
        own = [s for s in symbols if s in cond.free_symbols]
        box = [domain[symbols.index(s)] for s in own]
        cert = certify_sign(
            cond,
            own,
            box,
            max_boxes=max_boxes,
            min_width=1e-6,
            time_limit=None if budget is None else budget.remaining(),
        )
        ok = cert.sign is not None if kind in ("denominator", "tan") else cert.sign == 1
        if not ok:
            point = cert.zeros[0].point if cert.zeros else None
            failed.append(Condition(kind, cond, _exact_zero(cond, own, point)))
    return tuple(failed)


def _exact_zero(cond: sp.Expr, own, point: dict[str, float] | None) -> dict[str, float] | None:
    """The certified zero moved to a short rational where ``cond`` is exactly 0 there
    (a bisection's midpoint such as ``z = -4.1e-25`` for the zero ``z = 0``), else as
    found."""
    if point is None:
        return None
    snapped = {
        name: sp.nsimplify(v, tolerance=1e-9 * max(1.0, abs(v)), rational=True)
        if abs(v) > 1e-12
        else sp.Integer(0)
        for name, v in point.items()
    }
    at = {s: snapped[str(s)] for s in own if str(s) in snapped}
    try:
        exact = sp.simplify(cond.xreplace(at)) == 0
    except (TypeError, ValueError, NotImplementedError):
        exact = False
    return {k: float(v) for k, v in snapped.items()} if exact else point
