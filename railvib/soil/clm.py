"""Coupled-lumped-mass (CLM) soil of the time-domain source model, fitted to the 2.5D soil.

An infinite chain of masses m_f (one per sleeper, spacing d), each on a spring–dashpot (k_f, d_f) to a fixed
base and coupled to its neighbours by (k_c, d_c), has the exact Bloch (per-sleeper) dynamic stiffness

    K_CLM(k_y, ω) = k_f + iωd_f − ω²m_f + 2(k_c + iωd_c)(1 − cos k_y d).

The five parameters are chosen by bounded least squares so that K_CLM matches d·K_s(k_y, ω) of the real soil
(:func:`railvib.soil.interface_stiffness` of the track–soil interface, rigid vertical motion of the interface)
for 0 ≤ k_y ≤ π/d and the fitted frequency band. K_CLM is linear in the parameters, so the weighted complex fit
(residual (K_CLM − K)/|K|) is a convex problem solved exactly (``lsq_linear``, bounds ≥ 0); the optional
"logpolar" objective refines it in log-amplitude and phase (``least_squares``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from railvib.errors import InputError
from railvib.soil.interface import interface_stiffness

__all__ = ["CLMParameters", "clm_parameters", "clm_stiffness", "clm_target", "gazetas_start"]


@dataclass(frozen=True)
class CLMParameters:
    """CLM soil parameters per sleeper and the quality of their fit.

    Attributes
    ----------
    m_f : float
        Participating soil mass per sleeper [kg].
    k_f, d_f : float
        Spring [N/m] and dashpot [N s/m] from each mass to the fixed base.
    k_c, d_c : float
        Spring [N/m] and dashpot [N s/m] coupling neighbouring masses.
    spacing : float
        Sleeper spacing d the parameters belong to [m].
    err_abs : float
        RMS of |K_CLM|/|K| − 1 over the fitted (k_y, f) grid [-].
    err_phase : float
        RMS of arg K_CLM − arg K over the fitted grid [rad].
    err_complex : float
        RMS of |K_CLM − K|/|K| [-].
    k_z_gazetas, c_z_lysmer : float
        Start values: Gazetas (1991) static K_z [N/m] and Lysmer-analogue C_z [N s/m] of the footprint
        (track width × spacing).
    freqs_hz : tuple of float
        The fitted frequencies [Hz].
    """

    m_f: float
    k_f: float
    d_f: float
    k_c: float
    d_c: float
    spacing: float
    err_abs: float
    err_phase: float
    err_complex: float
    k_z_gazetas: float
    c_z_lysmer: float

    freqs_hz: tuple = ()

    @property
    def fit(self) -> dict:
        """Fit quality as a plain dict (errors over the fitted grid, band, start values)."""
        return {"err_abs": self.err_abs, "err_phase_rad": self.err_phase, "err_complex": self.err_complex,
                "frequency_range_hz": [min(self.freqs_hz), max(self.freqs_hz)] if self.freqs_hz else None,
                "ky_range_rad_per_m": [0.0, math.pi / self.spacing],
                "k_z_gazetas": self.k_z_gazetas, "c_z_lysmer": self.c_z_lysmer}

    def stiffness(self, ky, freqs_hz) -> np.ndarray:
        """K_CLM(k_y, ω) [N/m], shape (n_f, n_ky)."""
        return clm_stiffness(self, ky, freqs_hz)


def clm_stiffness(p, ky, freqs_hz) -> np.ndarray:
    """Bloch stiffness per sleeper of the infinite CLM chain, K_CLM [N/m], shape (n_f, n_ky)."""
    w = 2 * math.pi * np.atleast_1d(np.asarray(freqs_hz, dtype=float))[:, None]
    c = 2.0 * (1.0 - np.cos(np.atleast_1d(np.asarray(ky, dtype=float))[None, :] * p.spacing))
    return p.k_f + 1j * w * p.d_f - w ** 2 * p.m_f + c * (p.k_c + 1j * w * p.d_c)


def gazetas_start(soil, width_m: float, spacing_m: float) -> tuple[float, float]:
    """Gazetas (1991) vertical static stiffness and Lysmer-analogue dashpot of a width × spacing footprint.

    K_z = 2GL/(1−ν)·(0.73 + 1.54(B/L)^0.75) with half-sides B ≤ L; C_z = ρ·V_La·A, V_La = 3.4 C_s/(π(1−ν)).
    """
    top = soil.top
    g, nu, rho = top.shear_modulus, top.poisson_ratio, top.density
    half = sorted((width_m / 2, spacing_m / 2))
    bb, ll = half
    k_z = 2 * g * ll / (1 - nu) * (0.73 + 1.54 * (bb / ll) ** 0.75)
    v_la = 3.4 * top.shear_wave_speed / (math.pi * (1 - nu))
    c_z = rho * v_la * width_m * spacing_m
    return k_z, c_z


def clm_target(soil, width_m, spacing_m, ky, freqs_hz, n_elements=1) -> np.ndarray:
    """d·K_s(k_y, ω) of the soil for rigid vertical motion of the interface [N/m], shape (n_f, n_ky)."""
    out = np.empty((len(freqs_hz), len(ky)), dtype=complex)
    for i, f in enumerate(freqs_hz):
        k = interface_stiffness(soil, width_m, n_elements, ky, float(f))
        out[i] = spacing_m * k.sum(axis=(1, 2))
    return out


def clm_parameters(soil, track, freqs_hz=None, *, n_ky: int = 17, n_elements: int = 1,
                   objective: str = "complex") -> CLMParameters:
    """Fit the five CLM parameters per sleeper to the 2.5D soil under ``track``.

    Parameters
    ----------
    soil : railvib.models.Soil
    track : railvib.models.Track
        Gives the sleeper (support) spacing d and the track–soil interface width (``track.width``).
    freqs_hz : array_like, optional
        Fitted frequencies [Hz], > 0; default 1, 4, …, 100 Hz.
    n_ky : int
        Number of equally spaced k_y in [0, π/d].
    n_elements : int
        Interface elements for K_s (1: rigid strip).
    objective : {"complex", "logpolar"}
        "complex": minimise Σ|K_CLM − K|²/|K|² (exact, convex); "logpolar": then refine on
        log|K_CLM/K| and arg(K_CLM/K).

    Returns
    -------
    CLMParameters
    """
    if objective not in ("complex", "logpolar"):
        raise InputError("allowed: 'complex', 'logpolar'", key="objective", value=objective)
    if isinstance(n_ky, bool) or not isinstance(n_ky, int) or n_ky < 2:
        raise InputError("allowed: a whole number >= 2", key="n_ky", value=n_ky)
    f = np.arange(1.0, 101.0, 3.0) if freqs_hz is None else np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    if f.ndim != 1 or f.size < 3 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise InputError("allowed: at least 3 frequencies > 0 [Hz]", key="freqs_hz", value=freqs_hz)
    d = float(track.support_spacing)
    b = float(track.width)
    ky = np.linspace(0.0, math.pi / d, n_ky)
    target = clm_target(soil, b, d, ky, f, n_elements)
    k_z, c_z = gazetas_start(soil, b, d)

    w = 2 * math.pi * f[:, None]
    c = 2.0 * (1.0 - np.cos(ky[None, :] * d))
    ones = np.ones_like(w * c)
    # columns for (k_f, d_f, m_f, k_c, d_c), scaled by the start values for conditioning
    w_ref = 2 * math.pi * 20.0
    scale = np.array([k_z, c_z, k_z / w_ref ** 2, k_z, c_z])
    cols = np.stack([ones, 1j * w * ones, -(w ** 2) * ones, c * ones, 1j * w * c], axis=-1) * scale
    wgt = 1.0 / np.abs(target)
    a_c = (cols * wgt[..., None]).reshape(-1, 5)
    b_c = (target * wgt).ravel()
    a_r = np.concatenate([a_c.real, a_c.imag])
    b_r = np.concatenate([b_c.real, b_c.imag])
    sol = optimize.lsq_linear(a_r, b_r, bounds=(0.0, np.inf), method="bvls").x
    if objective == "logpolar":
        def resid(x):
            r = (cols @ x) / target
            return np.concatenate([np.log(np.abs(r)).ravel(), np.angle(r).ravel()])
        x0 = np.maximum(sol, 1e-9)
        sol = optimize.least_squares(resid, x0, bounds=(0.0, np.inf), x_scale=np.maximum(x0, 1e-3)).x
    k_f, d_f, m_f, k_c, d_c = (sol * scale).tolist()
    fit = cols @ sol
    ratio = fit / target
    return CLMParameters(m_f=m_f, k_f=k_f, d_f=d_f, k_c=k_c, d_c=d_c, spacing=d,
                         err_abs=float(np.sqrt(np.mean((np.abs(ratio) - 1) ** 2))),
                         err_phase=float(np.sqrt(np.mean(np.angle(ratio) ** 2))),
                         err_complex=float(np.sqrt(np.mean(np.abs(ratio - 1) ** 2))),
                         k_z_gazetas=k_z, c_z_lysmer=c_z, freqs_hz=tuple(float(x) for x in f))
