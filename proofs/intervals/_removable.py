r"""Removable singularities, kept removable: ``N(s)/(s - r)**k`` where ``N`` vanishes to order k.

A factorisation is full of quotients that are finite although their denominator
vanishes: the pendulum's :math:`\sin x_1 / x_1` at :math:`x_1 = 0`, the braking chord
slope :math:`E_\alpha = F_{z\alpha}[\mu(\lambda^* + e_\alpha) - \mu(\lambda^*)]/e_\alpha`
at :math:`e_\alpha = 0`, the secant
:math:`\mu(\lambda)/\lambda` at :math:`\lambda = 0`.  A plain interval evaluation of such
a quotient on a box that contains the singular point divides by a ball containing 0 and
returns an infinite ball, so nothing could be proved there and a naive checker would call
it a failure.

:class:`RemovableQuotient` ``(N, s, r, k)`` is the function
:math:`q = N/(s-r)^k`, continuously extended.  It requires (and :func:`regularize`
proves symbolically before creating one) that :math:`\partial_s^j N|_{s=r} \equiv 0` for
:math:`j < k` as a function of the other variables.  Taylor's theorem with the Lagrange
remainder then gives, for every :math:`x` in a box :math:`X`,

.. math:: q(x) = \frac{1}{k!}\,\partial_s^k N(\xi, y), \qquad
          \xi \in \operatorname{hull}(X_s \cup \{r\}),

so the rigorous enclosure of :math:`q` on :math:`X` is :math:`\tfrac{1}{k!}\partial_s^kN`
evaluated on :math:`X` with its :math:`s`-interval widened to contain :math:`r`
(intersected with the plain quotient when :math:`r \notin X_s`).  Derivatives stay in
the family: :math:`\partial_s q = \mathrm{RQ}((s-r)\partial_sN - kN,\ s, r, k+1)`,
:math:`\partial_y q = \mathrm{RQ}(\partial_y N, s, r, k)`, so mean-value forms work
too.  :func:`regularize` finds these quotients in a user's expression.

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.proofs.intervals._enclosure import ArbFunction, interval, bounds
>>> x = sp.Symbol("x", real=True)
>>> q = regularize(sp.sin(x) / x)
>>> q
RemovableQuotient(sin(x), x, 0, 1)
>>> lo, hi = bounds(ArbFunction(q, (x,))([interval(-0.1, 0.1)]))
>>> 0.99 < lo < hi <= 1.0000001
True
>>> q.subs(x, 0)
1
"""

from __future__ import annotations

import math

import sympy as sp

__all__ = [
    "RemovableQuotient",
    "removable_quotient",
    "regularize",
    "is_identically_zero",
    "is_pythagorean_zero",
    "readable",
]

#: The most distinct sine/cosine arguments :func:`is_pythagorean_zero` reduces over.
MAX_TRIG_ARGUMENTS = 8
#: The most terms of the numerator polynomial :func:`is_pythagorean_zero` reduces.
MAX_TRIG_TERMS = 2_000
_IN_SIN_COS = {
    sp.tan: lambda a: sp.sin(a) / sp.cos(a),
    sp.cot: lambda a: sp.cos(a) / sp.sin(a),
    sp.sec: lambda a: 1 / sp.cos(a),
    sp.csc: lambda a: 1 / sp.sin(a),
}


