"""Chapter-4 analyses: calibration of rho, simulation runs and claims, sensitivity, figures.
"""
