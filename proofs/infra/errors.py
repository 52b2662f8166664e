"""Every error the workbench raises, under one root, :class:`WorkbenchError`.

The module is the bottom of the import graph: it imports nothing of the project, so
every layer (``proofs``, ``sim``, ``analysis``) can raise these classes.  Each public
error also derives from the builtin exception a caller would expect, so both
``except WorkbenchError`` (anything the workbench refused or could not do) and the
builtin (``except ValueError``) catch it:

============================  ======================  =====================================
error                         builtin mix-in          raised when
============================  ======================  =====================================
:class:`OptionError`          :class:`ValueError`     an unknown or invalid option setting
:class:`SDCFileError`         :class:`ValueError`     an SDC model that cannot be checked
:class:`InvalidArgument`      :class:`ValueError`     an API argument with a bad value
:class:`InvalidArgumentType`  :class:`TypeError`      an API argument of a wrong type
:class:`LedgerError`          :class:`ValueError`     a bad claim id or an empty selection
:class:`FalsifyInputError`    :class:`ValueError`     a bad requirements or scenario file
:class:`RobustnessMismatch`   :class:`RuntimeError`   two STL monitors disagree on a run
:class:`RiccatiFailure`       :class:`RuntimeError`   no verified stabilizing CARE solution
:class:`IntegrationFailure`   :class:`RuntimeError`   the step size fell below its minimum
============================  ======================  =====================================

:class:`OutOfTime` (a :class:`BaseException`, like :class:`KeyboardInterrupt`) stops one
symbolic step at its hard time limit; it is the one class not under the root (its
docstring says why).

The usage errors (the :class:`ValueError` ones; :class:`InvalidArgumentType` is
both) are exit code 2 of the ``workbench`` command line; the two :class:`RuntimeError`
ones stop a simulation, which records the reason.

Examples
--------
>>> issubclass(SDCFileError, WorkbenchError) and issubclass(SDCFileError, ValueError)
True
>>> try:
...     raise RiccatiFailure("no solver gave a verified stabilizing solution")
... except WorkbenchError as exc:
...     print(type(exc).__name__, "-", exc)
RiccatiFailure - no solver gave a verified stabilizing solution
"""

from __future__ import annotations

__all__ = [
    "WorkbenchError",
    "OptionError",
    "SDCFileError",
    "InvalidArgument",
    "InvalidArgumentType",
    "LedgerError",
    "RiccatiFailure",
    "IntegrationFailure",
    "SDCAssertionError",
    "RecheckFailed",
    "FalsifyInputError",
    "RobustnessMismatch",
    "OutOfTime",
]


class WorkbenchError(Exception):
    """The root of every exception the workbench defines.

    Raised only through a subclass; catch it to handle any error of the workbench
    while letting the errors of Python and of the libraries (sympy, numpy, cvxpy)
    through.

    Examples
    --------
    >>> issubclass(LedgerError, WorkbenchError), issubclass(KeyError, WorkbenchError)
    (True, False)
    """


class OptionError(WorkbenchError, ValueError):
    """An unknown option key or an invalid option value (CLI exit code 2).

    Raised by :meth:`vehicle_workbench.proofs.options.Interpretation.with_setting` for a
    ``section.key=value`` setting whose key is not an option or whose value its parser
    rejects.

    Examples
    --------
    >>> try:
    ...     raise OptionError("unknown option 'yaw.nope'")
    ... except ValueError as exc:
    ...     print(exc)
    unknown option 'yaw.nope'
    """


