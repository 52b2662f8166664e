r"""LaTeX in the seed's notation, for the derivation notebooks and the figures.

The symbolic layers name their symbols for code (``lambda_star``, ``e_dot``,
``u_hat_4``, ``F0_rr``) and sympy prints such names literally (``\lambda_{star}``,
``e_{dot}``, ``u_{hat 4}``).  :func:`latex` prints them as the seed writes them
(:math:`\lambda^*`, :math:`\dot e`, :math:`\hat u_4`, :math:`F^0_{rr}`), with time
derivatives as dots, and the entire function ``exp_moment(n, x)`` of
:mod:`proofs.braking.friction` as :math:`\phi_n(x)`.

The rules, applied to a symbol's name:

* an entry of :data:`SYMBOL_NAMES` is used as it stands;
* ``X_dot`` / ``X_ddot`` / ``X_dd_Y`` become :math:`\dot X`, :math:`\ddot X`,
  :math:`\ddot X_Y` (``gamma_dd_d`` is :math:`\ddot\gamma_d`);
* ``X_hat_i`` becomes :math:`\hat X_i`, ``Delta_X_i`` becomes :math:`\Delta X_i`,
  ``F0_a`` becomes :math:`F^0_a`;
* everything else is printed by sympy (``V_x`` is :math:`V_{x}`, ``E1`` is :math:`E_{1}`);
* ``sign`` is printed :math:`\operatorname{sgn}`;
* a first or second derivative in ``t`` of an undefined function, ``Derivative(r(t), t)``,
  is :math:`\dot r`.

Examples
--------
>>> import sympy as sp
>>> latex(sp.Symbol("lambda_star") + sp.Symbol("e_dot"))
'\\dot{e} + \\lambda^{*}'
>>> latex(sp.Symbol("u_hat_4") * sp.Symbol("gamma_dd_d"))
'\\ddot{\\gamma}_{d} \\hat{u}_{4}'
"""
from __future__ import annotations

import re
from collections.abc import Mapping
from types import MappingProxyType

import sympy as sp
from sympy.printing.latex import LatexPrinter

__all__ = ["SYMBOL_NAMES", "symbol_latex", "latex", "equation"]

#: code name -> LaTeX, for the names the rules below do not cover
SYMBOL_NAMES: Mapping[str, str] = MappingProxyType({
    "lambda_star": r"\lambda^{*}",
    "a_obs": "a",
    "delta_amp": r"\delta_{0}",
    "omega_steer": r"\Omega",
    "norm_u0": r"\|u_{0}\|",
    "norm_w": r"\|w\|",
    "N": r"\|(D_sG_1)^{-1}\|",
    "epsilon": r"\varepsilon",
    "Delta_T": r"\Delta T",
    "F_xf": r"F_{xf}",
    "F_xrr": r"F_{xrr}",
    "F_xrl": r"F_{xrl}",
})

_GREEK = {"alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "kappa",
          "lambda", "mu", "nu", "xi", "rho", "sigma", "tau", "phi", "chi", "psi", "omega",
          "Gamma", "Delta", "Theta", "Lambda", "Xi", "Phi", "Psi", "Omega", "varpi"}


def _base(name: str) -> str:
    """LaTeX of a plain name: Greek letters as commands, ``a_b`` as a subscript."""
    if name in SYMBOL_NAMES:
        return SYMBOL_NAMES[name]
    head, _, sub = name.partition("_")
    if not sub and (m := re.fullmatch(r"([A-Za-z]+?)(\d+)", name)) and m[1] not in _GREEK:
        head, sub = m[1], m[2]
    head = "\\" + head if head in _GREEK else head
    return f"{head}_{{{sub.replace('_', ',')}}}" if sub else head


