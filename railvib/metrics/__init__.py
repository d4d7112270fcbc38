"""Vibration metrics: frequency weightings, running r.m.s., MTVV, VDV, PPV, KB, VdB, 1/3 octaves.

Pure functions on numpy arrays in SI units, time along axis 0. Standards followed (each module
says which clause):

* :mod:`railvib.metrics.weighting` — ISO 8041-1:2017 weightings ``Wb Wc Wd We Wj Wk Wm``
  (ISO 2631-1, -2, -4; BS 6841, BS 6472-1) and the DIN 45669-1 / DIN 4150-2 ``KB`` weighting,
  applied as exact analogue responses in the frequency domain.
* :mod:`railvib.metrics.timedomain` — running r.m.s. and MTVV (ISO 2631-1 6.3.1), VDV
  (ISO 2631-1 6.3.2), PPV and peak vector sum, KB_F(t)/KB_Fmax/KB_FTm (DIN 4150-2,
  DIN 45669-1), L_v in VdB (FTA manual 2018).
* :mod:`railvib.metrics.levels` — IEC 61260-1 base-10 one-third-octave bands, band levels,
  references (ISO 1683, DIN 45672-1, FTA).
* :mod:`railvib.metrics.record` — reading a CSV record and computing everything for the CLI.
"""
from __future__ import annotations

from railvib.metrics.levels import (REFERENCES, band_centres, band_edges, band_labels,
                                    band_numbers, level_db, nominal_frequencies,
                                    reference_value, third_octaves)
from railvib.metrics.record import (acceleration_to_velocity, format_metrics_table,
                                    read_record_csv, record_metrics, velocity_to_acceleration)
from railvib.metrics.timedomain import (KB_TAU_S, KB_V0_M_S, VDB_REF_M_S, kb_f, kb_fmax,
                                        kb_ftm, mtvv, ppv, pvs, running_rms, vdb, vdv,
                                        vdv_total)
from railvib.metrics.weighting import (PARAMETERS, WEIGHTING_NAMES, apply_weighting,
                                       weighting, weighting_decay_time)

__all__ = [
    "weighting", "apply_weighting", "weighting_decay_time", "WEIGHTING_NAMES", "PARAMETERS",
    "running_rms", "mtvv", "vdv", "vdv_total", "ppv", "pvs", "kb_f", "kb_fmax", "kb_ftm", "vdb",
    "VDB_REF_M_S", "KB_V0_M_S", "KB_TAU_S",
    "band_numbers", "band_centres", "band_edges", "nominal_frequencies", "band_labels",
    "third_octaves", "level_db", "reference_value", "REFERENCES",
    "read_record_csv", "record_metrics", "format_metrics_table",
    "velocity_to_acceleration", "acceleration_to_velocity",
]
