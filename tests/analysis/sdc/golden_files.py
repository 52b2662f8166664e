"""Golden check-sdc reports of the example files: what every machine must write.

``workbench check-sdc FILE --json OUT`` on each example file of
``analysis/sdc/examples`` gives a JSON document that is the same on every machine but
for its timings (``seconds``) and the ``version`` line: the counterexamples are
canonical (:func:`~vehicle_workbench.proofs.controllability._mode_search.canonical_mode`,
then the exact states of the recheck), the printed margins carry only the digits the
other CARE algorithm and single-threaded BLAS agree on, and no rate or timing enters
a detail.  The committed files in ``golden/`` are those documents, without the
timings.

Run as a script to rewrite them after a change that is meant to change a report::

    .venv/bin/python tests/analysis/sdc/golden_files.py            # all examples
    .venv/bin/python tests/analysis/sdc/golden_files.py pendulum   # one

and say in the commit why the report changed.
"""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parents[2] / "analysis" / "sdc" / "examples"
GOLDEN = HERE / "golden"


def examples() -> list[str]:
    """The example files' stems, sorted."""
    return sorted(p.name.removesuffix(".toml") for p in EXAMPLES.glob("*.toml"))


def without_timings(doc: dict) -> dict:
    """The document without ``seconds`` (top level and per property) and ``version``."""
    doc = {k: v for k, v in doc.items() if k not in ("seconds", "version")}
    doc["properties"] = [{k: v for k, v in p.items() if k != "seconds"}
                         for p in doc["properties"]]
    return doc


def run_cli(stem: str) -> dict:
    """``workbench check-sdc`` on the example, as a user runs it (default options)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "report.json"
        done = subprocess.run([sys.executable, "-m", "vehicle_workbench.analysis.cli",
                               "check-sdc", str(EXAMPLES / f"{stem}.toml"), "--json",
                               str(out)], capture_output=True, text=True, timeout=900)
        if not out.exists():
            raise RuntimeError(f"check-sdc {stem} wrote no JSON (exit {done.returncode}): "
                               f"{done.stderr.strip()[-2000:]}")
        return without_timings(json.loads(out.read_text()))


def differences(golden: dict, got: dict, path: str = "") -> list[str]:
    """Every field where ``got`` differs from ``golden``, as ``path: golden != got``."""
    if isinstance(golden, dict) and isinstance(got, dict):
        out = []
        for key in sorted(set(golden) | set(got)):
            if key not in got:
                out.append(f"{path}.{key}: missing")
            elif key not in golden:
                out.append(f"{path}.{key}: not in the golden file")
            else:
                out += differences(golden[key], got[key], f"{path}.{key}")
        return out
    if isinstance(golden, list) and isinstance(got, list) and len(golden) == len(got):
        out = []
        for i, (a, b) in enumerate(zip(golden, got)):
            name = a.get("name", i) if isinstance(a, dict) else i
            out += differences(a, b, f"{path}[{name}]")
        return out
    return [] if golden == got else [f"{path}: {golden!r} != {got!r}"]


def main(argv: list[str]) -> int:
    """Rewrite the golden files of the named examples (all when none is named)."""
    GOLDEN.mkdir(exist_ok=True)
    for stem in argv or examples():
        doc = run_cli(stem)
        (GOLDEN / f"{stem}.json").write_text(json.dumps(doc, indent=1, ensure_ascii=False)
                                            + "\n")
        print(f"written {GOLDEN / (stem + '.json')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
