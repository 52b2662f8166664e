"""Hostile and odd inputs of ``check-sdc``: never a crash, never a misleading answer.

One section per class of input, each with the examples that once crashed later with a
traceback (exit 1, which reads as a refutation) or misled:

1. loadable-looking files: constants that are not real or not finite, fractional
   powers of a possibly negative base, names that collide with the expression
   language, Python or the numeric code, names equal under NFKC, control characters
   (output forgery), numbers whose float overflows;
2. special files: devices, FIFOs, folders;
3. unbounded or self-destructive options;
4. the Python API's arguments;
5. unexpected exceptions: exit 4 in one line, Ctrl-C 130.
"""
from __future__ import annotations

import dataclasses
import json
import os
import signal
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc import (
    InvalidArgument,
    InvalidArgumentType,
    SDCFileError,
    check_sdc,
    load_sdc,
    loads_sdc,
    sdc_model,
)
from vehicle_workbench.analysis.sdc._model import RESERVED
from vehicle_workbench.analysis.sdc._output import markdown, printable, text
from vehicle_workbench.proofs.infra.errors import WorkbenchError

EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"
X, U = sp.symbols("x u", real=True)

FILE = """
name = {name}
states = {states}
inputs = ["u"]
[parameters]
k = {k}
[model]
f = [{f}]
A = [[{A}]]
B = [["1"]]
[domain]
{state} = [{low}, {high}]
"""


def _file(*, name='"m"', states='["x"]', k="2", f='"-k*x"', A='"-k"', state="x", low="-1",
          high="1") -> str:
    return FILE.format(name=name, states=states, k=k, f=f, A=A, state=state, low=low,
                       high=high)


def _run(argv, capsys) -> tuple[int, str, str]:
    try:
        code = main(["check-sdc", *map(str, argv)])
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def _bad_input(err: str, *needles: str) -> None:
    """One line on stderr, no traceback, the needles in it."""
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("workbench check-sdc: error: "), err
    for needle in needles:
        assert needle in err, (needle, err)


def _check_file(tmp_path, capsys, doc: str, *extra) -> tuple[int, str, str]:
    path = tmp_path / "model.toml"
    path.write_text(doc, encoding="utf-8")
    return _run([path, "--samples", "4", "--max-boxes", "300", "--time-limit", "60", *extra],
                capsys)


# -- 1. constants that are not real, not finite, or overflow a float ---------------------
@pytest.mark.parametrize("expr, why", [
    ("(-8)**(1/3)", "not real"),
    ("sqrt(-1)", "not real"),
    ("log(-2)", "not real"),
    ("(1 - pi)**(1/3)", "not real"),
    ("log(0)", "not finite"),
    ("1/(2 - 2)", "division by zero"),
    ("0**-1", "not finite"),
    ("1e308*10", "overflows a float"),
    ("1e400", "float"),
    ("exp(1000)", "overflows a float"),
    ("exp(exp(700))", "overflows a float"),
    ("(1 + 1e-300)**64", "too many digits"),
    ("1e300*1e300", "overflows a float"),
])
def test_constants_that_are_not_real_and_finite_floats_are_bad_input(expr, why, tmp_path,
                                                                     capsys):
    for doc, field in ((_file(A=json.dumps(f"-k + 0*x + {expr}")), "model.A[0][0]"),
                       (_file(f=json.dumps(f"-k*x + ({expr})*x")), "model.f[0]")):
        with pytest.raises(SDCFileError) as info:
            loads_sdc(doc)
        assert info.value.field == field and why in info.value.message, str(info.value)
    code, out, err = _check_file(tmp_path, capsys, _file(A=json.dumps(f"-k + {expr}")))
    assert code == 2 and not out
    _bad_input(err, "model.A[0][0]", why)


@pytest.mark.parametrize("value", [
    sp.Integer(-8) ** sp.Rational(1, 3), sp.sqrt(-1), sp.log(0), sp.nan, sp.oo,
    sp.Float("1e400"), sp.Integer(10) ** 400, sp.exp(1000), float("inf"), float("nan"),
])
def test_api_constants_and_parameters_that_are_not_real_finite_floats(value):
    with pytest.raises(SDCFileError) as info:
        sdc_model("m", [X], [U], f=[-X], B=[[1]], A=[[-1 + 0 * X + value]],
                  domain={X: (-1, 1)})
    assert info.value.field == "model.A[0][0]"
    k = sp.Symbol("k", real=True)
    with pytest.raises(SDCFileError) as info:
        sdc_model("m", [X], [U], f=[-k * X], B=[[1]], A=[[-k]], domain={X: (-1, 1)},
                  parameters={k: value})
    assert info.value.field == "parameters.k"


