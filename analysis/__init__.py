"""Checks, the claims ledger, the SDC checker, reports and the ``workbench`` command.

``analysis`` is the top layer: it imports ``proofs`` and ``sim``, never
the reverse.  The SDC checker is :mod:`~analysis.sdc`, the ledger
:mod:`~analysis.ledger`, the LMI certificates
:mod:`~analysis.lmi`.  This package imports nothing.
"""
