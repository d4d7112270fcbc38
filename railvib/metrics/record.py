"""All metrics of one record: CSV reading, velocity/acceleration conversion, summary table.

Used by ``railvib metrics FILE.csv``: :func:`read_record_csv` → :func:`record_metrics` →
:func:`format_metrics_table` (or ``json.dumps`` of the result, which holds only plain Python
floats, ints, strings, lists, dicts and ``None``).

Conversions (exact for band-limited signals, see the functions):
velocity → acceleration by spectral differentiation (jω), acceleration → velocity by spectral
integration (1/jω) with the mean of the acceleration removed (no linear drift) and the mean of
the velocity zero.
"""
from __future__ import annotations

import csv
import math
from decimal import Decimal, InvalidOperation
from pathlib import Path

import numpy as np
from scipy import fft as sfft

from railvib.errors import InputError
from railvib.metrics import _checks
from railvib.metrics.levels import (band_centres, band_edges, band_labels, reference_value,
                                    third_octaves)
from railvib.metrics.timedomain import KB_TAU_S, VDB_REF_M_S, kb_fmax, mtvv, ppv, pvs, vdb, vdv
from railvib.metrics.weighting import WEIGHTING_NAMES, apply_weighting

__all__ = ["read_record_csv", "record_metrics", "format_metrics_table",
           "velocity_to_acceleration", "acceleration_to_velocity", "MIN_DURATION_S",
           "SAMPLING_RTOL"]

#: Shortest record [s] accepted: the τ = 1 s running r.m.s. (MTVV, VdB) needs 1 s.
MIN_DURATION_S = 1.0
#: Allowed relative deviation of a time step from the median step (plus print rounding).
SAMPLING_RTOL = 1e-6

_QUANTITIES = ("velocity", "acceleration")


# --------------------------------------------------------------------------- conversions
def _end_value_and_slope(y: np.ndarray, at: float, idx: np.ndarray) -> tuple:
    """Value and slope (per sample) at index ``at`` of the degree-4 polynomial through y[idx]."""
    coef = np.polyfit(idx.astype(float) - at, y[idx].reshape(idx.size, -1), 4)
    return coef[-1].reshape(y.shape[1:]), coef[-2].reshape(y.shape[1:])


def velocity_to_acceleration(vel, fs: float) -> np.ndarray:
    """Acceleration [m/s²] from velocity [m/s] by spectral differentiation.

    The DFT of a record is the spectrum of its periodic continuation, whose jump and kink at
    the wrap would ring through a spectral derivative (Gibbs). So a cubic p(t) is removed
    first that matches the record's value and slope at t = 0 and at t = N/fs, where the
    periodic continuation resumes (both estimated from degree-4 polynomials through the first
    and the last five samples); the remainder is continuous with a continuous slope across the
    wrap and is differentiated by multiplying its DFT by j2πf (Nyquist bin set to 0); p′(t) is
    added back. Away from the ends this is the exact spectral derivative; within a few samples
    of the ends the error is that of the end fits, of order (2πf/fs)⁵ relative (0.4 % at
    f = fs/140, 9 % at the last sample for f = fs/12).

    Parameters
    ----------
    vel : array_like, shape (n_t,) or (n_t, n_ch)
        Velocity [m/s], uniformly sampled, at least 8 samples.
    fs : float
        Sampling frequency [Hz].

    Returns
    -------
    numpy.ndarray, same shape
        Acceleration [m/s²].
    """
    v = _checks.signal(vel, "vel", min_samples=8)
    fs = _checks.positive(fs, "fs")
    n = v.shape[0]
    v0, d0 = _end_value_and_slope(v, 0.0, np.arange(5))
    vn, dn = _end_value_and_slope(v, float(n), np.arange(n - 5, n))
    s = np.arange(n) / n  # t / (N/fs); slopes above are per sample, so times n per period
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s  # cubic Hermite basis
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    g00, g10, g01, g11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    o = np.multiply.outer
    p = o(h00, v0) + o(h10, n * d0) + o(h01, vn) + o(h11, n * dn)
    dp = (o(g00, v0) + o(g10, n * d0) + o(g01, vn) + o(g11, n * dn)) * (fs / n)
    spec = sfft.rfft(v - p, axis=0)
    jw = 2j * np.pi * sfft.rfftfreq(n, 1.0 / fs)
    if n % 2 == 0:
        jw[-1] = 0.0  # j·ω·(real Nyquist bin) is imaginary: not representable, drop it
    spec *= jw.reshape((-1,) + (1,) * (v.ndim - 1))
    return sfft.irfft(spec, n=n, axis=0) + dp


