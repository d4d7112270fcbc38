"""Running r.m.s., MTVV, VDV, PPV and VdB: closed forms and ISO 8041-1 reference indications.

Closed forms derived here (steady sine a(t) = A sin ωt, ω = 2πf, r.m.s. a = A/√2):

* linear running mean square over [t0 − τ, t0]:
  a²[1 − cos(2ωt0 − ωτ)·sin(ωτ)/(ωτ)], so MTVV = a·[1 + |sin 2πfτ|/(2πfτ)]^½
  (exactly a when fτ is a multiple of ½);
* exponential, steady state: (1/τ)∫_0^∞ A² sin²(ω(t0 − u)) e^{−u/τ} du
  = a²[1 − Re(e^{2jωt0}/(1 + 2jωτ))], so MTVV = a·[1 + (1 + (4πfτ)²)^−½]^½;
* VDV over T = whole half-periods: ∫ A⁴ sin⁴ = 3A⁴T/8, so VDV = A·(3T/8)^¼ = a·(1.5T)^¼.

Reference indications from the standards, written here as data:

* ISO 8041-1:2017 Table 6 and Figure 3 (test signal: saw-tooth bursts of 100 rad/s, amplitude
  1 m/s², rising from an upward zero crossing; N = 1, 2, 4, 8 or 16 cycles starting at 1 s and
  repeated every 10 s in a 60 s record; "continuous" fills the record from t = 0) and Table 8
  (r.m.s., VDV, MTVV linear and exponential, τ = 1 s, of the weighted signal; tolerance
  10 % and 12 % for the VDV). The Wm rows with bursts are those of ISO 8041-2:2021 Table 8.
* ISO 8041-1:2017 Table 10 (linear) and Table 11 (exponential): time for the running r.m.s.
  to fall to 10 % of its steady value after the signal stops.
"""
import math

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.metrics import (VDB_REF_M_S, apply_weighting, mtvv, ppv, pvs, running_rms, vdb, vdv,
                             vdv_total,
                             weighting)


def sine(f, fs, duration, amplitude=1.0, phase=0.0):
    t = np.arange(int(round(duration * fs))) / fs
    return t, amplitude * np.sin(2 * np.pi * f * t + phase)


@pytest.mark.parametrize("f,tau", [(1.3, 1.0), (0.7, 1.0), (2.2, 0.5), (3.0, 0.5), (5.0, 1.0),
                                   (0.45, 1.0)])
def test_linear_mtvv_of_a_steady_sine(f, tau):
    fs, a_amp = 2000.0, 2.0
    _, x = sine(f, fs, 12.0, a_amp)
    wt = 2 * np.pi * f * tau
    expected = a_amp / math.sqrt(2) * math.sqrt(1 + abs(math.sin(wt)) / wt)
    assert mtvv(x, fs, None, tau, "linear") == pytest.approx(expected, rel=1e-3)
    if (2 * f * tau) % 1 == 0:  # f·tau a multiple of 1/2: the running r.m.s. is flat
        r = running_rms(x, fs, tau)[int(tau * fs) + 1:]
        assert np.ptp(r) < 1e-6 * a_amp


@pytest.mark.parametrize("f,tau", [(0.5, 1.0), (2.0, 1.0), (1.0, 0.125), (8.0, 0.125)])
def test_exponential_running_rms_of_a_steady_sine(f, tau):
    fs, a_amp, duration = 2000.0, 1.5, 16 * tau + 4.0 / f
    _, x = sine(f, fs, duration, a_amp)
    r = running_rms(x, fs, tau, "exponential")
    settled = r[-int(2.0 / f * fs):]  # two periods at the end, after 16 τ
    ripple = 1 / math.sqrt(1 + (4 * np.pi * f * tau) ** 2)
    a = a_amp / math.sqrt(2)
    assert settled.max() == pytest.approx(a * math.sqrt(1 + ripple), rel=1e-3)
    assert settled.min() == pytest.approx(a * math.sqrt(1 - ripple), rel=1e-3)
    assert mtvv(x, fs, None, tau, "exponential") == pytest.approx(a * math.sqrt(1 + ripple),
                                                                   rel=1e-3)