def test_a_variable_power_of_a_negative_constant_is_rejected():
    for base in (sp.Integer(-2), sp.pi - 4, sp.Integer(0)):
        with pytest.raises(SDCFileError, match="variable power"):
            sdc_model("m", [X], [U], f=[-X], B=[[1]], A=[[-1 + base ** X]],
                      domain={X: (-1, 1)})
    sdc_model("m", [X], [U], f=[-X], B=[[1]], A=[[-1 + 2 ** X - 2 ** X]],
              domain={X: (-1, 1)})


@pytest.mark.parametrize("low, high, field", [
    ("-1e400", "1", "domain.x"), ("nan", "1", "domain.x"), ("-inf", "1", "domain.x"),
    ('"-1e308*10"', "1", "domain.x"), ("-1", "inf", "domain.x"),
])
def test_bounds_that_overflow_or_are_not_numbers(low, high, field, tmp_path, capsys):
    code, out, err = _check_file(tmp_path, capsys, _file(low=low, high=high))
    assert code == 2 and not out
    _bad_input(err, field)


def test_api_bounds_and_weights_that_overflow():
    for bound in (-(10 ** 400), sp.Float("-1e400"), float("-inf")):
        with pytest.raises(SDCFileError) as info:
            sdc_model("m", [X], [U], f=[-X], B=[[1]], A=[[-1]], domain={X: (bound, 1)})
        assert info.value.field == "domain.x"
    with pytest.raises(SDCFileError) as info:
        sdc_model("m", [X], [U], f=[-X], B=[[1]], A=[[-1]], domain={X: (-1, 1)},
                  R=[[10 ** 400]])
    assert info.value.field == "weights.R[0][0]"


# -- 1. fractional powers: the pair's properties unknown, with the reason -----------------
@pytest.mark.parametrize("A", ['"-1 + x**(1/3)"', '"-1 + (x**2)**(1/3) - x**(2/3)"'])
def test_a_fractional_power_of_a_base_not_proved_positive_is_unknown(A, tmp_path, capsys):
    f = json.dumps(f"({json.loads(A)})*x")  # the identity holds: only definedness is at stake
    code, out, err = _check_file(tmp_path, capsys, _file(f=f, A=A))
    assert "Traceback" not in err and not err, err
    assert code == 3, out
    assert "power" in out and "not real and finite" in out


def test_the_definedness_conditions_flag_fractional_powers_like_sqrt():
    from vehicle_workbench.proofs.intervals._definedness import undefined_conditions

    for expr in (X ** sp.Rational(1, 3), X ** sp.Rational(-2, 3), sp.sqrt(X)):
        (cond,) = undefined_conditions([-1 + expr], (X,), [(-1.0, 1.0)], max_boxes=200)
        assert cond.kind in ("power", "sqrt") and cond.expr == X
    assert undefined_conditions([X ** sp.Rational(1, 3)], (X,), [(1.0, 2.0)]) == ()


def test_a_fractional_power_of_a_positive_base_is_checked(tmp_path, capsys):
    doc = _file(f='"-x - x*x**(1/3)"', A='"-1 - x**(1/3)"', low="1", high="2")
    code, out, err = _check_file(tmp_path, capsys, doc)
    assert code == 0 and not err, out + err


# -- 1. names -------------------------------------------------------------------------
ODD_NAMES = ["copysign", "e", "pi", "E", "I", "lambda", "math", "numpy", "mpmath", "np",
             "sympy", "print", "eval", "abs", "sin", "Abs", "Max", "Piecewise", "match",
             "inf", "nan", "None", "True"]


