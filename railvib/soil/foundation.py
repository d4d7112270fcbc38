"""Lumped impedance of a building foundation on the soil surface."""
from __future__ import annotations

import math

from railvib.errors import InputError

__all__ = ["foundation_impedance"]


def foundation_impedance(soil, area_m2: float) -> tuple[float, float]:
    """Vertical spring and dashpot of a surface foundation of area ``area_m2``.

    K_f = 3.4·G·√A_f and D_f = 1.6·√(G·ρ·A_f), with the shear modulus G and density ρ of the
    surface material ``soil.top`` (elastic G; the material damping is not included).

    Parameters
    ----------
    soil : railvib.models.Soil
    area_m2 : float
        Foundation (footing) area A_f [m^2], > 0.

    Returns
    -------
    K_f : float
        Vertical stiffness [N/m].
    D_f : float
        Vertical damping coefficient [N s/m].
    """
    try:
        area = float(area_m2)
    except (TypeError, ValueError):
        raise InputError("expected a number > 0 [m^2]", key="area_m2", value=area_m2) from None
    if not math.isfinite(area) or area <= 0:
        raise InputError("allowed: > 0 [m^2]", key="area_m2", value=area_m2, has_value=True)
    g = soil.top.shear_modulus
    rho = soil.top.density
    return 3.4 * g * math.sqrt(area), 1.6 * math.sqrt(g * rho * area)
