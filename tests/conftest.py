"""Shared test configuration: Hypothesis profiles.

Profiles: ``ci`` (derandomised, no deadline; chosen when ``CI`` is set), ``dev``
(the default locally), ``thorough`` (many examples; ``HYPOTHESIS_PROFILE=thorough``).
"""
from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, max_examples=60,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=40)
settings.register_profile("thorough", deadline=None, max_examples=1000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE",
                                     "ci" if os.environ.get("CI") else "dev"))
