"""Shared test fixtures."""
from __future__ import annotations

import os

import pytest

# Keep BLAS single-threaded: tests run side by side on a 2-core machine.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(autouse=True)
def _isolated_cache(tmp_path_factory, monkeypatch):
    """Each test session caches into its own folder, never into the user's ~/.cache."""
    if "RAILVIB_CACHE" not in os.environ:
        monkeypatch.setenv("RAILVIB_CACHE", str(tmp_path_factory.getbasetemp() / "cache"))
