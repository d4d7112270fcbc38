"""Convergence of the source model: halving the time steps, doubling the rail elements per sleeper bay."""
import numpy as np
import pytest

import railvib
from railvib.models.defect import Defect
from railvib.source import simulate

VEH = railvib.load("vehicles/single_car")
TRACK = railvib.load("tracks/ballast")
SOIL = railvib.load("soils/homogeneous")
KW = dict(run_in=0.5, duration=0.1, visual=False)


@pytest.fixture(scope="module")
def base():
    d = Defect(name="np", type="negative_pulse", height=2e-3, length=0.5, position=0.0)
    return d, simulate(VEH, TRACK, SOIL, d, 120.0, **KW)


def test_halving_the_time_steps(base):
    d, r0 = base
    r1 = simulate(VEH, TRACK, SOIL, d, 120.0, dt=1e-4, dt_impact=1.25e-5, **KW)
    hit = [0, 1]                                   # the wheelsets that pass the defect in this window
    assert np.max(np.abs(r1.peak_force[hit] / r0.peak_force[hit] - 1)) < 0.01


def test_doubling_elements_per_bay(base):
    d, r0 = base
    r1 = simulate(VEH, TRACK, SOIL, d, 120.0, n_per_bay=8, **KW)
    hit = [0, 1]
    assert np.max(np.abs(r1.peak_force[hit] / r0.peak_force[hit] - 1)) < 0.01


def test_a_uniform_coarse_step_is_not_converged(base):
    """Why the fine step at the defect exists: 2e-4 s throughout misses the impact peak by several per cent."""
    d, r0 = base
    r2 = simulate(VEH, TRACK, SOIL, d, 120.0, dt_impact=None, **KW)
    assert np.max(np.abs(r2.peak_force[:2] / r0.peak_force[:2] - 1)) > 0.03
