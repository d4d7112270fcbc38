"""The source model: vehicle + 2D track + CLM soil + Hertz contact in Exudyn → wheel–rail force densities.

``simulate(vehicle, track, soil, defect, speed_kmh, ...)`` → :class:`SourceResult`. Exudyn is imported only in
:mod:`railvib.source.exudyn_adapter` (lazily, when a simulation is built).
"""
from __future__ import annotations

from railvib.source.result import SourceResult
from railvib.source.simulate import simulate, prepare

__all__ = ["simulate", "prepare", "SourceResult", "bench_source"]


def bench_source(repeat: int = 3) -> dict:
    """Benchmark of the source model (see :mod:`railvib.source.bench`)."""
    from railvib.source.bench import bench_source as _b
    return _b(repeat=repeat)
