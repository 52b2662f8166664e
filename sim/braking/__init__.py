"""The chapter-3 closed loop, numerically: generated model functions, ISMC, the 1 kHz
held SDRE loop and its run record.

Import the modules themselves; this package imports nothing (no sympy on import).
"""
