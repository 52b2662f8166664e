"""Loading is bounded by size measured on the DAG: shared definitions and deep chains.

A 1 kB file of definitions ``d_i = d_{i-1}*d_{i-1} + d_{i-1}`` stands for a tree of
:math:`2^{40}` nodes; a chain of 1000 ``sin`` is 1000 levels deep.  Every tree walk
(sympy's ``free_symbols``, ``xreplace``, ``diff``) would never end on the first and
overflows the interpreter's stack on the second.  The loader measures each value it
builds on its DAG (:func:`~proofs.infra.growth.shape`) and refuses, naming the
definition, what exceeds :data:`~proofs.infra.growth.MAX_TREE_NODES` or
:data:`~proofs.infra.growth.MAX_EXPRESSION_DEPTH`; what is inside the bounds is checked
without a ``RecursionError``.  The Python API applies the same bounds, and a model that
:func:`~analysis.sdc._model.sdc_model` did not build is validated before a check.
"""
from __future__ import annotations

import dataclasses
import multiprocessing
import subprocess
import sys
import time

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc import _isolated
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import loads_sdc
from vehicle_workbench.analysis.sdc._model import SDCModel, sdc_model
from vehicle_workbench.analysis.sdc._request import CheckRequest
from vehicle_workbench.proofs.infra.errors import SDCFileError
from vehicle_workbench.proofs.infra.growth import MAX_EXPRESSION_DEPTH, MAX_TREE_NODES

#: Definitions that use the previous one twice: the tree doubles at each.
DOUBLING = ["{p}*{p} + {p}", "({p} + x)*{p}", "sin({p})*{p} + {p}", "{p}**2*x - {p}"]
#: Definitions that nest the previous one once: the depth grows at each.
DEEP = ["sin({p})", "x*({p} + 1)", "({p} + x)**2", "exp({p}/2)", "tanh({p}) - x",
        "atan({p})*x"]
#: Nests on which sympy's own evaluation as it builds (the sign queries of ``Add`` and
#: ``Pow``) takes seconds to minutes well inside the size bounds: only the time limit of
#: the front ends bounds them (loading runs in the check process).
SLOW_TO_BUILD = ["1/(1 + {p}**2)", "sqrt(1 + {p}**2)", "{p}/(1 + {p}**2)"]


def _chain(n: int, form: str, use: str = "A") -> str:
    """A one-state model whose A (or f, or B) is the last of ``n`` definitions."""
    lines = ['states = ["x"]', 'inputs = ["u"]', "[definitions]", 'd0 = "x"']
    lines += [f'd{i} = "{form.format(p=f"d{i - 1}")}"' for i in range(1, n + 1)]
    entries = {"A": f"d{n}", "f": "x", "B": "1"}
    entries[use] = f"d{n}" if use != "f" else f"x*d{n}"
    if use == "f":
        entries["A"] = f"d{n}"
    lines += ["[model]", f'f = ["{entries["f"]}"]', f'B = [["{entries["B"]}"]]',
              f'A = [["{entries["A"]}"]]', "[domain]", "x = [1, 2]"]
    return "\n".join(lines) + "\n"


@settings(max_examples=12, deadline=None)
@given(form=st.sampled_from(DOUBLING), n=st.integers(30, 400),
       use=st.sampled_from(["A", "B", "f"]))
def test_shared_definitions_that_double_are_refused_naming_the_definition(form, n, use):
    with pytest.raises(SDCFileError) as err:
        loads_sdc(_chain(n, form, use))
    assert err.value.field.startswith("definitions.d")
    assert f"more than {MAX_TREE_NODES} parts as a tree" in err.value.message


@settings(max_examples=12, deadline=None)
@given(form=st.sampled_from(DEEP), n=st.integers(MAX_EXPRESSION_DEPTH + 1, 3000),
       use=st.sampled_from(["A", "B", "f"]))
def test_deep_chains_are_refused_naming_the_definition(form, n, use):
    with pytest.raises(SDCFileError) as err:
        loads_sdc(_chain(n, form, use))
    assert err.value.field.startswith("definitions.d")
    assert "levels deep" in err.value.message
    # the definition named is the first one past the bound, not the last of the chain
    assert int(err.value.field.removeprefix("definitions.d")) <= MAX_EXPRESSION_DEPTH


#: Seconds a load may take in the property below before the front end's bound is asked
#: for instead (the size bounds do not bound sympy's evaluation as it builds, e.g.
#: ``sin`` of a large sum asks its sign, which expands ``tanh`` parts as complex numbers).
LOAD_SECONDS = 10.0
#: The time limit given to the front end for a load that took longer.
FRONT_END_LIMIT = 5.0


def _load_and_tell(text: str, channel) -> None:
    try:
        model = loads_sdc(text)
    except SDCFileError as exc:
        channel.send(("bad input", exc.field))
    except BaseException as exc:  # noqa: BLE001 - the property is that none escapes
        channel.send(("escaped", f"{type(exc).__name__}: {exc}"[:300]))
    else:
        channel.send(("model", model.n))


def _load_in_child(text: str, seconds: float):
    """``loads_sdc(text)`` in a forked child: its outcome, or ``None`` after ``seconds``.

    A child, because an evaluation cut short by a signal could leave sympy's caches of
    this worker half-filled for the tests after it.
    """
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_load_and_tell, args=(text, sender), daemon=True)
    child.start()
    sender.close()
    outcome = receiver.recv() if receiver.poll(seconds) else None
    child.kill()
    child.join()
    return outcome


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(),
                    reason="each load runs in a forked child")
