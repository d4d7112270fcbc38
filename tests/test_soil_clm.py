"""Foundation impedance (hand-computed numbers) and the CLM fit to the 2.5D soil."""
from __future__ import annotations

import math

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.models.soil import Layer, Soil
from railvib.models.track import Ballast, Pad, Rail, Sleepers, Track
from railvib.soil import clm_parameters, clm_stiffness, foundation_impedance
from railvib.soil.clm import clm_target, gazetas_start

HS = Layer(youngs_modulus=100e6, poisson_ratio=0.35, density=2000, damping_ratio=0.05)
HOM = Soil(name="paper", halfspace=HS)
TRACK = Track(name="ballast", type="ballast", gauge=1.435,
              rail=Rail(youngs_modulus=2.1e11, second_moment=3.09e-5, density=7850, area=7.69e-3),
              pad=Pad(stiffness_per_length=6.15e8, damping_per_length=1.2e4),
              sleepers=Sleepers(spacing=0.65, mass_per_length=461.5),
              ballast=Ballast(stiffness_per_length=1.3e8, damping_per_length=1.3e5, density=1700, height=0.3,
                              area=0.59, poisson_ratio=0.3))


def test_foundation_impedance_hand_computed():
    # G = 100e6 / (2·1.35) = 37.037037e6 Pa; A = 4 m²: K = 3.4·G·2 = 251.85185e6 N/m,
    # D = 1.6·4·√(37.037037e6·2000) = 6.4·272165.53 = 1741859.4 N s/m (the dimensionally consistent reading of
    # the paper's 1.6·√(GρA_f), see foundation_impedance)
    k, d = foundation_impedance(HOM, 4.0)
    assert k == pytest.approx(251.851852e6, rel=1e-8)
    assert d == pytest.approx(1741859.4, rel=1e-7)
    # uses the surface layer, not the half-space
    lay = Soil(name="l", layers=(HS.replace(youngs_modulus=27e6, thickness=2.0),), halfspace=HS)
    assert foundation_impedance(lay, 1.0)[0] == pytest.approx(3.4 * 10e6, rel=1e-12)
    for bad in (0.0, -2.0, float("nan")):
        with pytest.raises(InputError, match="area_m2"):
            foundation_impedance(HOM, bad)


def test_foundation_impedance_is_lysmers_analogue():
    # Lysmer: a rigid circular footing of radius r on a half-space has K = 4Gr/(1 − ν), C = 3.4r²√(Gρ)/(1 − ν).
    # For the same area and ν = 0.35 both of railvib's values must lie within 4 % of them.
    area = 2.25
    r = (area / math.pi) ** 0.5
    g, rho, nu = HOM.top.shear_modulus, HOM.top.density, HOM.top.poisson_ratio
    k, d = foundation_impedance(HOM, area)
    assert k / (4 * g * r / (1 - nu)) == pytest.approx(1.0, abs=0.04)
    assert d / (3.4 * r ** 2 * (g * rho) ** 0.5 / (1 - nu)) == pytest.approx(1.0, abs=0.04)
    # dimensions: doubling the footing area doubles the dashpot (a dashpot per unit area is ρ·C_La-like)
    assert foundation_impedance(HOM, 2 * area)[1] == pytest.approx(2 * d, rel=1e-12)


def test_gazetas_start_values():
    k_z, c_z = gazetas_start(HOM, 2.0, 0.5)      # half-sides B = 0.25, L = 1
    G, nu = HS.shear_modulus, 0.35
    assert k_z == pytest.approx(2 * G * 1.0 / (1 - nu) * (0.73 + 1.54 * 0.25 ** 0.75), rel=1e-12)
    assert c_z == pytest.approx(2000 * 3.4 * HS.shear_wave_speed / (math.pi * (1 - nu)) * 1.0, rel=1e-12)


@pytest.fixture(scope="module")
def fitted():
    return clm_parameters(HOM, TRACK)


def test_clm_fit_reproduces_the_soil_within_the_reported_error(fitted):
    p = fitted
    assert min(p.m_f, p.k_f, p.d_f, p.k_c, p.d_c) >= 0
    d = TRACK.sleepers.spacing
    f = np.array(p.freqs_hz)
    ky = np.linspace(0, math.pi / d, 17)
    # target recomputed here: d·K_s of a rigid interface of the track width (N = 1: rigid strip)
    target = clm_target(HOM, TRACK.width, d, ky, f)
    fit = clm_stiffness(p, ky, f)
    ratio = fit / target
    assert np.sqrt(np.mean((np.abs(ratio) - 1) ** 2)) == pytest.approx(p.err_abs, rel=1e-9)
    assert np.sqrt(np.mean(np.angle(ratio) ** 2)) == pytest.approx(p.err_phase, rel=1e-9)
    # the optimum: perturbing any parameter by ±5 % does not lower the fitted objective
    base = np.mean(np.abs(ratio - 1) ** 2)
    for name in ("m_f", "k_f", "d_f", "k_c", "d_c"):
        for fac in (0.95, 1.05):
            q = type(p)(**{**p.__dict__, name: getattr(p, name) * fac})
            assert np.mean(np.abs(clm_stiffness(q, ky, f) / target - 1) ** 2) >= base * (1 - 1e-9)
    # reported quality is what it is: a 5-parameter chain cannot follow the |k_y|-linear, hysteretic soil
    assert p.err_abs < 0.5 and p.err_phase < 0.5
    assert p.fit["frequency_range_hz"] == [1.0, 100.0]


def test_stiffer_soil_gives_stiffer_clm(fitted):
    stiff = Soil(name="stiff", halfspace=HS.replace(youngs_modulus=300e6))
    q = clm_parameters(stiff, TRACK)
    assert q.k_f > 1.5 * fitted.k_f
    assert q.k_c > fitted.k_c


def test_clm_bad_input():
    with pytest.raises(InputError, match="objective"):
        clm_parameters(HOM, TRACK, objective="magic")
    with pytest.raises(InputError, match="freqs_hz"):
        clm_parameters(HOM, TRACK, freqs_hz=[0.0, 1.0, 2.0])