def test_mtvv_applies_the_weighting_first():
    fs, f = 1000.0, 8.0
    t = np.arange(int(12 * fs)) / fs
    env = 0.5 * (1 - np.cos(np.pi * np.clip(t / 2.0, 0, 1)))  # a quiet start
    x = env * np.sin(2 * np.pi * f * t)
    # f·τ = 8 is a multiple of 1/2: the steady linear MTVV is exactly |H| A/√2
    assert mtvv(x, fs, "Wm") == pytest.approx(abs(weighting("Wm", f)) / math.sqrt(2), rel=2e-3)


@pytest.mark.parametrize("f,duration", [(2.0, 10.0), (7.0, 3.5), (16.0, 1.0)])
def test_vdv_of_a_sine(f, duration):
    fs, amp = 1000.0, 0.3
    _, x = sine(f, fs, duration, amp)
    assert vdv(x, fs, None) == pytest.approx(amp * (3 * duration / 8) ** 0.25, rel=1e-6)
    # in terms of the r.m.s. a = A/√2: VDV = a (1.5 T)^(1/4)
    assert vdv(x, fs, None) == pytest.approx(amp / math.sqrt(2) * (1.5 * duration) ** 0.25,
                                             rel=1e-6)


def test_vdv_of_consecutive_periods_combines_to_the_fourth_power_sum():
    rng = np.random.default_rng(3)
    x = rng.standard_normal(6000)
    whole = vdv(x, 500.0, None)
    parts = [vdv(p, 500.0, None) for p in np.split(x, [1000, 3500])]
    assert vdv_total(parts) == pytest.approx(whole, rel=1e-12)
    assert vdv_total(parts) > max(parts)


# ISO 8041-1:2017 Table 8 (and ISO 8041-2:2021 Table 8 for the Wm burst rows):
# (weighting, cycles per burst or None for continuous): (r.m.s., VDV, MTVV lin, MTVV exp).
ISO8041_TABLE8 = {
    ("Wb", 2): (0.0435, 0.403, 0.137, 0.132),
    ("Wc", 8): (0.0550, 0.374, 0.174, 0.153),
    ("Wd", None): (0.0590, 0.197, 0.0611, 0.0594),
    ("Wk", 1): (0.0299, 0.323, 0.0944, 0.0922),
    ("Wk", 16): (0.115, 0.648, 0.363, 0.289),
    ("Wk", None): (0.362, 1.15, 0.364, 0.363),
    ("Wm", None): (0.158, 0.520, 0.160, 0.159),
    ("Wm", 1): (0.0149, 0.165, 0.0472, 0.0456),
    ("Wm", 8): (0.0363, 0.247, 0.115, 0.101),
}


def sawtooth_bursts(cycles, fs, f0=100 / (2 * math.pi)):
    """ISO 8041-1 Table 6 / Figure 3 whole-body test signal, amplitude 1 m/s²."""
    t = np.arange(int(round(60.0 * fs))) / fs

    def saw(u):  # rises 0 → 1 over half a cycle, falls to −1, rises back to 0
        u = np.mod(u, 1.0)
        return np.where(u < 0.5, 2 * u, 2 * u - 2)

    if cycles is None:
        return saw(f0 * t)
    x = np.zeros_like(t)
    for k in range(6):
        start = 1.0 + 10.0 * k
        inside = (t >= start) & (t < start + cycles / f0)
        x[inside] = saw(f0 * (t[inside] - start))
    return x


@pytest.mark.parametrize("key", sorted(ISO8041_TABLE8, key=str))
def test_signal_burst_indications_of_iso8041_table8(key):
    name, cycles = key
    fs = 4000.0
    x = sawtooth_bursts(cycles, fs)
    aw = apply_weighting(x, fs, name)
    got = (np.sqrt(np.mean(aw ** 2)), vdv(aw, fs, None), mtvv(aw, fs, None, 1.0, "linear"),
           mtvv(aw, fs, None, 1.0, "exponential"))
    # the standard allows 10 % (12 % on the VDV); an exact weighting lands within the
    # 3-figure print, so 1.5 % is demanded
    for g, printed in zip(got, ISO8041_TABLE8[key]):
        assert g == pytest.approx(printed, rel=0.015), (key, got)
    # the same four numbers straight from mtvv/vdv with the weighting inside them
    assert vdv(x, fs, name) == pytest.approx(got[1], rel=1e-12)
    assert mtvv(x, fs, name) == pytest.approx(got[2], rel=1e-12)


