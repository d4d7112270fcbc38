"""The 2.5D machinery end to end: the radiated field of the interface elements (green_2p5d) against direct
quadrature and symmetry, and the point-load receptance against Boussinesq, the Rayleigh phase, and an
independent Hankel-transform evaluation of Lamb's problem."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, special

from railvib.errors import InputError
from railvib.models.soil import Layer, Soil
from railvib.soil import green_2p5d, point_load_response, surface_green
from railvib.soil.wavenumber import asymptote_coefficients

HS = Layer(youngs_modulus=100e6, poisson_ratio=0.35, density=2000, damping_ratio=0.05)
HOM = Soil(name="paper", halfspace=HS)
LAYERED = Soil(name="layered", layers=(
    Layer(youngs_modulus=2 * 1800 * 100.0 ** 2 * 1.4, poisson_ratio=0.4, density=1800, damping_ratio=0.05,
          thickness=3.0),), halfspace=Layer(youngs_modulus=2 * 2000 * 250.0 ** 2 * 1.33, poisson_ratio=0.33,
                                            density=2000, damping_ratio=0.03))


def lamb_hankel(soil, f, r):
    """u_z(r) = (1/2π)∫ G_zz(k) J0(kr) k dk by adaptive Gauss–Kronrod (scipy quad_vec), with the two-term
    static asymptote A/√(k²+c²) + B/(k²+c²)^{3/2} subtracted and added back in closed form
    (∫ k J0(kr)/√(k²+c²) dk = e^{−cr}/r, ∫ k J0(kr)/(k²+c²)^{3/2} dk = e^{−cr}/c)."""
    w = 2 * math.pi * f
    mu, ks2, a1, a3, _, _ = asymptote_coefficients(soil.top, w)
    c = abs(np.sqrt(ks2))
    A = a1 / mu
    B = a3 * ks2 / mu + A * c * c / 2

    def fun(k):
        g = surface_green(soil, k, f).zz
        return (g - A / np.sqrt(k * k + c * c) - B / (k * k + c * c) ** 1.5) * special.j0(k * r) * k / (2 * math.pi)
    speeds = sorted({v for lay in soil.all_layers
                     for v in (lay.compression_wave_speed, lay.shear_wave_speed, lay.rayleigh_wave_speed)})
    pts = sorted({0.0} | {w / v for v in speeds} | {0.9 * w / v for v in speeds} | {1.1 * w / v for v in speeds})
    kmax = 40 * w / soil.min_shear_wave_speed
    pts = [p for p in pts if p < kmax] + [kmax]
    tot = 0
    for a, b in zip(pts[:-1], pts[1:]):
        tot = tot + integrate.quad_vec(fun, a, b, epsrel=1e-9, epsabs=0, limit=4000)[0]
    return tot + (A * np.exp(-c * r) / r + B * np.exp(-c * r) / c) / (2 * math.pi)


def test_boussinesq_static_limit():
    r = np.array([5.0, 10.0, 20.0])
    u = point_load_response(HOM, [1e-4], r)[0]     # k_R·r ≈ 1e-4: quasi-static
    G, nu = HS.shear_modulus, HS.poisson_ratio
    mu_star = G * (1 + 2j * HS.damping_ratio)        # rate-independent damping: the static limit is (1−ν)/(2πG*r)
    np.testing.assert_allclose(u, (1 - nu) / (2 * math.pi * mu_star * r), rtol=2e-3)
    np.testing.assert_allclose(np.abs(u), (1 - nu) / (2 * math.pi * G * r), rtol=0.01)


def test_phase_follows_the_rayleigh_wave():
    f = 50.0
    r = np.linspace(20.0, 50.0, 31)
    u = point_load_response(HOM, [f], r)[0]
    phase = np.unwrap(np.angle(u))
    slope = np.polyfit(r, phase, 1)[0]
    assert -slope == pytest.approx(2 * math.pi * f / HS.rayleigh_wave_speed, rel=0.01)
    # geometric spreading √r and material damping e^{−ξ k_R r}
    amp = np.abs(u) * np.sqrt(r)
    decay = -np.polyfit(r, np.log(amp), 1)[0]
    assert decay == pytest.approx(HS.damping_ratio * 2 * math.pi * f / HS.rayleigh_wave_speed, rel=0.05)


def test_point_load_equals_lamb_hankel_transform():
    r = np.array([5.0, 10.0, 20.0, 50.0])
    freqs = [5.0, 20.0, 50.0, 80.0]
    u = point_load_response(HOM, freqs, r)
    for i, f in enumerate(freqs):
        ref = lamb_hankel(HOM, f, r)
        np.testing.assert_allclose(np.abs(u[i]), np.abs(ref), rtol=1e-3)
        np.testing.assert_allclose(u[i], ref, rtol=1e-3)


def test_layered_point_load_equals_hankel_transform():
    r = np.array([4.0, 12.0, 30.0])
    for f in (6.0, 40.0):
        u = point_load_response(LAYERED, [f], r)[0]
        np.testing.assert_allclose(u, lamb_hankel(LAYERED, f, r), rtol=1e-3)


def _direct_2p5d(soil, x, ky, f, xj, a):
    """(u_x, u_y, u_z) (n_x, N, 3) of unit tractions on elements of width a at x_j, by adaptive quadrature over
    k_x (scipy quad_vec) of the defining integral (1/2π)∫ G_iz(k_x, k_y) a·sinc(k_x a/2) e^{−ik_x(x − x_j)} dk_x."""
    w = 2 * math.pi * f
    X = (x[:, None] - xj[None, :])

    def fun(kx):
        k = math.hypot(kx, ky)
        g = surface_green(soil, k, f)
        s = a * np.sinc(kx * a / (2 * math.pi)) / math.pi
        return np.stack([-1j * (kx / k) * g.rz * s * np.sin(kx * X), (ky / k) * g.rz * s * np.cos(kx * X),
                         g.zz * s * np.cos(kx * X)], axis=-1)
    pts = sorted({0.0} | {math.sqrt(max((w / v) ** 2 - ky ** 2, 0)) for v in
                          (HS.rayleigh_wave_speed, HS.shear_wave_speed, HS.compression_wave_speed)})
    kmax = 200 * w / HS.shear_wave_speed
    tot = 0
    for lo, hi in zip(pts, pts[1:] + [kmax]):
        tot = tot + integrate.quad_vec(fun, lo, hi, epsrel=1e-8, epsabs=1e-20, limit=20000)[0]
    return tot


def test_green_2p5d_against_direct_quadrature():
    b, n, f = 2.0, 2, 30.0
    a = b / n
    xj = -b / 2 + a * (np.arange(n) + 0.5)
    ky = np.array([0.0, 0.7]) * 2 * math.pi * f / HS.shear_wave_speed
    x = np.array([-3.0, 6.0])
    g = green_2p5d(HOM, x, ky, f, b, n)
    for iy, kyv in enumerate(ky):
        ref = _direct_2p5d(HOM, x, kyv, f, xj, a)
        for c in range(3):
            np.testing.assert_allclose(g[iy, ..., c], ref[..., c], rtol=0, atol=2e-5 * np.abs(ref[..., 2]).max())


def test_green_2p5d_symmetry_and_parity():
    b, n, f = 1.967, 4, 25.0
    x = np.array([1.5, 4.0, 12.0])
    ky = np.array([-0.9, 0.0, 0.9])
    g = green_2p5d(LAYERED, np.concatenate([x, -x]), ky, f, b, n)
    gp, gm = g[:, :3], g[:, 3:]
    # mirror x → −x swaps element j with N−1−j: u_z, u_y even, u_x odd
    np.testing.assert_allclose(gm[..., ::-1, 2], gp[..., 2], rtol=1e-10)
    np.testing.assert_allclose(gm[..., ::-1, 1], gp[..., 1], rtol=1e-10, atol=1e-25)
    np.testing.assert_allclose(gm[..., ::-1, 0], -gp[..., 0], rtol=1e-10)
    # k_y → −k_y: u_z, u_x even; u_y odd (zero at k_y = 0)
    np.testing.assert_allclose(g[0, ..., 2], g[2, ..., 2], rtol=1e-12)
    np.testing.assert_allclose(g[0, ..., 0], g[2, ..., 0], rtol=1e-12)
    np.testing.assert_allclose(g[0, ..., 1], -g[2, ..., 1], rtol=1e-12)
    assert np.all(g[1, ..., 1] == 0)
    # per="force" divides by the element width
    gf = green_2p5d(LAYERED, x, ky, f, b, n, per="force")
    np.testing.assert_allclose(gf, gp * n / b, rtol=1e-14)


def test_integrating_green_2p5d_over_ky_gives_the_point_load():
    # an independent k_y quadrature (adaptive quad_vec) of the small-element 2.5D field reproduces the point load
    f, a = 20.0, 0.01
    r = np.array([6.0, 15.0])
    w = 2 * math.pi * f

    def fun(ky):
        return green_2p5d(HOM, r, [ky], f, a, 1, per="force")[0, :, 0, 2] / math.pi
    pts = [0.0, 0.9 * w / HS.compression_wave_speed, w / HS.compression_wave_speed, w / HS.shear_wave_speed,
           w / HS.rayleigh_wave_speed, 1.1 * w / HS.rayleigh_wave_speed, 2 * w / HS.shear_wave_speed, 8.0]
    tot = 0
    for lo, hi in zip(pts[:-1], pts[1:]):
        tot = tot + integrate.quad_vec(fun, lo, hi, epsrel=1e-7, epsabs=0, limit=400)[0]
    np.testing.assert_allclose(tot, point_load_response(HOM, [f], r, load_width=a)[0], rtol=1e-4)


def test_bad_input():
    with pytest.raises(InputError, match="footprint"):
        green_2p5d(HOM, [0.5], [0.0], 10.0, 2.0, 2)
    with pytest.raises(InputError, match="per"):
        green_2p5d(HOM, [3.0], [0.0], 10.0, 2.0, 2, per="newton")
    with pytest.raises(InputError):
        point_load_response(HOM, [0.0], [5.0])
    with pytest.raises(InputError):
        point_load_response(HOM, [5.0], [-1.0])


def test_green_2p5d_static_closed_forms():
    # f = 0: u_z(x, k_y) = (1−ν)/(πG)∫_elem K0(|k_y||x − x'|)dx'; at k_y = 0 the horizontal displacement of a
    # vertical line load of intensity P = t·a is the Flamant value (1−2ν)P/(4G)·sign(x) (outward for an upward load)
    G, nu = HS.shear_modulus, HS.poisson_ratio
    b, x = 2.0, np.array([-7.0, 1.0, 3.0])
    ky = np.array([0.0, 0.5, 2.0])
    g = green_2p5d(HOM, x, ky, 0.0, b, 1)[:, :, 0]
    np.testing.assert_allclose(g[0, :, 0], (1 - 2 * nu) * b / (4 * G) * np.sign(x), rtol=1e-7)
    assert np.all(np.isinf(g[0, :, 2]))
    for iy in (1, 2):
        kap = ky[iy]
        ref = np.array([integrate.quad(lambda s: special.k0(kap * abs(xv - s)), -b / 2, b / 2, limit=200)[0]
                        for xv in x]) * (1 - nu) / (math.pi * G)
        np.testing.assert_allclose(g[iy, :, 2], ref, rtol=0, atol=1e-7 * np.abs(ref).max())
