"""KB_F(t), KB_Fmax and KB_FTm (DIN 4150-2, DIN 45669-1) against closed forms and printed values.

Closed form (derived in test_metrics_timedomain): a steady sine of velocity amplitude A [mm/s]
has, after the KB weighting and the exponential running r.m.s. with τ = 0.125 s,
KB_Fmax = (A/√2)·|H_KB(f)|·[1 + (1 + (4πfτ)²)^−½]^½ (the second term is the ripple).

Printed values, written here as data (DIN 45669-1:2010-09 with Corrigendum 1:2012-12):

* 6.2.3.12, reference conditions: a 1 mm/s sine at 16 Hz must show |v|max = 1.00 mm/s,
  KB_F = 0.667 (fluctuating by ±2 %), KB_Fmax = 0.680, KB_FTm = 0.680 (tolerance 4 %).
* Table 9, building range, 1 mm/s sine: (KB_F, KB_Fmax) at 1, 5.6, 31.5, 80 and 315 Hz.
  KB_F fluctuates; the printed value is its mean.
* Table 8 as Corrigendum 1 prints it: bursts of an 80 Hz sine once a second, KB_Fmax as a
  percentage of the continuous signal's KB_F.
"""
import math

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.metrics import kb_f, kb_fmax, kb_ftm, weighting

TAU = 0.125


def ramped_sine(f, fs, duration, amplitude_m_s=1e-3, ramp=1.0):
    """A sine raised over ``ramp`` seconds: an abrupt start would overshoot (see kb_f)."""
    t = np.arange(int(round(duration * fs))) / fs
    env = 0.5 * (1 - np.cos(np.pi * np.clip(t / ramp, 0, 1)))
    return t, amplitude_m_s * env * np.sin(2 * np.pi * f * t)


def kb_fmax_closed_form(f, amplitude_mm_s=1.0):
    ripple = 1 / math.sqrt(1 + (4 * math.pi * f * TAU) ** 2)
    return amplitude_mm_s / math.sqrt(2) * abs(weighting("KB", f)) * math.sqrt(1 + ripple)


@pytest.mark.parametrize("f", [1.0, 5.6, 8.0, 16.0, 31.5, 63.0])
def test_kb_fmax_of_steady_sines_closed_form(f):
    fs, amp = 2048.0, 2.5e-3  # 2.5 mm/s
    t, v = ramped_sine(f, fs, 6.0, amp)
    k = kb_f(v, fs)
    assert k[t > 3.0].max() == pytest.approx(kb_fmax_closed_form(f, 2.5), rel=1e-3)
    assert kb_fmax(v, fs) == pytest.approx(kb_fmax_closed_form(f, 2.5), rel=1e-3)


# DIN 45669-1 Table 9 and 6.2.3.12: frequency [Hz] -> (KB_F mean, KB_Fmax) for 1 mm/s.
DIN45669_TABLE9 = {1.0: (0.103, 0.130), 5.6: (0.500, 0.528), 16.0: (0.667, 0.680),
                   31.5: (0.693, 0.700), 80.0: (0.594, 0.597), 315.0: (0.071, 0.071)}


@pytest.mark.parametrize("f", sorted(DIN45669_TABLE9))
def test_din45669_table9_and_reference_indications(f):
    fs = 4096.0
    t, v = ramped_sine(f, fs, 8.0)
    k = kb_f(v, fs)[t > 4.0]
    kbf_mean, kbf_max = DIN45669_TABLE9[f]
    assert k.mean() == pytest.approx(kbf_mean, abs=1e-3)
    assert k.max() == pytest.approx(kbf_max, abs=1e-3)
    if f == 16.0:  # 6.2.3.12: |v|max 1.00 mm/s and KB_F within its ±2 % band
        assert np.max(np.abs(v)) * 1e3 == pytest.approx(1.00, abs=5e-3)
        assert (k.max() - k.min()) / k.mean() <= 0.04


# DIN 45669-1 Table 8 (Corrigendum 1:2012-12): burst duration [ms] -> KB_Fmax [%].
DIN45669_TABLE8 = [(None, 100.4), (800, 100.3), (400, 98.3), (200, 89.7), (100, 74.5),
                   (50, 57.6), (25, 42.7), (12.5, 30.9)]


def test_din45669_table8_burst_response():
    fs = 2560.0  # 32 samples per 80 Hz cycle: the bursts are whole cycles
    t = np.arange(int(20 * fs)) / fs
    carrier = 1e-3 * np.sin(2 * np.pi * 80.0 * t)
    continuous = kb_f(carrier, fs)[t > 4.0].mean()
    for duration_ms, percent in DIN45669_TABLE8:
        gate = 1.0 if duration_ms is None else (np.mod(t, 1.0) < duration_ms / 1e3 - 1e-9)
        shown = kb_f(carrier * gate, fs)[t > 4.0].max()
        # the table prints no tolerance: 0.6 points covers its rounding and the sampling of
        # the one- and two-cycle bursts
        assert 100 * shown / continuous == pytest.approx(percent, abs=0.6), duration_ms


def test_kb_ftm_of_a_steady_sine_equals_kb_fmax():
    fs = 1024.0
    t, v = ramped_sine(31.5, fs, 62.0)
    assert kb_ftm(v, fs) == pytest.approx(kb_fmax_closed_form(31.5), rel=2e-3)


def test_kb_ftm_counts_a_quiet_interval_as_zero():
    fs = 512.0
    t, v = ramped_sine(16.0, fs, 60.0)
    v = np.where(t < 25.0, v, 0.04 * v)  # second 30 s interval: KB_F ≈ 0.03 ≤ 0.1 → 0
    k1 = kb_f(v, fs)[: int(30 * fs)].max()
    assert kb_ftm(v, fs) == pytest.approx(k1 / math.sqrt(2), rel=1e-9)
    with pytest.raises(InputError, match="30"):
        kb_ftm(v[: int(20 * fs)], fs)


def test_kb_input_is_velocity_in_m_per_s_and_output_is_relative_to_1_mm_s():
    fs = 1024.0
    _, v = ramped_sine(16.0, fs, 5.0, amplitude_m_s=1e-3)
    assert kb_fmax(10 * v, fs) == pytest.approx(10 * kb_fmax(v, fs), rel=1e-12)
    assert 0.5 < kb_fmax(v, fs) < 1.0  # ~0.68, not 680 or 0.00068
    two = kb_fmax(np.column_stack([v, 2 * v]), fs)
    assert two.shape == (2,) and two[1] == pytest.approx(2 * two[0])
