"""Time-domain vibration metrics.

* Running r.m.s., linear and exponential, and MTVV: ISO 2631-1:1997 6.3.1 (running r.m.s.
  method; τ = 1 s recommended); the instrument side is ISO 8041-1:2017 (its Tables 10 and 11
  give the decay of both averagings).
* VDV: ISO 2631-1:1997 6.3.2 (fourth power vibration dose method); BS 6472-1:2008 uses it with
  ``Wb`` (vertical) and ``Wd`` (horizontal).
* PPV and peak vector sum: DIN 4150-3, BS 7385-2, FTA (the unweighted peak particle velocity).
* KB_F(t), KB_Fmax, KB_FTm: DIN 4150-2:1999 and DIN 45669-1:2010-09 5.1.6 (τ = 0.125 s
  exponential running r.m.s. of the KB-weighted velocity, normalised by v0 = 1 mm/s).
* L_v [VdB]: FTA, *Transit Noise and Vibration Impact Assessment Manual* (FTA Report
  No. 0123, 2018): 20 lg(v_rms / 1 µin/s), v_rms "typically calculated over a one-second
  period".

Every function takes time along axis 0: a 1-D array is one channel, an (n_t, n_ch) array is
n_ch channels, and a per-channel result is a float (1-D input) or an (n_ch,) array.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import signal as ssig

from railvib.errors import InputError
from railvib.metrics import _checks
from railvib.metrics.weighting import apply_weighting

__all__ = ["running_rms", "mtvv", "vdv", "vdv_total", "ppv", "pvs", "kb_f", "kb_fmax", "kb_ftm",
           "vdb", "VDB_REF_M_S", "KB_V0_M_S", "KB_TAU_S"]

#: FTA reference velocity: 1 µin/s [m/s].
VDB_REF_M_S = 2.54e-8
#: DIN 4150-2 / DIN 45669-1: KB is velocity over v0 = 1 mm/s [m/s], time constant τ [s].
KB_V0_M_S = 1e-3
KB_TAU_S = 0.125

_MODES = ("linear", "exponential")


def running_rms(x, fs: float, tau: float = 1.0, mode: str = "linear") -> np.ndarray:
    """Running r.m.s. (ISO 2631-1:1997 6.3.1), started from rest at the first sample.

    Parameters
    ----------
    x : array_like, shape (n_t,) or (n_t, n_ch)
        Signal, any unit (usually weighted acceleration [m/s²]).
    fs : float
        Sampling frequency [Hz].
    tau : float
        Integration time (linear) or time constant (exponential) [s]; 1 s for MTVV.
    mode : {"linear", "exponential"}
        ``"linear"``: a(t0) = [(1/τ)∫_{t0−τ}^{t0} x² dt]^½, the mean of the last
        m = round(τ·fs) samples, the signal being taken as zero before the record.
        ``"exponential"``: a(t0) = [(1/τ)∫_{−∞}^{t0} x² e^{(t−t0)/τ} dt]^½, computed as
        y[n] = α y[n−1] + (1 − α) x²[n], α = e^{−1/(fs τ)}, y[−1] = 0 (unit gain for a steady
        mean square, which the rectangle rule dt/τ would miss by ≈ dt/(2τ)).

    Returns
    -------
    numpy.ndarray, same shape as ``x``
        The running r.m.s., in the unit of ``x``.
    """
    a = _checks.signal(x, "x")
    fs = _checks.positive(fs, "fs")
    tau = _checks.positive(tau, "tau")
    _checks.choice(mode, "mode", _MODES)
    sq = a * a
    if mode == "linear":
        m = int(round(tau * fs))
        if m < 1:
            raise InputError(f"tau·fs = {tau * fs:g} rounds to no sample; make tau ≥ 1/fs",
                             key="tau", value=tau)
        # cumulative sum with m leading zeros: a quiet stretch gives exactly 0, not round-off
        c = np.cumsum(np.concatenate([np.zeros((m,) + sq.shape[1:]), sq]), axis=0)
        ms = (c[m:] - c[:-m]) / m
        np.maximum(ms, 0.0, out=ms)
    else:
        alpha = math.exp(-1.0 / (fs * tau))
        ms = ssig.lfilter([1.0 - alpha], [1.0, -alpha], sq, axis=0)
    return np.sqrt(ms)


def _weighted(acc, fs, weighting):
    a = _checks.signal(acc, "acc")
    fs = _checks.positive(fs, "fs")
    return (a if weighting is None else apply_weighting(a, fs, weighting)), fs


def mtvv(acc, fs: float, weighting: str | None = "Wm", tau: float = 1.0,
         mode: str = "linear"):
    """Maximum transient vibration value, ISO 2631-1:1997 6.3.1: max over t0 of the running r.m.s.

    Parameters
    ----------
    acc : array_like, shape (n_t,) or (n_t, n_ch)
        Acceleration [m/s²].
    fs : float
        Sampling frequency [Hz].
    weighting : str or None
        Frequency weighting applied first (``"Wm"`` for buildings, ISO 2631-2); ``None`` if
        ``acc`` is already weighted.
    tau, mode :
        See :func:`running_rms` (ISO 2631-1: τ = 1 s).

    Returns
    -------
    float or numpy.ndarray (n_ch,)
        MTVV [m/s²] = max over t0 of the running r.m.s.
    """
    aw, fs = _weighted(acc, fs, weighting)
    return _checks.scalar_or_channels(np.max(running_rms(aw, fs, tau, mode), axis=0), aw)


def vdv(acc, fs: float, weighting: str | None = "Wb"):
    """Vibration dose value, ISO 2631-1:1997 6.3.2: VDV = [∫ a_w⁴ dt]^¼.

    Parameters
    ----------
    acc : array_like, shape (n_t,) or (n_t, n_ch)
        Acceleration [m/s²].
    fs : float
        Sampling frequency [Hz]; the integral is the sum Σ a_w⁴ / fs over the record.
    weighting : str or None
        ``"Wb"`` (vertical, BS 6472-1) by default, ``"Wd"`` horizontal; ``None`` if weighted.

    Returns
    -------
    float or numpy.ndarray (n_ch,)
        VDV [m/s^1.75] of the record.
    """
    aw, fs = _weighted(acc, fs, weighting)
    return _checks.scalar_or_channels((np.sum(aw ** 4, axis=0) / fs) ** 0.25, aw)


def vdv_total(values) -> float:
    """Combined VDV of several periods, (Σ VDV_i⁴)^¼ [m/s^1.75] (ISO 2631-1 6.3.2, BS 6472-1)."""
    v = np.asarray(values, dtype=float)
    if v.size == 0 or not np.all(np.isfinite(v)) or np.any(v < 0):
        raise InputError("must be a non-empty list of finite, non-negative VDVs", key="values")
    return float(np.sum(v ** 4) ** 0.25)


def ppv(vel, vector_sum: bool = False):
    """Peak particle velocity: max |v(t)| of the unweighted velocity.

    Parameters
    ----------
    vel : array_like, shape (n_t,) or (n_t, n_ch)
        Velocity [m/s].
    vector_sum : bool
        False: the peak of each component. True: the peak vector sum
        max_t √(Σ_ch v_ch(t)²) over the channels (the components must be simultaneous).

    Returns
    -------
    float or numpy.ndarray (n_ch,)
        PPV [m/s]; a float for 1-D input or when ``vector_sum`` is True.
    """
    v = _checks.signal(vel, "vel")
    if vector_sum:
        v2 = v if v.ndim == 2 else v[:, None]
        return float(np.max(np.sqrt(np.sum(v2 * v2, axis=1))))
    return _checks.scalar_or_channels(np.max(np.abs(v), axis=0), v)


def pvs(vel) -> float:
    """Peak vector sum [m/s] of simultaneous components, ``ppv(vel, vector_sum=True)``."""
    return ppv(vel, vector_sum=True)


def kb_f(vel, fs: float) -> np.ndarray:
    """KB_F(t), the weighted vibration severity of DIN 4150-2 / DIN 45669-1.

    Parameters
    ----------
    vel : array_like, shape (n_t,) or (n_t, n_ch)
        Velocity [m/s]. Let the record start quiet: a signal switched on abruptly drives the
        0.8 Hz band limitation with a step and the maximum keeps that transient.
    fs : float
        Sampling frequency [Hz].

    Returns
    -------
    numpy.ndarray, same shape as ``vel``
        KB_F(t) [-]: the ``"KB"``-weighted velocity divided by v0 = 1 mm/s, then the
        exponential running r.m.s. with τ = 0.125 s ("Fast").
    """
    v = _checks.signal(vel, "vel")
    fs = _checks.positive(fs, "fs")
    return running_rms(apply_weighting(v / KB_V0_M_S, fs, "KB"), fs, KB_TAU_S, "exponential")


def kb_fmax(vel, fs: float):
    """KB_Fmax = max KB_F(t) [-] (DIN 4150-2, DIN 45669-1); float or (n_ch,) array."""
    k = kb_f(vel, fs)
    return _checks.scalar_or_channels(np.max(k, axis=0), k)


def kb_ftm(vel, fs: float, t_clock: float = 30.0, threshold: float = 0.1):
    """KB_FTm, the r.m.s. of the clock maxima (DIN 4150-2 / DIN 45669-1 Formula (2)).

    The record is cut into whole clock intervals of ``t_clock`` (30 s) from its first sample; a
    trailing partial interval is not counted (DIN 45669-1 5.1.6.4). KB_FTi = max KB_F(t) in
    interval i; values ≤ ``threshold`` (0.1) enter as 0 but still count in N;
    KB_FTm = [(1/N) Σ KB_FTi²]^½.

    Returns
    -------
    float or numpy.ndarray (n_ch,)
        KB_FTm [-].
    """
    k = kb_f(vel, fs)
    fs = float(fs)
    t_clock = _checks.positive(t_clock, "t_clock")
    m = int(round(t_clock * fs))
    n_int = k.shape[0] // m
    if n_int < 1:
        raise InputError(f"the record is {k.shape[0] / fs:g} s long; KB_FTm needs at least one "
                         f"whole clock interval of {t_clock:g} s", key="vel")
    maxima = np.max(k[: n_int * m].reshape((n_int, m) + k.shape[1:]), axis=1)
    maxima = np.where(maxima > threshold, maxima, 0.0)
    return _checks.scalar_or_channels(np.sqrt(np.mean(maxima ** 2, axis=0)), k)


def vdb(vel, fs: float, tau: float = 1.0, mode: str = "linear"):
    """FTA vibration velocity level L_v [VdB re 1 µin/s] from the maximum 1 s running r.m.s.

    Parameters
    ----------
    vel : array_like, shape (n_t,) or (n_t, n_ch)
        Velocity [m/s] (unweighted).
    fs : float
        Sampling frequency [Hz].
    tau : float
        Averaging time [s]; the FTA manual averages "over a one-second period".
    mode : {"linear", "exponential"}
        ``"linear"`` (default) is that one-second average taken literally, a 1 s sliding mean
        square; ``"exponential"`` is the "slow" (τ = 1 s) detector many vibration meters use.
        Both read E/τ for an impulse much shorter than τ (E = ∫v² dt); for an event lasting
        about τ the exponential reads lower (−2 dB for a steady 1 s burst, 1 − e⁻¹ of its mean
        square), and for a steady sine it adds the small ripple term (+0.02 dB at 10 Hz).

    Returns
    -------
    float or numpy.ndarray (n_ch,)
        L_v = 20 lg(max_t v_rms(t) / 2.54e-8 m/s) [VdB]; −inf for an all-zero record.
    """
    r = running_rms(vel, fs, tau, mode)
    peak = np.max(r, axis=0)
    with np.errstate(divide="ignore"):
        lv = 20.0 * np.log10(peak / VDB_REF_M_S)
    return _checks.scalar_or_channels(lv, r)