def acceleration_to_velocity(acc, fs: float) -> np.ndarray:
    """Velocity [m/s] from acceleration [m/s²] by spectral integration, drift removed.

    The mean of the acceleration is removed (a constant offset would integrate to a linear
    drift), the DFT is divided by j2πf with the DC and Nyquist bins set to 0, so the velocity
    has zero mean. Exact for periodic records and for transients quiet at both ends. A net
    velocity change over the record cannot be told from an acceleration offset (drift), so it
    is removed with it: the result is v(t) − (Δv/T)·t − const. The integration constant is not
    observable from acceleration and is taken so that the mean velocity is zero.

    Parameters
    ----------
    acc : array_like, shape (n_t,) or (n_t, n_ch)
        Acceleration [m/s²], uniformly sampled.
    fs : float
        Sampling frequency [Hz].

    Returns
    -------
    numpy.ndarray, same shape
        Velocity [m/s].
    """
    a = _checks.signal(acc, "acc", min_samples=2)
    fs = _checks.positive(fs, "fs")
    n = a.shape[0]
    spec = sfft.rfft(a - a.mean(axis=0), axis=0)
    jw = 2j * np.pi * sfft.rfftfreq(n, 1.0 / fs)
    inv = np.zeros_like(jw)
    inv[1:] = 1.0 / jw[1:]
    if n % 2 == 0:
        inv[-1] = 0.0
    spec *= inv.reshape((-1,) + (1,) * (a.ndim - 1))
    return sfft.irfft(spec, n=n, axis=0)


# --------------------------------------------------------------------------- CSV reading
def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _split_rows(lines, delim):
    if delim is None:
        return [line.split() for line in lines]
    return [[c.strip() for c in row] for row in csv.reader(lines, delimiter=delim)]


def _resolution(cell: str) -> float:
    """The unit of the last printed digit of a number, e.g. 1e-4 for "0.0333"."""
    try:
        return 10.0 ** Decimal(cell).as_tuple().exponent
    except (InvalidOperation, TypeError, ValueError):
        return 0.0


