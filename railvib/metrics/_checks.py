"""Input checks shared by the metrics modules: every bad argument raises :class:`InputError`."""
from __future__ import annotations

import math

import numpy as np

from railvib.errors import InputError


def positive(value, key: str) -> float:
    """``value`` as a finite float > 0, else InputError naming ``key``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError("must be a positive number", key=key, value=value) from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError("must be a positive, finite number", key=key, value=value)
    return v


def signal(x, key: str, min_samples: int = 1) -> np.ndarray:
    """A finite float array of shape (n_t,) or (n_t, n_ch), time along axis 0."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError("must be a numeric array of shape (n_t,) or (n_t, n_ch)",
                         key=key) from None
    if a.ndim not in (1, 2):
        raise InputError(f"must have shape (n_t,) or (n_t, n_ch); got {a.ndim} dimensions "
                         f"{a.shape}", key=key)
    if a.shape[0] < min_samples:
        raise InputError(f"needs at least {min_samples} samples along axis 0; got {a.shape[0]}",
                         key=key)
    if a.ndim == 2 and a.shape[1] == 0:
        raise InputError("has no channels (shape (n_t, 0))", key=key)
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        where = tuple(int(i) for i in bad)
        raise InputError(f"contains NaN or inf (first at index {where})", key=key)
    return a


def choice(value, key: str, allowed) -> str:
    """``value`` if it is one of ``allowed`` (exact strings), else InputError listing them."""
    if value not in allowed:
        raise InputError(f"must be one of {', '.join(map(repr, allowed))}", key=key, value=value)
    return value


def scalar_or_channels(a: np.ndarray, template: np.ndarray):
    """A per-channel result: a float for 1-D input, a (n_ch,) array for 2-D input."""
    return float(a) if template.ndim == 1 else np.asarray(a, dtype=float)
