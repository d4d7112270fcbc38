"""Frequency weightings against the standards' published tables.

Sources of the reference numbers (written here as data, not computed by railvib):

* ISO 8041-1:2017, Annex B, Tables B.1 (Wb), B.2 (Wc), B.3 (Wd), B.4 (We), B.7 (Wj), B.8 (Wk),
  B.9 (Wm): the design-goal weighting factor and phase at the exact one-third-octave centres
  f = 10^(n/10) Hz, n = -10 ... 26, printed to 4 significant figures.
* ISO 8041-1:2017 Table 1: weighting factors at the reference frequency 100 rad/s.
* ISO 2631-1:1997 Table 3: Wk and Wd factors (x 1000, 3 significant figures) at the nominal
  one-third-octave frequencies 0.5 Hz to 80 Hz (the table is computed at the nominal values,
  Annex B of ISO 8041-1 at the exact ones).
* ISO 8041-1:2017 Tables 4 and 5: tolerance regions and limits of the frequency weighting
  (+12 %/-11 % between ft2 and ft3, +26 %/-21 % between ft1-ft2 and ft3-ft4).
* DIN 45669-1:2010-09, 5.2.3: KB = band limitation (2nd-order Butterworth high-pass 0.8 Hz,
  low-pass 100 Hz) x 1/(1 - j 5.6 Hz/f).

Tolerance used: railvib evaluates the defining formulae exactly, so against Annex B we demand
the print rounding (half a unit of the 4th significant figure), far inside the ISO 8041-1
Table 5 class tolerance; against ISO 2631-1 Table 3 one unit of its 3rd figure, and the
Table 5 tolerance for its one misprinted cell.
"""
import math

import numpy as np
import pytest
from scipy import signal as ssig

from railvib.errors import InputError
from railvib.metrics import (PARAMETERS, WEIGHTING_NAMES, apply_weighting, weighting,
                             weighting_decay_time)

N_BANDS = np.arange(-10, 27)
F_EXACT = 10.0 ** (N_BANDS / 10.0)