def is_identically_zero(expr: sp.Expr) -> bool:
    """Whether ``expr`` is symbolically 0 (expand; one denominator; small simplify).

    ``False`` means *not proved* zero, not proved nonzero.  A value clearly away from 0
    at a rational point returns False early.  ``True`` is a symbolic proof (an
    identity of sympy's rewriting), which is what :func:`regularize` needs before it
    treats a numerator as vanishing at a pole.

    Parameters
    ----------
    expr : sympy.Expr
        The expression; one containing ``zoo``, ``nan`` or ``oo`` is never zero.

    Returns
    -------
    bool
        True when ``expr`` was proved identically 0 in all its symbols.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> is_identically_zero(sp.sin(x)**2 + sp.cos(x)**2 - 1)
    True
    >>> is_identically_zero((x**2 - 1) / (x - 1) - x - 1)
    True
    >>> is_identically_zero(sp.sin(x))
    False
    """
    if expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo, sp.DiracDelta, sp.Heaviside):
        return False  # not a real function's value everywhere: never "identically zero"
    expr = sp.expand(expr)
    if expr == 0:
        return True
    free = sorted(expr.free_symbols, key=str)
    for k in (1, 2):  # a value far from 0 at a rational point settles it quickly
        point = {s: sp.Rational(7 * k + i, 13 + 2 * i) for i, s in enumerate(free)}
        value = expr.xreplace(point).evalf(30)
        if value.is_number and value.is_finite and (abs(value) > 1e-20) is sp.true:
            return False
    try:
        if sp.expand(sp.numer(sp.together(expr))) == 0:
            return True
        return sp.count_ops(expr) <= 60 and sp.simplify(expr) == 0  # small: cannot hang
    except (sp.PolynomialError, RecursionError, ValueError, TypeError):  # pragma: no cover
        return False