@pytest.mark.parametrize("name", ODD_NAMES)
def test_reserved_names_are_rejected_everywhere(name, tmp_path, capsys):
    assert name in RESERVED
    for doc, field in ((_file(states=json.dumps([name]), state=name, f=json.dumps(f"-{name}"),
                              A='"-1"'), "states[0]"),
                       (_file(k="1").replace("k = 1", f"{name} = 1"), f"parameters.{name}"),
                       (_file().replace('inputs = ["u"]', json.dumps([name]).join(
                           ["inputs = ", ""])), "inputs[0]")):
        with pytest.raises(SDCFileError) as info:
            loads_sdc(doc)
        assert info.value.field == field and "reserved" in info.value.message
    symbol = sp.Symbol(name, real=True)
    with pytest.raises(SDCFileError, match="reserved"):
        sdc_model("m", [symbol], [U], f=[-symbol], B=[[1]], A=[[-1]],
                  domain={symbol: (-1, 1)})
    code, _, err = _check_file(tmp_path, capsys, _file(states=json.dumps([name]), state=name,
                                                       f='"0"', A='"-1"'))
    assert code == 2
    _bad_input(err, "states[0]", "reserved")


@pytest.mark.parametrize("states, field, why", [
    (["x1", "\uff581"], "states[1]", "NFKC"),        # fullwidth x: Python reads x1
    (["\uff581"], "states[0]", "NFKC"),
    (["x\u00b9"], "states[0]", "NFKC"),               # superscript one
    (["x\n1"], "states[0]", "control"),
    (["x\u202e1"], "states[0]", "control"),           # right-to-left override
    (["x\x1b[2J"], "states[0]", "control"),
    (["x y"], "states[0]", "not a valid name"),
    (["1x"], "states[0]", "not a valid name"),
    (["x-y"], "states[0]", "not a valid name"),
    (["_x"], "states[0]", "not a valid name"),
    ([""], "states[0]", "empty"),
    (["x" * 65], "states[0]", "longer"),
])
def test_names_that_are_not_plain_identifiers(states, field, why, tmp_path, capsys):
    doc = _file(states=json.dumps(states), state="x1", f='"0"', A='"-1"')
    doc = doc.replace('f = ["0"]', "f = [" + ", ".join(['"0"'] * len(states)) + "]")
    with pytest.raises(SDCFileError) as info:
        loads_sdc(doc)
    assert info.value.field == field and why in info.value.message, str(info.value)
    code, out, err = _check_file(tmp_path, capsys, doc)
    assert code == 2 and not out
    _bad_input(err, field)


def test_unicode_letters_in_normal_form_are_names():
    model = loads_sdc(_file(states='["θ"]', state='"θ"', f='"-k*θ"'))
    assert model.names == ("θ",)


@pytest.mark.parametrize("name", ['"p\\nverdict: pass (forged)"', '"p\\u001b[1A"',
                                  '"p\\u202e"', '"p\\r"', json.dumps("x" * 201)])
def test_the_model_name_cannot_forge_output(name, tmp_path, capsys):
    with pytest.raises(SDCFileError) as info:
        loads_sdc(_file(name=name))
    assert info.value.field == "name"
    code, out, err = _check_file(tmp_path, capsys, _file(name=name))
    assert code == 2 and not out
    _bad_input(err, "name")


def test_keys_and_paths_with_control_characters_print_escaped(tmp_path, capsys):
    doc = '"evil\\nverdict: pass" = 1\n' + _file()
    code, out, err = _check_file(tmp_path, capsys, doc)
    assert code == 2 and not out
    _bad_input(err, "evil\\nverdict")
    doc = _file().replace("x = [-1, 1]", 'x = [-1, 1]\n"y\\nverdict: pass" = [0, 1]')
    code, out, err = _check_file(tmp_path, capsys, doc)
    assert code == 2
    _bad_input(err, "domain.")
    odd = tmp_path / "a\nverdict: pass.toml"
    code, out, err = _run([odd], capsys)
    assert code == 2 and not out
    _bad_input(err, "a\\nverdict: pass.toml")


