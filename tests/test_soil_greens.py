"""Surface Green's functions of the layered half-space: closed forms, layer stacks, an independent
implementation of Kausel's layer matrices, stability, the Rayleigh pole and the 3D rotation."""
from __future__ import annotations

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.models.soil import Layer, Soil, rayleigh_speed_ratio
from railvib.soil import surface_green, surface_green_xyz

HS = Layer(youngs_modulus=100e6, poisson_ratio=0.35, density=2000, damping_ratio=0.05)
HOM = Soil(name="paper", halfspace=HS)
LAYERED = Soil(name="two", layers=(
    Layer(youngs_modulus=40e6, poisson_ratio=0.3, density=1800, damping_ratio=0.04, thickness=2.5),
    Layer(youngs_modulus=150e6, poisson_ratio=0.4, density=1900, damping_ratio=0.03, thickness=4.0)),
    halfspace=Layer(youngs_modulus=400e6, poisson_ratio=0.28, density=2100, damping_ratio=0.02))


def test_static_halfspace_closed_form():
    # ω = 0: F_zz = F_rr = (1−ν)/(Gk), F_tt = 1/(Gk), F_rz = +i(1−2ν)/(2Gk) (z up; Boussinesq/Cerruti)
    k = np.array([1e-3, 0.1, 1.0, 37.0])
    g = surface_green(HOM, k, 0.0)
    G, nu = HS.shear_modulus, HS.poisson_ratio
    np.testing.assert_allclose(g.zz, (1 - nu) / (G * k), rtol=1e-12)
    np.testing.assert_allclose(g.rr, (1 - nu) / (G * k), rtol=1e-12)
    np.testing.assert_allclose(g.tt, 1 / (G * k), rtol=1e-12)
    np.testing.assert_allclose(g.rz, 1j * (1 - 2 * nu) / (2 * G * k), rtol=1e-12)
    np.testing.assert_allclose(g.zr, -g.rz, rtol=1e-12)


def test_low_frequency_tends_to_static():
    k = np.array([0.05, 0.5, 5.0])
    g0 = surface_green(HOM, k, 0.0)
    g1 = surface_green(HOM, k, 1e-4)            # hysteretic: μ* = μ(1 + 2iξ) for any ω > 0
    np.testing.assert_allclose(g1.zz, g0.zz / (1 + 2j * HS.damping_ratio), rtol=1e-8)


def test_static_layered_undamped_limit_continuity():
    # an elastic layered static solution equals the ω → 0 limit to round-off (no degeneracy at ω = 0)
    el = Soil(name="el", layers=tuple(l.replace(damping_ratio=1e-9) for l in LAYERED.layers),
              halfspace=LAYERED.halfspace.replace(damping_ratio=1e-9))
    k = np.array([0.02, 0.3, 3.0])
    a = surface_green(el, k, 0.0)
    b = surface_green(el, k, 1e-7)
    for name in a._fields:
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=1e-7)


def test_k0_one_dimensional_closed_forms():
    # k = 0: vertical = 1D P waves, horizontal = 1D S waves; half-space impedance ρC* and one layer over it
    f = 50.0
    w = 2 * np.pi * f
    mu = HS.shear_modulus * (1 + 2j * HS.damping_ratio)
    m = (HS.lame_lambda + 2 * HS.shear_modulus) * (1 + 2j * HS.damping_ratio)
    g = surface_green(HOM, 0.0, f)
    np.testing.assert_allclose(g.zz, 1 / (1j * w * np.sqrt(HS.density * m)), rtol=1e-12)
    np.testing.assert_allclose(g.rr, 1 / (1j * w * np.sqrt(HS.density * mu)), rtol=1e-12)
    np.testing.assert_allclose(g.tt, g.rr, rtol=1e-12)
    assert abs(g.rz) == 0
    # layer over half-space, 1D: K = Z·coth-type stiffness of the layer + half-space impedance, condensed
    one = Soil(name="1", layers=(LAYERED.layers[0],), halfspace=LAYERED.halfspace)
    lay, hs = one.layers[0], one.halfspace

    def one_d(modulus_fn):
        ml = modulus_fn(lay) * (1 + 2j * lay.damping_ratio)
        mh = modulus_fn(hs) * (1 + 2j * hs.damping_ratio)
        kl = w * np.sqrt(lay.density / ml)
        h = lay.thickness
        k11 = ml * kl / np.tan(kl * h)            # clamped–clamped 1D layer stiffness, cot/csc form
        k12 = -ml * kl / np.sin(kl * h)
        khs = 1j * w * np.sqrt(hs.density * mh)
        return 1 / (k11 - k12 ** 2 / (k11 + khs))
    g1 = surface_green(one, 0.0, f)
    np.testing.assert_allclose(g1.zz, one_d(lambda L: L.lame_lambda + 2 * L.shear_modulus), rtol=1e-10)
    np.testing.assert_allclose(g1.rr, one_d(lambda L: L.shear_modulus), rtol=1e-10)
    # and continuity k → 0
    g2 = surface_green(one, 1e-7, f)
    np.testing.assert_allclose(g2.zz, g1.zz, rtol=1e-9)
    np.testing.assert_allclose(g2.rr, g1.rr, rtol=1e-9)
    assert abs(g2.rz) < 1e-6 * abs(g2.zz)