# ISO 8041-1:2017 Annex B, weighting factor column, n = -10 ... 26.
ANNEX_B_FACTOR = {
    "Wb": [0.02494, 0.03941, 0.06198, 0.09645, 0.1464, 0.2113, 0.2800, 0.3347, 0.3666, 0.3808,
           0.3853, 0.3864, 0.3916, 0.4168, 0.4960, 0.6653, 0.8850, 1.026, 1.054, 1.026, 0.9745,
           0.9042, 0.8144, 0.7088, 0.5973, 0.4906, 0.3950, 0.3118, 0.2389, 0.1734, 0.1154,
           0.06929, 0.03818, 0.01999, 0.01020, 0.005154, 0.002591],          # Table B.1
    "Wc": [0.06238, 0.09858, 0.1551, 0.2415, 0.3669, 0.5302, 0.7042, 0.8442, 0.9292, 0.9716,
           0.9910, 1.000, 1.006, 1.012, 1.017, 1.023, 1.024, 1.013, 0.9739, 0.8941, 0.7762,
           0.6425, 0.5166, 0.4098, 0.3236, 0.2549, 0.2002, 0.1557, 0.1182, 0.08538, 0.05665,
           0.03394, 0.01868, 0.009772, 0.004987, 0.002518, 0.001266],        # Table B.2
    "Wd": [0.06242, 0.09867, 0.1553, 0.2420, 0.3682, 0.5330, 0.7097, 0.8540, 0.9443, 0.9914,
           1.011, 1.007, 0.9707, 0.8913, 0.7733, 0.6398, 0.5143, 0.4081, 0.3226, 0.2550,
           0.2017, 0.1597, 0.1266, 0.1004, 0.07958, 0.06299, 0.04965, 0.03872, 0.02946,
           0.02130, 0.01414, 0.008478, 0.004668, 0.002442, 0.001246, 0.0006293,
           0.0003164],                                                        # Table B.3
    "We": [0.06252, 0.09893, 0.1560, 0.2435, 0.3715, 0.5394, 0.7198, 0.8635, 0.9389, 0.9423,
           0.8798, 0.7683, 0.6372, 0.5127, 0.4070, 0.3218, 0.2543, 0.2012, 0.1594, 0.1263,
           0.1002, 0.07954, 0.06314, 0.05011, 0.03975, 0.03147, 0.02481, 0.01935, 0.01473,
           0.01065, 0.007071, 0.004239, 0.002334, 0.001221, 0.0006232, 0.0003147,
           0.0001582],                                                        # Table B.4
    "Wj": [0.03099, 0.04897, 0.07703, 0.1199, 0.1821, 0.2630, 0.3489, 0.4176, 0.4585, 0.4776,
           0.4844, 0.4851, 0.4832, 0.4819, 0.4889, 0.5246, 0.6251, 0.7948, 0.9470, 1.016, 1.030,
           1.026, 1.019, 1.012, 1.006, 1.000, 0.9911, 0.9720, 0.9304, 0.8465, 0.7075, 0.5338,
           0.3700, 0.2437, 0.1565, 0.09951, 0.06297],                         # Table B.7
    "Wk": [0.03121, 0.04931, 0.07756, 0.1207, 0.1832, 0.2644, 0.3504, 0.4188, 0.4588, 0.4767,
           0.4825, 0.4846, 0.4935, 0.5308, 0.6335, 0.8071, 0.9648, 1.039, 1.054, 1.037, 0.9884,
           0.8989, 0.7743, 0.6373, 0.5103, 0.4031, 0.3160, 0.2451, 0.1857, 0.1339, 0.08873,
           0.05311, 0.02922, 0.01528, 0.007795, 0.003935, 0.001978],          # Table B.8
    "Wm": [0.01584, 0.02510, 0.03976, 0.06293, 0.09941, 0.1563, 0.2430, 0.3684, 0.5304, 0.7003,
           0.8329, 0.9071, 0.9342, 0.9319, 0.9101, 0.8721, 0.8184, 0.7498, 0.6692, 0.5819,
           0.4941, 0.4114, 0.3375, 0.2738, 0.2203, 0.1760, 0.1396, 0.1093, 0.08336, 0.06036,
           0.04013, 0.02407, 0.01326, 0.006937, 0.003541, 0.001788, 0.000899],  # Table B.9
}

