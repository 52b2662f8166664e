"""Chapter-3 analyses: simulation runs and claims, the margin map, figures.
"""