def _check_time(t: np.ndarray, file, lines=None, cell=None, key="t"):
    """Strictly increasing, uniformly sampled time [s]; returns fs [Hz]."""
    where = (lambda i: f"line {lines[i]}") if lines is not None else (lambda i: f"t[{i}]")
    if t.size < 2:
        raise InputError("needs at least 2 samples to know the sampling rate", file=file,
                         key=key)
    dt = np.diff(t)
    bad = np.flatnonzero(dt <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise InputError(f"time must increase: t = {t[i + 1]:.10g} s at {where(i + 1)} is not "
                         f"after t = {t[i]:.10g} s at {where(i)}", file=file, key=key)
    step = float(np.median(dt))
    dev = np.abs(dt - step)
    tol = SAMPLING_RTOL * step
    suspect = np.flatnonzero(dev > tol)
    if suspect.size and cell is not None:
        # printed times are rounded: a step may be off by one unit of the last printed digit
        if suspect.size <= 2000:
            res = np.array([_resolution(cell(i)) + _resolution(cell(i + 1)) for i in suspect])
        else:  # a whole column printed alike: its coarsest digit over a sample of rows
            idx = np.unique(np.linspace(0, t.size - 1, 2000).astype(int))
            res = 2.0 * max(_resolution(cell(int(i))) for i in idx)
        suspect = suspect[dev[suspect] > tol + 1.01 * res]
    if suspect.size:
        i = int(suspect[np.argmax(dev[suspect])])
        raise InputError(f"uneven sampling: the step to {where(i + 1)} is {dt[i]:.10g} s but the "
                         f"median step is {step:.10g} s (relative deviation "
                         f"{dev[i] / step:.3g}; allowed {SAMPLING_RTOL:g} plus print rounding); "
                         f"resample to a uniform time step", file=file, key=key)
    return (t.size - 1) / float(t[-1] - t[0])


def _check_duration(n, fs, file, key):
    duration = n / fs
    if duration < MIN_DURATION_S * (1.0 - 1e-9):
        need = int(math.ceil(MIN_DURATION_S * fs))
        raise InputError(f"the record is {duration:.6g} s long ({n} samples at {fs:.6g} Hz); the "
                         f"τ = 1 s running r.m.s. (MTVV, VdB) needs at least {MIN_DURATION_S:g} s, "
                         f"i.e. {need} samples at this rate", file=file, key=key)


def read_record_csv(path):
    """Read a record: a time column in s, then one or more signal columns.

    Format: one row per sample, cells separated by ``,`` (or ``;``, tab, or blanks, detected
    from the first row); an optional header row (recognised by a non-numeric first cell) gives
    the channel names; blank lines and lines starting with ``#`` are skipped. Time must be
    strictly increasing and uniformly sampled (each step within 1e-6 of the median step, plus
    the rounding of the printed digits) and the record at least 1 s long.

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file.

    Returns
    -------
    t : numpy.ndarray, shape (n_t,)
        Time [s].
    signals : numpy.ndarray, shape (n_t, n_ch)
        The signal columns, in the file's units (SI expected: m/s or m/s²).
    names : list of str
        Channel names from the header, else ``"ch1"``, ``"ch2"``, ...

    Raises
    ------
    InputError
        Naming the file, and the line and column where that applies: unreadable or empty file,
        fewer than 2 columns, ragged rows, non-numeric, NaN or infinite cells, non-increasing
        time, uneven sampling (the worst step), a record shorter than 1 s.
    """
    fname = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError("file not found", file=fname) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the file ({exc})", file=fname) from None
    numbered = [(i + 1, line) for i, line in enumerate(text.splitlines())
                if line.strip() and not line.lstrip().startswith("#")]
    if not numbered:
        raise InputError("the file is empty; expected a time column in s then one or more "
                         "signal columns", file=fname)
    first_ln, first = numbered[0]
    delim = next((d for d in (",", ";", "\t") if d in first), None)
    head = _split_rows([first], delim)[0]
    header = head if head and not _is_number(head[0]) else None
    body = numbered[1:] if header is not None else numbered
    ncol = len(head)
    if ncol < 2:
        raise InputError(f"found {ncol} column; expected a time column in s followed by at "
                         f"least one signal column", file=fname, key=f"line {first_ln}")
    if not body:
        raise InputError("has a header but no data rows", file=fname)
    names = ([h if h else f"ch{j}" for j, h in enumerate(header[1:], 1)] if header is not None
             else [f"ch{j}" for j in range(1, ncol)])
    colname = ["time"] + names
    lines = [ln for ln, _ in body]
    texts = [line for _, line in body]

    def cell(i, j):  # the text of one cell, for messages and the print-rounding allowance
        return _split_rows([texts[i]], delim)[0][j]

    try:  # fast C parser; any problem is then located cell by cell below
        data = np.loadtxt(texts, delimiter=delim, ndmin=2, dtype=float, comments=None)
        if data.shape[1] != ncol:
            raise ValueError("column count")
    except ValueError:
        rows = _split_rows(texts, delim)
        for ln, row in zip(lines, rows):
            if len(row) != ncol:
                raise InputError(f"has {len(row)} cells, expected {ncol} (time + {ncol - 1} "
                                 f"signals)", file=fname, key=f"line {ln}") from None
        for ln, row in zip(lines, rows):
            for j, c in enumerate(row):
                if not _is_number(c):
                    raise InputError("is not a number" if c else "is empty; a number is "
                                     "needed", file=fname,
                                     key=f"line {ln}, column {j + 1} ({colname[j]})",
                                     value=c, has_value=True) from None
        data = np.array(rows, dtype=float)
    finite = np.isfinite(data)
    if not finite.all():
        i, j = (int(k) for k in np.argwhere(~finite)[0])
        raise InputError("is NaN or infinite; every cell must be a finite number", file=fname,
                         key=f"line {lines[i]}, column {j + 1} ({colname[j]})",
                         value=cell(i, j))
    t = data[:, 0]
    fs = _check_time(t, fname, lines=lines, cell=lambda i: cell(i, 0), key="time column")
    _check_duration(t.size, fs, fname, key="time column")
    return t, data[:, 1:], names


# --------------------------------------------------------------------------- all metrics
def _num(x):
    """A plain float, or None for NaN/inf (JSON has neither)."""
    v = float(x)
    return v if math.isfinite(v) else None


def _nums(a):
    return [_num(v) for v in np.ravel(a)]


def record_metrics(t, signals, quantity: str = "velocity", weighting: str = "Wm", names=None,
                   *, vdv_weighting: str = "Wb", tau: float = 1.0, mode: str = "linear",
                   fmin_hz: float = 1.0, fmax_hz: float = 80.0, velocity_ref="velocity",
                   acceleration_ref="acceleration", band_method: str = "fft") -> dict:
    """Every metric of a record, per channel, as JSON-serialisable plain Python types.

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Time [s], increasing and uniformly sampled, at least 1 s long.
    signals : array_like, shape (n_t,) or (n_t, n_ch)
        Velocity [m/s] or acceleration [m/s²] of each channel.
    quantity : {"velocity", "acceleration"}
        What ``signals`` holds. The other quantity is derived with
        :func:`velocity_to_acceleration` or :func:`acceleration_to_velocity`.
    weighting : str
        Weighting of the MTVV and weighted r.m.s. acceleration (``"Wm"``, ISO 2631-2).
    names : list of str, optional
        Channel names (default ``"ch1"``, ...).
    vdv_weighting : str
        Weighting of the VDV (``"Wb"``, BS 6472-1 vertical; ``"Wd"`` horizontal).
    tau, mode :
        Running r.m.s. of the MTVV and of L_v (τ = 1 s, ``"linear"``; see
        :func:`railvib.metrics.running_rms`).
    fmin_hz, fmax_hz : float
        One-third-octave range [Hz]; the top is lowered to the last band below fs/2.
    velocity_ref, acceleration_ref : float or str
        Band-level references (1e-9 m/s and 1e-6 m/s² by default).
    band_method : {"fft", "filter"}
        See :func:`railvib.metrics.third_octaves`.

    Returns
    -------
    dict
        ``quantity``, ``fs_hz``, ``duration_s``, ``n_samples``, ``settings`` (what was used),
        ``bands`` (``centre_hz``, ``nominal``), ``channels`` (one dict each: ``name``,
        ``ppv_m_s``, ``ppv_mm_s``, ``peak_acceleration_m_s2``, ``rms_velocity_m_s``,
        ``rms_acceleration_m_s2``, ``weighted_rms_m_s2``, ``mtvv_m_s2``, ``vdv_m_s1_75``,
        ``kb_fmax``, ``vdb``, ``velocity_levels_db``, ``acceleration_levels_db``), and
        ``pvs_m_s`` / ``pvs_mm_s`` (peak vector sum, ``None`` for one channel).
        Band levels are ``None`` where a short record holds no DFT bin in the band (or the band
        has no energy at all); likewise any metric that is not finite.
    """
    _checks.choice(quantity, "quantity", _QUANTITIES)
    for key, name in (("weighting", weighting), ("vdv_weighting", vdv_weighting)):
        if str(name).lower() not in {w.lower() for w in WEIGHTING_NAMES if w != "KB"}:
            raise InputError(f"must be an acceleration weighting: "
                             f"{', '.join(w for w in WEIGHTING_NAMES if w != 'KB')}",
                             key=key, value=name)
    tt = _checks.signal(t, "t", min_samples=2)
    if tt.ndim != 1:
        raise InputError(f"must be 1-D; got shape {tt.shape}", key="t")
    x = _checks.signal(signals, "signals")
    x2 = x if x.ndim == 2 else x[:, None]
    if x2.shape[0] != tt.size:
        raise InputError(f"has {x2.shape[0]} samples but t has {tt.size}", key="signals")
    fs = _check_time(tt, None, key="t")
    _check_duration(tt.size, fs, None, key="t")
    n_ch = x2.shape[1]
    if names is None:
        names = [f"ch{j}" for j in range(1, n_ch + 1)]
    names = [str(n) for n in names]
    if len(names) != n_ch:
        raise InputError(f"has {len(names)} names for {n_ch} channels", key="names")

    if quantity == "velocity":
        vel, acc = x2, velocity_to_acceleration(x2, fs)
    else:
        acc, vel = x2, acceleration_to_velocity(x2, fs)

    centres = band_centres(fmin_hz, fmax_hz)
    upper = band_edges(centres)[1]
    centres = centres[upper < fs / 2.0]
    if centres.size:
        _, lv = third_octaves(vel, fs, centres[0], centres[-1], velocity_ref, band_method)
        _, la = third_octaves(acc, fs, centres[0], centres[-1], acceleration_ref, band_method)
    else:
        lv = la = np.empty((0, n_ch))

    aw = apply_weighting(acc, fs, weighting)
    res_ppv = ppv(vel)
    res = {
        "quantity": quantity,
        "fs_hz": float(fs),
        "duration_s": float(tt.size / fs),
        "n_samples": int(tt.size),
        "settings": {
            "mtvv_weighting": weighting, "running_rms_tau_s": float(tau),
            "running_rms_mode": mode, "vdv_weighting": vdv_weighting,
            "kb": f"DIN 4150-2 / DIN 45669-1: KB-weighted velocity / 1 mm/s, exponential "
                  f"tau = {KB_TAU_S} s",
            "vdb_ref_m_s": VDB_REF_M_S,
            "velocity_ref_m_s": reference_value(velocity_ref),
            "acceleration_ref_m_s2": reference_value(acceleration_ref),
            "band_method": band_method,
            "conversion": ("acceleration = spectral derivative of velocity" if quantity ==
                           "velocity" else "velocity = spectral integral of acceleration, "
                           "mean removed"),
        },
        "bands": {"centre_hz": _nums(centres), "nominal": band_labels(centres)
                  if centres.size else []},
        "channels": [],
        "pvs_m_s": None,
        "pvs_mm_s": None,
    }
    peak_acc = np.max(np.abs(acc), axis=0)
    rms_v = np.sqrt(np.mean(vel ** 2, axis=0))
    rms_a = np.sqrt(np.mean(acc ** 2, axis=0))
    rms_aw = np.sqrt(np.mean(aw ** 2, axis=0))
    m = np.atleast_1d(mtvv(aw, fs, None, tau, mode))
    d = np.atleast_1d(vdv(acc, fs, vdv_weighting))
    kb = np.atleast_1d(kb_fmax(vel, fs))
    lvdb = np.atleast_1d(vdb(vel, fs, tau, mode))
    for j in range(n_ch):
        res["channels"].append({
            "name": names[j],
            "ppv_m_s": _num(res_ppv[j]),
            "ppv_mm_s": _num(res_ppv[j] * 1e3),
            "peak_acceleration_m_s2": _num(peak_acc[j]),
            "rms_velocity_m_s": _num(rms_v[j]),
            "rms_acceleration_m_s2": _num(rms_a[j]),
            "weighted_rms_m_s2": _num(rms_aw[j]),
            "mtvv_m_s2": _num(m[j]),
            "vdv_m_s1_75": _num(d[j]),
            "kb_fmax": _num(kb[j]),
            "vdb": _num(lvdb[j]),
            "velocity_levels_db": _nums(lv[:, j]),
            "acceleration_levels_db": _nums(la[:, j]),
        })
    if n_ch >= 2:
        p = pvs(vel)
        res["pvs_m_s"], res["pvs_mm_s"] = _num(p), _num(p * 1e3)
    return res


def _fmt(v, spec):
    return "-" if v is None else format(v, spec)


def format_metrics_table(result: dict) -> str:
    """A plain-text summary of :func:`record_metrics` output (ASCII only)."""
    s = result["settings"]
    w, wv = s["mtvv_weighting"], s["vdv_weighting"]
    out = [f"{result['quantity']} record: {result['n_samples']} samples at "
           f"{result['fs_hz']:.6g} Hz ({result['duration_s']:.6g} s)",
           f"MTVV: {w}-weighted acceleration, {s['running_rms_mode']} running r.m.s., tau = "
           f"{s['running_rms_tau_s']:g} s; VDV: {wv}; KB_Fmax: DIN 4150-2 (tau = 0.125 s); "
           f"L_v: dB re 1 uin/s", ""]
    cols = [("channel", 12, None, None), ("PPV [mm/s]", 11, "ppv_mm_s", ".4g"),
            ("peak a [m/s^2]", 15, "peak_acceleration_m_s2", ".4g"),
            (f"a_w,rms({w}) [m/s^2]", 20, "weighted_rms_m_s2", ".4g"),
            (f"MTVV({w}) [m/s^2]", 18, "mtvv_m_s2", ".4g"),
            (f"VDV({wv}) [m/s^1.75]", 20, "vdv_m_s1_75", ".4g"),
            ("KB_Fmax [-]", 12, "kb_fmax", ".4g"), ("L_v [VdB]", 10, "vdb", ".1f")]
    out.append("".join(f"{c[0]:>{c[1]}}" if i else f"{c[0]:<{c[1]}}"
                       for i, c in enumerate(cols)))
    for ch in result["channels"]:
        cells = [f"{ch['name'][:11]:<12}"]
        cells += [f"{_fmt(ch[k], f):>{wd}}" for _, wd, k, f in cols[1:]]
        out.append("".join(cells))
    if result.get("pvs_mm_s") is not None:
        out.append(f"peak vector sum: {result['pvs_mm_s']:.4g} mm/s")
    nominal = result["bands"]["nominal"]
    if nominal:
        chans = result["channels"]
        for title, key, ref, unit in (
                ("velocity", "velocity_levels_db", s["velocity_ref_m_s"], "m/s"),
                ("acceleration", "acceleration_levels_db", s["acceleration_ref_m_s2"],
                 "m/s^2")):
            out += ["", f"one-third-octave {title} levels [dB re {ref:g} {unit}]"]
            out.append(f"{'band [Hz]':<10}" + "".join(f"{c['name'][:9]:>10}" for c in chans))
            for i, lab in enumerate(nominal):
                out.append(f"{lab:<10}" + "".join(f"{_fmt(c[key][i], '.1f'):>10}"
                                                  for c in chans))
    return "\n".join(out) + "\n"