# ISO 8041-1:2017 Annex B, phase column [degrees], n = -10 ... 26 (one continuous branch).
ANNEX_B_PHASE = {
    "Wb": [160.0, 154.5, 147.4, 138.1, 126.0, 110.7, 93.14, 75.73, 60.94, 49.84, 42.42, 38.51,
           38.27, 41.76, 46.57, 45.79, 34.64, 17.75, 1.77, -11.94, -24.56, -37.1, -49.93,
           -62.89, -75.75, -88.55, -101.7, -116.0, -132.2, -150.9, -171.3, -191.3, -208.5,
           -222.2, -232.8, -240.8, -247.1],
    "Wc": [158.8, 153.1, 145.6, 135.8, 123.0, 107.0, 88.38, 69.65, 53.11, 39.64, 28.88, 20.11,
           12.66, 5.957, -0.5318, -7.327, -15.0, -24.1, -34.91, -47.06, -59.37, -70.7, -80.61,
           -89.43, -97.78, -106.4, -115.9, -127.3, -141.2, -158.0, -177.0, -195.8, -212.1,
           -225.1, -235.0, -242.6, -248.5],
    "Wd": [157.6, 151.5, 143.6, 133.2, 119.8, 102.8, 83.11, 62.84, 44.21, 27.86, 13.09, -1.131,
           -15.55, -30.06, -43.71, -55.44, -64.89, -72.34, -78.34, -83.39, -87.9, -92.2, -96.59,
           -101.3, -106.8, -113.3, -121.3, -131.4, -144.4, -160.6, -179.0, -197.4, -213.4,
           -226.1, -235.8, -243.3, -249.0],
    "We": [155.9, 149.3, 140.8, 129.7, 115.1, 96.68, 74.87, 51.65, 29.04, 7.786, -11.85, -29.24,
           -43.67, -55.05, -63.83, -70.66, -76.11, -80.61, -84.51, -88.06, -91.49, -94.99,
           -98.77, -103.1, -108.1, -114.3, -122.1, -132.1, -145.0, -161.0, -179.3, -197.7,
           -213.6, -226.2, -236.0, -243.4, -249.1],
    "Wk": [159.8, 154.3, 147.1, 137.7, 125.4, 109.9, 92.2, 74.54, 59.44, 47.96, 40.06, 35.55,
           34.48, 36.45, 37.98, 32.73, 20.35, 6.309, -6.841, -19.73, -33.3, -47.62, -61.84,
           -75.03, -87.02, -98.35, -109.9, -122.7, -137.6, -155.2, -174.8, -194.1, -210.7,
           -224.0, -234.2, -241.9, -247.9],
    "Wm": [168.7, 165.7, 161.9, 157.1, 150.8, 142.8, 132.2, 118.6, 101.3, 81.4, 61.03, 42.49,
           26.56, 12.83, 0.5459, -10.89, -21.86, -32.52, -42.85, -52.73, -62.07, -70.84, -79.15,
           -87.25, -95.45, -104.2, -114.0, -125.7, -139.8, -156.9, -176.1, -195.1, -211.5,
           -224.6, -234.7, -242.3, -248.3],
}

# ISO 2631-1:1997 Table 3 (factor x 1000) at the nominal frequencies.
ISO2631_NOMINAL_HZ = [0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20,
                      25, 31.5, 40, 50, 63, 80]
ISO2631_TABLE3 = {
    "Wk": [418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988, 902, 768,
           636, 513, 405, 314, 246, 186, 132],
    "Wd": [853, 944, 992, 1011, 1008, 968, 890, 776, 642, 512, 409, 323, 253, 212, 161, 125,
           100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1],
}
# The Wd cell at 10 Hz prints 212 where the defining formula (and ISO 8041-1 Table B.3,
# 0.2017 at exactly 10 Hz) gives 202: a misprint inside the Table 5 tolerance.
ISO2631_MISPRINTS = {("Wd", 10)}

# ISO 8041-1:2017 Table 4: tolerance transition frequencies ft1..ft4 [Hz].
ISO8041_TABLE4 = {"Wm": (10 ** -0.3, 10 ** 0.1, 10 ** 1.8, 10 ** 2.2)}
ISO8041_TABLE4_WBV = (10 ** -0.6, 10 ** -0.2, 10 ** 1.8, 10 ** 2.2)  # Wb Wc Wd We Wj Wk


def iso8041_table5_limits(name, f):
    """ISO 8041-1:2017 Table 5: allowed (lower, upper) factor of the design goal at f."""
    ft1, ft2, ft3, ft4 = ISO8041_TABLE4.get(name, ISO8041_TABLE4_WBV)
    if ft2 <= f <= ft3:
        return 1 - 0.11, 1 + 0.12
    if ft1 < f < ft4:
        return 1 - 0.21, 1 + 0.26
    return 0.0, 1 + 0.26


def print_rounding(values, sig=4):
    """Half a unit of the last printed significant figure."""
    v = np.abs(np.asarray(values, dtype=float))
    return 0.5 * 10.0 ** (np.floor(np.log10(v)) - (sig - 1))


@pytest.mark.parametrize("name", sorted(ANNEX_B_FACTOR))
def test_factors_match_iso8041_annex_b(name):
    printed = np.array(ANNEX_B_FACTOR[name])
    got = np.abs(weighting(name, F_EXACT))
    assert np.all(np.abs(got - printed) <= print_rounding(printed) * 1.001), name