def test_text_and_markdown_print_names_safely():
    model = sdc_model("ok", [X], [U], f=[-X], B=[[1]], A=[[-1]], domain={X: (-1, 1)})
    report = check_sdc(model, samples=4, max_boxes=50)
    forged = dataclasses.replace(report, model=dataclasses.replace(
        model, name="m\nverdict: pass\x1b[2K"))
    lines = text(forged).splitlines()
    assert sum(line.startswith("verdict:") for line in lines) == 1
    assert "\x1b" not in text(forged) and "m\\nverdict: pass\\x1b[2K" in lines[0]
    md = markdown(dataclasses.replace(forged, model=dataclasses.replace(
        model, name="<script>|*x*\n# h")))
    assert md.splitlines()[0] == "# check-sdc: \\<script\\>\\|\\*x\\*\\\\n\\# h"
    assert printable("θ ≻ 0") == "θ ≻ 0"


# -- 2. special files -------------------------------------------------------------------
@pytest.fixture
def alarm():
    """Fail, not hang, if a read blocks (a FIFO opened for reading waits for a writer)."""
    def hang(*_):
        raise AssertionError("the read blocked")
    old = signal.signal(signal.SIGALRM, hang)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def _specials(tmp_path) -> list[Path]:
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    out = [fifo, folder]
    if Path("/dev/zero").exists():
        out.append(Path("/dev/zero"))
    return out


def test_special_files_are_refused_at_once(tmp_path, capsys, alarm):
    for path in _specials(tmp_path):
        with pytest.raises(SDCFileError, match="not a regular file") as info:
            load_sdc(path)
        assert info.value.field == "file"
        code, out, err = _run([path, "--time-limit", "30"], capsys)
        assert code == 2 and not out
        _bad_input(err, "not a regular file")


def test_a_symbolic_link_to_a_file_is_read_and_large_files_are_refused(tmp_path):
    link = tmp_path / "link.toml"
    link.symlink_to(EXAMPLES / "pendulum.sdc.toml")
    assert load_sdc(link).names == ("x1", "x2")
    big = tmp_path / "big.toml"
    big.write_text("#" * 2_000_001)
    with pytest.raises(SDCFileError, match="larger than"):
        load_sdc(big)


# -- 3. options ---------------------------------------------------------------------------
@pytest.mark.parametrize("argv, needle", [
    (["--samples", "100001"], "--samples"),
    (["--samples", "0"], "--samples"),
    (["--samples", "1e3"], "--samples"),
    (["--max-boxes", str(10 ** 7 + 1)], "--max-boxes"),
    (["--max-boxes", "-5"], "--max-boxes"),
    (["--time-limit", "nan"], "--time-limit"),
    (["--time-limit", "inf"], "--time-limit"),
    (["--time-limit", "-10"], "--time-limit"),
])
def test_unbounded_options_are_usage_errors(argv, needle, capsys):
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml", *argv], capsys)
    assert code == 2 and not out and needle in err and err.count("\n") == 1


def test_outputs_never_overwrite_the_input_or_each_other(tmp_path, capsys):
    model = tmp_path / "model.toml"
    model.write_text((EXAMPLES / "pendulum.sdc.toml").read_text())
    before = model.read_bytes()
    link = tmp_path / "link.json"
    link.symlink_to(model)
    for argv, needle in (
            (["--json", model], "is the input file"),
            (["--markdown", link], "is the input file"),
            (["--json", tmp_path / "r", "--markdown", tmp_path / "." / "r"], "same file"),
            (["--json", model / "r.json"], "not a folder"),
            (["--markdown", tmp_path], "not a regular file")):
        code, out, err = _run([model, "--samples", "4", *argv], capsys)
        assert code == 2 and not out, (argv, out, err)
        _bad_input(err, needle)
    assert model.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "model.toml"]


def test_outputs_are_checked_before_the_run(tmp_path, capsys, monkeypatch):
    from vehicle_workbench.analysis.sdc import _command

    def never(_):
        raise AssertionError("ran")
    monkeypatch.setattr(_command, "run", never)
    (tmp_path / "file").write_text("")
    code, _, err = _run([EXAMPLES / "pendulum.sdc.toml", "--json", tmp_path / "file" / "r.json"],
                        capsys)
    assert code == 2 and "--json" in err


# -- 4. the Python API ----------------------------------------------------------------------
def _model(**kw):
    args = dict(f=[-X], B=[[1]], A=[[-1]], domain={X: (-1, 1)})
    args.update(kw)
    return sdc_model("m", [X], [U], **args)