@settings(max_examples=30, deadline=None)
@given(forms=st.lists(st.sampled_from(DOUBLING + DEEP), min_size=1, max_size=300))
def test_loads_sdc_raises_only_its_own_error_on_any_chain(forms, tmp_path_factory):
    """Any chain loads to a model or is refused with :class:`SDCFileError`; one whose
    load outlasts :data:`LOAD_SECONDS` ends under the front end's time limit instead."""
    lines = ['states = ["x"]', 'inputs = ["u"]', "[definitions]", 'd0 = "x"']
    lines += [f'd{i} = "{form.format(p=f"d{i - 1}")}"' for i, form in enumerate(forms, 1)]
    lines += ["[model]", f'f = ["x*d{len(forms)}"]', 'B = [["1"]]',
              f'A = [["d{len(forms)}"]]', "[domain]", "x = [1, 2]"]
    text = "\n".join(lines) + "\n"
    outcome = _load_in_child(text, LOAD_SECONDS)
    if outcome is not None:
        kind, value = outcome
        assert kind in ("model", "bad input"), value
        if kind == "model":
            assert value == 1
        else:
            assert value.startswith(("definitions.", "model.")), value
        return
    path = tmp_path_factory.mktemp("slow") / "chain.toml"
    path.write_text(text)
    start = time.monotonic()
    run = _isolated.run_isolated(
        path, CheckRequest(time_limit=FRONT_END_LIMIT, samples=3, max_boxes=200, workers=1))
    assert time.monotonic() - start < FRONT_END_LIMIT + 10
    assert run.internal_error is None and run.exit_code in (2, 3), run
    assert run.bad_input is not None or run.stopped == "time limit", run


@pytest.mark.parametrize(("form", "needle"), [(DOUBLING[0], "parts as a tree"),
                                              (DEEP[0], "levels deep")])
def test_the_command_refuses_in_one_line_with_exit_2(form, needle, tmp_path, capsys):
    path = tmp_path / "hostile.toml"
    path.write_text(_chain(1000, form))
    assert main(["check-sdc", str(path), "--time-limit", "30"]) == 2
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and needle in err and "definitions.d" in err
    assert not out


@pytest.mark.parametrize("form", SLOW_TO_BUILD)
def test_a_file_slow_to_build_ends_within_the_time_limit(form, tmp_path):
    path = tmp_path / "slow.toml"
    path.write_text(_chain(80, form))
    done = subprocess.run([sys.executable, "-m", "vehicle_workbench.analysis.cli",
                           "check-sdc", str(path), "--time-limit", "10"],
                          capture_output=True, text=True, timeout=90)
    assert done.returncode in (0, 1, 2, 3), done  # a verdict, bad input, or unknown
    assert "Traceback" not in done.stderr
    if done.returncode == 2:
        assert done.stderr.count("\n") == 1 and "definitions.d" in done.stderr
    else:
        assert "verdict:" in done.stdout and not done.stderr


def _deepest_accepted(form: str) -> str:
    """The longest chain of ``form`` that the loader accepts (at the depth bound)."""
    n = 1
    while True:
        try:
            loads_sdc(_chain(n + 1, form))
        except SDCFileError:
            return _chain(n, form)
        n += 1


@pytest.mark.parametrize("form", [DEEP[0], DEEP[1], DEEP[2]])
def test_a_chain_at_the_depth_bound_is_checked_without_recursion_error(form):
    model = loads_sdc(_deepest_accepted(form))
    outcome = _isolated.run_isolated(
        model, CheckRequest(time_limit=15, samples=3, max_boxes=200, workers=1))
    assert outcome.internal_error is None and outcome.bad_input is None
    for result in outcome.report.properties:
        assert "Recursion" not in result.detail and not result.detail.startswith("crash"), \
            (result.name, result.detail)


def test_the_api_bounds_an_expression_shared_in_python():
    x, u = sp.symbols("x u", real=True)
    d = x
    for _ in range(20):  # 2**20 nodes as a tree, 41 levels deep
        d = d * d + d
    with pytest.raises(SDCFileError, match="parts as a tree") as err:
        sdc_model("dag", [x], [u], f=[x * d], B=[[1]], A=[[d]], domain={x: (1, 2)})
    assert err.value.field == "model.f[0]"
    deep = x
    for _ in range(MAX_EXPRESSION_DEPTH + 5):
        deep = sp.sin(deep)
    with pytest.raises(SDCFileError, match="levels deep"):
        sdc_model("deep", [x], [u], f=[x], B=[[deep]], A=[[1]], domain={x: (1, 2)})


def _linear() -> SDCModel:
    x, u = sp.symbols("x u", real=True)
    return sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})


@pytest.mark.parametrize(("change", "field"), [
    ({"domain": ((sp.Integer(1), sp.Integer(-1)),)}, "domain.x"),
    ({"R": sp.ImmutableMatrix([[-1]])}, "weights.R"),
    ({"Q": sp.ImmutableMatrix([[-1]])}, "weights.Q"),
    ({"A": sp.ImmutableMatrix([[sp.Max(sp.Symbol("x", real=True), 0)]])}, "model.A[0][0]"),
    ({"B": sp.ImmutableMatrix([[1, 2]])}, "model.B"),
])
def test_a_model_not_built_by_sdc_model_is_validated_before_a_check(change, field):
    model = dataclasses.replace(_linear(), **change)
    with pytest.raises(SDCFileError) as err:
        check_sdc(model, samples=4, max_boxes=50)
    assert err.value.field.startswith(field)


def test_a_model_built_directly_with_valid_content_is_checked_as_the_validated_one():
    good = _linear()
    direct = SDCModel(*(getattr(good, f.name) for f in dataclasses.fields(SDCModel)
                        if f.init))
    assert check_sdc(direct, samples=4, max_boxes=50).verdict == "pass"
