"""Metrics of a vibration record: write a CSV, read it back, compute and print every metric.

Usage::

    python examples/metrics_of_a_record.py [OUTDIR]

OUTDIR (default: the current directory) receives ``record.csv`` (a synthetic three-component
floor velocity: a 5 s train passage, one wheel impact per axle) and ``metrics.json``. The same
numbers come from ``railvib metrics OUTDIR/record.csv``.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from railvib.metrics import format_metrics_table, read_record_csv, record_metrics


def synthetic_passage(fs: float = 1000.0, duration: float = 5.0):
    """Velocity [m/s] of a floor excited by 8 axle impacts, with a quiet start and end."""
    t = np.arange(int(duration * fs)) / fs
    v = np.zeros((t.size, 3))
    axles = 0.6 + np.array([0.0, 0.17, 1.0, 1.17, 1.5, 1.67, 2.5, 2.67])  # s
    modes = [(11.5, 0.03, 1.0), (28.8, 0.05, 0.6)]  # building mode, soil peak (Hz, ζ, weight)
    gains = (0.15e-3, 0.1e-3, 0.5e-3)  # x, y, z peak velocity per impact [m/s]
    for ta in axles:
        tau = np.clip(t - ta, 0.0, None)
        for f, zeta, w in modes:
            resp = w * np.exp(-zeta * 2 * np.pi * f * tau) * np.sin(2 * np.pi * f * tau)
            for j, g in enumerate(gains):
                v[:, j] += g * resp
    return t, v


def main(outdir: Path) -> dict:
    outdir.mkdir(parents=True, exist_ok=True)
    t, v = synthetic_passage()
    csv_path = outdir / "record.csv"
    with open(csv_path, "w", encoding="utf-8") as fh:
        fh.write("# synthetic floor velocity [m/s]\ntime_s,x,y,z\n")
        for ti, row in zip(t, v):
            fh.write(f"{ti:.6f}," + ",".join(f"{x:.6e}" for x in row) + "\n")

    t, signals, names = read_record_csv(csv_path)
    result = record_metrics(t, signals, quantity="velocity", weighting="Wm", names=names)
    print(format_metrics_table(result))
    (outdir / "metrics.json").write_text(json.dumps(result, indent=1, allow_nan=False))
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd())