@pytest.mark.parametrize("freq", [0.0, 3.0, 50.0, 400.0])
def test_stack_of_identical_layers_is_the_halfspace(freq):
    stack = Soil(name="stack", layers=tuple(HS.replace(thickness=h) for h in (2.0, 10.0, 30.0)), halfspace=HS)
    k = np.concatenate([[0.0], np.geomspace(1e-3, 200.0, 60)]) if freq else np.geomspace(1e-3, 200.0, 60)
    a = surface_green(HOM, k, freq)
    b = surface_green(stack, k, freq)
    for name in a._fields:
        x, y = getattr(a, name), getattr(b, name)
        scale = np.abs(x).max()
        assert np.max(np.abs(x - y)) <= 1e-10 * scale, name


def test_thick_layer_high_frequency_no_overflow():
    thick = Soil(name="thick", layers=(HS.replace(thickness=200.0),), halfspace=HS)
    k = np.linspace(0.0, 100 * 2 * np.pi * 500 / HS.shear_wave_speed, 301)
    a = surface_green(HOM, k, 500.0)
    b = surface_green(thick, k, 500.0)
    for name in a._fields:
        y = getattr(b, name)
        assert np.all(np.isfinite(y)), name
        np.testing.assert_allclose(y, getattr(a, name), rtol=1e-10, atol=1e-10 * np.abs(getattr(a, name)).max())
    # different materials, 200 m layer, 500 Hz: still finite
    c = surface_green(Soil(name="t2", layers=(LAYERED.layers[0].replace(thickness=200.0),), halfspace=HS), k, 500.0)
    assert all(np.all(np.isfinite(getattr(c, n))) for n in c._fields)


def _kausel_layered(soil, k, omega):
    """Independent implementation of the layer and half-space matrices of Kausel (2006), as quoted in the
    design note: DOFs (u_x, i·u_z) (z down), real symmetric for elastic soil; plain cosh/sinh (moderate kh)."""
    n = 2 * (len(soil.layers) + 1)
    kg = np.zeros((n, n), dtype=complex)
    for i, lay in enumerate(soil.all_layers):
        G = lay.shear_modulus * (1 + 2j * lay.damping_ratio)
        M = (lay.lame_lambda + 2 * lay.shear_modulus) * (1 + 2j * lay.damping_ratio)
        cs, cp = np.sqrt(G / lay.density), np.sqrt(M / lay.density)
        p = np.sqrt(1 - (omega / (k * cp)) ** 2)
        s = np.sqrt(1 - (omega / (k * cs)) ** 2)
        if lay.thickness is None:
            blk = 2 * k * G * ((1 - s * s) / (2 * (1 - p * s)) * np.array([[p, -1], [-1, s]])
                               + np.array([[0, 1], [1, 0]]))
            kg[2 * i:2 * i + 2, 2 * i:2 * i + 2] += blk
            continue
        h = lay.thickness
        S1, S2 = k * G * (1 - s * s), k * G * (1 + s * s)
        Cp, Sp, Cs, Ss = np.cosh(k * p * h), np.sinh(k * p * h), np.cosh(k * s * h), np.sinh(k * s * h)
        D = 2 * (1 - Cp * Cs) + (1 / (p * s) + p * s) * Sp * Ss
        k11 = S1 * (Cp * Ss - p * s * Sp * Cs) / (s * D)
        k22 = S1 * (Sp * Cs - p * s * Cp * Ss) / (p * D)
        k12 = S1 * (1 - Cp * Cs + p * s * Sp * Ss) / D + S2
        K11 = np.array([[k11, k12], [k12, k22]])
        K22 = np.array([[k11, -k12], [-k12, k22]])
        K12 = S1 / D * np.array([[(p * s * Sp - Ss) / s, Cp - Cs], [-(Cp - Cs), (p * s * Ss - Sp) / p]])
        sl = slice(2 * i, 2 * i + 4)
        kg[sl, sl] += np.block([[K11, K12], [K12.T, K22]])
    f = np.linalg.inv(kg)[:2, :2]
    return f


