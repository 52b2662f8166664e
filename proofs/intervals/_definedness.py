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

from vehicle_workbench.proofs.intervals._removable import RemovableQuotient, regularize
from vehicle_workbench.proofs.intervals._sign import certify_sign

__all__ = ["Condition", "undefined_conditions"]


@dataclass(frozen=True)
class Condition:
    """``expr`` must be nonzero (``denominator``, ``tan``) or positive (``sqrt``, ``log``,
    ``power``) on the box and is not proved so; ``point`` is a certified zero of it, if
    one was found."""

    kind: str
    expr: sp.Expr
    point: dict[str, float] | None

    def describe(self) -> str:
        need = "≠ 0" if self.kind in ("denominator", "tan") else "> 0"
        where = "" if self.point is None else " (it is 0 at " + ", ".join(
            f"{k}={v:.10g}" for k, v in self.point.items()) + ")"
        return f"{self.kind}: {self.expr} {need} not proved on the domain{where}"


def _conditions(expr: sp.Expr) -> list[tuple[str, sp.Expr]]:
    out = []
    for node in sp.preorder_traversal(expr):
        if isinstance(node, RemovableQuotient):
            continue
        if node.is_Pow and node.exp.is_Number:
            if node.exp.is_Integer and node.exp < 0:
                out.append(("denominator", node.base))
            elif not node.exp.is_Integer:
                out.append(("sqrt" if node.exp in (sp.S.Half, -sp.S.Half) else "power",
                            node.base))
        elif node.is_Pow:
            out.append(("power", node.base))
        elif isinstance(node, sp.log):
            out.append(("log", node.args[0]))
        elif isinstance(node, sp.tan):
            out.append(("tan", sp.cos(node.args[0])))
    return out


def undefined_conditions(exprs: Sequence[sp.Expr], symbols: Sequence[sp.Symbol],
                         domain: Sequence[tuple[float, float]], max_boxes: int = 2000
                         ) -> tuple[Condition, ...]:
    """The conditions for ``exprs`` to be real and finite on the box that are not proved."""
    symbols = tuple(symbols)
    seen: dict[tuple[str, sp.Expr], None] = {}
    for e in exprs:
        for kind, cond in _conditions(regularize(e)):
            if cond.free_symbols & set(symbols):
                for factor in sp.Mul.make_args(sp.factor(cond) if kind == "denominator"
                                               else cond):
                    base = factor.as_base_exp()[0] if kind == "denominator" else factor
                    if base.free_symbols & set(symbols):
                        seen.setdefault((kind, base), None)
    failed = []
    for kind, cond in seen:
        own = [s for s in symbols if s in cond.free_symbols]
        box = [domain[symbols.index(s)] for s in own]
        cert = certify_sign(cond, own, box, max_boxes=max_boxes, min_width=1e-6)
        ok = cert.sign is not None if kind in ("denominator", "tan") else cert.sign == 1
        if not ok:
            point = cert.zeros[0].point if cert.zeros else None
            failed.append(Condition(kind, cond, point))
    return tuple(failed)
