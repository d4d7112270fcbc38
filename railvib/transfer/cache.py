"""Disk cache of transfer functions, keyed by a hash of every input.

Directory: ``$RAILVIB_CACHE`` (the folder itself) or ``~/.cache/railvib/transfer``. Files are written to a
temporary name and moved into place with ``os.replace``, so a crashed or concurrent writer never leaves a
half-written entry behind.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from railvib.files import atomic_save_npz
from railvib.models._base import model_hash

__all__ = ["cache_dir", "key", "load", "store", "path_for"]


def cache_dir(override=None) -> Path:
    """The cache folder (``override``, else ``$RAILVIB_CACHE``, else ``~/.cache/railvib/transfer``)."""
    if override is not None:
        return Path(override)
    env = os.environ.get("RAILVIB_CACHE")
    if env:
        return Path(env)
    return Path.home() / ".cache" / "railvib" / "transfer"


def key(track, soil, freqs, x, options) -> str:
    """SHA-256 key of all inputs of :func:`railvib.transfer.compute`."""
    return model_hash(track, soil, extra=dict(freqs=np.asarray(freqs, float), x=np.asarray(x, float),
                                              options=options))


def path_for(k: str, override=None) -> Path:
    """File of a cache entry."""
    return cache_dir(override) / f"tf-{k[:32]}.npz"


def load(k: str, override=None):
    """The cached :class:`TransferFunction` of key ``k``, or None (missing or unreadable entry)."""
    from railvib.transfer.compute import TransferFunction
    p = path_for(k, override)
    if not p.exists():
        return None
    try:
        with np.load(p, allow_pickle=False) as d:
            tf = TransferFunction.from_arrays(d)
    except Exception:   # a corrupt or old-format entry is recomputed, never trusted
        return None
    if tf.info.get("key") != k:
        return None
    return tf


def store(k: str, tf, override=None) -> Path:
    """Write ``tf`` under key ``k`` atomically; returns the file path."""
    # uncompressed: complex spectra hardly compress, and loading must take about a second
    return atomic_save_npz(path_for(k, override), compressed=False, **tf.to_arrays())
