"""Rayleigh dispersion (independent Kausel-matrix determinant) against the exact half-space root, its physical
limits, the poles of the layered Green's function (direct stiffness method), and optionally disba."""
from __future__ import annotations

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.models.soil import Layer, Soil, rayleigh_speed_ratio
from railvib.soil import rayleigh_dispersion, surface_green

HS = Layer(youngs_modulus=100e6, poisson_ratio=0.35, density=2000, damping_ratio=0.05)
SOFT_TOP = Soil(name="layered", layers=(
    Layer(youngs_modulus=2 * 1800 * 100.0 ** 2 * 1.4, poisson_ratio=0.4, density=1800, damping_ratio=0.05,
          thickness=3.0),), halfspace=Layer(youngs_modulus=2 * 2000 * 250.0 ** 2 * 1.33, poisson_ratio=0.33,
                                            density=2000, damping_ratio=0.03))
THREE = Soil(name="three", layers=(
    Layer(youngs_modulus=2 * 1900 * 150.0 ** 2 * 1.33, poisson_ratio=0.33, density=1900, damping_ratio=0.05,
          thickness=1.5),
    Layer(youngs_modulus=2 * 1750 * 110.0 ** 2 * 1.45, poisson_ratio=0.45, density=1750, damping_ratio=0.05,
          thickness=3.0),
    Layer(youngs_modulus=2 * 1950 * 220.0 ** 2 * 1.33, poisson_ratio=0.33, density=1950, damping_ratio=0.04,
          thickness=6.0)),
    halfspace=Layer(youngs_modulus=2 * 2100 * 400.0 ** 2 * 1.3, poisson_ratio=0.3, density=2100, damping_ratio=0.03))


def test_halfspace_is_nondispersive_at_the_rayleigh_speed():
    c = rayleigh_dispersion(Soil(name="h", halfspace=HS), [0.5, 10.0, 200.0], n_modes=2)
    np.testing.assert_allclose(c[:, 0], HS.shear_wave_speed * rayleigh_speed_ratio(0.35), rtol=1e-9)
    assert np.all(np.isnan(c[:, 1]))


def test_limits_of_the_fundamental_mode():
    c = rayleigh_dispersion(SOFT_TOP, [0.2, 400.0])[:, 0]
    assert c[0] == pytest.approx(SOFT_TOP.halfspace.rayleigh_wave_speed, rel=0.01)   # wavelength ≫ layer
    assert c[1] == pytest.approx(SOFT_TOP.layers[0].rayleigh_wave_speed, rel=1e-3)   # wavelength ≪ layer


@pytest.mark.parametrize("soil", [SOFT_TOP, THREE], ids=["soft_top", "three_layer"])
def test_poles_of_the_layered_green_function_lie_on_the_dispersion_curves(soil):
    low = Soil(name="low", layers=tuple(l.replace(damping_ratio=1e-3) for l in soil.layers),
               halfspace=soil.halfspace.replace(damping_ratio=1e-3))
    freqs = np.array([5.0, 20.0, 50.0])
    c = rayleigh_dispersion(soil, freqs, n_modes=3)
    n_checked = 0
    for f, cm in zip(freqs, c):
        w = 2 * np.pi * f
        k = np.linspace(w / soil.halfspace.shear_wave_speed * 1.0001, w / (0.8 * soil.min_shear_wave_speed), 200001)
        z = np.abs(surface_green(low, k, f).zz)
        pk = np.nonzero((z[1:-1] > z[:-2]) & (z[1:-1] > z[2:]))[0] + 1
        c_peaks = np.sort(w / k[pk])
        modes = cm[np.isfinite(cm)]
        assert c_peaks.size >= modes.size
        np.testing.assert_allclose(c_peaks[:modes.size], modes, rtol=1e-3)
        n_checked += modes.size
    assert n_checked >= 6


def test_against_disba_if_installed():
    disba = pytest.importorskip("disba")
    lay = THREE.all_layers
    thick = np.array([l.thickness or 0.0 for l in lay]) / 1e3            # km, last = half-space
    vp = np.array([l.compression_wave_speed for l in lay]) / 1e3
    vs = np.array([l.shear_wave_speed for l in lay]) / 1e3
    rho = np.array([l.density for l in lay]) / 1e3
    periods = 1.0 / np.array([50.0, 20.0, 8.0])
    pd = disba.PhaseDispersion(thick, vp, vs, rho)
    ref = pd(np.sort(periods), mode=0, wave="rayleigh").velocity * 1e3
    mine = rayleigh_dispersion(THREE, 1.0 / np.sort(periods))[:, 0]
    np.testing.assert_allclose(mine, ref, rtol=1e-4)


def test_bad_input():
    with pytest.raises(InputError):
        rayleigh_dispersion(SOFT_TOP, [0.0])
    with pytest.raises(InputError):
        rayleigh_dispersion(SOFT_TOP, [1.0], n_modes=0)
