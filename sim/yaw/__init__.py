"""The chapter-4 closed loop, numerically: generated 7-DOF functions, the RSMC law,
reference, faults, scenarios, the side-slip response and the run record.

Import the modules themselves; this package imports nothing (no sympy on import).
"""
