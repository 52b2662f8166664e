"""Plants from the control literature, each with an answer worked by hand (in the file's
top comment): the checker's answer must never contradict it, and it must decide every
one it is known to decide.

A wrong answer (``proved`` where the hand answer fails, ``refuted`` where it holds) is
a soundness bug; an ``unknown`` where the hand answer is a page of algebra is a gap,
listed in :data:`GAPS` with the reason, so that a change that closes it shows here.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from vehicle_workbench.analysis.sdc import check_sdc, load_sdc

HERE = Path(__file__).resolve().parent / "literature"

#: name -> (controllable on the box, stabilizable on the box), by hand (file comments)
ANSWERS = {
    "acrobot": (True, True),
    "cartpole_coulomb": (True, True),
    "cstr": (True, True),
    "flexjoint": (True, True),
    "furuta": (True, True),
    "lorenz": (False, True),
    "lotka_volterra": (True, True),
    "maglev": (True, True),
    "mass_chain16": (False, False),
    "missile": (True, True),
    "pendubot": (False, False),
    "pvtol": (True, True),
    "tora": (False, False),
    "unicycle": (False, False),
}
#: name -> why the checker leaves it unknown (a known gap, not a wrong answer)
GAPS: dict[str, str] = {}


def test_every_file_has_an_answer():
    assert sorted(p.name.removesuffix(".sdc.toml") for p in HERE.glob("*.sdc.toml")) == sorted(
        ANSWERS)


@pytest.mark.parametrize("name", sorted(ANSWERS))
def test_the_answer_is_never_wrong_and_decided_where_known(name):
    report = check_sdc(load_sdc(HERE / f"{name}.sdc.toml"), time_limit=60, samples=16,
                       workers=1)
    for prop, holds in zip(("controllability", "stabilizability"), ANSWERS[name]):
        status = report[prop].status
        assert status != ("refuted" if holds else "proved"), (name, prop, report[prop].detail)
        if name not in GAPS:
            assert status == ("proved" if holds else "refuted"), (name, prop, status)
    assert report["identity"].status == "proved"
