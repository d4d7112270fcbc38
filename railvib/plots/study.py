"""Figures of a study, like the paper's Figures 17–26.

Each function takes plain arrays or the case records that :mod:`railvib.study.pipeline` writes and saves one PNG.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path) -> Path:
    from railvib.files import atomic_path
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    _plt().close(fig)
    return path


def response_panels(path, title: str, series: list[dict], quantity: str, tau: float = 1.0) -> Path:
    """Three panels: time history, 1/3-octave levels, running RMS with its maximum (MTVV).

    Parameters
    ----------
    path : path
        PNG file to write.
    title : str
        Figure title.
    series : list of dict
        One per curve: ``label``, ``t`` (n_t,) [s], ``x`` (n_t,) the signal [m/s or m/s²], ``oct_f`` (n_b,) [Hz],
        ``oct_db`` (n_b,) [dB], ``oct_ref`` (str), ``rms`` (n_t,) weighted running RMS [m/s²], ``mtvv`` [m/s²].
    quantity : {"velocity", "acceleration"}
        What ``x`` is (axis label).
    """
    plt = _plt()
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    unit = "m/s" if quantity == "velocity" else "m/s²"
    for s in series:
        ax[0].plot(s["t"], s["x"], lw=0.7, label=s["label"])
        ax[1].semilogx(s["oct_f"], s["oct_db"], marker="o", ms=3, label=s["label"])
        ax[2].plot(s["t"], s["rms"], lw=1.0, label=f"{s['label']} (MTVV {s['mtvv']:.2e})")
    ax[0].set(xlabel="time [s]", ylabel=f"{quantity} [{unit}]", title="time history")
    ref = series[0]["oct_ref"] if series else ""
    ax[1].set(xlabel="1/3-octave band centre [Hz]", ylabel=f"level [dB re {ref}]", title="1/3 octaves")
    ax[2].set(xlabel="time [s]", ylabel=f"running RMS, W_m weighted, τ = {tau:g} s [m/s²]",
              title="running RMS and MTVV")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def versus_distance(path, title: str, series: list[dict]) -> Path:
    """MTVV and PPV against distance, one curve per case (``label``, ``distance`` [m], ``mtvv`` [m/s²],
    ``ppv`` [mm/s])."""
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for s in series:
        ax[0].loglog(s["distance"], s["mtvv"], marker="o", label=s["label"])
        ax[1].loglog(s["distance"], s["ppv"], marker="o", label=s["label"])
    ax[0].set(xlabel="distance from the track [m]", ylabel="MTVV [m/s²]", title="MTVV")
    ax[1].set(xlabel="distance from the track [m]", ylabel="PPV [mm/s]", title="PPV")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def spectra(path, title: str, series: list[dict], ylabel: str) -> Path:
    """Magnitude spectra against frequency (``label``, ``f`` (n_f,) [Hz], ``a`` (n_f,) magnitude)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for s in series:
        ax.plot(s["f"], s["a"], lw=0.8, label=s["label"])
    ax.set(xlabel="frequency [Hz]", ylabel=ylabel, title=title, xlim=(0, max(s["f"][-1] for s in series)))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def octave_comparison(path, title: str, series: list[dict]) -> Path:
    """1/3-octave levels and running RMS of several receivers of one case (soil, buildings)."""
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for s in series:
        ax[0].semilogx(s["oct_f"], s["oct_db"], marker="o", ms=3, label=s["label"])
        ax[1].plot(s["t"], s["rms"], lw=1.0, label=s["label"])
    ref = series[0]["oct_ref"] if series else ""
    ax[0].set(xlabel="1/3-octave band centre [Hz]", ylabel=f"acceleration level [dB re {ref}]",
              title="1/3 octaves")
    ax[1].set(xlabel="time [s]", ylabel="running RMS, W_m weighted [m/s²]", title="running RMS")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)
