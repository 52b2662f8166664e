"""STL requirements: the workbench's evaluator against rtamt's monitor, and refusals."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.falsify.stl import parse_requirement
from vehicle_workbench.proofs.infra.errors import FalsifyInputError

H = 0.25          # the grid's period
N = 17            # samples: t = 0 .. 4 s
SIGNALS = ("x", "y")


def _direct(node, x, y, k):
    """Robustness at sample k by the definitions, one sample at a time (a third
    evaluator: neither rtamt's nor the vectorised one)."""
    kind = node[0]
    if kind == "pred":
        _, op, a, c = node
        v = {"x": x[k], "y": y[k], "absx": abs(x[k]), "x-y": x[k] - y[k],
             "abs(x-y)": abs(x[k] - y[k])}[a]
        return c - v if op == "<=" else v - c
    if kind == "not":
        return -_direct(node[1], x, y, k)
    if kind in ("and", "or", "implies"):
        a, b = _direct(node[1], x, y, k), _direct(node[2], x, y, k)
        if kind == "implies":
            a = -a
        return min(a, b) if kind == "and" else max(a, b)
    _, lo, hi, inner = node
    idx = [j for j in range(k + lo, k + hi + 1) if j < N]
    vals = [_direct(inner, x, y, j) for j in idx]
    if kind == "always":
        return min(vals, default=math.inf)
    return max(vals, default=-math.inf)


def _text(node):
    kind = node[0]
    if kind == "pred":
        _, op, a, c = node
        term = {"x": "x", "y": "y", "absx": "abs(x)", "x-y": "x - y", "abs(x-y)": "abs(x - y)"}[a]
        return f"({term} {op} {c!r})"
    if kind == "not":
        return f"(not {_text(node[1])})"
    if kind in ("and", "or", "implies"):
        return f"({_text(node[1])} {kind} {_text(node[2])})"
    _, lo, hi, inner = node
    return f"({kind}[{lo * H:g},{hi * H:g}] {_text(inner)})"


def _reach(node):
    if node[0] == "pred":
        return 0
    if node[0] == "not":
        return _reach(node[1])
    if node[0] in ("and", "or", "implies"):
        return max(_reach(node[1]), _reach(node[2]))
    return node[2] + _reach(node[3])


preds = st.tuples(st.just("pred"), st.sampled_from(["<=", ">="]),
                  st.sampled_from(["x", "y", "absx", "x-y", "abs(x-y)"]),
                  st.floats(-1, 1, allow_nan=False).map(lambda v: round(v, 3)))


def _extend(children):
    windows = st.tuples(st.integers(0, 4), st.integers(0, 4)).map(lambda w: (w[0], w[0] + w[1]))
    return st.one_of(
        st.tuples(st.just("not"), children),
        st.tuples(st.sampled_from(["and", "or", "implies"]), children, children),
        st.builds(lambda k, w, c: (k, w[0], w[1], c), st.sampled_from(["always", "eventually"]),
                  windows, children))


formulas = st.recursive(preds, _extend, max_leaves=5).filter(lambda f: _reach(f) <= N - 1)
signals = st.lists(st.floats(-2, 2, allow_nan=False), min_size=N, max_size=N)


@settings(max_examples=150, deadline=None)
@given(formulas, signals, signals)
def test_three_evaluators_agree_on_random_formulas_and_signals(f, x, y):
    req = parse_requirement("r", _text(f), signals=SIGNALS, period=H, horizon=(N - 1) * H)
    x, y = np.array(x), np.array(y)
    own = float(req.robustness({"x": x[None], "y": y[None]})[0])
    direct = _direct(f, x, y, 0)
    theirs = req.rtamt_robustness({"x": x, "y": y})
    assert own == pytest.approx(direct, abs=1e-12)
    if math.isfinite(direct):
        assert theirs == pytest.approx(direct, abs=1e-9)
    assert req.cross_check({"x": x, "y": y}) == own


def test_a_batch_is_evaluated_run_by_run():
    req = parse_requirement("r", "always[0,2] (abs(x) <= 1) and eventually[1,3] (y >= 0.5)",
                            signals=SIGNALS, period=H, horizon=4.0)
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-1.5, 1.5, (6, N)), rng.uniform(-1, 1, (6, N))
    batch = req.robustness({"x": x, "y": y})
    single = [req.robustness({"x": x[b:b + 1], "y": y[b:b + 1]})[0] for b in range(6)]
    assert batch.tolist() == single


@pytest.mark.parametrize("formula, message", [
    ("x until y", "Until is not supported"),
    ("always[0,1] (next (x <= 1))", "Next is not supported"),
    ("always[0,1] (x == 1)", "only <=, <, >=, >"),
    ("always[0,1] (sqrt(x) <= 1)", "Sqrt is not supported"),
    ("always[0,1] (z <= 1)", "unknown signal 'z'"),
    ("always[0,5] (x <= 1)", "looks 5 s ahead but the runs last 4 s"),
    ("always (x <= 1", "does not parse as STL"),
    ("", "non-empty"),
    ("always[0,1] (x <= 1)" + " and (x <= 1)" * 300, "longer than"),
])
def test_a_formula_outside_the_fragment_is_one_clear_error(formula, message):
    with pytest.raises(FalsifyInputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse_requirement("r", formula, signals=SIGNALS, period=H, horizon=4.0)


def test_a_disagreement_of_the_two_monitors_is_refused(monkeypatch):
    from vehicle_workbench.analysis.falsify import stl

    req = parse_requirement("r", "always[0,1] (x <= 1)", signals=SIGNALS, period=H,
                            horizon=4.0)
    monkeypatch.setattr(stl.Requirement, "rtamt_robustness", lambda self, s: 123.0)
    with pytest.raises(stl.RobustnessMismatch):
        req.cross_check({"x": np.zeros(N), "y": np.zeros(N)})
