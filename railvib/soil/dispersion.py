"""Surface-wave (Rayleigh) dispersion of the layered elastic soil, by root finding of the stiffness determinant.

Independent of :mod:`railvib.soil.greens`: the layer and half-space matrices here are Kausel's closed forms
(Kausel & Roësset 1981; Kausel 2006) in his real symmetric convention (DOFs u_x, i·u_z), written with
exponentially scaled hyperbolic functions, for the ELASTIC moduli (damping is ignored). For a phase velocity
c < C_s of the half-space (a guided mode) the global stiffness matrix at k = ω/c is real; its determinant
vanishes at the modes. Sign changes are bracketed on a grid in c, refined by bisection, and sign changes through
poles of the layer matrices (clamped-layer resonances) are rejected by their growing |det|.
"""
from __future__ import annotations

import math

import numpy as np

from railvib.errors import InputError

__all__ = ["rayleigh_dispersion", "secular"]


def _scaled(x):
    """cosh x, sinh x scaled by e^{−Re x}, and e^{−Re x} (x complex, Re x ≥ 0)."""
    e = np.exp(-2.0 * x.real)
    ph = np.exp(1j * x.imag)
    ch = 0.5 * (ph + e / ph)
    sh = 0.5 * (ph - e / ph)
    return ch, sh, np.exp(-x.real)


def _blocks(lay, k, omega):
    g = lay.shear_modulus
    cs, cp = lay.shear_wave_speed, lay.compression_wave_speed
    p = np.sqrt((1 - (omega / (k * cp)) ** 2).astype(complex))
    s = np.sqrt((1 - (omega / (k * cs)) ** 2).astype(complex))
    if lay.thickness is None:
        c = (1 - s * s) / (2 * (1 - p * s))
        f = 2 * k * g
        return f * c * p, f * (1 - c), f * c * s
    h = lay.thickness
    s1, s2 = k * g * (1 - s * s), k * g * (1 + s * s)
    cp_, sp_, ep = _scaled(k * p * h)
    cs_, ss_, es = _scaled(k * s * h)
    d = 2 * (ep * es - cp_ * cs_) + (1 / (p * s) + p * s) * sp_ * ss_
    k11 = s1 * (cp_ * ss_ - p * s * sp_ * cs_) / (s * d)
    k22 = s1 * (sp_ * cs_ - p * s * cp_ * ss_) / (p * d)
    k12 = s1 * (ep * es - cp_ * cs_ + p * s * sp_ * ss_) / d + s2
    m11 = s1 / d * (p * s * sp_ * es - ss_ * ep) / s
    m12 = s1 / d * (cp_ * es - cs_ * ep)
    m22 = s1 / d * (p * s * ss_ * ep - sp_ * es) / p
    return k11, k12, k22, m11, m12, m22


def secular(soil, k, omega):
    """Sign and log|det| of the global P–SV stiffness matrix (elastic) at real wavenumbers k (array) and ω."""
    with np.errstate(all="ignore"):     # 0/0 exactly at a layer's wave speed: NaN, rejected by the caller
        return _secular(soil, k, omega)


def _secular(soil, k, omega):
    k = np.asarray(k, dtype=float)
    n = 2 * (len(soil.layers) + 1)
    kg = np.zeros(k.shape + (n, n), dtype=complex)
    for i, lay in enumerate(soil.layers):
        k11, k12, k22, m11, m12, m22 = _blocks(lay, k, omega)
        j = 2 * i
        kg[..., j, j] += k11
        kg[..., j, j + 1] += k12
        kg[..., j + 1, j] += k12
        kg[..., j + 1, j + 1] += k22
        kg[..., j + 2, j + 2] += k11
        kg[..., j + 2, j + 3] -= k12
        kg[..., j + 3, j + 2] -= k12
        kg[..., j + 3, j + 3] += k22
        # K12 = [[m11, m12], [−m12, m22]] couples top (j, j+1) to bottom (j+2, j+3); K21 = K12ᵀ
        for (r, c), v in {(0, 0): m11, (0, 1): m12, (1, 0): -m12, (1, 1): m22}.items():
            kg[..., j + r, j + 2 + c] += v
            kg[..., j + 2 + c, j + r] += v
    a11, a12, a22 = _blocks(soil.halfspace, k, omega)
    j = n - 2
    kg[..., j, j] += a11
    kg[..., j, j + 1] += a12
    kg[..., j + 1, j] += a12
    kg[..., j + 1, j + 1] += a22
    scale = k[..., None, None] * soil.halfspace.shear_modulus
    return np.linalg.slogdet((kg / scale).real)


def rayleigh_dispersion(soil, freqs_hz, n_modes: int = 1, n_scan: int = 600) -> np.ndarray:
    """Phase velocities of the guided surface-wave modes (c < C_s of the half-space) of the elastic soil.

    Parameters
    ----------
    soil : railvib.models.Soil
        Damping ratios are ignored (elastic moduli).
    freqs_hz : array_like, shape (n_f,)
        Frequencies [Hz], > 0.
    n_modes : int
        Number of modes (0 = fundamental, ordered by increasing phase velocity at each frequency).
    n_scan : int
        Grid points in c used to bracket the roots.

    Returns
    -------
    ndarray, shape (n_f, n_modes)
        Phase velocities [m/s]; NaN where a mode does not exist (below its cut-off frequency).
    """
    f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise InputError("allowed: frequencies > 0 [Hz]", key="freqs_hz", value=freqs_hz)
    if isinstance(n_modes, bool) or not isinstance(n_modes, int) or n_modes < 1:
        raise InputError("allowed: a whole number >= 1", key="n_modes", value=n_modes)
    cs_hs = soil.halfspace.shear_wave_speed
    c_lo = 0.8 * min(lay.shear_wave_speed for lay in soil.all_layers)
    # a grid that avoids the layers' own wave speeds (where p or s = 0 and the closed forms are 0/0)
    c = np.linspace(c_lo, cs_hs * (1 - 1e-7), n_scan)
    speeds = [v for lay in soil.all_layers for v in (lay.shear_wave_speed, lay.compression_wave_speed)]
    for v in speeds:
        c = np.where(np.abs(c / v - 1) < 1e-9, c * (1 + 3e-9), c)
    omega = 2 * math.pi * f
    sgn, logd = secular(soil, omega[:, None] / c[None, :], omega[:, None])
    out = np.full((f.size, n_modes), np.nan)
    ii, jj = np.nonzero(sgn[:, :-1] * sgn[:, 1:] < 0)
    if ii.size == 0:
        return out
    lo, hi = c[jj].copy(), c[jj + 1].copy()
    s_lo = sgn[ii, jj]
    w = omega[ii]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        s_mid, _ = secular(soil, w / mid, w)
        left = s_mid == s_lo
        lo = np.where(left, mid, lo)
        hi = np.where(left, hi, mid)
    root = 0.5 * (lo + hi)
    _, l_root = secular(soil, w / root, w)
    ok = l_root < np.minimum(logd[ii, jj], logd[ii, jj + 1]) - 2.0      # |det| dropped: a root, not a pole
    for i in range(f.size):
        r = np.sort(root[(ii == i) & ok])[:n_modes]
        out[i, :r.size] = r
    return out
