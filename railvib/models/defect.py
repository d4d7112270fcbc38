"""Singular rail defects: the four geometric shapes of the paper's Figure 8, or a measured profile."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from railvib.errors import InputError
from railvib.models._base import Model, param

DEFECT_KINDS = ("step_up", "step_down", "positive_pulse", "negative_pulse", "measured")


@dataclass(frozen=True)
class Defect(Model):
    """A singular defect on the rail head.

    ``position`` is the along-track coordinate y [m] where the defect starts, in the coordinate system of
    the study (receivers are at y = 0 unless they say otherwise). For ``measured``, the profile is read
    from ``profile_file`` (CSV, columns x [m] from the defect start, z [m] rail-top height, up positive) and
    stored in ``profile_x`` / ``profile_z``.
    """

    name: str = param("", "defect name")
    type: Literal["step_up", "step_down", "positive_pulse", "negative_pulse", "measured"] = param(
        "", "defect type")
    height: float | None = param("m", "defect height h (shape types)", default=None, gt=0, le=0.1)
    length: float | None = param("m", "defect length l (pulses: required; steps: optional ramp length, null = "
                                 "sharp step)", default=None, gt=0, le=100)
    position: float = param("m", "along-track position y of the defect start", default=0.0)
    profile_file: str | None = param("", "CSV profile for type measured (relative to the YAML file)", default=None)
    profile_x: tuple[float, ...] = param("m", "measured profile abscissae from the defect start", default=())
    profile_z: tuple[float, ...] = param("m", "measured rail-top height, up positive", default=())
    description: str = param("", "free text", default="")

    def _validate(self):
        if self.type == "measured":
            if len(self.profile_x) < 2:
                raise InputError("a measured defect needs a profile of at least 2 points (profile_file)",
                                 key="profile_file", value=self.profile_file)
            if len(self.profile_x) != len(self.profile_z):
                raise InputError("profile_x and profile_z differ in length", key="profile_z")
            x = np.asarray(self.profile_x)
            if not np.all(np.isfinite(x)) or not np.all(np.isfinite(self.profile_z)):
                raise InputError("profile contains NaN or inf", key="profile_file", value=self.profile_file)
            if np.any(np.diff(x) <= 0):
                raise InputError("profile x must increase strictly", key="profile_file", value=self.profile_file)
        else:
            needed = ("height", "length") if self.type.endswith("pulse") else ("height",)
            for k in needed:
                if getattr(self, k) is None:
                    raise InputError(f"missing required key for type {self.type!r} [m]", key=k)
            if self.profile_file is not None or self.profile_x:
                raise InputError("only type 'measured' takes a profile", key="profile_file", value=self.profile_file)

    @property
    def extent(self) -> float:
        """Length of rail the defect occupies [m] (a step occupies its ramp length)."""
        if self.type == "measured":
            return float(self.profile_x[-1] - self.profile_x[0])
        return float(self.length or 0.0)