# ISO 8041-1:2017 Tables 10 (linear) and 11 (exponential): (τ [s], time [s], tolerance [s]).
ISO8041_TABLE10 = [(0.125, 0.124, 0.005), (1.0, 0.99, 0.05), (8.0, 7.92, 0.2)]
ISO8041_TABLE11 = [(0.125, 0.58, 0.03), (1.0, 4.61, 0.25), (8.0, 36.8, 2.0)]


@pytest.mark.parametrize("mode,row", [("linear", r) for r in ISO8041_TABLE10]
                         + [("exponential", r) for r in ISO8041_TABLE11])
def test_decay_after_the_signal_stops_iso8041_tables_10_11(mode, row):
    tau, printed, tol = row
    fs, f = 400.0, 100 / (2 * math.pi)  # the whole-body reference frequency
    t_off = math.ceil(12 * tau * f) / f  # steady first, then off at a zero crossing
    t = np.arange(int(round((t_off + 6 * tau + 1.0) * fs))) / fs
    x = np.where(t < t_off, np.sin(2 * np.pi * f * t), 0.0)
    r = running_rms(x, fs, tau, mode)
    before = (t > t_off - max(tau, 1.0 / f)) & (t < t_off)
    steady = r[before].mean()
    after = np.flatnonzero((t >= t_off) & (r <= 0.1 * steady))
    fall = t[after[0]] - t_off
    assert fall == pytest.approx(printed, abs=tol)


def test_ppv_and_peak_vector_sum():
    t = np.linspace(0, 1, 1001)
    v = np.column_stack([3e-3 * np.cos(2 * np.pi * t), 3e-3 * np.sin(2 * np.pi * t),
                         -5e-3 * np.exp(-((t - 0.3) / 0.01) ** 2)])
    assert np.allclose(ppv(v), [3e-3, 3e-3, 5e-3])  # a negative peak counts
    assert ppv(v[:, 2]) == pytest.approx(5e-3)
    # x and y form a circle of radius 3 mm/s; z adds 5 mm/s at t = 0.3
    c = math.hypot(3e-3, 5e-3)
    assert pvs(v) == pytest.approx(c, rel=1e-6)
    assert pvs(v[:, :2]) == pytest.approx(3e-3, rel=1e-9)
    assert ppv(v, vector_sum=True) == pvs(v)


def test_vdb_reference_and_sine_level():
    assert VDB_REF_M_S == pytest.approx(0.0254 * 1e-6, rel=1e-15)  # 1 µin/s
    fs, f = 1000.0, 10.0
    v_rms = VDB_REF_M_S * 10 ** (80 / 20)  # 80 VdB
    _, v = sine(f, fs, 5.0, v_rms * math.sqrt(2))
    assert vdb(v, fs) == pytest.approx(80.0, abs=1e-3)  # f·τ = 10: the 1 s mean is exact
    ripple = 1 / math.sqrt(1 + (4 * np.pi * f) ** 2)
    _, v = sine(f, fs, 20.0, v_rms * math.sqrt(2))
    assert vdb(v, fs, mode="exponential") == pytest.approx(80 + 10 * math.log10(1 + ripple),
                                                           abs=1e-3)


def test_two_dimensional_input_gives_one_value_per_channel():
    fs = 500.0
    _, a = sine(4.0, fs, 4.0)
    x = np.column_stack([a, 2 * a])
    assert np.allclose(mtvv(x, fs, "Wk"), [mtvv(a, fs, "Wk"), 2 * mtvv(a, fs, "Wk")])
    assert np.allclose(vdv(x, fs), [vdv(a, fs), 2 * vdv(a, fs)])
    assert running_rms(x, fs).shape == x.shape
    assert isinstance(mtvv(a, fs), float)


def test_running_rms_rejects_bad_arguments():
    with pytest.raises(InputError, match="mode"):
        running_rms(np.ones(10), 100.0, 1.0, "peak")
    with pytest.raises(InputError, match="tau"):
        running_rms(np.ones(10), 100.0, 0.001)
    with pytest.raises(InputError, match="tau"):
        running_rms(np.ones(10), 100.0, -1.0)
    with pytest.raises(InputError):
        vdv_total([])