class SDCFileError(WorkbenchError, ValueError):
    """A model file or API input of the SDC checker that cannot be checked (exit code 2).

    Raised by the loader (``load_sdc``, ``loads_sdc``, ``parse_expression``) and by
    ``sdc_model`` for anything that is not a valid model: bad TOML, a disallowed
    expression, wrong shapes, undeclared names, a bad domain or bad weights.  The
    message is ``"{field}: {message}"``.

    Parameters
    ----------
    field : str
        Where the problem is, e.g. ``model.A[1][0]`` or ``domain.x1``.
    message : str
        What is wrong there.

    Attributes
    ----------
    field : str
        As given.
    message : str
        As given.

    Examples
    --------
    >>> exc = SDCFileError("domain.x1", "low 3 > high 2")
    >>> exc.field, str(exc)
    ('domain.x1', 'domain.x1: low 3 > high 2')
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")

    def __reduce__(self):  # pickled (sent from a check process) with both parts
        return type(self), (self.field, self.message)


class InvalidArgument(WorkbenchError, ValueError):
    """An argument of a workbench function with a value the function does not accept.

    Raised by the Python API (for example ``check_sdc(model, samples=0)``) before any
    work is done; the CLI's own flags are checked by its parser instead.  The message
    is ``"{argument}: {message}"`` and names the value given.

    Parameters
    ----------
    argument : str
        The argument's name, e.g. ``samples``.
    message : str
        What is wrong with its value.

    Attributes
    ----------
    argument : str
        As given.
    message : str
        As given.

    Examples
    --------
    >>> exc = InvalidArgument("samples", "must be an integer in 1..100000, got 0")
    >>> exc.argument, str(exc), isinstance(exc, ValueError)
    ('samples', 'samples: must be an integer in 1..100000, got 0', True)
    """

    def __init__(self, argument: str, message: str):
        self.argument = argument
        self.message = message
        super().__init__(f"{argument}: {message}")

    def __reduce__(self):  # pickled (sent from a check process) with both parts
        return type(self), (self.argument, self.message)


class InvalidArgumentType(InvalidArgument, TypeError):
    """An argument of the wrong type: an :class:`InvalidArgument` that is also a :class:`TypeError`.

    Parameters
    ----------
    argument : str
        The argument's name.
    message : str
        The type expected and the one given.

    Examples
    --------
    >>> exc = InvalidArgumentType("model", "expected an SDCModel, got str 'x'")
    >>> isinstance(exc, TypeError), isinstance(exc, ValueError), exc.argument
    (True, True, 'model')
    """


class LedgerError(WorkbenchError, ValueError):
    """A usage error of the claims ledger (CLI exit code 2).

    Raised for a check registered under an id that is not in the claims table, for
    two checks of one id, and for an ``--only`` selection that matches no claim.

    Examples
    --------
    >>> try:
    ...     raise LedgerError("--only C9.* matches no claim")
    ... except WorkbenchError as exc:
    ...     print(exc)
    --only C9.* matches no claim
    """


class RiccatiFailure(WorkbenchError, RuntimeError):
    r"""No solver gave a verified stabilizing CARE solution (the message says why).

    Raised by the Riccati solvers of ``sim.solvers`` when neither Newton–Kleinman nor
    any full CARE solver returns a :math:`P` whose residual is small and whose gain
    makes :math:`A - BR^{-1}B^\top P` Hurwitz; a simulation stops with the reason
    instead of continuing on an unverified gain.

    Examples
    --------
    >>> issubclass(RiccatiFailure, RuntimeError)
    True
    """


class IntegrationFailure(WorkbenchError, RuntimeError):
    """The error control of the integrator asked for a step below ``min_step``.

    Raised by the Dormand–Prince hold integrator of ``sim.solvers``: the model has
    become too stiff to trust, and the simulator records the stop rather than carry
    on with a wrong answer.

    Examples
    --------
    >>> issubclass(IntegrationFailure, RuntimeError)
    True
    """


class SDCAssertionError(WorkbenchError, AssertionError):
    """A factorisation checked by ``assert_sdc`` (or the pytest plugin) that does not pass.

    The message lists every property that falls short, with its detail, counterexample
    and the 50-digit replay of the refuting state.

    Examples
    --------
    >>> issubclass(SDCAssertionError, AssertionError)
    True
    """


class RecheckFailed(WorkbenchError, RuntimeError):
    """A proof's certificate did not recheck apart from its prover: a prover bug.

    Raised by ``analysis.sdc._recheck`` before a ``proved`` would be reported; the CLI
    reports it as an internal error (exit 4, one line), never as a proof.

    Examples
    --------
    >>> issubclass(RecheckFailed, RuntimeError)
    True
    """


class FalsifyInputError(WorkbenchError, ValueError):
    """A requirements file, scenario file or campaign setting that cannot be used
    (``workbench falsify``, exit code 2): bad TOML, an unknown key, an STL formula
    outside the supported fragment, a parameter out of its range.

    Examples
    --------
    >>> issubclass(FalsifyInputError, ValueError)
    True
    """


class RobustnessMismatch(WorkbenchError, RuntimeError):
    """rtamt's monitor and the workbench's own evaluator disagree on a run's robustness
    (``workbench falsify``, exit code 3): a defect of one of them, never a verdict.

    Examples
    --------
    >>> issubclass(RobustnessMismatch, RuntimeError)
    True
    """


class OutOfTime(BaseException):  # noqa: N818 - an interrupt, named like KeyboardInterrupt
    """A symbolic step stopped by :func:`proofs.infra.alarm.interrupt_after`.

    The one exception of the workbench *not* under :class:`WorkbenchError`, on purpose:
    it is raised from a signal handler at any bytecode inside sympy, and a library's
    ``except Exception`` (sympy has such guards around its fast paths) would turn it into
    a wrong value on the way up.  Like :class:`KeyboardInterrupt` it derives from
    :class:`BaseException` only, and only the code that armed the alarm catches it.

    Examples
    --------
    >>> issubclass(OutOfTime, Exception), issubclass(OutOfTime, BaseException)
    (False, True)
    """
