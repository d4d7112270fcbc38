"""railvib: ground and building vibration from trains passing singular rail defects.

The hybrid time–frequency chain of Connolly, Galvín, Olivier, Romero & Kouroussis:
multibody source (Exudyn) → 2.5D FE–BE track–soil transfer → free field → building → metrics.
"""
from __future__ import annotations

__version__ = "0.1.0"

from railvib.errors import InputError  # noqa: E402

__all__ = ["InputError", "load", "__version__"]


def load(path):
    """Read any railvib model file (YAML) and return its typed, validated model object.

    Parameters
    ----------
    path : str or pathlib.Path
        A model file, or the name of a built-in model such as ``"vehicles/am96"``.

    Returns
    -------
    Vehicle, Track, Soil, Defect, Building, Receivers or Study
    """
    from railvib.io import load as _load
    return _load(path)
