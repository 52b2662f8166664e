r"""How large a user's expression would grow under ``expand``: a cheap bound, before trying.

The symbolic steps of ``check-sdc`` (the identity's zero test, the equilibrium's values
at the origin) call sympy's ``expand``/``together``/``simplify`` on the user's
expressions.  A short text can hide an enormous expansion: ``((x1+x2+1)**64+1)**64``
is 20 characters and expands to about :math:`10^{120}` monomials, and eight nested
``exp`` make the high-precision evaluation sympy does at a rational point need
:math:`10^{78}` digits.  Neither can be interrupted once started, so
:func:`symbolic_cost` bounds them *before* any rewriting, from the tree alone, and the
caller takes its numeric path instead (50-digit arb sampling for the identity,
``unknown`` for the equilibrium) when the bound is exceeded.

The bound on the terms :math:`T(e)` of the expanded :math:`e` is, recursively,

.. math::

    T(a + b) = T(a) + T(b), \quad T(ab) = T(a)\,T(b), \quad
    T(s^k) = \binom{T(s) + |k| - 1}{|k|}\ (k \in \mathbb Z), \quad T(\text{atom}) = 1,

(the multinomial count: a power of a sum of :math:`t` terms has at most that many
distinct monomials), a function's value counts as one term and its argument's expansion
is added to the total, and :math:`k` is :math:`\lfloor|k|\rfloor` for a non-integer
rational exponent.  It is an upper bound on what ``expand`` produces (cancellation only
makes it smaller), computed in time linear in the tree and capped, so it never itself
grows.

Examples
--------
>>> import sympy as sp
>>> x1, x2 = sp.symbols("x1 x2", real=True)
>>> expanded_terms((x1 + x2 + 1)**3)          # the 10 monomials of degree <= 3 in x1, x2
10
>>> symbolic_cost(sp.sin(x1) / x1) is None
True
>>> symbolic_cost(((x1 + x2 + 1)**64 + 1)**64)
'it would expand to more than 2000 terms'
>>> symbolic_cost(sp.exp(sp.exp(sp.exp(sp.exp(x1)))))
'it nests exp 4 deep (more than 3)'
"""
from __future__ import annotations

import math

import sympy as sp

__all__ = ["MAX_EXPANDED_TERMS", "MAX_EXP_NESTING", "expanded_terms", "exp_nesting",
           "symbolic_cost"]

#: Most terms an expression may expand to before its symbolic rewriting is skipped.
#: sympy's ``expand`` and the zero test after it take about a millisecond a term, so the
#: bound keeps one such step to a few seconds (a few percent of a typical time limit).
MAX_EXPANDED_TERMS = 2_000
#: Deepest nesting of ``exp`` (or of a power with a non-constant exponent) that is still
#: evaluated by sympy at high precision: ``exp`` four deep of a number near 1 is about
#: :math:`10^{78}`, five deep needs that many digits.
MAX_EXP_NESTING = 3


def _terms(expr: sp.Basic, cap: int, memo: dict) -> tuple[int, int]:
    """``(terms of the expanded expr, size of the expanded function arguments below)``,
    both capped at ``cap + 1``."""
    if expr in memo:
        return memo[expr]
    if expr.is_Atom:
        out = (1, 0)
    elif expr.is_Add or expr.is_Mul:
        terms, inner = (0, 0) if expr.is_Add else (1, 0)
        for arg in expr.args:
            t, i = _terms(arg, cap, memo)
            terms = terms + t if expr.is_Add else terms * t
            terms, inner = min(terms, cap + 1), min(inner + i, cap + 1)
        out = (terms, inner)
    elif expr.is_Pow and expr.exp.is_Rational:
        t, inner = _terms(expr.base, cap, memo)
        k = int(abs(expr.exp)) if expr.exp.is_Integer else math.floor(abs(expr.exp))
        if t <= 1 or k <= 1:
            out = (t, inner)
        elif t > cap:
            out = (cap + 1, inner)
        else:
            out = (min(math.comb(t + k - 1, k), cap + 1), inner)
    else:  # a function, a symbolic power: one term; its arguments expand inside it
        inner = 0
        for arg in expr.args:
            t, i = _terms(arg, cap, memo)
            inner = min(inner + t + i, cap + 1)
        out = (1, inner)
    memo[expr] = out
    return out


def expanded_terms(expr: sp.Basic, cap: int = MAX_EXPANDED_TERMS) -> int:
    """An upper bound on the size of ``sympy.expand(expr)`` (terms, with those inside
    function arguments), capped at ``cap + 1`` (module docstring).

    Parameters
    ----------
    expr : sympy.Basic
        The expression (not modified, never rewritten).
    cap : int
        Counting stops past this: the result is at most ``cap + 1``.

    Returns
    -------
    int
        The bound, or ``cap + 1`` when it exceeds ``cap``.

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y", real=True)
    >>> expanded_terms((x + y)**2 * (x - 1)), expanded_terms(sp.sin((x + y)**2))
    (6, 4)
    >>> expanded_terms((x + y + 1)**64, cap=100)
    101
    """
    terms, inner = _terms(sp.sympify(expr), cap, {})
    return min(terms + inner, cap + 1)


def exp_nesting(expr: sp.Basic) -> int:
    """How deep ``exp`` (and powers with a non-constant exponent) nest in ``expr``.

    Parameters
    ----------
    expr : sympy.Basic
        The expression.

    Returns
    -------
    int
        0 without any; ``exp(exp(x))`` is 2.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> exp_nesting(sp.exp(x) + sp.exp(sp.sin(sp.exp(x)))), exp_nesting(2**(x**2))
    (2, 1)
    """
    memo: dict = {}
    # iterative post-order walk: a deep tree must not overflow the interpreter's stack
    stack = [(sp.sympify(expr), False)]
    while stack:
        node, done = stack.pop()
        if node in memo:
            continue
        if not done:
            stack.append((node, True))
            stack.extend((a, False) for a in node.args if a not in memo)
            continue
        below = max((memo[a] for a in node.args), default=0)
        grows = isinstance(node, sp.exp) or (node.is_Pow and not node.exp.is_number)
        memo[node] = below + 1 if grows else below
    return memo[sp.sympify(expr)]


def symbolic_cost(expr: sp.Basic, expand: bool = True) -> str | None:
    """Why the symbolic rewriting of ``expr`` would be too costly to start, or None.

    Parameters
    ----------
    expr : sympy.Basic
        The expression about to be expanded, simplified or evaluated by sympy.
    expand : bool
        Whether it is about to be expanded (the term bound applies); ``False``: only
        substituted and evaluated (only the ``exp`` nesting bound applies).

    Returns
    -------
    str or None
        A reason for a report (the bound exceeded: :data:`MAX_EXPANDED_TERMS` or
        :data:`MAX_EXP_NESTING`), or None when it is within both.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> symbolic_cost((x + 1)**64) is None, symbolic_cost((x + 2)**2 * (x**2 + x + 1)**2000)
    (True, 'it would expand to more than 2000 terms')
    >>> symbolic_cost((x**2 + x + 1)**2000, expand=False) is None
    True
    """
    try:
        terms = expanded_terms(expr) if expand else 0
    except RecursionError:  # a tree deeper than the interpreter's stack: too large too
        return "it is nested too deeply to expand"
    if terms > MAX_EXPANDED_TERMS:
        return f"it would expand to more than {MAX_EXPANDED_TERMS} terms"
    depth = exp_nesting(expr)
    if depth > MAX_EXP_NESTING:
        return f"it nests exp {depth} deep (more than {MAX_EXP_NESTING})"
    return None
