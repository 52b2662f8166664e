"""check-sdc writes the same JSON on every machine: each example against its golden file.

The golden files (``golden/*.json``, written by ``golden_files.py``) hold the report of
each example file as ``workbench check-sdc FILE --json`` writes it, timings and the
version line aside; the test runs the command and compares field by field (statuses,
details, canonical counterexamples, certificates).  A difference on another machine is
a reproducibility bug, not a tolerance to widen.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from golden_files import GOLDEN, differences, examples, run_cli  # noqa: E402


def test_every_example_has_a_golden_file():
    assert examples() and {p.stem for p in GOLDEN.glob("*.json")} == set(examples())


@pytest.mark.slow
@pytest.mark.parametrize("stem", examples())
def test_the_report_is_the_golden_one(stem):
    golden = json.loads((GOLDEN / f"{stem}.json").read_text())
    got = run_cli(stem)
    assert not differences(golden, got), "\n".join(differences(golden, got))
