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
from dataclasses import dataclass

import sympy as sp

__all__ = [
    "MAX_EXPANDED_TERMS",
    "MAX_EXP_NESTING",
    "MAX_TREE_NODES",
    "MAX_MODEL_NODES",
    "MAX_EXPRESSION_DEPTH",
    "Shape",
    "shape",
    "shape_problem",
    "expanded_terms",
    "exp_nesting",
    "symbolic_cost",
]

#: Most terms an expression may expand to before its symbolic rewriting is skipped.
#: sympy's ``expand`` and the zero test after it take about a millisecond a term, so the
#: bound keeps one such step to a few seconds (a few percent of a typical time limit).
MAX_EXPANDED_TERMS = 2_000
#: Deepest nesting of ``exp`` (or of a power with a non-constant exponent) that is still
#: evaluated by sympy at high precision: ``exp`` four deep of a number near 1 is about
#: :math:`10^{78}`, five deep needs that many digits.
MAX_EXP_NESTING = 3
#: Most nodes one entry of a model may have as a tree, a shared sub-expression counted at
#: each of its uses (what every tree walk of sympy visits).  The largest entry of the
#: example gallery has 129; a definition squared and added to itself 40 times over has
#: :math:`2^{40}`, in a 1 kB file.
MAX_TREE_NODES = 20_000
#: Most tree nodes of all the entries of a model together.
MAX_MODEL_NODES = 200_000
#: Deepest nesting of operations in one entry.  sympy's recursive algorithms
#: (``diff``, ``xreplace``, ``expand``) take five to ten interpreter frames a level, and
#: the interpreter stops at 1000; the gallery's deepest entry has 10 levels.
MAX_EXPRESSION_DEPTH = 60


@dataclass(frozen=True)
class Shape:
    """What tree walks of an expression will meet, measured once on its DAG.

    Attributes
    ----------
    nodes : int
        Nodes of the expression as a tree (a shared sub-expression counted at each use),
        capped at :data:`MAX_MODEL_NODES` + 1.
    depth : int
        Levels of nesting (an atom is 1).
    free : bool
        Whether a symbol occurs in it.
    nonfinite : bool
        Whether ``zoo``, ``nan``, ``oo`` or ``-oo`` occurs in it.
    imaginary : bool
        Whether the imaginary unit occurs in it.
    """

    nodes: int
    depth: int
    free: bool
    nonfinite: bool
    imaginary: bool


_NONFINITE = (sp.zoo, sp.nan, sp.oo, sp.S.NegativeInfinity)


def shape(expr: sp.Basic, memo: dict | None = None) -> Shape:
    """The :class:`Shape` of ``expr``, each distinct sub-expression visited once.

    A walk over the DAG with an explicit stack: its cost is the number of *distinct*
    nodes (those not already in ``memo``), however often they are shared and however
    deep they nest, where a tree walk (``free_symbols``, ``has``, ``xreplace``) costs
    :attr:`Shape.nodes` and recurses :attr:`Shape.depth` deep.

    Parameters
    ----------
    expr : sympy.Basic
        The expression (not modified).
    memo : dict, optional
        Shapes already measured (shared across the expressions of one model, so that
        measuring every entry costs the model's DAG once).

    Returns
    -------
    Shape
        Its tree size, depth and the flags.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> d = x
    >>> for _ in range(60):
    ...     d = d**2 + d
    >>> s = shape(d)
    >>> s.nodes > MAX_TREE_NODES, s.depth, s.free      # 2**60 nodes, counted up to a cap
    (True, 121, True)
    """
    memo = {} if memo is None else memo
    cap = MAX_MODEL_NODES + 1
    stack = [(expr, False)]
    while stack:
        node, ready = stack.pop()
        if node in memo:
            continue
        if not ready:
            stack.append((node, True))
            stack.extend((a, False) for a in node.args if a not in memo)
            continue
        parts = [memo[a] for a in node.args]
        memo[node] = Shape(
            nodes=min(cap, 1 + sum(p.nodes for p in parts)),
            depth=1 + max((p.depth for p in parts), default=0),
            free=isinstance(node, sp.Symbol) or any(p.free for p in parts),
            nonfinite=any(node is c for c in _NONFINITE) or any(p.nonfinite for p in parts),
            imaginary=node is sp.I or any(p.imaginary for p in parts),
        )
    return memo[expr]


def shape_problem(measured: Shape) -> str | None:
    """Why an entry of this shape is too large for the checker's tree walks, or None.

    Parameters
    ----------
    measured : Shape
        From :func:`shape`.

    Returns
    -------
    str or None
        The bound exceeded (:data:`MAX_TREE_NODES`, :data:`MAX_EXPRESSION_DEPTH`).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> shape_problem(shape(sp.sin(x) + x)) is None
    True
    >>> e = x
    >>> for _ in range(70):
    ...     e = sp.sin(e)
    >>> shape_problem(shape(e))
    'it is nested 71 levels deep (at most 60)'
    """
    if measured.depth > MAX_EXPRESSION_DEPTH:
        return f"it is nested {measured.depth} levels deep (at most {MAX_EXPRESSION_DEPTH})"
    if measured.nodes > MAX_TREE_NODES:
        return (
            f"it has more than {MAX_TREE_NODES} parts as a tree (a definition counts "
            "once at each use)"
        )
    return None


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
