"""Chapter 3 of the seed, symbolically: parameters, friction, the SDC model (3.4)/(3.6),
Assumption 3.4 (M, det(M12)), its envelope certificate, ISMC reaching and oversteer.

Import the modules themselves (``proofs.braking.model`` and so on); this package
imports nothing.
"""
