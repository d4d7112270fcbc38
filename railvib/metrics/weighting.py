"""Frequency weightings of human-vibration and building-vibration standards.

Exact analogue responses H(j2πf), evaluated stage by stage:

* ISO 8041-1:2017, frequency weightings (parameters in its Table 3): band-limiting high-pass
  and low-pass (2nd-order Butterworth, Q = 1/√2), acceleration–velocity transition and upward
  step, multiplied. The same definitions are in ISO 2631-1:1997 Annex A (``Wk``, ``Wd``,
  ``Wc``, ``We``, ``Wj``), ISO 2631-2:2003 Annex A (``Wm``, buildings) and ISO 2631-4:2001 Annex A / BS 6841:1987
  / BS 6472-1:2008 (``Wb``). BS 6841 writes ``Wb`` with gain 0.4 and an un-normalised upward
  step; it is the same response, so it is given here once, in the ISO 8041-1 form.
* DIN 45669-1:2010-09, 5.2.3 (used by DIN 4150-2): the ``KB`` weighting of a velocity signal,
  band limitation by 2nd-order Butterworth high-pass at 0.8 Hz and low-pass at 100 Hz (the
  1 Hz to 80 Hz building range, corners at 0.8·f_u and f_o/0.8) times H = 1/(1 − j f0/f) with
  f0 = 5.6 Hz.

:func:`apply_weighting` multiplies the signal's spectrum by the exact response. No stage is
ever merged into a high-order polynomial (which loses several dB at low frequency once fs is a
few kHz), and no bilinear transform is used (which sags near the top of the band at low fs).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import fft as sfft

from railvib.errors import InputError
from railvib.metrics import _checks

__all__ = ["WEIGHTING_NAMES", "WeightingParameters", "PARAMETERS", "weighting", "apply_weighting",
           "weighting_decay_time", "KB_F0_HZ", "KB_BAND_HZ"]

_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 8041-1 weighting [Hz, dimensionless]; ``inf`` removes a stage.

    f1, f2 : band-limiting high-pass and low-pass corners (Q1 = Q2 = 1/√2).
    f3, f4, q4 : a–v transition K(1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²).
    f5, q5, f6, q6 : upward step (ω5/ω6)²(1 + s/(Q5 ω5) + s²/ω5²)/(1 + s/(Q6 ω6) + s²/ω6²).
    k : gain.
    """

    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    k: float
    use: str


_INF = math.inf
#: ISO 8041-1:2017 Table 3 (ISO 2631-1/-2/-4 Annex A give the same numbers; ISO 2631-4
#: rounds Q1 of Wb to 0.71, the exact 1/√2 is used here).
PARAMETERS: dict[str, WeightingParameters] = {
    "Wb": WeightingParameters(0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024,
                              "vertical, rail passengers and BS 6472-1 buildings"),
    "Wc": WeightingParameters(0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0,
                              "seat back, x (ISO 2631-1)"),
    "Wd": WeightingParameters(0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0,
                              "horizontal x, y (ISO 2631-1, BS 6472-1)"),
    "We": WeightingParameters(0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0,
                              "rotational (ISO 2631-1)"),
    "Wj": WeightingParameters(0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0,
                              "vertical head, recumbent (ISO 2631-1)"),
    "Wk": WeightingParameters(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0,
                              "vertical z, seated/standing (ISO 2631-1)"),
    "Wm": WeightingParameters(10.0 ** -0.1, 100.0, 1.0 / (0.028 * 2.0 * math.pi),
                              1.0 / (0.028 * 2.0 * math.pi), 0.5, _INF, 1.0, _INF, 1.0, 1.0,
                              "buildings, any direction (ISO 2631-2:2003)"),
}

#: DIN 45669-1:2010-09 5.2.3: KB corner frequency [Hz] and band-limitation corners [Hz].
KB_F0_HZ = 5.6
KB_BAND_HZ = (0.8, 100.0)

