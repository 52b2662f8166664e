"""Chapter 4 of the seed, symbolically: parameters, the Magic Formula, the 7-DOF model,
relative degree (4.10), the RSMC law (4.24)/(4.25), the fault observer (4.27)-(4.28),
the disturbance and the side-slip bound (4.26).

Import the modules themselves; this package imports nothing.
"""
