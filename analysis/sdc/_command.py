"""``workbench check-sdc FILE``: the subcommand's arguments, help text and handler.

:mod:`analysis.cli` adds the subparser with :func:`add_parser` and dispatches to
:func:`run_command`: the usage checks the parser cannot make (outputs that would
overwrite the input or each other, or cannot be written), then :func:`run`, with every
exception mapped to an exit code.  Exit codes: 0 pass, 1 fail (something refuted), 2
bad input (file or usage), 3 unknown (nothing refuted, something unproved), 4 internal
error (one line; never 1, which is a refutation), 130 interrupted (Ctrl-C), 143 and 129
terminated (SIGTERM, SIGHUP).  However the run is stopped (those signals, the time
limit, an exception, or SIGKILL of this process), no process it started is left behind
(:func:`~vehicle_workbench.proofs.infra.parallel.die_with_parent`).  Every message is
one line, and what comes from the user (a path) is printed escaped.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import signal
import sys
import threading
import time
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

from vehicle_workbench.analysis.sdc._request import MAX_BOXES, MAX_SAMPLES, MAX_WORKERS
from vehicle_workbench.proofs.infra.safe_io import shown

if TYPE_CHECKING:
    from tqdm import tqdm

__all__ = [
    "add_parser",
    "run",
    "run_command",
    "EPILOG",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "DEFAULT_TIME_LIMIT",
]

#: Exit code of an unexpected exception (a bug: one line on stderr, never a traceback).
EXIT_INTERNAL = 4
#: Exit code of Ctrl-C.
EXIT_INTERRUPTED = 130
#: ``--time-limit`` when none is given: no file loads or checks for ever.
DEFAULT_TIME_LIMIT = 600.0

EPILOG = """\
file format (TOML):
  name = "pendulum"
  states = ["x1", "x2"]
  inputs = ["u"]
  [parameters]                 # numbers, or exact constants of numbers, pi, e
  g = 9.81
  k = "5/7"
  [definitions]                # optional: named sub-expressions, earlier ones usable
  s = "sinc(x1)"               #   later; states and parameters only, no inputs
  [model]
  f = ["x2", "-g*sin(x1)"]     # drift, one expression per state
  B = [["0"], ["1"]]           # input matrix, n x m
  A = [["0", "1"], ["-g*s", "0"]]   # the SDC matrix, n x n
  b = ["0", "0"]               # optional bias (default zeros)
  [domain]                     # every state: [low, high], numbers or exact constants
  x1 = ["-pi", "pi"]           #   exactly [-pi, pi]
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

limits: the file is loaded and checked in a child process.  --time-limit SECONDS
  (default 600) bounds the whole run, loading included (the process is stopped 2 s
  after it); what did not finish is unknown (time limit).  --memory-limit MB caps its address space
  (default: the smaller of 8192 MB and 3/4 of the RAM); what it stopped is unknown
  (memory limit).  Unfinished properties never let the verdict pass.

names (states, inputs, parameters): plain identifiers in Unicode normal form (NFKC:
  no fullwidth or superscript look-alikes), no control characters, not reserved: the
  functions above, pi e E I inf nan, math numpy mpmath sympy, Python's keywords and
  builtins.  The name field has no control characters either.

options: --samples is at most 100000 and --max-boxes at most 10000000; --json and
  --markdown must be different files, neither the input, and writable (checked before
  the run).  The input must be a regular file of at most 2000000 bytes.

exit codes: 0 pass, 1 fail, 2 bad input (file or usage), 3 unknown, 4 internal error
  (fail: something refuted; unknown: nothing refuted, something not proved; internal
  error: a bug, reported in one line -- please report it); 130 interrupted; 143 terminated
  (SIGTERM; 129 SIGHUP).
