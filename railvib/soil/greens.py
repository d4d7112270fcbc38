"""Surface Green's functions of a horizontally layered visco-elastic half-space (direct stiffness method).

Conventions
-----------
* Time factor e^{+iωt}; horizontal transform u(x) = (1/2π)∫ũ(k)e^{−ikx}dk, so a plane wave is e^{i(ωt − kx)}.
* Hysteretic damping μ* = μ(1 + 2iξ sign ω), λ* = λ(1 + 2iξ sign ω); outgoing waves decay (Im k < 0 poles).
* **The vertical axis z points UP** (out of the soil) in every public output: t_z > 0 pulls the surface up,
  u_z > 0 is an upward displacement. ``zz``, ``rr``, ``tt`` do not depend on this choice; ``rz`` and ``zr``
  (and the Cartesian xz, yz, zx, zy terms) change sign if z is taken downward.
* Cylindrical (P–SV + SH) decomposition at horizontal wavenumber k ≥ 0: the flexibilities are those of a plane
  wave travelling in +x, i.e. ``rr`` = G_xx(k_x=k, k_y=0), ``tt`` = G_yy(k, 0), ``rz`` = G_xz(k, 0) (horizontal
  displacement along the wave vector per unit vertical traction), ``zr`` = G_zx(k, 0) = −``rz``. For elastic
  soil ``rz`` is purely imaginary; its static limit is +i(1−2ν)/(2Gk) (z up).

Method
------
Each layer and the half-space get an exact dynamic stiffness matrix at (k, ω) built from down- and up-going
P–SV waves, each normalised at the interface it leaves, so every exponential is e^{−ν h} with Re ν ≥ 0 (no
overflow for thick layers or high frequency). The S-wave column is replaced by the divided difference
(S − iP)/a_s, a_s = k − ν_s, which stays independent of the P column as ω → 0: the same formulas then give the
static (ω = 0) solution with its z·e^{−kz} terms, without a separate branch. The layer matrices are assembled
and condensed to the surface like finite elements (Kausel & Roësset 1981) and inverted.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from railvib.errors import InputError

__all__ = ["SurfaceGreen", "surface_green", "surface_green_xyz", "check_damped"]


class SurfaceGreen(NamedTuple):
    """Surface flexibilities in the cylindrical decomposition [m^3/N], arrays shaped like the broadcast input."""

    zz: np.ndarray
    rr: np.ndarray
    tt: np.ndarray
    rz: np.ndarray
    zr: np.ndarray


def check_damped(soil) -> None:
    """Raise InputError unless every layer has a damping ratio > 0."""
    for i, lay in enumerate(soil.all_layers):
        if not lay.damping_ratio > 0:
            key = f"layers[{i}].damping_ratio" if i < len(soil.layers) else "halfspace.damping_ratio"
            raise InputError("must be > 0 for the wavenumber integrals (e.g. 0.01): with undamped soil the "
                             "Rayleigh pole lies on the real integration path", key=key,
                             value=lay.damping_ratio, has_value=True)


def _material(layer, omega):
    """Complex μ*, ks², kp² and the (real) ratio κ = μ/(λ+2μ) = kp²/ks² for angular frequencies ``omega``."""
    sgn = np.sign(omega)
    mu = layer.shear_modulus * (1.0 + 2j * layer.damping_ratio * sgn)
    ks2 = layer.density * omega ** 2 / mu
    nu = layer.poisson_ratio
    kappa = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
    return mu, ks2, kappa * ks2, kappa


# 2×2 complex matrices are tuples (a00, a01, a10, a11) of arrays: elementwise algebra is much faster than
# batched LAPACK calls on tiny matrices.
def _mul(a, b):
    return (a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3],
            a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3])


def _inv(a):
    det = a[0] * a[3] - a[1] * a[2]
    return (a[3] / det, -a[1] / det, -a[2] / det, a[0] / det)


def _add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def _sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def _psv_consts(k, ks2, kp2, kappa):
    nup = np.sqrt(k * k - kp2)
    nus = np.sqrt(k * k - ks2)
    a_s = ks2 / (k + nus)                     # = k − ν_s without cancellation
    r = kappa * (k + nus) / (k + nup)         # = a_p / a_s, finite as ω → 0
    return nup, nus, a_s, r


def _psv_columns(k, nup, nus, a_s, r, ks2, mu, zeta):
    """Displacements U (rows x, z) and tractions S (rows τ_xz, τ_zz) of the down-going basis (P, Q) at depth
    ζ below the interface it is normalised at (z down inside this module)."""
    if np.all(zeta == 0):
        ep = es = 1.0
        d = 0.0
    else:
        ep = np.exp(-nup * zeta)
        es = np.exp(-nus * zeta)
        dnu = a_s * (1.0 - r)                 # = ν_p − ν_s
        x = dnu * zeta
        with np.errstate(all="ignore"):
            direct = (es - ep) / dnu
        # (e^{−ν_s ζ} − e^{−ν_p ζ})/(ν_p − ν_s) = ζ e^{−ν_p ζ} φ1(x), φ1 = expm1(x)/x, for small x
        series = ep * zeta * (1 + x / 2 * (1 + x / 3 * (1 + x / 4 * (1 + x / 5 * (1 + x / 6)))))
        d = np.where(np.abs(x) < 1e-2, series, direct)
    one_r = 1.0 - r
    kd = k * one_r * d
    u = (-1j * k * ep, kd - es, -nup * ep, -1j * (kd + r * ep))
    s = (2j * mu * k * nup * ep,
         mu * (-2.0 * k * kd + 2.0 * k * (es - r * ep) - a_s * es),
         mu * (2.0 * k * k - ks2) * ep,
         1j * mu * (2.0 * k * kd - 2.0 * a_s * kd - a_s * ep))
    return u, s


def _psv_halfspace(k, mat):
    mu, ks2, kp2, kappa = mat
    c = _psv_consts(k, ks2, kp2, kappa)
    u0, s0 = _psv_columns(k, *c, ks2, mu, 0.0)
    return tuple(-x for x in _mul(s0, _inv(u0)))


def _psv_layer(k, mat, h):
    """(K11, K12, K21, K22) of one layer (z down), via its mirror symmetry (even and odd wave fields)."""
    mu, ks2, kp2, kappa = mat
    c = _psv_consts(k, ks2, kp2, kappa)
    u0, s0 = _psv_columns(k, *c, ks2, mu, 0.0)
    uh, sh = _psv_columns(k, *c, ks2, mu, h)
    muh = (uh[0], uh[1], -uh[2], -uh[3])      # M·U(h), M = diag(1, −1): mirror of displacements
    nsh = (-sh[0], -sh[1], sh[2], sh[3])      # N·S(h), N = diag(−1, 1): mirror of tractions
    ke = tuple(-x for x in _mul(_add(s0, nsh), _inv(_add(u0, muh))))
    ko = tuple(-x for x in _mul(_sub(s0, nsh), _inv(_sub(u0, muh))))
    k11 = tuple((x + y) / 2 for x, y in zip(ke, ko))
    dd = tuple((x - y) / 2 for x, y in zip(ke, ko))
    k12 = (dd[0], -dd[1], dd[2], -dd[3])      # (Ke − Ko)/2 · M
    k21 = (k12[0], -k12[1], -k12[2], k12[3])  # M K12 M
    k22 = (k11[0], -k11[1], -k11[2], k11[3])  # M K11 M
    return k11, k12, k21, k22


def _sh_layer(k, mat, h):
    mu, ks2, _, _ = mat
    nus = np.sqrt(k * k - ks2)
    x = nus * h
    e1 = np.exp(-x)
    one_m = -np.expm1(-2.0 * x)
    kc = mu * nus * (1.0 + e1 * e1) / one_m
    ks = -mu * nus * 2.0 * e1 / one_m
    return kc, ks


def _flex(soil, k, omega, sh=True):
    """Surface flexibility (z DOWN): returns (Fxx, Fxz, Fzx, Fzz) and F_tt (or None). Broadcasts k, ω."""
    k, omega = np.broadcast_arrays(np.asarray(k), np.asarray(omega, dtype=float))
    k = k.astype(complex) if np.iscomplexobj(k) else k.astype(float)
    with np.errstate(all="ignore"):
        mats = [_material(lay, omega) for lay in soil.all_layers]
        kb = _psv_halfspace(k, mats[-1])
        for lay, mat in zip(soil.layers[::-1], mats[-2::-1]):
            k11, k12, k21, k22 = _psv_layer(k, mat, lay.thickness)
            kb = _sub(k11, _mul(_mul(k12, _inv(_add(k22, kb))), k21))
        f = _inv(kb)
        ftt = None
        if sh:
            mu, ks2, _, _ = mats[-1]
            kt = mu * np.sqrt(k * k - ks2)
            for lay, mat in zip(soil.layers[::-1], mats[-2::-1]):
                kc, ks = _sh_layer(k, mat, lay.thickness)
                kt = kc - ks * ks / (kc + kt)
            ftt = 1.0 / kt
    both0 = (k == 0) & (omega == 0)
    if np.any(both0):                          # static load of infinite extent: unbounded displacement
        f = tuple(np.where(both0, np.inf + 0j, x) for x in f)
        f = (f[0], np.where(both0, 0j, f[1]), np.where(both0, 0j, f[2]), f[3])
        if ftt is not None:
            ftt = np.where(both0, np.inf + 0j, ftt)
    return f, ftt


def _halfspace_zz_rz(layer, k, omega, rz=True):
    """F_zz (and F_rz, z up) of a homogeneous half-space only: fast path for the wavenumber integrals."""
    mu, ks2, kp2, kappa = _material(layer, omega)
    with np.errstate(all="ignore"):
        nup, nus, a_s, r = _psv_consts(k, ks2, kp2, kappa)
        # F = −U0 S0⁻¹ with U0 = [[−ik, −1], [−ν_p, −ir]], S0 = [[s00, s01], [s10, s11]]
        s00 = 2j * k * nup
        s01 = 2.0 * k * (1.0 - r) - a_s
        s10 = 2.0 * k * k - ks2
        s11 = -1j * a_s
        det = mu * (s00 * s11 - s01 * s10)
        fzz = (1j * r * s00 - nup * s01) / det
        if not rz:
            return fzz
        return fzz, (1j * k * s01 - s00) / det


def _halfspace_zz(layer, k, omega):
    """F_zz of a homogeneous half-space (fast path of the wavenumber integrals).

    F_zz = −k_s²ν_p/(μR), R = (2k² − k_s²)² − 4k²ν_pν_s (Rayleigh function). For k > 1.5|k_s| R loses digits to
    cancellation, so there R is rationalised: −R·(conjugate) = k_s²·P(k²) with the Rayleigh cubic
    P(K) = 16(1−κ)K³ + 8k_s²(2κ−3)K² + 8k_s⁴K − k_s⁶ (no cancellation, exact static limit).
    """
    mu, ks2, kp2, kappa = _material(layer, omega)
    with np.errstate(all="ignore"):
        kk = k * k
        nup = np.sqrt(kk - kp2)
        nus = np.sqrt(kk - ks2)
        q = 2.0 * kk - ks2
        four = 4.0 * kk * nup * nus
        direct = -ks2 * nup / (mu * (q * q - four))
        p = (((16.0 * (1.0 - kappa)) * kk + 8.0 * ks2 * (2.0 * kappa - 3.0)) * kk * kk
             + (8.0 * ks2 * ks2) * kk - ks2 ** 3)
        rat = nup * (four + q * q) / (mu * p)
        return np.where(kk < 2.25 * np.abs(ks2), direct, rat)


def _as_k(k, name="k"):
    k = np.asarray(k, dtype=float)
    if not np.all(np.isfinite(k)) or np.any(k < 0):
        raise InputError("wavenumbers must be finite and >= 0 [rad/m]", key=name,
                         value=float(k.min()) if k.size else None)
    return k


def _as_freq(freq_hz):
    f = np.asarray(freq_hz, dtype=float)
    if not np.all(np.isfinite(f)):
        raise InputError("frequencies must be finite [Hz]", key="freq_hz", value=freq_hz)
    return f


def surface_green(soil, k, freq_hz) -> SurfaceGreen:
    """Surface flexibilities of a layered half-space at horizontal wavenumber k and frequency f.

    Parameters
    ----------
    soil : railvib.models.Soil
        Every layer must have a damping ratio > 0.
    k : array_like
        Horizontal wavenumber magnitude [rad/m], >= 0.
    freq_hz : array_like
        Frequency [Hz]; broadcast against ``k`` (e.g. ``k[None, :]`` and ``f[:, None]`` give (n_f, n_k)).

    Returns
    -------
    SurfaceGreen
        ``zz, rr, tt, rz, zr`` [m^3/N], complex, shaped like the broadcast of k and f, such that
        ũ(k_x, k_y) = G(k_x, k_y) t̃(k_x, k_y) (see the module doc for axes and signs; z is up).
        At k = 0 and f = 0 together the static flexibility is unbounded: zz, rr, tt are inf, rz, zr 0.
    """
    check_damped(soil)
    k = _as_k(k)
    omega = 2.0 * np.pi * _as_freq(freq_hz)
    (fxx, fxz, fzx, fzz), ftt = _flex(soil, k, omega)
    return SurfaceGreen(zz=fzz, rr=fxx, tt=ftt, rz=-fxz, zr=-fzx)


def surface_green_xyz(soil, kx, ky, freq_hz) -> np.ndarray:
    """Cartesian surface flexibility tensor G_ij(k_x, k_y, f) [m^3/N], i, j over (x, y, z), z up.

    Parameters
    ----------
    soil : railvib.models.Soil
    kx, ky : array_like
        Wavenumbers [rad/m] (any sign), broadcast together and with ``freq_hz`` [Hz].

    Returns
    -------
    ndarray, complex, shape (..., 3, 3)
        ``G[..., i, j]``: displacement u_i per unit traction t_j. G_xx = (k_x²F_rr + k_y²F_tt)/k², G_xy =
        k_x k_y(F_rr − F_tt)/k², G_xz = (k_x/k)F_rz, G_zx = (k_x/k)F_zr, G_zz = F_zz, and so on.
    """
    kx = np.asarray(kx, dtype=float)
    ky = np.asarray(ky, dtype=float)
    if not (np.all(np.isfinite(kx)) and np.all(np.isfinite(ky))):
        raise InputError("wavenumbers must be finite [rad/m]", key="kx/ky")
    kx, ky, f = np.broadcast_arrays(kx, ky, _as_freq(freq_hz))
    k = np.hypot(kx, ky)
    g = surface_green(soil, k, f)
    with np.errstate(all="ignore"):
        c = np.where(k > 0, kx / np.where(k > 0, k, 1.0), 1.0)
        s = np.where(k > 0, ky / np.where(k > 0, k, 1.0), 0.0)
    out = np.empty(k.shape + (3, 3), dtype=complex)
    out[..., 0, 0] = c * c * g.rr + s * s * g.tt
    out[..., 1, 1] = s * s * g.rr + c * c * g.tt
    out[..., 0, 1] = out[..., 1, 0] = c * s * (g.rr - g.tt)
    out[..., 0, 2] = c * g.rz
    out[..., 1, 2] = s * g.rz
    out[..., 2, 0] = c * g.zr
    out[..., 2, 1] = s * g.zr
    out[..., 2, 2] = g.zz
    return out
