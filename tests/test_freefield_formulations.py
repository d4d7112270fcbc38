"""Free-field formulations against exact time-domain answers.

With a frequency-independent Gaussian kernel H(y) = exp(−y²/2s²) (H̃(k_y) = s√(2π) exp(−s²k_y²/2)), the response
to forces g_k(t) on wheels at y_k + v·t is exactly u(y, t) = Σ_k g_k(t) H(y − y_k − v t) (moving loads) and
Σ_k g_k(t) H(y − y_d) (fixed defect). The wavenumber-domain implementations must reproduce these sums.
"""
from __future__ import annotations

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.freefield import (FreeField, check_window, fixed_defect_spectra, moving_load_spectra,
                               quasi_static_spectra, spectra_to_time, time_to_spectra)

S = 1.0  # kernel width [m]
DF, FMAX = 0.25, 250.0
FREQS = np.arange(int(FMAX / DF) + 1) * DF
N_T = 2 * (len(FREQS) - 1)
T = np.arange(N_T) / (2 * FMAX)
KY = np.linspace(0, 12 / S, 12001)  # linear interpolation error ~ (Δk)²/8·|H̃''| ≈ 3e-7


def kernel_y(y):
    return np.exp(-y ** 2 / (2 * S ** 2))


def kernel_ky(ky):
    return S * np.sqrt(2 * np.pi) * np.exp(-(S * ky) ** 2 / 2)


def h_tilde(n_x=1):
    return np.broadcast_to(kernel_ky(KY)[None, :, None], (len(FREQS), len(KY), n_x)).astype(complex)


def test_spectra_round_trip():
    rng = np.random.default_rng(1)
    g = rng.standard_normal((N_T, 3))
    f, spec = time_to_spectra(g, 2 * FMAX)
    assert np.allclose(f, FREQS)
    # the Nyquist bin of a random signal is not recoverable in general; compare band-limited
    g2 = spectra_to_time(spec, FREQS)
    spec[-1] = spec[-1].real
    assert np.allclose(spectra_to_time(spec, FREQS), g2)
    gp = np.fft.irfft(np.fft.rfft(g, axis=0)[:-1], n=N_T, axis=0)  # drop Nyquist
    spec2 = time_to_spectra(gp, 2 * FMAX)[1]
    assert np.allclose(spectra_to_time(spec2, FREQS), gp, atol=1e-12)


def test_quasi_static_load_travels_with_the_train():
    v = 30.0
    y0 = np.array([-20.0, -22.5, -40.0])  # wheel positions at t = 0 [m]
    P = np.array([1.0e5, 1.1e5, 0.9e5])
    y = np.array([0.0, 10.0, 35.0])
    spec = quasi_static_spectra(FREQS, P, y0, v, KY, h_tilde(), np.zeros(3, int), y)
    u = spectra_to_time(spec, FREQS)
    exact = sum(P[k] * kernel_y(y[None, :] - y0[k] - v * T[:, None]) for k in range(3))
    assert np.max(np.abs(u - exact)) < 1e-6 * np.max(np.abs(exact))
    # the peak at each receiver arrives when the first wheel passes it: travel with the train (+y)
    t_peak = T[np.argmax(np.abs(u), axis=0)]
    np.testing.assert_allclose(t_peak[1] - t_peak[0], 10.0 / v, atol=2 / (2 * FMAX))


def _wheel_forces(y0, v, yd, sigma_t=0.01, amp=2.0e4):
    """Dynamic force pulses, one per wheel, centred when the wheel is at the defect."""
    t_hit = (yd - y0) / v
    g = amp * np.exp(-((T[:, None] - t_hit[None, :]) ** 2) / (2 * sigma_t ** 2)) * \
        np.cos(2 * np.pi * 30 * (T[:, None] - t_hit[None, :]))
    return g, t_hit


@pytest.mark.parametrize("v", [15.0, 40.0])
def test_moving_load_equals_direct_time_domain_sum(v):
    y0 = np.array([-3.0, -5.56, -22.0, -24.56])
    yd = 0.0
    g, _ = _wheel_forces(y0, v, yd)
    fd = time_to_spectra(g, 2 * FMAX)[1]
    y = np.array([0.0, 2.0, -1.5])
    spec = moving_load_spectra(FREQS, fd, y0, v, KY, h_tilde(), np.zeros(3, int), y)
    u = spectra_to_time(spec, FREQS)
    exact = sum(g[:, [k]] * kernel_y(y[None, :] - y0[k] - v * T[:, None]) for k in range(len(y0)))
    err = np.max(np.abs(u - exact)) / np.max(np.abs(exact))
    assert err < 1e-4


