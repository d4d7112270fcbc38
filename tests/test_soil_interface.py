"""Flat track–soil interface (Galerkin BE): rigid-strip formula by an independent quadrature, convergence in N
and in the k_x rule, symmetry, reciprocity, parity in k_y, the layered table, the static case."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from railvib.errors import InputError
from railvib.models.soil import Layer, Soil
from railvib.soil import interface_flexibility, interface_stiffness, surface_green

HS = Layer(youngs_modulus=100e6, poisson_ratio=0.35, density=2000, damping_ratio=0.05)
HOM = Soil(name="paper", halfspace=HS)
LAYERED = Soil(name="layered", layers=(
    Layer(youngs_modulus=2 * 1800 * 100.0 ** 2 * 1.4, poisson_ratio=0.4, density=1800, damping_ratio=0.05,
          thickness=3.0),), halfspace=Layer(youngs_modulus=2 * 2000 * 250.0 ** 2 * 1.33, poisson_ratio=0.33,
                                            density=2000, damping_ratio=0.03))
B = 0.59 / 0.3        # ballast mean width of the paper's track [m]


def _strip_quad(soil, b, ky, f):
    """K_s of the rigid strip, 2π / ∫ G_zz(k_x, k_y) sinc²(k_x b/2) dk_x, with adaptive quadrature (scipy quad)
    on the real axis, break points at the Rayleigh/shear/compression wavenumbers, and the 1/k tail in closed form."""
    w = 2 * math.pi * f
    top = soil.top

    def g(kx):
        return complex(surface_green(soil, math.hypot(kx, ky), f).zz) * np.sinc(kx * b / (2 * math.pi)) ** 2

    speeds = [lay.rayleigh_wave_speed for lay in soil.all_layers] + \
             [lay.shear_wave_speed for lay in soil.all_layers] + [lay.compression_wave_speed for lay in soil.all_layers]
    pts = sorted({math.sqrt(max((w / c) ** 2 - ky ** 2, 0.0)) for c in speeds} | {0.0})
    kmax = max(200 * w / soil.min_shear_wave_speed, 400.0 / b)
    edges = pts + [kmax]
    tot = 0j
    for a, c in zip(edges[:-1], edges[1:]):
        if c <= a:
            continue
        tot += integrate.quad(lambda x: g(x).real, a, c, limit=4000, epsabs=0, epsrel=1e-11)[0]
        tot += 1j * integrate.quad(lambda x: g(x).imag, a, c, limit=4000, epsabs=0, epsrel=1e-11)[0]
    mu = top.shear_modulus * (1 + 2j * top.damping_ratio * np.sign(f))
    # tail: G ~ (1−ν)/(μk), sinc² ~ 2/(k b)² on average
    tot += (1 - top.poisson_ratio) / mu * 1.0 / (b ** 2 * kmax ** 2)
    return 2 * math.pi / (2 * tot)


@pytest.mark.parametrize("soil,f", [(HOM, 5.0), (HOM, 50.0), (HOM, 150.0), (LAYERED, 20.0)])
def test_rigid_strip_equals_independent_quadrature(soil, f):
    ks = 2 * math.pi * f / soil.min_shear_wave_speed
    ky = np.array([0.0, 0.6, 1.05, 2.0]) * ks
    k = interface_stiffness(soil, B, 1, ky, f)[:, 0, 0]
    ref = np.array([_strip_quad(soil, B, kyv, f) for kyv in ky])
    np.testing.assert_allclose(k, ref, rtol=2e-6)


def test_static_strip_equals_independent_quadrature():
    ky = np.array([0.2, 1.0, 5.0])
    k = interface_stiffness(HOM, B, 1, ky, 0.0)[:, 0, 0]
    ref = np.array([_strip_quad(HOM, B, kyv, 0.0) for kyv in ky])
    np.testing.assert_allclose(k, ref, rtol=2e-6)
    # no static resistance of the 2D (k_y = 0) problem
    assert interface_stiffness(HOM, B, 1, [0.0], 0.0)[0, 0, 0] == 0


def test_kx_rule_converged():
    ky = np.linspace(0, 3, 7) * 2 * math.pi * 50 / HS.shear_wave_speed
    for soil in (HOM, LAYERED):
        a = interface_flexibility(soil, B, 6, ky, 50.0)
        b = interface_flexibility(soil, B, 6, ky, 50.0, c_band=0.6, kmax_factor=60.0, table=False)
        assert np.max(np.abs(a - b)) < 1e-7 * np.max(np.abs(b))


def test_converges_with_number_of_elements():
    f = 50.0
    ky = np.array([0.0, 1.0, 2.0, 3.0]) * 2 * math.pi * f / HS.shear_wave_speed

    def rigid(n):
        k = interface_stiffness(HOM, B, n, ky, f)
        u = interface_flexibility(HOM, B, n, ky, f)
        a = B / n
        x = -B / 2 + a * (np.arange(n) + 0.5)
        ones = np.ones(n)
        idx = np.abs(np.arange(n)[:, None] - np.arange(n)[None, :])
        # mean displacement under a uniform unit traction: Σ_ij Û_ij / b² (smooth traction: fast convergence)
        flex = u[:, idx].sum(axis=(1, 2)) / B ** 2
        return np.einsum("i,kij,j->k", ones, k, ones), np.einsum("i,kij,j->k", x, k, x), flex
    v8, r8, u8 = rigid(8)
    v16, r16, u16 = rigid(16)
    v32, r32, u32 = rigid(32)
    # uniform-pressure strip: independent of N up to round-off (the Galerkin rule is exact for it)
    np.testing.assert_allclose(u16, u8, rtol=1e-9)
    # rigid strip (vertical, rocking): the traction has 1/√ edge singularities, so constant elements converge at
    # first order: each doubling halves the change; N = 8 → 16 changes < 2 % (< 1 % for k_y ≥ 2 k_s)
    d1, d2 = np.abs(v16 / v8 - 1), np.abs(v32 / v16 - 1)
    assert np.max(d1) < 0.02 and np.max(d1[2:]) < 0.01
    np.testing.assert_allclose(d2[:2] / d1[:2], 0.5, atol=0.15)     # asymptotic rate (k_y ≤ k_s)
    assert np.all(d2 < d1)
    # rocking (x·K·x, more weight at the edges) converges at the same first order, with a larger constant
    e1, e2 = np.abs(r16 / r8 - 1), np.abs(r32 / r16 - 1)
    assert np.max(e1) < 0.07
    np.testing.assert_allclose(e2 / e1, 0.5, atol=0.15)
    # Richardson extrapolation from N = 16, 32: N = 32 is within 1 % of the limit
    v_inf = 2 * v32 - v16
    assert np.max(np.abs(v32 / v_inf - 1)) < 0.01


def test_symmetry_reciprocity_and_parity():
    f = 30.0
    ky = np.array([-1.7, -0.4, 0.0, 0.4, 1.7])
    k = interface_stiffness(LAYERED, B, 5, ky, f)
    np.testing.assert_allclose(k, np.swapaxes(k, 1, 2), rtol=1e-12, atol=0)          # reciprocity
    np.testing.assert_allclose(k, k[:, ::-1, ::-1], rtol=1e-12, atol=0)              # mirror x → −x
    np.testing.assert_allclose(k[:2], k[[4, 3]], rtol=0, atol=0)                       # even in k_y
    assert k.shape == (5, 5, 5)
    # a positive-definite real part at low frequency (static-like) and radiation damping (Im > 0)
    k1 = interface_stiffness(HOM, B, 1, [0.5], 5.0)[0, 0, 0]
    assert k1.real > 0 and k1.imag > 0


def test_single_element_uses_averaged_compatibility():
    # N = 1: K = b² / Û with Û = (1/π)∫ b² sinc² G dk_x; the flexibility row is that scalar
    u = interface_flexibility(HOM, B, 1, [0.3], 20.0)[0, 0]
    k = interface_stiffness(HOM, B, 1, [0.3], 20.0)[0, 0, 0]
    assert k == pytest.approx(B ** 2 / u, rel=1e-14)


def test_bad_input():
    with pytest.raises(InputError, match="width_m"):
        interface_stiffness(HOM, -1.0, 2, [0.0], 10.0)
    with pytest.raises(InputError, match="n_elements"):
        interface_stiffness(HOM, 2.0, 0, [0.0], 10.0)
    with pytest.raises(InputError, match="freq_hz"):
        interface_stiffness(HOM, 2.0, 2, [0.0], [10.0, 20.0])
    with pytest.raises(InputError, match="damping"):
        interface_stiffness(Soil(name="u", halfspace=HS.replace(damping_ratio=0.0)), 2.0, 2, [0.0], 10.0)