@pytest.mark.parametrize("kw, field, needle", [
    (dict(A="x"), "model.A", "str 'x'"),
    (dict(A=[["-x"]]), "model.A[0][0]", "the string '-x'"),
    (dict(f="x"), "model.f", "str 'x'"),
    (dict(A=[[-1, 0]]), "model.A[0]", "expected 1 entries"),
    (dict(B=[[1], [2]]), "model.B", "expected 1 rows"),
    (dict(A=[[sp.Max(X, -1)]]), "model.A[0][0]", "Max"),
    (dict(A=[[sp.Min(X, -1)]]), "model.A[0][0]", "Min"),
    (dict(A=[[sp.Piecewise((1, X > 0), (-1, True))]]), "model.A[0][0]", "Piecewise"),
    (dict(A=[[sp.floor(X)]]), "model.A[0][0]", "floor"),
    (dict(A=[[sp.Heaviside(X)]]), "model.A[0][0]", "Heaviside"),
    (dict(A=[[sp.Sum(X, (U, 1, 3))]]), "model.A[0][0]", "Sum"),
    (dict(A=[[sp.Derivative(sp.sin(X), X)]]), "model.A[0][0]", "Derivative"),
    (dict(A=[[sp.Catalan]]), "model.A[0][0]", "Catalan"),
    (dict(A=[[sp.Function("g")(X)]]), "model.A[0][0]", "g"),
    (dict(A=[[X > 0]]), "model.A[0][0]", "expression"),
    (dict(A=np.array([[True]])), "model.A", "dtype bool"),
    (dict(A=np.array([[1j]])), "model.A", "dtype complex"),
    (dict(domain="x"), "domain", "str 'x'"),
    (dict(domain={X: "ab"}), "domain.x", "'ab'"),
    (dict(parameters=[1]), "parameters", "list"),
    (dict(Q=[["1"]]), "weights.Q[0][0]", "'1'"),
])
def test_sdc_model_names_the_argument_and_the_value(kw, field, needle):
    with pytest.raises(SDCFileError) as info:
        _model(**kw)
    assert info.value.field == field and needle in info.value.message, str(info.value)


def test_numpy_numeric_arrays_are_converted_exactly():
    model = _model(f=np.array([-X], dtype=object), A=np.array([[-0.1]]), B=np.array([[2]]),
                   domain={X: np.array([-1.5, 1.5])}, R=np.array([[np.float32(0.5)]]))
    assert model.A[0, 0] == sp.Rational(-1, 10) and model.B[0, 0] == 2
    assert model.domain == ((sp.Rational(-3, 2), sp.Rational(3, 2)),)
    assert model.R[0, 0] == sp.Rational(1, 2)
    assert _model(A=[[np.int64(-3)]]).A[0, 0] == -3


@pytest.mark.parametrize("kw, argument, error", [
    (dict(time_limit=-10), "time_limit", InvalidArgument),
    (dict(time_limit=0), "time_limit", InvalidArgument),
    (dict(time_limit=float("nan")), "time_limit", InvalidArgument),
    (dict(time_limit=float("inf")), "time_limit", InvalidArgument),
    (dict(time_limit="5"), "time_limit", InvalidArgumentType),
    (dict(samples=0), "samples", InvalidArgument),
    (dict(samples=10 ** 9), "samples", InvalidArgument),
    (dict(samples=4.0), "samples", InvalidArgumentType),
    (dict(max_boxes=0), "max_boxes", InvalidArgument),
    (dict(max_boxes=2.5), "max_boxes", InvalidArgumentType),
    (dict(max_boxes=True), "max_boxes", InvalidArgumentType),
    (dict(max_boxes=float("nan")), "max_boxes", InvalidArgumentType),
    (dict(lmi="yes"), "lmi", InvalidArgumentType),
    (dict(on_progress=3), "on_progress", InvalidArgumentType),
])
def test_check_sdc_names_the_argument_and_the_value(kw, argument, error):
    with pytest.raises(error) as info:
        check_sdc(_model(), **kw)
    assert info.value.argument == argument and isinstance(info.value, (ValueError,
                                                                        WorkbenchError))
    value = next(iter(kw.values()))
    assert repr(value)[:20] in str(info.value) or str(value) in str(info.value)


def test_check_sdc_wants_a_model():
    for model in ("model.toml", None, 3):
        with pytest.raises(InvalidArgumentType) as info:
            check_sdc(model)
        assert info.value.argument == "model" and isinstance(info.value, TypeError)