#: Names accepted by :func:`weighting` and :func:`apply_weighting`.
WEIGHTING_NAMES: tuple[str, ...] = tuple(PARAMETERS) + ("KB",)
_CANONICAL = {n.lower(): n for n in WEIGHTING_NAMES}


def _canonical(name) -> str:
    key = str(name).strip().lower() if isinstance(name, str) else None
    if key not in _CANONICAL:
        raise InputError(f"unknown frequency weighting; allowed: {', '.join(WEIGHTING_NAMES)}",
                         key="weighting", value=name)
    return _CANONICAL[key]


def _quad(s, w, q):
    """s² + (w/q)s + w², the denominator of one 2nd-order stage."""
    return s * s + (w / q) * s + w * w


def _stages(p: WeightingParameters, s):
    """The ISO 8041-1 stages at s (complex array); each written so that s = 0 is finite."""
    w1, w2 = 2 * math.pi * p.f1, 2 * math.pi * p.f2
    h = (s * s / _quad(s, w1, _Q_BUTTERWORTH)) * (w2 * w2 / _quad(s, w2, _Q_BUTTERWORTH))
    if math.isfinite(p.f4):
        w3, w4 = 2 * math.pi * p.f3, 2 * math.pi * p.f4
        num = (1.0 + s / w3) if math.isfinite(p.f3) else 1.0
        h = h * num * (w4 * w4) / _quad(s, w4, p.q4)
    if math.isfinite(p.f5):
        w5, w6 = 2 * math.pi * p.f5, 2 * math.pi * p.f6
        # (ω5/ω6)²(1 + s/(Q5ω5) + s²/ω5²)/(1 + s/(Q6ω6) + s²/ω6²), written in monic form
        h = h * _quad(s, w5, p.q5) / _quad(s, w6, p.q6)
    return p.k * h


def _kb(s):
    """DIN 45669-1 band limitation (0.8 Hz HP, 100 Hz LP, Butterworth 2nd order) × KB."""
    wl, wh, w0 = (2 * math.pi * KB_BAND_HZ[0], 2 * math.pi * KB_BAND_HZ[1],
                  2 * math.pi * KB_F0_HZ)
    band = (s * s / _quad(s, wl, _Q_BUTTERWORTH)) * (wh * wh / _quad(s, wh, _Q_BUTTERWORTH))
    # 1/(1 - j f0/f) = s/(s + ω0): a first-order high-pass on velocity
    return band * s / (s + w0)


def weighting(name: str, freqs_hz) -> np.ndarray:
    """Complex response H(j2πf) of a frequency weighting.

    Parameters
    ----------
    name : str
        ``"Wm"``, ``"Wk"``, ``"Wd"``, ``"Wb"``, ``"Wc"``, ``"We"``, ``"Wj"`` (ISO 8041-1,
        applied to acceleration [m/s²]) or ``"KB"`` (DIN 45669-1 / DIN 4150-2, applied to
        velocity, band limitation included). Case-insensitive.
    freqs_hz : array_like
        Frequencies [Hz], any shape; negative frequencies give the complex conjugate.

    Returns
    -------
    numpy.ndarray of complex, same shape as ``freqs_hz``
        The dimensionless response (phase in the e^{+jωt} convention, so a causal stage at
        s = j2πf). ``H(0) = 0`` for every weighting (all have a high-pass).

    Raises
    ------
    InputError
        Unknown name (the message lists the allowed ones) or non-finite frequencies.
    """
    canon = _canonical(name)
    f = np.asarray(freqs_hz, dtype=float)
    if not np.all(np.isfinite(f)):
        raise InputError("frequencies must be finite", key="freqs_hz")
    s = 2j * np.pi * f
    h = _kb(s) if canon == "KB" else _stages(PARAMETERS[canon], s)
    return np.asarray(h, dtype=complex)