"""


def _positive(kind, high=None):
    """An argparse type: a positive (finite) ``kind``, at most ``high`` if given."""

    def parse(text: str):
        try:
            value = kind(text)
        except (ValueError, OverflowError):
            what = "an integer" if kind is int else "a number"
            raise argparse.ArgumentTypeError(f"expected {what}, got {shown(text)}") from None
        if not (value > 0 and math.isfinite(value)):
            raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {shown(text)}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"must be at most {high}, got {shown(text)}")
        return value

    parse.__name__ = kind.__name__
    return parse


def _one_line(text: str, limit: int = 500) -> str:
    text = shown(" ".join(str(text).split()))
    return text if len(text) <= limit else text[: limit - 3] + "..."


def add_parser(sub) -> argparse.ArgumentParser:
    """Add ``check-sdc`` to the subparsers of the ``workbench`` parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        What ``parser.add_subparsers()`` returned for the ``workbench`` parser.

    Returns
    -------
    argparse.ArgumentParser
        The ``check-sdc`` parser (its arguments, help and epilog of exit codes).

    Examples
    --------
    >>> import argparse
    >>> top = argparse.ArgumentParser(prog="workbench")
    >>> parser = add_parser(top.add_subparsers(dest="command"))
    >>> args = top.parse_args(["check-sdc", "model.toml", "--samples", "8"])
    >>> args.command, str(args.file), args.samples, args.time_limit
    ('check-sdc', 'model.toml', 8, 600.0)
    """
    parser = sub.add_parser(
        "check-sdc",
        help="check an SDC factorisation file before it is deployed",
        description="Check a state-dependent-coefficient factorisation f(x) = A(x)x + b(x)\n"
        "of xdot = f(x) + B(x)u over a box of states: identity, equilibrium,\n"
        "controllability, stabilizability, detectability and the Riccati\n"
        "equation, each proved, refuted with a counterexample state, unknown\n"
        "(with the reason) or sampled.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("file", type=Path, help="the TOML file (format below)")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the JSON report")
    parser.add_argument("--markdown", type=Path, metavar="FILE", help="write a Markdown report")
    parser.add_argument(
        "--time-limit",
        type=_positive(float),
        metavar="SECONDS",
        default=DEFAULT_TIME_LIMIT,
        help=f"seconds for the whole check, loading included (default {DEFAULT_TIME_LIMIT:g})",
    )
    parser.add_argument(
        "--memory-limit",
        type=_positive(float),
        metavar="MB",
        help="megabytes of address space for the check process (default: "
        "the smaller of 8192 and 3/4 of the RAM)",
    )
    parser.add_argument(
        "--samples",
        type=_positive(int, MAX_SAMPLES),
        default=64,
        metavar="N",
        help=f"deterministic sample size, plus the box centre (default 64, "
        f"at most {MAX_SAMPLES}): the scrambled-Sobol states of the "
        "riccati property, of the identity's 50-digit test where the "
        "symbolic zero test is inconclusive, and of the --lmi evidence",
    )
    parser.add_argument(
        "--lmi",
        action="store_true",
        help="also report LMI evidence at the Riccati sample: the "
        "stabilizability margin and a common Lyapunov function of the "
        "sampled closed loops (sampled; not part of the verdict)",
    )
    parser.add_argument(
        "--max-boxes",
        type=_positive(int, MAX_BOXES),
        default=20_000,
        metavar="N",
        help=f"box budget of each branch and bound (default 20000, at most {MAX_BOXES})",
    )
    parser.add_argument(
        "--workers",
        type=_positive(int, MAX_WORKERS),
        default=None,
        metavar="N",
        help="local worker processes for the branch and bound "
        f"(default: one per core, at most {MAX_WORKERS}; "
        "1: none); the report does not depend on it",
    )
    parser.add_argument(
        "--scheduler",
        type=_address,
        default=None,
        metavar="ADDRESS",
        help="run the branch and bound on the Dask cluster whose scheduler "
        "is at ADDRESS, scheme://host:port (e.g. tcp://127.0.0.1:8786); "
        "exit 2 if none with workers answers within 5 s",
    )
    return parser


def _address(text: str) -> str:
    """An argparse type: a scheduler address ``scheme://host:port``
    (:func:`~vehicle_workbench.proofs.infra.parallel.address_problem`); whether a scheduler
    answers there is checked by the check process, within a few seconds."""
    from vehicle_workbench.proofs.infra.parallel import address_problem

    problem = address_problem(text)
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return text


def run(args) -> int:
    """Load, check, print, write; return the exit code.

    Loading and checking run in a child process under ``--time-limit`` (counted from
    here) and ``--memory-limit`` (:func:`~analysis.sdc._runner.run_check`, isolated); this
    process only waits, shows the progress the child sends and writes the report, so it
    imports the checker only once the child has started.
    """
    start = time.monotonic()
    from vehicle_workbench.analysis.sdc._request import CheckRequest
    from vehicle_workbench.analysis.sdc._runner import run_check

    bars: dict[str, tqdm] = {}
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
        request = CheckRequest(
            time_limit=args.time_limit,
            samples=args.samples,
            max_boxes=args.max_boxes,
            lmi=args.lmi,
            isolate=True,
            memory_limit=getattr(args, "memory_limit", None),
            workers=getattr(args, "workers", None),
            scheduler=getattr(args, "scheduler", None),
        )
        outcome = run_check(args.file, request, on_progress=on_progress, start=start)
    finally:
        for bar in bars.values():
            bar.close()
    if outcome.bad_input is not None:
        print(
            f"workbench check-sdc: error: {shown(args.file)}: {_one_line(outcome.bad_input)}",
            file=sys.stderr,
        )
        return 2
    if outcome.internal_error is not None:  # one line, no report that reads "exit code 3"
        print(_internal_error_line(outcome.internal_error), file=sys.stderr)
        return EXIT_INTERNAL
    from vehicle_workbench.analysis.sdc._output import text, write_json, write_markdown

    report = outcome.report
    print(text(report))
    try:
        if args.json is not None:
            print(f"JSON written to {write_json(args.json, report)}")
        if args.markdown is not None:
            print(f"Markdown written to {write_markdown(args.markdown, report)}")
    except OSError as exc:
        print(
            f"workbench check-sdc: error: cannot write a report: {_one_line(str(exc))}",
            file=sys.stderr,
        )
        return 2
    return outcome.exit_code


def _internal_error_line(what: str) -> str:
    return f"workbench check-sdc: internal error: {_one_line(what)} (please report)"


def _output_problems(args) -> str | None:
    """Why ``--json`` / ``--markdown`` cannot be written as asked, or None (before the run)."""
    from vehicle_workbench.proofs.infra.safe_io import output_problem

    def real(path: Path) -> Path:
        try:
            return Path(path).resolve()
        except (OSError, RuntimeError, ValueError):
            return Path(path).absolute()

    source = real(args.file)
    outputs = [
        (flag, path)
        for flag, path in (("--json", args.json), ("--markdown", args.markdown))
        if path is not None
    ]
    for flag, path in outputs:
        if real(path) == source:
            return f"{flag} {shown(path)}: is the input file; it would be overwritten"
    if len(outputs) == 2 and real(outputs[0][1]) == real(outputs[1][1]):
        return (
            f"--json {shown(outputs[0][1])} and --markdown {shown(outputs[1][1])} are "
            "the same file; give two"
        )
    for flag, path in outputs:
        problem = output_problem(path)
        if problem:
            return f"{flag} {shown(path)}: {_one_line(problem)}"
    return None


#: The signal that ended the run, when it was SIGTERM or SIGHUP (set by the handler).
_TERMINATED_BY: list[int] = []


@contextlib.contextmanager
def _termination_as_interrupt():
    """SIGTERM and SIGHUP unwind the block as Ctrl-C does, so that its ``finally`` blocks
    stop the check process before this one exits (exit code 128 + signal); main thread
    only, the handlers before are put back after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        _TERMINATED_BY[:] = [signum]
        raise KeyboardInterrupt  # unwinds like Ctrl-C: the finally blocks stop the child

    saved = {}
    _TERMINATED_BY.clear()
    for name in ("SIGTERM", "SIGHUP"):
        number = getattr(signal, name, None)
        if number is not None:
            saved[number] = signal.signal(number, handler)
    try:
        yield
    finally:
        for number, previous in saved.items():
            signal.signal(number, previous)


