"""Fixtures shared by the check-sdc tests."""
from __future__ import annotations

import multiprocessing

import pytest

from vehicle_workbench.analysis.sdc import _isolated


@pytest.fixture
def forked(monkeypatch):
    """Fix the check's child process to the ``fork`` start method.

    A failure planted with ``monkeypatch`` in this process reaches the child only by
    fork; :func:`~analysis.sdc._isolated._context` chooses ``spawn`` whenever another
    thread runs, and which threads run depends on the tests an xdist worker ran before
    (a local cluster's threads, say).  The choice is fixed when the test runs.
    """
    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("the planted failures reach the child by fork")
    monkeypatch.setattr(_isolated, "_context", lambda: multiprocessing.get_context("fork"))

# the literature plants are data of test_literature.py (which checks each property
# against its hand answer), not items for the workbench's own pytest plugin
collect_ignore_glob = ["literature/*.sdc.toml"]
