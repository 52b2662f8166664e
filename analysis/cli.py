"""The ``workbench`` command.

``workbench verify`` runs the claims ledger (``--option-matrix`` then re-runs the quick
claims under each alternative interpretation option, :func:`analysis.ledger.option_matrix`).
Exit codes: 0 every check ran (whatever the statuses), 1 a check raised (status
``error``) or the option matrix failed, 2 bad usage (unknown option or
``--set`` key/value, an ``--only`` that matches nothing, a ``--json`` or ``--report``
that cannot be written: checked before any claim runs), 130 interrupted (Ctrl-C; the
outputs are written atomically, so none is left half-written).

``workbench check-sdc FILE`` checks an SDC factorisation file
(:mod:`analysis.sdc`).  Exit codes: 0 pass, 1 fail, 2 bad input, 3 unknown, 4 internal
error.

``workbench falsify REQUIREMENTS`` runs a falsification campaign, ``workbench falsify
--replay SCENARIO`` re-runs a counterexample (:mod:`analysis.falsify.command`).  Exit
codes: 0 not falsified, 1 falsified, 2 bad input, 130 interrupted.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from vehicle_workbench.proofs.infra.safe_io import output_problem as _output_problem

__all__ = ["main"]

EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line (exit code 2)."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="workbench", description=(
        "Verification workbench for the SDRE+ISMC braking and reliable yaw SMC "
        "controllers: re-derives, re-checks and re-simulates the seed's claims."))
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    verify = sub.add_parser("verify", help="run the claims ledger", description=(
        "Run every claim's check and print the ledger. Exit 0 when every check ran, 1 "
        "when a check raised (status error), 2 on bad usage."))
    verify.add_argument("--only", action="append", metavar="GLOB",
                        help="run only the claims whose id matches GLOB (repeatable), "
                             "e.g. 'C4.beta*'")
    verify.add_argument("--set", action="append", default=[], metavar="SECTION.OPTION=VALUE",
                        dest="settings", help="switch an interpretation option, e.g. "
                                              "yaw.rho=2 (repeatable)")
    verify.add_argument("--json", type=Path, metavar="FILE",
                        help="write the ledger in the JSON form of claims.md")
    verify.add_argument("--report", type=Path, metavar="DIR",
                        help="write DIR/report.md with figures in DIR/figures")
    verify.add_argument("--list-options", action="store_true",
                        help="print the interpretation options and exit")
    verify.add_argument("--option-matrix", action="store_true",
                        help="then re-run each claim that took at most 5 s under every "
                             "alternative value of its chapter's options (braking -> C3, "
                             "yaw -> C4), print the status changes and write the claim x "
                             "option matrix into the report (slower; off by default)")
    from vehicle_workbench.analysis.sdc import add_parser as add_check_sdc

    add_check_sdc(sub)
    from vehicle_workbench.analysis.falsify.command import add_parser as add_falsify

    add_falsify(sub)
    return parser


def _falsify_systems():
    """The loops ``workbench falsify`` knows, by the ``system`` name of a file."""
    from vehicle_workbench.analysis.braking.falsify_loop import BrakingLoop
    from vehicle_workbench.analysis.yaw.falsify_loop import YawLoop

    def yaw(doc):
        return YawLoop(scheme=doc.scheme or "RSMC",
                       t_end=doc.horizon if doc.horizon is not None else 10.0)

    def braking(doc):
        return BrakingLoop(case=doc.scheme or "SDRE+ISMC",
                           t_end=doc.horizon if doc.horizon is not None else 6.0)
    return {"yaw": yaw, "braking": braking}


def _list_options() -> str:
    from vehicle_workbench.proofs.options import OPTIONS

    lines = []
    for section, options in OPTIONS.items():
        for name, opt in options.items():
            lines.append(f"{section}.{name} = {opt.default!s:<15} ({opt.rule}) {opt.doc}")
    return "\n".join(lines)


def _check_outputs(args) -> str | None:
    """Why ``--json`` / ``--report`` cannot be written as asked, or None (before the run).

    The JSON file may not be the report folder, nor any file inside it (the report
    writes ``report.md`` there and figures may follow): either would be lost or fail
    after minutes of work."""
    from vehicle_workbench.proofs.infra.safe_io import output_target, shown

    for flag, path, directory in (("--json", args.json, False),
                                  ("--report", args.report, True)):
        if path is not None:
            problem = _output_problem(path, directory)
            if problem:
                return f"{flag} {shown(path)}: {shown(problem)}"
    if args.json is not None and args.report is not None:
        json_file, folder = output_target(args.json), output_target(args.report)
        if json_file == folder or folder in json_file.parents:
            return (f"--json {shown(args.json)}: is the --report folder "
                    f"{shown(args.report)} or inside it; name a file outside the report "
                    "folder")
    return None


def _verify(args) -> int:
    from vehicle_workbench.analysis.checks import LEDGER
    from vehicle_workbench.analysis.ledger import (
        CheckContext,
        summary,
        table,
        write_json,
        write_markdown,
    )
    from vehicle_workbench.proofs.infra.errors import LedgerError, OptionError

    if args.list_options:
        print(_list_options())
        return EXIT_OK
    try:
        interp = LEDGER.default_interpretation()
        for setting in args.settings:
            interp = interp.with_setting(setting)
        claims = LEDGER.select(args.only)
    except (OptionError, LedgerError) as exc:
        print(f"workbench: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    problem = _check_outputs(args)
    if problem:
        print(f"workbench: error: {problem}", file=sys.stderr)
        return EXIT_USAGE
    ctx = CheckContext(interp, args.report)
    done = []
    progress = None
    if sys.stderr.isatty():
        from tqdm import tqdm
        progress = tqdm(total=len(claims), desc="claims", unit="claim", leave=False)

    def on_result(result):
        done.append(result)
        if progress is not None:
            progress.set_postfix_str(result.claim.id)
            progress.update()
        if args.report is not None:
            write_markdown(LEDGER, args.report, done, interp, total=len(claims))

    results = LEDGER.run(claims, ctx, on_result)
    if progress is not None:
        progress.close()
    print(table(results))
    print()
    print(summary(results))
    if args.json is not None:
        write_json(args.json, results, interp)
        print(f"JSON written to {args.json}")
    matrix, failed = None, False
    if args.option_matrix:
        from vehicle_workbench.analysis.ledger import option_matrix

        try:
            matrix = option_matrix(LEDGER, results, interp)
        except Exception as exc:  # the ledger's report must not be lost to the extra study
            print(f"workbench: error: the option matrix failed ({type(exc).__name__}: {exc})",
                  file=sys.stderr)
            failed = True
        else:
            changes = matrix.changes()
            settings = sum(len(v) for v in matrix.settings.values())
            print(f"option matrix: {len(matrix.statuses)} claims re-run under {settings} "
                  f"option values, {len(changes)} status changes"
                  + "".join(f"\n  {cid}: {old} -> {new} under {setting}"
                            for cid, setting, old, new in changes))
    if args.report is not None:
        path = write_markdown(LEDGER, args.report, results, interp, matrix=matrix)
        print(f"report written to {path}")
    errors = [r for r in results if r.status == "error"]
    for r in errors:
        print(f"error in {r.claim.id}: {r.detail}", file=sys.stderr)
    return EXIT_ERROR if errors or failed else EXIT_OK


def main(argv: list[str] | None = None) -> int:
    """The ``workbench`` command: its exit code (Ctrl-C at any moment, even while the
    parser imports its modules, is exit 130 in one line, never a traceback)."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print("workbench: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def _main(argv: list[str] | None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "verify":
        try:
            return _verify(args)
        except KeyboardInterrupt:
            print("workbench: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
    if args.command == "check-sdc":
        from vehicle_workbench.analysis.sdc import run_command

        return run_command(args)
    if args.command == "falsify":
        from vehicle_workbench.analysis.falsify.command import run as run_falsify

        try:
            return run_falsify(args, _falsify_systems())
        except KeyboardInterrupt:
            print("workbench: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
    raise AssertionError(args.command)  # argparse enforces the choices


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