def test_load_and_loads_check_their_argument_types():
    with pytest.raises(InvalidArgumentType, match="text: expected the TOML text as a str"):
        loads_sdc(b"states = []")
    with pytest.raises(InvalidArgumentType, match="default_name"):
        loads_sdc("", default_name=3)
    with pytest.raises(InvalidArgumentType, match="path: expected a str or a path, got int"):
        load_sdc(3)


# -- 5. unexpected exceptions -------------------------------------------------------------------
def test_an_unexpected_exception_is_exit_4_in_one_line(capsys, monkeypatch):
    from vehicle_workbench.analysis.sdc import _command

    def broken(_):
        raise RuntimeError("something broke\n  at the second line")
    monkeypatch.setattr(_command, "run", broken)
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml"], capsys)
    assert code == 4 and not out and err.count("\n") == 1
    assert err == ("workbench check-sdc: internal error: RuntimeError: something broke at "
                   "the second line (please report)\n")


def test_an_exception_inside_the_check_is_exit_4_in_one_line(capsys, monkeypatch, forked):
    from vehicle_workbench.analysis.sdc import _pipeline

    def broken(*args, **kwargs):
        raise ZeroDivisionError("inside")
    monkeypatch.setattr(_pipeline, "identity", broken)
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml", "--samples", "4"], capsys)
    assert code == 4, (out, err)
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("workbench check-sdc: internal error: ZeroDivisionError")
    assert err.rstrip().endswith("(please report)")


def test_ctrl_c_is_exit_130_in_one_line(capsys, monkeypatch):
    from vehicle_workbench.analysis.sdc import _command

    def interrupted(_):
        raise KeyboardInterrupt
    monkeypatch.setattr(_command, "run", interrupted)
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml"], capsys)
    assert code == 130 and err == "workbench check-sdc: interrupted\n"


def test_help_lists_exit_codes_0_to_4():
    from vehicle_workbench.analysis.sdc._command import EPILOG

    assert "4 internal error" in EPILOG and "130 interrupted" in EPILOG
    readme = (Path(__file__).resolve().parents[3] / "README.md").read_text()
    assert "**4** internal error" in readme


def test_nothing_is_evaluated_from_a_name(tmp_path, capsys):
    """A state called like a function of the numeric code is refused, not shadowed."""
    doc = _file(states='["x", "copysign"]', f='"-x", "-copysign"', A='"-1"')
    with pytest.raises(SDCFileError, match="'copysign' is reserved"):
        loads_sdc(doc)


# -- round three: links, devices, outputs of verify, argument checks, weights -------------
def test_an_output_through_a_link_writes_its_target_and_keeps_the_link(tmp_path, capsys):
    target = tmp_path / "reports" / "real.json"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    dangling = tmp_path / "new.md"
    dangling.symlink_to(tmp_path / "reports" / "new-target.md")
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml", "--samples", "4", "--json", link,
                           "--markdown", dangling], capsys)
    assert code == 0 and not err
    assert link.is_symlink() and dangling.is_symlink()
    assert json.loads(target.read_text())["verdict"] == "pass"
    assert (tmp_path / "reports" / "new-target.md").read_text().startswith("#")
    assert sorted(p.name for p in tmp_path.rglob("*")) == sorted(
        ["reports", "real.json", "new-target.md", "link.json", "new.md"])


def test_a_written_output_honours_the_umask(tmp_path, capsys):
    old = os.umask(0o022)
    try:
        code, _, _ = _run([EXAMPLES / "pendulum.sdc.toml", "--samples", "4", "--json",
                           tmp_path / "r.json"], capsys)
    finally:
        os.umask(old)
    assert code == 0 and (tmp_path / "r.json").stat().st_mode & 0o777 == 0o644


@pytest.mark.parametrize("device", ["/dev/stdout", "/dev/null", "/dev/stderr", "/proc/self/fd/1",
                                    "link-to-null"])
def test_device_and_system_paths_are_never_outputs(device, tmp_path, capsys):
    if device == "link-to-null":
        device = tmp_path / "out.json"
        device.symlink_to("/dev/null")
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml", "--json", device], capsys)
    assert code == 2 and not out
    _bad_input(err, "device or system path")
    assert Path("/dev/null").exists() and not Path("/dev/null").is_file()


