"""Soil subsystem: layered visco-elastic half-space Green's functions and what the other stages need of the soil.

Conventions (all functions): SI units, frequencies in Hz, time factor e^{+iωt}, spatial transforms
u(x) = (1/2π)∫ũ(k)e^{−ikx}dk, hysteretic damping μ* = μ(1 + 2iξ sign ω), vertical axis z pointing UP.

Public API
----------
* :func:`foundation_impedance` — K_f, D_f of a surface footing.
* :func:`surface_green`, :func:`surface_green_xyz` — surface flexibilities in the wavenumber domain.
* :func:`interface_stiffness` — 2.5D Galerkin BE stiffness of a flat track–soil interface (N elements).
* :func:`green_2p5d` — radiated surface field of unit tractions on the interface elements (eq. 7, Ũ_r).
* :func:`point_load_response` — vertical surface receptance of a point load, through the 2.5D machinery.
* :func:`clm_parameters` — coupled-lumped-mass soil parameters per sleeper for the time-domain source model.
* :func:`rayleigh_dispersion` — surface-wave phase velocities of the layered soil (elastic).
"""
from __future__ import annotations

from railvib.soil.clm import CLMParameters, clm_parameters, clm_stiffness
from railvib.soil.dispersion import rayleigh_dispersion
from railvib.soil.foundation import foundation_impedance
from railvib.soil.greens import SurfaceGreen, surface_green, surface_green_xyz
from railvib.soil.interface import green_2p5d, interface_flexibility, interface_stiffness, point_load_response

__all__ = ["foundation_impedance", "SurfaceGreen", "surface_green", "surface_green_xyz", "interface_stiffness",
           "interface_flexibility", "green_2p5d", "point_load_response", "CLMParameters", "clm_parameters",
           "clm_stiffness", "rayleigh_dispersion", "bench_soil"]


def bench_soil(repeat: int = 3) -> dict:
    """Soil benchmark (see :func:`railvib.soil.bench.bench_soil`)."""
    from railvib.soil.bench import bench_soil as _b
    return _b(repeat=repeat)
