"""Checks of the claims ledger, one module per topic; every module here is imported
by :func:`analysis.ledger._registry.discover` and registers its checks with ``@check(id)``."""