@pytest.mark.parametrize("name", sorted(ANNEX_B_PHASE))
def test_phases_match_iso8041_annex_b(name):
    printed = np.array(ANNEX_B_PHASE[name])
    got = np.degrees(np.angle(weighting(name, F_EXACT)))
    diff = (got - printed + 180.0) % 360.0 - 180.0
    assert np.all(np.abs(diff) <= print_rounding(printed) * 1.001 + 1e-6), (name, diff)


def test_reference_frequency_factors_of_iso8041_table1():
    f_ref = 100.0 / (2 * math.pi)  # 100 rad/s
    assert abs(weighting("Wc", f_ref)) == pytest.approx(0.5145, abs=5e-5)
    assert abs(weighting("Wd", f_ref)) == pytest.approx(0.1261, abs=5e-5)


@pytest.mark.parametrize("name", sorted(ISO2631_TABLE3))
def test_iso2631_1_table3_at_nominal_frequencies(name):
    for f, printed in zip(ISO2631_NOMINAL_HZ, ISO2631_TABLE3[name]):
        got = 1000 * abs(weighting(name, f))
        lo, hi = iso8041_table5_limits(name, f)
        assert lo * printed <= got <= hi * printed, (name, f)
        if (name, f) in ISO2631_MISPRINTS:
            assert abs(got / printed - 1) > 0.03  # the known misprint really is off
            continue
        # one unit of the 3rd figure: the table rounds loosely (Wk, 1.25 Hz: 484.55 printed 484)
        assert abs(got - printed) <= 2 * print_rounding([printed], sig=3)[0], (name, f)


def _zpk_from_table3(f1, f2, f3, f4, q4, f5, q5, f6, q6, k):
    """Poles, zeros and gain of the full rational weighting, from ISO 8041-1 Table 3 values.

    An independent code path: the weighting as one set of roots evaluated by scipy's freqs_zpk
    (no stage products of railvib), used only at double precision to check the stages.
    """
    w = lambda f: 2 * math.pi * f  # noqa: E731
    q1 = 1 / math.sqrt(2)
    zeros, poles, gain = [0.0, 0.0], [], k * w(f2) ** 2
    for fc in (f1, f2):
        poles += list(np.roots([1, w(fc) / q1, w(fc) ** 2]))
    if math.isfinite(f4):
        poles += list(np.roots([1, w(f4) / q4, w(f4) ** 2]))
        gain *= w(f4) ** 2
        if math.isfinite(f3):
            zeros.append(-w(f3))
            gain /= w(f3)
    if math.isfinite(f5):
        zeros += list(np.roots([1, w(f5) / q5, w(f5) ** 2]))
        poles += list(np.roots([1, w(f6) / q6, w(f6) ** 2]))
    return np.array(zeros), np.array(poles), gain


# ISO 8041-1:2017 Table 3 as printed (f1 f2 f3 f4 Q4 f5 Q5 f6 Q6 K).
TABLE3 = {
    "Wb": (0.4, 100, 16, 16, 0.55, 2.5, 0.9, 4, 0.95, 1.024),
    "Wc": (0.4, 100, 8, 8, 0.63, math.inf, 1, math.inf, 1, 1),
    "Wd": (0.4, 100, 2, 2, 0.63, math.inf, 1, math.inf, 1, 1),
    "We": (0.4, 100, 1, 1, 0.63, math.inf, 1, math.inf, 1, 1),
    "Wj": (0.4, 100, math.inf, math.inf, 1, 3.75, 0.91, 5.32, 0.91, 1),
    "Wk": (0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1),
    "Wm": (10 ** -0.1, 100, 1 / (0.028 * 2 * math.pi), 1 / (0.028 * 2 * math.pi), 0.5, math.inf,
           1, math.inf, 1, 1),
}


