r"""``workbench falsify``: run a campaign from a requirements file, or replay a scenario.

::

    workbench falsify REQUIREMENTS [--budget N] [--seed S] [--search both|cma-es|random]
                      [--workers N | --scheduler ADDRESS] [--out DIR] [--no-figures]
    workbench falsify --replay SCENARIO

Exit codes: 0 the campaign ran and found no counterexample (or the replayed scenario
satisfies its requirement), 1 a counterexample holds (the requirement is falsified),
2 bad input (a file that cannot be used, an unknown option, an unreachable scheduler),
3 rtamt's monitor and the workbench's evaluator disagree on a run (a defect, reported,
never a verdict), 130 interrupted.  Outputs (:mod:`analysis.falsify.report`) go to
``--out`` (default ``out/falsify/<requirement name>``).

The systems a file may name are given to :func:`add_parser` by the ``workbench``
command (``yaw``: the chapter-4 loop), so this module knows no loop itself.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

from vehicle_workbench.proofs.infra.errors import (
    FalsifyInputError,
    InvalidArgument,
    RobustnessMismatch,
)

__all__ = ["add_parser", "run", "EXIT_OK", "EXIT_FALSIFIED", "EXIT_USAGE"]

EXIT_OK, EXIT_FALSIFIED, EXIT_USAGE, EXIT_MISMATCH, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
DEFAULT_BUDGET = 300

EPILOG = """\
exit codes: 0 not falsified (or the replay satisfies the requirement), 1 falsified
(a counterexample holds on replay), 2 bad input, 3 the two STL monitors disagree
(a defect), 130 interrupted.

A found counterexample is written as a scenario file (counterexample.toml) that
--replay re-runs; a search that finds nothing is sampled evidence, reported with the
runs, the lowest robustness and a Clopper-Pearson bound, never a proof."""


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if not 0 <= value < 2**31:
        raise argparse.ArgumentTypeError(f"must be in [0, 2^31), got {value}")
    return value


def add_parser(sub) -> argparse.ArgumentParser:
    """Add ``falsify`` to the subparsers of the ``workbench`` parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        What ``parser.add_subparsers()`` returned.

    Returns
    -------
    argparse.ArgumentParser
        The ``falsify`` parser.
    """
    parser = sub.add_parser(
        "falsify",
        help="search a scenario space for a run that breaks an STL requirement",
        description="Falsify an STL requirement on a closed loop: CMA-ES and uniform random "
        "search over the scenario space of a requirements file; a counterexample "
        "is kept only if it holds on replay with a second integrator.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "file", type=Path, nargs="?", metavar="REQUIREMENTS", help="the requirements file (TOML)"
    )
    parser.add_argument(
        "--replay",
        type=Path,
        metavar="SCENARIO",
        help="re-run a scenario file (a counterexample) instead of a campaign",
    )
    parser.add_argument(
        "--budget",
        type=_positive_int,
        metavar="N",
        help=f"most runs of each search (default: the file's, else {DEFAULT_BUDGET})",
    )
    parser.add_argument("--seed", type=_seed, metavar="S", help="the campaign's seed")
    parser.add_argument("--search", choices=("both", "cma-es", "random"), default="both")
    parser.add_argument(
        "--workers",
        type=_positive_int,
        metavar="N",
        help="local worker processes (default: every core)",
    )
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786"
    )
    parser.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="output folder (default out/falsify/<requirement name>)",
    )
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument(
        "--all-budget",
        action="store_true",
        help="run each search's whole budget (do not stop at the first counterexample)",
    )
    return parser


def _system(doc, systems: Mapping[str, Callable]):
    if doc.system not in systems:
        raise FalsifyInputError(
            f"{doc.path}: unknown system {doc.system!r} (known: {', '.join(sorted(systems))})"
        )
    return systems[doc.system](doc)


def _load(path: Path, systems: Mapping[str, Callable], scenario: bool = False):
    """The file, its system and its requirement parsed over the system's signals."""
    from vehicle_workbench.analysis.falsify.requirements import load_document
    from vehicle_workbench.analysis.falsify.stl import parse_requirement

    doc = load_document(path, scenario=scenario)
    system = _system(doc, systems)
    req = parse_requirement(
        doc.requirement_name,
        doc.formula,
        signals=system.signals,
        period=system.period,
        horizon=system.horizon,
    )
    return doc, system, req


