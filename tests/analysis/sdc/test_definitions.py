"""The file format's ``[definitions]``, exact constants and the Unicode-key hint."""
from __future__ import annotations

import pytest
import sympy as sp

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc._loader import loads_sdc
from vehicle_workbench.analysis.sdc._model import float_box
from vehicle_workbench.proofs.infra.errors import SDCFileError

GOOD = """
name = "defs"
states = ["x1", "x2"]
inputs = ["u"]
[parameters]
g = "981/100"
k = "5/7"
h = "pi/2"
[definitions]
s = "sinc(x1)"
gs = "g*s"
[model]
f = ["x2", "-g*sin(x1)"]
B = [["0"], ["1"]]
A = [["0", "1"], ["-gs", "0"]]
[domain]
x1 = ["-pi", "pi"]
x2 = [-5.0, "h"]
"""


def test_definitions_and_exact_constants():
    model = loads_sdc(GOOD)
    x1 = model.states[0]
    assert model.A[1, 0] == -sp.Rational(981, 100) * sp.sinc(x1)
    assert model.parameters == {"g": sp.Rational(981, 100), "k": sp.Rational(5, 7),
                                "h": sp.pi / 2}
    assert model.domain == ((-sp.pi, sp.pi), (-5, sp.pi / 2))
    (lo, hi), (_, top) = float_box(model.domain)
    assert sp.Rational(lo) < -sp.pi and sp.Rational(hi) > sp.pi and sp.Rational(top) > sp.pi / 2


@pytest.mark.parametrize("change, field, words", [
    (('s = "sinc(x1)"', 's = "s*x1"'), "definitions.s", "refers to itself"),
    (('s = "sinc(x1)"', 's = "gs + 1"'), "definitions.s", "cycle: s -> gs -> s"),
    (('s = "sinc(x1)"', 's = "sinc(x1)*u"'), "definitions.s", "input"),
    (('s = "sinc(x1)"', 's = "y"'), "definitions.s", "undeclared"),
    (('s = "sinc(x1)"', 'x1 = "1"'), "definitions.x1", "state"),
    (('k = "5/7"', 'k = "sqrt(-1)"'), "parameters.k", "not real"),
    (('k = "5/7"', 'k = "1/0"'), "parameters.k", "division by zero"),
    (('k = "5/7"', 'k = "log(0)"'), "parameters.k", "not finite"),
    (('x1 = ["-pi", "pi"]', 'x1 = ["-pi", "x2"]'), "domain.x1", "uses the state 'x2'"),
])
def test_bad_definitions_and_constants_exit_2(tmp_path, capsys, change, field, words):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(*change))
    with pytest.raises(SDCFileError) as info:
        loads_sdc(path.read_text())
    assert info.value.field == field and words in str(info.value)
    assert main(["check-sdc", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err


def test_a_bare_unicode_key_gets_a_hint():
    with pytest.raises(SDCFileError) as info:
        loads_sdc('states = ["θ"]\ninputs = ["u"]\n[domain]\nθ = [0, 1]\n')
    assert 'quote non-ASCII keys: "θ" = ...' in str(info.value)