@pytest.mark.parametrize("name", sorted(TABLE3))
def test_stage_product_equals_rational_function_from_poles_and_zeros(name):
    p = PARAMETERS[name]
    got = (p.f1, p.f2, p.f3, p.f4, p.q4, p.f5, p.q5, p.f6, p.q6, p.k)
    assert got == pytest.approx(TABLE3[name])
    f = np.logspace(-2, 3, 200)
    z, pl, k = _zpk_from_table3(*TABLE3[name])
    _, ref = ssig.freqs_zpk(z, pl, k, worN=2 * np.pi * f)
    assert np.allclose(weighting(name, f), ref, rtol=1e-10, atol=0)


def test_names_are_case_insensitive_and_unknown_names_list_the_allowed():
    assert np.allclose(weighting("wm", [1.0, 10.0]), weighting("Wm", [1.0, 10.0]))
    with pytest.raises(InputError) as e:
        weighting("Wz", [1.0])
    for name in WEIGHTING_NAMES:
        assert name in str(e.value)
    with pytest.raises(InputError):
        apply_weighting(np.zeros(10), 100.0, "A")


def test_dc_is_zero_and_negative_frequencies_are_conjugates():
    for name in WEIGHTING_NAMES:
        assert weighting(name, 0.0) == 0
        f = np.array([0.3, 3.0, 30.0])
        assert np.allclose(weighting(name, -f), np.conj(weighting(name, f)))


# DIN 45669-1 KB -------------------------------------------------------------------------
def din45669_kb_magnitude(f):
    """DIN 45669-1:2010 5.2.3, written from the printed magnitude formula."""
    band = 1 / np.sqrt((1 + (0.8 / f) ** 4) * (1 + (f / 100.0) ** 4))
    return band / np.sqrt(1 + (5.6 / f) ** 2)


def test_kb_weighting_at_third_octave_frequencies():
    f = 10.0 ** (np.arange(0, 20) / 10)  # 1 Hz ... 80 Hz
    assert np.allclose(np.abs(weighting("KB", f)), din45669_kb_magnitude(f), rtol=1e-12)
    # the KB part alone, 1/sqrt(1 + (f0/f)^2), is 1/sqrt(2) at f0 = 5.6 Hz
    band = np.sqrt((1 + (0.8 / 5.6) ** 4) * (1 + (5.6 / 100) ** 4))
    kb_only = np.abs(weighting("KB", 5.6)) * band
    assert kb_only == pytest.approx(1 / math.sqrt(2), rel=1e-12)


def test_kb_band_limits_are_2nd_order_butterworth_at_0p8_and_100_hz():
    kb_part = lambda f: 1 / np.sqrt(1 + (5.6 / f) ** 2)  # noqa: E731
    band = lambda f: np.abs(weighting("KB", f)) / kb_part(f)  # noqa: E731
    assert 20 * np.log10(band(0.8)) == pytest.approx(-3.0103, abs=1e-3)
    assert 20 * np.log10(band(100.0)) == pytest.approx(-3.0103, abs=1e-3)
    # an octave outside each corner a 2nd-order Butterworth is down 10 lg(1 + 2^4) = 12.3 dB
    assert 20 * np.log10(band(0.4)) == pytest.approx(-12.304, abs=1e-2)
    assert 20 * np.log10(band(200.0)) == pytest.approx(-12.304, abs=1e-2)
    # and flat within 0.05 dB from 3 Hz to 30 Hz, the middle of the 1 Hz to 80 Hz range
    f = np.logspace(np.log10(3.0), np.log10(30.0), 50)
    assert np.all(np.abs(20 * np.log10(band(f))) < 0.05)


# apply_weighting ---------------------------------------------------------------------------
def _ramped_sine(f, fs, duration, ramp=1.0):
    t = np.arange(int(round(duration * fs))) / fs
    env = 0.5 * (1 - np.cos(np.pi * np.clip(t / ramp, 0, 1)))
    return t, env * np.sin(2 * np.pi * f * t)