@pytest.mark.parametrize("freq", [2.0, 20.0, 80.0])
def test_layered_against_kausel_closed_form_matrices(freq):
    omega = 2 * np.pi * freq
    ks_top = omega / LAYERED.top.shear_wave_speed
    # k/ks ≤ 6: the plain cosh/sinh reference loses ~(k/ks)⁴ digits to cancellation in D beyond that
    for k in ks_top * np.array([0.3, 0.9, 1.4, 3.0, 6.0]):
        fk = _kausel_layered(LAYERED, k, omega)
        g = surface_green(LAYERED, k, freq)
        # DOF map: Kausel (u_x, i·u_z), z down  ->  ours: zz = F22, rr = F11, rz(z up) = −F_xz(z down) = −i·F12
        np.testing.assert_allclose(g.zz, fk[1, 1], rtol=1e-9)
        np.testing.assert_allclose(g.rr, fk[0, 0], rtol=1e-9)
        np.testing.assert_allclose(g.rz, -1j * fk[0, 1], rtol=1e-9)
        np.testing.assert_allclose(g.zr, 1j * fk[1, 0], rtol=1e-9)


def test_rayleigh_pole_of_the_halfspace():
    # at small damping |G_zz(k)| peaks at the Rayleigh wavenumber ω/C_R, C_R from the exact Rayleigh root
    soil = Soil(name="lowdamp", halfspace=HS.replace(damping_ratio=1e-4))
    f = 40.0
    ks = 2 * np.pi * f / HS.shear_wave_speed
    k = np.linspace(1.0, 1.2, 200001) * ks
    i = np.argmax(np.abs(surface_green(soil, k, f).zz))
    ratio = 2 * np.pi * f / k[i] / HS.shear_wave_speed
    assert ratio == pytest.approx(rayleigh_speed_ratio(HS.poisson_ratio), rel=2e-5)


def test_cartesian_rotation_and_reciprocity():
    kx = np.array([0.7, -1.3, 0.0, 2.0])
    ky = np.array([0.4, 0.9, -1.1, 0.0])
    f = 30.0
    g = surface_green_xyz(LAYERED, kx, ky, f)
    gm = surface_green_xyz(LAYERED, -kx, -ky, f)
    # reciprocity: G_ij(k) = G_ji(−k)
    np.testing.assert_allclose(g, np.swapaxes(gm, -1, -2), rtol=1e-12, atol=1e-22)
    c = surface_green(LAYERED, np.hypot(kx, ky), f)
    np.testing.assert_allclose(g[..., 2, 2], c.zz, rtol=1e-14)
    # wave vector along x: xx = rr, yy = tt; along y: xx = tt
    np.testing.assert_allclose(g[3, 0, 0], c.rr[3], rtol=1e-14)
    np.testing.assert_allclose(g[3, 1, 1], c.tt[3], rtol=1e-14)
    np.testing.assert_allclose(g[2, 0, 0], c.tt[2], rtol=1e-14)
    np.testing.assert_allclose(g[2, 1, 2], -c.rz[2], rtol=1e-14)   # k along −y
    # trace invariance under rotation of the horizontal axes
    np.testing.assert_allclose(g[..., 0, 0] + g[..., 1, 1], c.rr + c.tt, rtol=1e-12)


def test_vectorised_over_frequency():
    k = np.linspace(0.0, 5.0, 7)
    f = np.array([0.0, 10.0, 60.0])
    g = surface_green(LAYERED, k[None, :], f[:, None])
    assert g.zz.shape == (3, 7)
    for i, fi in enumerate(f):
        np.testing.assert_array_equal(g.zz[i], surface_green(LAYERED, k, fi).zz)
    assert np.isinf(g.zz[0, 0])   # static load of infinite extent


def test_undamped_soil_and_bad_input_rejected():
    with pytest.raises(InputError, match="damping"):
        surface_green(Soil(name="u", halfspace=HS.replace(damping_ratio=0.0)), 1.0, 10.0)
    with pytest.raises(InputError, match=r"layers\[0\]"):
        surface_green(Soil(name="u", layers=(HS.replace(damping_ratio=0.0, thickness=1.0),), halfspace=HS), 1.0, 10.0)
    with pytest.raises(InputError):
        surface_green(HOM, -1.0, 10.0)