def symbol_latex(name: str) -> str | None:
    r"""The seed's LaTeX for a symbol name, or ``None`` when sympy's own printing is right.

    Parameters
    ----------
    name : str
        A sympy symbol's name.

    Returns
    -------
    str or None
        LaTeX, e.g. ``\dot{V}_{x}`` for ``V_x_dot``; ``None`` for ordinary names.

    Examples
    --------
    >>> symbol_latex("V_x_dot"), symbol_latex("F0_rr"), symbol_latex("V_x") is None
    ('\\dot{V}_{x}', 'F^{0}_{rr}', True)
    """
    if name in SYMBOL_NAMES:
        return SYMBOL_NAMES[name]
    for suffix, accent in (("_ddot", r"\ddot"), ("_dot", r"\dot")):
        if name.endswith(suffix):
            head, _, sub = name[: -len(suffix)].partition("_")
            return _accent(accent, head, sub)
    if m := re.fullmatch(r"([A-Za-z]+)_dd_(\w+)", name):
        return _accent(r"\ddot", m[1], m[2])
    if m := re.fullmatch(r"([A-Za-z]+)_hat_(\w+)", name):
        return _accent(r"\hat", m[1], m[2])
    if m := re.fullmatch(r"Delta_([A-Za-z]+)_(\w+)", name):
        return rf"\Delta {_base(m[1] + '_' + m[2])}"
    if m := re.fullmatch(r"F0_(\w+)", name):
        return f"F^{{0}}_{{{m[1]}}}"
    return None


def _accent(accent: str, head: str, sub: str) -> str:
    core = "\\" + head if head in _GREEK else head
    return f"{accent}{{{core}}}" + (f"_{{{sub.replace('_', ',')}}}" if sub else "")


class _SeedPrinter(LatexPrinter):
    """sympy's LaTeX printer with the seed's symbol names and φ_n for ``exp_moment``."""

    def _print_Symbol(self, expr, style="plain"):
        if expr in self._settings["symbol_names"]:
            return self._settings["symbol_names"][expr]
        name = symbol_latex(expr.name)
        return name if name is not None else super()._print_Symbol(expr, style)

    def _print_sign(self, expr, exp=None):
        out = rf"\operatorname{{sgn}}\left({self._print(expr.args[0])}\right)"
        return rf"\left({out}\right)^{{{exp}}}" if exp is not None else out

    def _print_Derivative(self, expr):
        """A first or second derivative in time ``t`` of one function as a dot."""
        (var, count), = expr.variable_count if len(expr.variable_count) == 1 else ((None, 0),)
        if var is not None and var.name == "t" and count in (1, 2) and \
                isinstance(expr.expr, sp.core.function.AppliedUndef):
            head, _, sub = type(expr.expr).__name__.partition("_")
            return _accent(r"\dot" if count == 1 else r"\ddot", head, sub)
        return super()._print_Derivative(expr)

    def _print_Function(self, expr, exp=None):
        name = type(expr).__name__
        if name == "exp_moment":
            n, x = expr.args
            out = rf"\phi_{{{self._print(n)}}}\left({self._print(x)}\right)"
        elif name.endswith("'"):  # the abstract slope f_x' of proofs.yaw.model
            head = _base(name[:-1])
            args = ", ".join(self._print(a) for a in expr.args)
            out = rf"{head}'\left({args}\right)"
        else:
            return super()._print_Function(expr, exp)
        return rf"\left({out}\right)^{{{exp}}}" if exp is not None else out


def latex(expr, **settings) -> str:
    r"""LaTeX of a sympy object in the seed's notation (see the module docstring).

    Parameters
    ----------
    expr : sympy object
        An expression, a matrix, a relation; plain numbers are sympified.
    **settings
        Passed to sympy's LaTeX printer (``symbol_names`` entries win over the rules).

    Returns
    -------
    str
        The LaTeX source, for ``IPython.display.Math`` or a matplotlib label.

    Examples
    --------
    >>> import sympy as sp
    >>> V, Vd = sp.symbols("V_x V_x_dot")
    >>> latex(sp.Eq(Vd, -V / 2))
    '\\dot{V}_{x} = - \\frac{V_{x}}{2}'
    """
    settings.setdefault("symbol_names", {})
    return _SeedPrinter(settings).doprint(sp.sympify(expr))


def equation(*parts, **settings) -> str:
    r"""``part_1 = part_2 = ...`` with sympy parts printed by :func:`latex` and strings kept.

    Parameters
    ----------
    *parts : str or sympy object
        The sides; a string is taken as LaTeX already.
    **settings
        Passed to :func:`latex`.

    Returns
    -------
    str
        The LaTeX of the chain of equalities.

    Examples
    --------
    >>> import sympy as sp
    >>> equation(r"\sigma", sp.Symbol("e_dot") + sp.Symbol("k_2") * sp.Symbol("e"))
    '\\sigma = e k_{2} + \\dot{e}'
    """
    return " = ".join(p if isinstance(p, str) else latex(p, **settings) for p in parts)
