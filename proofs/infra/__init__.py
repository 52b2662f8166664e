"""Infrastructure: what every layer stands on, and no vehicle: errors, budgets, workers,
files, caches.

:mod:`~proofs.infra.errors`
    The workbench's exception types and what each means to a user.
:mod:`~proofs.infra.budget`
    Deadlines and box budgets shared out over the steps of a check.
:mod:`~proofs.infra.growth`
    Bounds on the size of a symbolic step before sympy is asked to take it.
:mod:`~proofs.infra.parallel`
    Local worker processes or a Dask cluster for batches of boxes.
:mod:`~proofs.infra.safe_io`
    Reading user files without following tricks; atomic writes; safe display.
:mod:`~proofs.infra.symbolic_cache`
    The on-disk cache of symbolic derivations, keyed by their source.
:mod:`~proofs.infra.interpretation`
    Options and interpretations of an option table (the thesis's table is
    :mod:`proofs.options`).

It sits in ``proofs`` because that is the bottom layer; it imports nothing above it and
nothing of the thesis.  Import the modules themselves (this package imports nothing).
"""
