"""``workbench check-sdc FILE``: the subcommand's arguments, help text and handler.

:mod:`analysis.cli` adds the subparser with :func:`add_parser` and dispatches to
:func:`run`.  Exit codes: 0 pass, 1 fail (something refuted), 2 bad input (file or
usage), 3 unknown (nothing refuted, something unproved).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_parser", "run", "EPILOG"]

EPILOG = """\
file format (TOML):
  name = "pendulum"
  states = ["x1", "x2"]
  inputs = ["u"]
  [parameters]                 # numbers only
  g = 9.81
  [model]
  f = ["x2", "-g*sin(x1)"]     # drift, one expression per state
  B = [["0"], ["1"]]           # input matrix, n x m
  A = [["0", "1"], ["-g*sinc(x1)", "0"]]   # the SDC matrix, n x n
  b = ["0", "0"]               # optional bias (default zeros)
  [domain]                     # every state: [low, high]
  x1 = [-3.0, 3.0]
  x2 = [-5.0, 5.0]
  [weights]                    # optional, default identity
  Q = [[1, 0], [0, 1]]
  R = [[1]]

expressions: numbers, declared names, pi, + - * / **, and the functions
  sin cos tan exp log sqrt atan sinc abs sign tanh (sinc(x) = sin(x)/x).
  They are parsed by walking Python's ast over this whitelist and building sympy
  objects; nothing is ever evaluated.  Anything else is rejected (exit code 2).
  Removable quotients such as sin(x)/x are fine; a true pole of A or B inside the
  domain (or sqrt/log of an argument not proved positive) leaves the pair unknown.

properties: identity, equilibrium (information), controllability, stabilizability,
  detectability, riccati; statuses proved / refuted (with a state) / unknown (why) /
  sampled.  verdict: fail if identity, stabilizability, detectability or riccati is
  refuted; pass if identity, stabilizability, detectability are proved and riccati is
  sampled; unknown otherwise.

exit codes: 0 pass, 1 fail, 2 bad input (file or usage), 3 unknown.
"""


def _positive(kind):
    def parse(text: str):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
        return value
    parse.__name__ = kind.__name__
    return parse


def add_parser(sub) -> argparse.ArgumentParser:
    """Add ``check-sdc`` to the subparsers of the ``workbench`` parser."""
    parser = sub.add_parser(
        "check-sdc", help="check an SDC factorisation file before it is deployed",
        description="Check a state-dependent-coefficient factorisation f(x) = A(x)x + b(x)\n"
                    "of xdot = f(x) + B(x)u over a box of states: identity, equilibrium,\n"
                    "controllability, stabilizability, detectability and the Riccati\n"
                    "equation, each proved, refuted with a counterexample state, unknown\n"
                    "(with the reason) or sampled.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("file", type=Path, help="the TOML file (format below)")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the JSON report")
    parser.add_argument("--markdown", type=Path, metavar="FILE",
                        help="write a Markdown report")
    parser.add_argument("--time-limit", type=_positive(float), metavar="SECONDS",
                        help="seconds for the whole check (default: no limit; the box "
                             "budget bounds it)")
    parser.add_argument("--samples", type=_positive(int), default=64, metavar="N",
                        help="Sobol states for the Riccati property (default 64)")
    parser.add_argument("--lmi", action="store_true",
                        help="also report LMI evidence at the Riccati sample: the "
                             "stabilizability margin and a common Lyapunov function of the "
                             "sampled closed loops (sampled; not part of the verdict)")
    parser.add_argument("--max-boxes", type=_positive(int), default=20_000, metavar="N",
                        help="box budget of each branch and bound (default 20000)")
    return parser


def run(args) -> int:
    """Load, check, print, write; return the exit code."""
    from vehicle_workbench.analysis.sdc._checker import check_sdc
    from vehicle_workbench.analysis.sdc._loader import load_sdc
    from vehicle_workbench.analysis.sdc._output import text, write_json, write_markdown
    from vehicle_workbench.proofs.errors import SDCFileError

    try:
        model = load_sdc(args.file)
    except SDCFileError as exc:
        print(f"workbench check-sdc: error: {args.file}: {exc}", file=sys.stderr)
        return 2
    bars: dict[str, object] = {}
    on_progress = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        def on_progress(name: str, boxes: int, fraction: float):
            if name not in bars:
                bars[name] = tqdm(total=args.max_boxes, desc=name, unit="box", leave=False)
            bar = bars[name]
            bar.n = min(boxes, args.max_boxes)
            bar.set_postfix_str(f"{100 * fraction:.2f}% certified")
            bar.refresh()
    try:
        report = check_sdc(model, time_limit=args.time_limit, samples=args.samples,
                           max_boxes=args.max_boxes, lmi=args.lmi,
                           on_progress=on_progress)
    finally:
        for bar in bars.values():
            bar.close()
    print(text(report))
    try:
        if args.json is not None:
            print(f"JSON written to {write_json(args.json, report)}")
        if args.markdown is not None:
            print(f"Markdown written to {write_markdown(args.markdown, report)}")
    except OSError as exc:
        print(f"workbench check-sdc: error: cannot write a report: {exc}", file=sys.stderr)
        return 2
    return report.exit_code