def run_command(args) -> int:
    """``check-sdc``: the usage checks, :func:`run`, and every exception as an exit code.

    Parameters
    ----------
    args : argparse.Namespace
        As parsed by the parser of :func:`add_parser`.

    Returns
    -------
    int
        0 pass, 1 fail, 2 bad input or usage (one line on stderr), 3 unknown, 4 an
        unexpected exception (one line on stderr: ``workbench check-sdc: internal
        error: <type>: <message> (please report)``; never a traceback, never 1), 130
        interrupted.

    Examples
    --------
    >>> import argparse, contextlib, io
    >>> top = argparse.ArgumentParser(prog="workbench")
    >>> _ = add_parser(top.add_subparsers(dest="command"))
    >>> args = top.parse_args(["check-sdc", "no-such-file.toml"])
    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     code = run_command(args)
    >>> code, err.getvalue().startswith("workbench check-sdc: error: ")
    (2, True)
    """
    from vehicle_workbench.proofs.infra.errors import InvalidArgument, SDCFileError

    try:
        problem = _output_problems(args)
        if problem:
            print(f"workbench check-sdc: error: {problem}", file=sys.stderr)
            return 2
        # numerical warnings (overflow in a solver's balancing, a failed QZ sweep) are
        # not for the terminal: what they mean is in the properties' details
        with warnings.catch_warnings(), _termination_as_interrupt():
            warnings.simplefilter("ignore")
            return run(args)
    except KeyboardInterrupt:
        if _TERMINATED_BY:
            signum = _TERMINATED_BY.pop()
            print(
                f"workbench check-sdc: terminated ({signal.Signals(signum).name})", file=sys.stderr
            )
            # end here, children already stopped: CPython's own exit after a handled
            # KeyboardInterrupt can still end the process by SIGINT (measured under
            # strace: kill(getpid(), SIGINT) after finalisation, about one SIGTERM in
            # fifteen at a random moment), which would replace the documented 128 + signum
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(128 + signum)
        print("workbench check-sdc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (SDCFileError, InvalidArgument) as exc:
        print(
            f"workbench check-sdc: error: {shown(args.file)}: {_one_line(str(exc))}",
            file=sys.stderr,
        )
        return 2
    except Exception as exc:  # noqa: BLE001 - a bug, reported in one line
        print(_internal_error_line(f"{type(exc).__name__}: {exc}"), file=sys.stderr)
        return EXIT_INTERNAL