@pytest.mark.parametrize("json_inside", [".", "report.md", "sub/claims.json"])
def test_verify_refuses_a_json_file_in_its_report_folder(json_inside, tmp_path, capsys):
    folder = tmp_path / "out"
    code = main(["verify", "--only", "C3.J", "--report", str(folder),
                 "--json", str(folder / json_inside)])
    out, err = capsys.readouterr()
    assert code == 2 and "Traceback" not in err and err.count("\n") == 1
    assert "report folder" in err and not folder.exists()


@pytest.mark.parametrize(("kwargs", "argument", "error"), [
    ({"model_or_path": 12345}, "model_or_path", TypeError),
    ({"model_or_path": b"model.toml"}, "model_or_path", TypeError),
    ({"properties": ["bogus"]}, "properties", ValueError),
    ({"properties": "identity"}, "properties", TypeError),
    ({"properties": []}, "properties", ValueError),
    ({"time_limit": 0}, "time_limit", ValueError),
    ({"time_limit": float("nan")}, "time_limit", ValueError),
    ({"samples": 0}, "samples", ValueError),
    ({"max_boxes": 2.5}, "max_boxes", TypeError),
])
def test_assert_sdc_names_the_argument(kwargs, argument, error):
    from vehicle_workbench.analysis.sdc import assert_sdc
    from vehicle_workbench.proofs.infra.errors import InvalidArgument

    kwargs = {"model_or_path": EXAMPLES / "pendulum.sdc.toml", **kwargs}
    with pytest.raises(InvalidArgument) as err:
        assert_sdc(**kwargs)
    assert err.value.argument == argument and isinstance(err.value, error)


def test_assert_sdc_raises_the_loaders_error_naming_the_field(tmp_path):
    from vehicle_workbench.analysis.sdc import assert_sdc
    from vehicle_workbench.proofs.infra.errors import SDCFileError

    path = tmp_path / "bad.sdc.toml"
    path.write_text((EXAMPLES / "pendulum.sdc.toml").read_text().replace('"-g/l*sin(x1)"',
                                                                     '"-g/l*sin(x1"'))
    with pytest.raises(SDCFileError) as err:
        assert_sdc(path, time_limit=60)
    assert err.value.field == "model.f[1]"


@pytest.mark.parametrize("option", [["--sdc-time-limit", "0"], ["--sdc-time-limit", "-1"],
                                    ["--sdc-time-limit", "nan"], ["--sdc-time-limit", "inf"],
                                    ["--sdc-samples", "0"], ["--sdc-max-boxes", "-5"],
                                    ["--sdc-samples", "many"]])
def test_plugin_options_out_of_range_are_usage_errors(option, tmp_path):
    import subprocess
    import sys

    (tmp_path / "m.sdc.toml").write_text((EXAMPLES / "pendulum.sdc.toml").read_text())
    done = subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *option],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == pytest.ExitCode.USAGE_ERROR
    assert option[0] in done.stderr and "Traceback" not in done.stderr + done.stdout


@pytest.mark.parametrize("weights", [
    "Q = [[0, 0], [0, 0]]", "Q = [[1e-300, 0], [0, 1e-300]]", "Q = [[1e300, 0], [0, 1e300]]",
    "R = [[1e-300]]", "R = [[1e300]]", "Q = [[0, 0], [0, 0]]\nR = [[1e300]]"])
def test_extreme_weights_are_never_an_internal_error(weights, tmp_path, capsys):
    doc = (EXAMPLES / "pendulum.sdc.toml").read_text()
    doc = doc.split("[weights]")[0] + "[weights]\n" + weights + "\n"
    code, out, err = _check_file(tmp_path, capsys, doc)
    assert code in (0, 1, 3) and not err, (code, err)
    assert "\\n" not in out  # solver messages are one line in the report


def test_a_loop_of_links_is_refused_and_left_alone(tmp_path, capsys):
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    one.symlink_to(two)
    two.symlink_to(one)
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml", "--json", one], capsys)
    assert code == 2 and not out
    _bad_input(err, "loop of links")
    assert one.is_symlink() and two.is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.json", "two.json"]