def is_pythagorean_zero(expr: sp.Expr) -> bool:
    r"""Whether ``expr`` is 0 modulo :math:`\sin^2 a + \cos^2 a = 1` for each argument ``a``.

    Each :math:`\sin a`, :math:`\cos a` of a distinct argument ``a`` is replaced by a
    fresh symbol :math:`s_a`, :math:`c_a`; the numerator :math:`P` of the result (one
    denominator) is a polynomial in the states, the :math:`s_a, c_a` and any other atom
    taken as a free generator, and it is reduced by the Gröbner basis of the ideal
    :math:`I = \langle s_a^2 + c_a^2 - 1 \rangle_a`.  A zero remainder means
    :math:`P = \sum_a g_a (s_a^2 + c_a^2 - 1)` as polynomials, so substituting
    :math:`s_a = \sin a`, :math:`c_a = \cos a` gives :math:`P \equiv 0` and the
    expression is 0 wherever it is defined: a proof, whatever the arguments.  The
    converse (completeness) holds for independent angles: the generators are in
    disjoint variables, so :math:`I` is the prime, real-radical ideal of a product of
    circles, and every polynomial vanishing on it lies in :math:`I`; for dependent
    arguments (``a`` and ``2a``) a nonzero remainder only means *not proved*.

    Parameters
    ----------
    expr : sympy.Expr
        The expression (``tan``, ``cot``, ``sec``, ``csc`` are rewritten in ``sin`` and
        ``cos`` first).

    Returns
    -------
    bool
        True when proved identically 0; False when not proved (no sine or cosine, more
        than :data:`MAX_TRIG_ARGUMENTS` arguments or :data:`MAX_TRIG_TERMS` terms, a
        denominator reducing to 0, a nonzero remainder).

    Examples
    --------
    >>> import sympy as sp
    >>> x, t = sp.symbols("x t", real=True)
    >>> is_pythagorean_zero(sp.expand(x * (sp.cos(t)**2 - 1 + sp.sin(t)**2) * (x + sp.cos(t))**3))
    True
    >>> is_pythagorean_zero(sp.cos(t)**2 - 1)
    False
    """
    if expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        return False
    try:
        expr = expr.replace(
            lambda e: isinstance(e, (sp.tan, sp.cot, sp.sec, sp.csc)),
            lambda e: _IN_SIN_COS[type(e)](e.args[0]),
        )
        args = sorted({t.args[0] for t in expr.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)
        if not args or len(args) > MAX_TRIG_ARGUMENTS:
            return False
        s = [sp.Dummy(f"s{i}") for i in range(len(args))]
        c = [sp.Dummy(f"c{i}") for i in range(len(args))]
        repl = {}
        for a, si, ci in zip(args, s, c):
            repl[sp.sin(a)] = si
            repl[sp.cos(a)] = ci
        poly_expr = expr.xreplace(repl)
        if poly_expr.has(sp.sin, sp.cos, sp.tan, sp.cot, sp.sec, sp.csc):
            return False  # an argument itself trigonometric: left alone
        num, den = sp.fraction(sp.together(poly_expr))
        num = sp.expand(num)
        if num == 0:
            return True
        if len(sp.Add.make_args(num)) > MAX_TRIG_TERMS:
            return False
        gens = s + c
        relations = [si**2 + ci**2 - 1 for si, ci in zip(s, c)]
        basis = list(sp.groebner(relations, *gens, order="grevlex"))
        _, remainder = sp.reduced(num, basis, *gens, order="grevlex")
        if sp.expand(remainder) != 0:
            return False
        den_rest = sp.reduced(sp.expand(den), basis, *gens, order="grevlex")[1]
        return sp.expand(den_rest) != 0
    except (
        sp.PolynomialError,
        sp.polys.polyerrors.PolificationFailed,
        RecursionError,
        ValueError,
        TypeError,
        NotImplementedError,
    ):
        return False


def readable(expr) -> str:
    """``expr`` as a reader writes it: each :class:`RemovableQuotient` as its quotient.

    For messages only (the text is not the same function at the removed point, and is
    never parsed back): ``RemovableQuotient(N, s, r, k)`` prints as ``N/(s - r)**k``.

    Parameters
    ----------
    expr : sympy.Expr
        Any expression (numbers and plain expressions print as ``str`` does).

    Returns
    -------
    str
        The text.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> readable(-RemovableQuotient(sp.cos(x) - 1, x, 0, 2) ** 2)
    '-(cos(x) - 1)**2/x**4'
    >>> readable(3 * RemovableQuotient(sp.sin(x), x, 1, 1))
    '3*sin(x)/(x - 1)'
    """
    expr = sp.sympify(expr)
    if not isinstance(expr, sp.Basic) or not expr.has(RemovableQuotient):
        return str(expr)
    plain = expr.replace(
        lambda e: isinstance(e, RemovableQuotient),
        lambda e: e.args[0] / (e.args[1] - e.args[2]) ** e.args[3],
    )
    return str(plain)


class RemovableQuotient(sp.Function):
    r"""``RemovableQuotient(N, s, r, k)`` = :math:`N/(s-r)^k`, continuously extended at s = r.

    ``s`` is a Symbol, ``r`` a Rational, ``k >= 1``; :math:`N` must vanish to order
    ``k`` at ``s = r`` identically in the other variables (use :func:`regularize`,
    which proves it, rather than building one by hand).  Substitute with ``subs``
    (not ``xreplace``) so that ``s = r`` gives the Taylor coefficient.

    Its interval enclosure (see the module) is Taylor's theorem with the Lagrange
    remainder, :math:`q(x) = \partial_s^k N(\xi, y)/k!` for some :math:`\xi` between
    :math:`s` and :math:`r`, so a box containing :math:`s = r` gives a finite ball.

    Parameters
    ----------
    N : sympy.Expr
        The numerator, vanishing to order ``k`` in ``s`` at ``s = r``.
    s : sympy.Symbol
        The variable of the removable singularity.
    r : sympy.Rational
        The singular point.
    k : sympy.Integer
        The order of the pole cancelled, ``k >= 1``.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.proofs.intervals._enclosure import ArbFunction, interval
    >>> x = sp.Symbol("x", real=True)
    >>> q = RemovableQuotient(1 - sp.cos(x), x, 0, 2)       # (1 - cos x)/x**2
    >>> q.subs(x, 0), q.subs(x, 2)
    (1/2, 1/4 - cos(2)/4)
    >>> q.taylor_coefficient()
    cos(x)/2
    >>> sp.diff(q, x)                                       # stays in the family
    RemovableQuotient(x*sin(x) + 2*cos(x) - 2, x, 0, 3)
    >>> ArbFunction(q, (x,))([interval(-0.1, 0.1)]).is_finite()   # 0 is in the box
    True
    """

    nargs = 4
    is_real = True

    @classmethod
    def eval(cls, N, s, r, k):
        """sympy's automatic evaluation: 0 for ``N == 0``, the plain quotient at a
        number ``s != r``, else unevaluated (None)."""
        if N == 0:
            return sp.S.Zero
        if s.is_Number:  # reached only through xreplace; subs goes through _eval_subs
            if s != r:
                return N / (s - r) ** k
        return None

    def taylor_coefficient(self) -> sp.Expr:
        r""":math:`\partial_s^k N / k!` as an expression (the value of q, at some ξ)."""
        N, s, r, k = self.args
        return sp.diff(N, s, int(k)) / math.factorial(int(k))

    def _eval_subs(self, old, new):
        N, s, r, k = self.args
        if old == s:
            if new == r:
                return self.taylor_coefficient().subs(s, r)
            if new.is_Symbol:
                return RemovableQuotient(N.subs(s, new), new, r, k)
            return N.subs(s, new) / (new - r) ** k
        if s in getattr(old, "free_symbols", ()):
            return None
        return RemovableQuotient(N.subs(old, new), s, r, k)

    def _eval_derivative(self, x):
        N, s, r, k = self.args
        if x == s:
            return RemovableQuotient(sp.expand((s - r) * sp.diff(N, s) - k * N), s, r, k + 1)
        return RemovableQuotient(sp.diff(N, x), s, r, k)

    def _eval_evalf(self, prec):
        return None

    def _eval_is_finite(self):
        return True

    def _sympystr(self, printer):
        N, s, r, k = self.args
        return f"RemovableQuotient({printer._print(N)}, {s}, {r}, {k})"

    def _latex(self, printer):
        N, s, r, k = self.args
        den = printer._print(s - r if r != 0 else s)
        den = den if k == 1 else f"\\left({den}\\right)^{{{k}}}"
        return f"\\left[\\frac{{{printer._print(N)}}}{{{den}}}\\right]_{{\\mathrm{{rem}}}}"

    def _pythoncode(self, printer):
        """Float code for ``lambdify(..., modules="math")``: the quotient away from the
        root, its Taylor polynomial (degree 2) within 1e-5 of it.  Floats are for
        sampling and searching; proofs use :meth:`_arb_compile`.  The variable is
        printed as the printer names it: callers generate from private dummies
        (:func:`~vehicle_workbench.proofs.controllability._mode_search.float_matrix_function`),
        so no user name (a state ``e``, ``abs``, ``math``) reaches the code."""
        N, s, r, k = self.args
        var, root = printer._print(s), printer._print(sp.Float(r, 17))
        k = int(k)
        # near the root: the Taylor polynomial of q to second order, accurate to O(h^3)
        taylor = sum(
            sp.diff(N, s, k + j).subs(s, r) / math.factorial(k + j) * (s - r) ** j for j in range(3)
        )
        return (
            f"(({printer._print(N)})/(({var}) - ({root}))**{k} "
            f"if abs(({var}) - ({root})) > 1e-5*(1 + abs({root})) "
            f"else ({printer._print(taylor)}))"
        )

    def _arb_compile(self, compile_, index):
        """The rigorous rule :mod:`proofs.intervals._enclosure` uses (Taylor form, see the
        module)."""
        from vehicle_workbench.proofs.intervals._enclosure import hull, interval

        N, s, r, k = self.args
        if s not in index:
            raise ValueError(f"free symbol {s} is not an argument")
        pos = index[s]
        num = compile_(N, index)
        coef = compile_(self.taylor_coefficient(), index)
        root = interval(r, r)
        k = int(k)

        def quotient(xs):
            ball = xs[pos]
            shifted = ball - root
            plain = None
            if not shifted.contains(0):
                plain = num(xs) / shifted**k
                if plain.is_finite() and plain.rad() <= 1e-3 * abs(plain.mid()):
                    return plain  # tight already (away from the root): skip the Taylor form
            widened = list(xs)
            widened[pos] = hull(ball, root)
            taylor = coef(widened)
            if plain is None:
                return taylor
            if not (plain.is_finite() and taylor.is_finite()):
                return taylor if taylor.is_finite() else plain
            if not plain.overlaps(taylor):  # cannot happen for a true enclosure
                raise ArithmeticError("inconsistent enclosures of a removable quotient")
            return plain.intersection(taylor)

        return quotient


def removable_quotient(N: sp.Expr, s: sp.Symbol, r, k: int) -> sp.Expr:
    r"""``c * RemovableQuotient(N', s, r, k)`` with the rational content ``c`` of ``N``
    taken out and the sign normalised, so the same quotient written twice (as
    ``-2*(g(e) - g(0))`` and ``g(0) - g(e)``, say) is one sympy atom.

    The value is :math:`N/(s - r)^k`, continuously extended at :math:`s = r`.  Nothing
    is proved here: the caller guarantees that :math:`\partial_s^j N|_{s=r} \equiv 0`
    for :math:`j < k` (:func:`regularize` proves it before calling this).

    Parameters
    ----------
    N : sympy.Expr
        The numerator, vanishing to order ``k`` at ``s = r``.
    s : sympy.Symbol
        The variable of the singularity.
    r : number
        The singular point, made a sympy ``Rational``.
    k : int
        The order of the pole, ``k >= 1``.

    Returns
    -------
    sympy.Expr
        ``c * RemovableQuotient(N', s, r, k)`` with ``N = c * N'``, ``c`` rational.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> removable_quotient(2 - 2 * sp.cos(x), x, 0, 2)
    -2*RemovableQuotient(cos(x) - 1, x, 0, 2)
    >>> removable_quotient(-sp.sin(x), x, 0, 1) == -removable_quotient(sp.sin(x), x, 0, 1)
    True
    """
    coeff, rest = sp.factor_terms(N).as_coeff_Mul()
    if rest.could_extract_minus_sign():
        coeff, rest = -coeff, -rest
    return coeff * RemovableQuotient(rest, s, sp.Rational(r), sp.Integer(k))


def _linear_root(base: sp.Expr) -> tuple[sp.Symbol, sp.Rational, sp.Rational] | None:
    """``(s, r, a)`` when ``base = a (s - r)`` with rational a != 0, r; else None."""
    free = base.free_symbols
    if len(free) != 1:
        return None
    (s,) = free
    poly = sp.Poly(base, s) if base.is_polynomial(s) else None
    if poly is None or poly.degree() != 1:
        return None
    a, c = poly.all_coeffs()
    if not (a.is_Rational and c.is_Rational):
        return None
    return s, -c / a, a


def _vanishing_order(N: sp.Expr, s: sp.Symbol, r: sp.Rational, k: int) -> int:
    """Largest j <= k with d^i N/ds^i (s=r) == 0 identically for i < j (proved)."""
    if not _smooth_in(N, s):
        return 0  # Taylor's theorem needs N smooth (C^k) in s
    j, current = 0, N
    while j < k and is_identically_zero(current.subs(s, r)):
        j += 1
        current = sp.diff(current, s)
    return j


def _smooth_in(N: sp.Expr, s: sp.Symbol) -> bool:
    r"""Whether ``N`` is built from functions analytic in ``s`` everywhere.

    Taylor's theorem with the Lagrange remainder (the module docstring) needs
    :math:`\partial_s^k N` continuous on the whole hull, so a numerator with ``Abs``,
    ``sign``, a fractional or negative power, ``log`` or ``tan`` of an argument in ``s``
    is not accepted: :math:`\sqrt{s^2 + s^4}/s = \operatorname{sign}(s)\sqrt{1 + s^2}`
    vanishes at 0 to order 1 in value but jumps there.  Polynomials, ``sin``, ``cos``,
    ``exp``, ``atan``, ``tanh``, ``sinc`` and powers with non-negative integer
    exponents are analytic; a sub-expression free of ``s`` is a constant in ``s``.
    A negative integer power :math:`b(s)^{-j}` (the CSTR's Arrhenius factor
    :math:`\exp(\gamma z/(\gamma + z))`) is analytic wherever :math:`b \ne 0`; where
    :math:`b` can vanish on the hull the arb enclosure of the Taylor coefficient is not
    finite (arb's division by a ball containing 0 is NaN, and NaN propagates through
    every function), so the quotient's rule falls back to the plain quotient, which is
    not finite either: a pole there never yields a value.
    """
    for node in sp.preorder_traversal(N):
        if not (isinstance(node, sp.Basic) and s in node.free_symbols):
            continue
        if isinstance(node, (sp.Abs, sp.sign, sp.log, sp.tan, sp.Piecewise)):
            return False
        if node.is_Pow and not node.exp.is_Integer:
            return False
        if isinstance(node, sp.Function) and not isinstance(
            node, (sp.sin, sp.cos, sp.exp, sp.atan, sp.tanh, sp.sinc, RemovableQuotient)
        ):
            return False
    return True


def _regularize_mul(expr: sp.Expr) -> sp.Expr:
    num_factors, den = [], []
    for factor in expr.args:
        base, exp = factor.as_base_exp()
        if exp.is_Integer and exp < 0:
            den.append([base, int(-exp)])
        else:
            num_factors.append(factor)
    changed = False
    for entry in den:
        base, k = entry
        info = _linear_root(base)
        if info is None:
            continue
        s, r, a = info
        for i, f in enumerate(num_factors):
            if s not in f.free_symbols or isinstance(f, RemovableQuotient):
                continue
            j = _vanishing_order(f, s, r, k)
            if j:
                num_factors[i] = removable_quotient(f, s, r, j) / a**j
                entry[1] = k - j
                changed = True
                break
    if not changed:
        return expr
    return sp.Mul(*num_factors) / sp.Mul(*(b**k for b, k in den))


def regularize(expr: sp.Expr) -> sp.Expr:
    r"""Rewrite every removable quotient :math:`N/(a(s-r))^k` of ``expr`` as a
    :class:`RemovableQuotient` (value unchanged wherever the original is defined).

    A quotient is recognised in a product whose denominator has a factor linear in one
    symbol, ``a (s - r)``, and whose numerator has a factor that provably vanishes at
    ``s = r`` (with its s-derivatives, to the order of the pole).  Sums whose terms have
    such a denominator are brought over one denominator first (``(g(a+e) - g(a))/e``
    written as two fractions).

    The vanishing is *proved* (:func:`is_identically_zero` of :math:`N` and its
    :math:`s`-derivatives at :math:`s = r`); a true pole such as ``1/x`` is left as it
    is, to be reported by :func:`undefined_conditions`.  A numerator with ``Abs`` or
    ``sign`` is not regularised (Taylor's theorem needs it smooth in :math:`s`).

    Parameters
    ----------
    expr : sympy.Expr
        The expression (anything ``sympify`` takes).

    Returns
    -------
    sympy.Expr
        An expression equal to ``expr`` wherever ``expr`` is defined, with each
        recognised removable quotient a :class:`RemovableQuotient`.

    Examples
    --------
    >>> import sympy as sp
    >>> x, e = sp.symbols("x e", real=True)
    >>> regularize(sp.sin(x) / x), regularize(1 / x)
    (RemovableQuotient(sin(x), x, 0, 1), 1/x)
    >>> regularize((sp.cos(x) - 1) / x**2)
    RemovableQuotient(cos(x) - 1, x, 0, 2)
    >>> regularize((sp.exp(x + e) - sp.exp(x)) / e)          # a difference quotient
    -RemovableQuotient(exp(x) - exp(e + x), e, 0, 1)
    >>> regularize(sp.sin(x) / x).subs(x, 0)
    1
    """
    expr = sp.sympify(expr)
    if expr.is_Atom or isinstance(expr, RemovableQuotient):
        return expr
    args = [regularize(a) for a in expr.args]
    if any(a is not b for a, b in zip(args, expr.args)):
        expr = expr.func(*args)
    if expr.is_Mul:
        return _regularize_mul(expr)
    if expr.is_Add and any(_has_linear_pole(t) for t in expr.args):
        together = sp.together(expr)
        if together.is_Mul:
            done = _regularize_mul(together)
            if done is not together:
                return done
    return expr


def _has_linear_pole(term: sp.Expr) -> bool:
    for factor in sp.Mul.make_args(term):
        base, exp = factor.as_base_exp()
        if exp.is_Integer and exp < 0 and _linear_root(base) is not None:
            return True
    return False