def _replay(args, systems) -> int:
    from vehicle_workbench.analysis.falsify.report import fmt

    doc, system, req = _load(args.replay, systems, scenario=True)
    point = system.point(doc.scenario)
    rep = system.replay(point)
    rho = req.cross_check(rep.signals)
    verdict = "VIOLATED" if rho < 0 else "satisfied"
    print(
        f"{req.name}: {verdict}, robustness {fmt(rho)} (rtamt and the workbench agree) "
        f"on replay: {rep.integrator}; run ended: {rep.stop}"
    )
    return EXIT_FALSIFIED if rho < 0 else EXIT_OK


def _campaign(args, systems) -> int:
    from vehicle_workbench.analysis.falsify.campaign import run_campaign
    from vehicle_workbench.analysis.falsify.report import fmt, write_outputs
    from vehicle_workbench.proofs.infra.parallel import address_problem
    from vehicle_workbench.proofs.infra.safe_io import output_problem, shown

    doc, system, req = _load(args.file, systems)
    space = system.space(doc.space)
    out = args.out or Path("out") / "falsify" / req.name
    problem = output_problem(out, True)
    if problem:
        raise FalsifyInputError(f"--out {shown(out)}: {shown(problem)}")
    if args.scheduler is not None:
        problem = address_problem(args.scheduler)
        if problem:
            raise FalsifyInputError(f"--scheduler: {problem}")
    budget = args.budget or doc.search.get("budget", DEFAULT_BUDGET)
    seed = args.seed if args.seed is not None else doc.search.get("seed", 0)
    searches = ("cma-es", "random") if args.search == "both" else (args.search,)
    progress = (lambda line: print(line, file=sys.stderr)) if sys.stderr.isatty() else None
    result = run_campaign(
        system,
        req,
        space,
        budget=budget,
        seed=seed,
        searches=searches,
        workers=args.workers,
        scheduler=args.scheduler,
        random_batch=doc.search.get("batch", 100),
        stop_at_first=not args.all_budget,
        progress=progress,
    )
    written = write_outputs(
        result, req, system, out, figures=not args.no_figures, scheme=doc.scheme
    )
    d = result.as_dict()
    for s in d["searches"].values():
        print(
            f"{s['search']}: {s['runs']} runs, lowest robustness {fmt(s['lowest_robustness'])}"
            + (f", falsified after {s['runs_to_falsify']} runs" if s["counterexample"] else "")
        )
    if result.counterexample is not None:
        ce = result.counterexample
        print(
            f"{req.name}: FALSIFIED, replayed robustness {fmt(ce['replayed_robustness'])}; "
            f"scenario written to {written['scenario']}"
        )
    else:
        bound = d["violation_probability_bound"]
        print(
            f"{req.name}: not falsified in {d['runs']} runs (lowest robustness "
            f"{fmt(d['lowest_robustness'])})"
            + (
                f"; P(violation) <= {fmt(bound)} at 95 % (Clopper-Pearson, "
                f"{d['random_runs']} uniform runs)"
                if bound is not None
                else ""
            )
        )
    print(f"report written to {written['report']}")
    return EXIT_FALSIFIED if result.counterexample is not None else EXIT_OK


def run(args, systems: Mapping[str, Callable]) -> int:
    """Run the ``falsify`` command for parsed ``args``; its exit code.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_parser`.
    systems : mapping
        System name -> factory of the loop from the parsed file.

    Returns
    -------
    int
        The exit code (see the module docstring).
    """
    if (args.file is None) == (args.replay is None):
        print(
            "workbench falsify: error: give a requirements file or --replay SCENARIO (one of them)",
            file=sys.stderr,
        )
        return EXIT_USAGE
    if args.workers is not None and args.scheduler is not None:
        print(
            "workbench falsify: error: --workers and --scheduler exclude each other",
            file=sys.stderr,
        )
        return EXIT_USAGE
    try:
        return _replay(args, systems) if args.replay is not None else _campaign(args, systems)
    except (FalsifyInputError, InvalidArgument) as exc:
        print(f"workbench falsify: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except RobustnessMismatch as exc:
        print(f"workbench falsify: internal error: {exc}", file=sys.stderr)
        return EXIT_MISMATCH