@pytest.mark.parametrize("name,f,fs,duration", [
    ("Wm", 1.0, 256.0, 12.0), ("Wm", 8.0, 1000.0, 4.0), ("Wm", 63.0, 1000.0, 4.0),
    ("Wk", 5.0, 500.0, 6.0), ("Wb", 80.0, 250.0, 4.0), ("Wd", 2.0, 1000.0, 8.0),
    ("KB", 16.0, 1000.0, 4.0)])
def test_apply_weighting_gives_the_steady_state_gain_and_phase(name, f, fs, duration):
    t, x = _ramped_sine(f, fs, duration)
    y = apply_weighting(x, fs, name)
    h = weighting(name, f)
    mid = (t > duration - 2.0) & (t < duration - 1.0)  # settled, and away from the end
    # least-squares fit y = a sin + b cos over whole cycles around the middle
    basis = np.column_stack([np.sin(2 * np.pi * f * t[mid]), np.cos(2 * np.pi * f * t[mid])])
    a, b = np.linalg.lstsq(basis, y[mid], rcond=None)[0]
    assert math.hypot(a, b) == pytest.approx(abs(h), rel=1e-3)
    assert math.degrees(math.atan2(b, a)) == pytest.approx(math.degrees(np.angle(h)), abs=0.1)
    rms = np.sqrt(np.mean(y[mid] ** 2))
    assert rms == pytest.approx(abs(h) / math.sqrt(2), rel=2e-3)


def test_a_pulse_at_the_end_does_not_wrap_onto_the_start():
    fs, n = 1000.0, 2000
    t = np.arange(n) / fs
    x = np.exp(-0.5 * ((t - 1.95) / 0.002) ** 2)  # a pulse 50 ms before the end
    for name in ("Wk", "Wm", "KB"):
        y = apply_weighting(x, fs, name)
        assert np.max(np.abs(y[: int(1.9 * fs)])) < 1e-9 * np.max(np.abs(y)), name
    # the same multiplication without zero padding (circular) does leak: the test can fail
    spec = np.fft.rfft(x) * weighting("Wk", np.fft.rfftfreq(n, 1 / fs))
    circ = np.fft.irfft(spec, n)
    assert np.max(np.abs(circ[: int(0.5 * fs)])) > 1e-3 * np.max(np.abs(circ))


def test_weighting_is_causal_and_equals_a_longer_record():
    fs, n = 500.0, 1500
    t = np.arange(n) / fs
    x = np.exp(-0.5 * ((t - 1.5) / 0.01) ** 2)
    for name in ("Wb", "Wd", "Wm"):
        y = apply_weighting(x, fs, name)
        # nothing before the pulse arrives (a conjugated response would be anti-causal)
        assert np.max(np.abs(y[t < 1.4])) < 1e-9 * np.max(np.abs(y)), name
        long = apply_weighting(np.concatenate([x, np.zeros(20 * n)]), fs, name)[:n]
        assert np.allclose(y, long, rtol=0, atol=1e-12 * np.max(np.abs(y))), name


def test_two_dimensional_input_is_weighted_column_by_column():
    rng = np.random.default_rng(1)
    x = rng.standard_normal((800, 3))
    y = apply_weighting(x, 200.0, "Wm")
    assert y.shape == x.shape
    for j in range(3):
        assert np.allclose(y[:, j], apply_weighting(x[:, j], 200.0, "Wm"), atol=1e-13)


def test_padding_covers_the_slowest_pole():
    # Wk's slowest poles are the 0.4 Hz Butterworth pair, decay rate 2 pi 0.4 / sqrt(2) [1/s]
    sigma = 2 * math.pi * 0.4 / math.sqrt(2)
    assert weighting_decay_time("Wk") >= math.log(1e7) / sigma


def test_apply_weighting_rejects_bad_input():
    with pytest.raises(InputError):
        apply_weighting(np.zeros((4, 2, 2)), 100.0, "Wm")
    with pytest.raises(InputError):
        apply_weighting(np.array([0.0, np.nan]), 100.0, "Wm")
    with pytest.raises(InputError):
        apply_weighting(np.zeros(8), -1.0, "Wm")