def _denominators(canon: str) -> list[tuple[float, float]]:
    """(ω, Q) of every 2nd-order pole pair, and (ω, inf-marker) of first-order poles."""
    if canon == "KB":
        return [(2 * math.pi * KB_BAND_HZ[0], _Q_BUTTERWORTH),
                (2 * math.pi * KB_BAND_HZ[1], _Q_BUTTERWORTH), (2 * math.pi * KB_F0_HZ, 0.0)]
    p = PARAMETERS[canon]
    out = [(2 * math.pi * p.f1, _Q_BUTTERWORTH), (2 * math.pi * p.f2, _Q_BUTTERWORTH)]
    if math.isfinite(p.f4):
        out.append((2 * math.pi * p.f4, p.q4))
    if math.isfinite(p.f6):
        out.append((2 * math.pi * p.f6, p.q6))
    return out


def weighting_decay_time(name: str, level: float = 1e-7) -> float:
    """Time [s] for the weighting's impulse response to decay to ``level`` of its envelope.

    From the slowest pole (smallest |Re p|), with a factor 1.5 for repeated poles. Used to size
    the zero padding of :func:`apply_weighting` so that nothing wraps around.
    """
    sigma = math.inf
    for w, q in _denominators(_canonical(name)):
        if q == 0.0:  # first-order pole at -ω
            sigma = min(sigma, w)
            continue
        roots = np.roots([1.0, w / q, w * w])
        sigma = min(sigma, float(np.min(np.abs(roots.real))))
    return 1.5 * math.log(1.0 / level) / sigma


def apply_response(x: np.ndarray, fs: float, response, decay_s: float) -> np.ndarray:
    """Multiply the spectrum of ``x`` (time along axis 0) by ``response(f)``; linear convolution.

    The record is zero-padded to a fast FFT length of at least 2·n_t and at least
    n_t + decay_s·fs, so the response to the end of the record decays inside the padding
    instead of wrapping onto its start. The output is the filter response from rest,
    truncated at the end of the record.
    """
    n = x.shape[0]
    n_fft = sfft.next_fast_len(max(2 * n, n + int(math.ceil(decay_s * fs))), real=True)
    spec = sfft.rfft(x, n=n_fft, axis=0)
    h = np.asarray(response(sfft.rfftfreq(n_fft, 1.0 / fs)), dtype=complex)
    if n_fft % 2 == 0:
        h[-1] = h[-1].real  # a real signal's Nyquist bin is real; irfft would drop Im anyway
    spec *= h.reshape((-1,) + (1,) * (x.ndim - 1))
    return sfft.irfft(spec, n=n_fft, axis=0)[:n]


def apply_weighting(signal, fs: float, name: str) -> np.ndarray:
    """Frequency-weight a signal with the exact analogue response, in the frequency domain.

    Parameters
    ----------
    signal : array_like, shape (n_t,) or (n_t, n_ch)
        Acceleration [m/s²] for the ISO weightings, velocity [m/s] for ``"KB"`` (then the output
        is weighted velocity [m/s]; divide by 1 mm/s for the KB signal, see
        :func:`railvib.metrics.kb_f`). Time along axis 0, uniformly sampled.
    fs : float
        Sampling frequency [Hz].
    name : str
        A weighting of :data:`WEIGHTING_NAMES`.

    Returns
    -------
    numpy.ndarray, same shape as ``signal``
        The weighted signal, in the input's unit.

    Notes
    -----
    The spectrum (zero-padded to ≥ 2·n_t and beyond the weighting's decay time, see
    :func:`weighting_decay_time`) is multiplied by H(j2πf) at every FFT bin. This is the
    response of the analogue weighting started from rest at the first sample, exact for the
    band-limited signal the samples represent: no bilinear warping, no polynomial expansion,
    and no wrap-around of the end of a short record onto its start.
    """
    canon = _canonical(name)
    x = _checks.signal(signal, "signal")
    fs = _checks.positive(fs, "fs")
    return apply_response(x, fs, lambda f: weighting(canon, f), weighting_decay_time(canon))
