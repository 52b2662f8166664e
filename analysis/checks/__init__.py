"""The thesis's checks of its claims ledger, one module per topic.

:data:`LEDGER` is the thesis's :class:`~analysis.ledger.Ledger` (claims table, option
table, chapters, notebooks); every module here is imported by its
:meth:`~analysis.ledger.Ledger.discover` and registers its checks with ``@check(id)``.
"""
from vehicle_workbench.analysis.checks._ledger import LEDGER as LEDGER
from vehicle_workbench.analysis.checks._ledger import NOTEBOOKS as NOTEBOOKS
from vehicle_workbench.analysis.checks._ledger import check as check
from vehicle_workbench.analysis.checks.claims import CLAIMS as CLAIMS

__all__ = ["LEDGER", "CLAIMS", "NOTEBOOKS", "check"]
