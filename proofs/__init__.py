"""Symbolic models, factorisations and derivations (sympy).

``proofs`` is the bottom layer of the workbench: it imports neither ``sim`` nor
``analysis``.  Every model is built by a cached factory function; nothing symbolic is
constructed at import time.
"""
from __future__ import annotations

from proofs.options import Interpretation as Interpretation
from proofs.options import OptionError as OptionError
from proofs.options import default_interpretation as default_interpretation

__all__ = ["Interpretation", "OptionError", "default_interpretation"]
