"""Symbolic models, factorisations and derivations (sympy).

``proofs`` is the bottom layer of the workbench: it imports neither
``sim`` nor ``analysis``.  Generic engines (:mod:`~proofs.intervals`,
:mod:`~proofs.controllability`) know nothing of vehicles; the thesis
sits on top of them (:mod:`~proofs.braking`,
:mod:`~proofs.yaw`).  Every model is built by a cached factory
function; nothing symbolic is constructed at import time, and this package imports
nothing.
"""
