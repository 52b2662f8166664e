"""Execute the derivation notebooks from their jupytext twins.

``notebooks/NAME.py`` (jupytext percent format) is the reviewed source;
``notebooks/NAME.ipynb`` is generated from it with outputs, for reading.  ``python -m
vehicle_workbench.analysis.notebooks`` regenerates every ``.ipynb``; the tests execute
every twin and check that the pair is in sync.
"""
from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["NOTEBOOK_DIR", "twins", "execute", "in_sync", "main"]

NOTEBOOK_DIR = Path(__file__).resolve().parents[1] / "notebooks"


def twins() -> list[Path]:
    """The jupytext sources, ``notebooks/*.py``."""
    return sorted(NOTEBOOK_DIR.glob("*.py"))


def execute(source: Path, timeout: int = 600):
    """Read a jupytext twin, run it top to bottom in a fresh kernel, return the notebook.

    Raises ``nbclient.exceptions.CellExecutionError`` on the first failing cell.
    """
    import jupytext
    from nbclient import NotebookClient

    nb = jupytext.read(source)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    NotebookClient(nb, timeout=timeout, kernel_name="python3",
                   resources={"metadata": {"path": str(source.parent)}}).execute()
    return nb


def _code(nb) -> list[tuple[str, str]]:
    return [(c.cell_type, c.source.strip()) for c in nb.cells]


def in_sync(source: Path) -> bool:
    """Whether ``NAME.ipynb`` has exactly the cells of its twin ``NAME.py``."""
    import jupytext
    import nbformat

    ipynb = source.with_suffix(".ipynb")
    if not ipynb.exists():
        return False
    return _code(jupytext.read(source)) == _code(nbformat.read(ipynb, as_version=4))


def main(argv: list[str] | None = None) -> int:
    import nbformat

    parser = argparse.ArgumentParser(prog="python -m vehicle_workbench.analysis.notebooks")
    parser.add_argument("names", nargs="*", help="notebook names (default: all)")
    args = parser.parse_args(argv)
    for source in twins():
        if args.names and source.stem not in args.names:
            continue
        nb = execute(source)
        nbformat.write(nb, source.with_suffix(".ipynb"))
        print(f"executed {source.name} -> {source.with_suffix('.ipynb').name}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