def test_fixed_defect_equals_direct_sum_and_approaches_moving_at_low_speed():
    y0 = np.array([-3.0, -5.56])
    y = np.array([0.0, 1.0])
    h_def = np.broadcast_to(kernel_y(y - 0.0)[None, :], (len(FREQS), 2)).astype(complex)
    diffs = []
    speeds = (2.5, 5.0, 10.0)
    for v in speeds:
        g, _ = _wheel_forces(y0, v, 0.0)
        fd = time_to_spectra(g, 2 * FMAX)[1]
        u_fd = spectra_to_time(fixed_defect_spectra(fd, h_def), FREQS)
        exact_fd = g.sum(axis=1)[:, None] * kernel_y(y)[None, :]
        assert np.max(np.abs(u_fd - exact_fd)) < 1e-9 * np.max(np.abs(exact_fd))
        u_ml = spectra_to_time(moving_load_spectra(FREQS, fd, y0, v, KY, h_tilde(), np.zeros(2, int), y), FREQS)
        diffs.append(np.sqrt(np.mean((u_ml - u_fd) ** 2)) / np.sqrt(np.mean(u_fd ** 2)))
    # the error is the neglected wheel travel v·σ_t during the force pulse: first order in v, vanishing as v → 0
    assert diffs[0] < diffs[1] < diffs[2]
    np.testing.assert_allclose(np.array(diffs[1:]) / diffs[0], np.array(speeds[1:]) / speeds[0], rtol=0.1)


def test_freefield_derivatives_and_time_histories():
    rng = np.random.default_rng(2)
    disp = rng.standard_normal((len(FREQS), 2)) + 1j * rng.standard_normal((len(FREQS), 2))
    disp[0] = disp[0].real
    disp[-1] = 0
    ff = FreeField(FREQS, np.array([[5.0, 0.0], [10.0, 0.0]]), disp)
    u = ff.time_history("displacement")
    vel = ff.time_history("velocity")
    # spectral derivative = finite-difference derivative for a band-limited periodic signal (central difference
    # is second order: compare against the spectral derivative of the same samples via the exact formula)
    dudt = np.fft.irfft(1j * 2 * np.pi * np.fft.rfftfreq(N_T, 1 / (2 * FMAX))[:, None] *
                        np.fft.rfft(u, axis=0), n=N_T, axis=0)
    assert np.allclose(vel, dudt, atol=1e-9 * np.abs(vel).max())
    assert ff.fs == 2 * FMAX and len(ff.times) == N_T
    with pytest.raises(InputError, match="allowed"):
        ff.time_history("jerk")


def test_window_check():
    check_window(4.0, 0.2, 2.5, 50.0, 127.0)
    with pytest.raises(InputError, match="too short") as e:
        check_window(4.0, 0.2, 4.8, 50.0, 127.0)
    assert "df_hz" in str(e.value)


def test_callable_transfer_equals_array_transfer():
    v = 30.0
    y0 = np.array([-20.0, -22.5])
    y = np.array([0.0, 4.0])
    g, _ = _wheel_forces(y0, v, 0.0)
    fd = time_to_spectra(g, 2 * FMAX)[1]
    H = h_tilde()

    def h_of(j, k):
        return kernel_ky(k)[:, None].astype(complex)

    a = moving_load_spectra(FREQS, fd, y0, v, KY, H, np.zeros(2, int), y)
    b = moving_load_spectra(FREQS, fd, y0, v, KY[-1:], h_of, np.zeros(2, int), y)
    assert np.max(np.abs(a - b)) < 1e-6 * np.max(np.abs(a))
    P = np.array([1e5, 1e5])
    qa = quasi_static_spectra(FREQS, P, y0, v, KY, H, np.zeros(2, int), y)
    qb = quasi_static_spectra(FREQS, P, y0, v, KY[-1:], h_of, np.zeros(2, int), y)
    assert np.max(np.abs(qa - qb)) < 1e-6 * np.max(np.abs(qa))
