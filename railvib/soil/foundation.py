"""Lumped impedance of a building foundation on the soil surface."""
from __future__ import annotations

import math

from railvib.errors import InputError

__all__ = ["foundation_impedance"]


def foundation_impedance(soil, area_m2: float) -> tuple[float, float]:
    """Vertical spring and dashpot of a surface foundation of area ``area_m2``.

    K_f = 3.4·G·√A_f and D_f = 1.6·A_f·√(G·ρ), with the shear modulus G and density ρ of the
    surface material ``soil.top`` (elastic G; the material damping is not included).

    The paper (after Auersch) prints the dashpot as 1.6·√(G·ρ·A_f), which has units kg/(m·s), not N·s/m; it
    equals the form used here only for A_f = 1 m². Both constants are Lysmer's analogue for a circular footing
    of equal area, K = 4Gr/(1 − ν) and C = 3.4r²√(Gρ)/(1 − ν), at ν ≈ 1/3: 3.4·G·√A_f and 1.6·A_f·√(G·ρ) are
    within 4 % of them for ν = 0.35, while the printed dashpot is not even dimensionally comparable.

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
    return 3.4 * g * math.sqrt(area), 1.6 * area * math.sqrt(g * rho)
