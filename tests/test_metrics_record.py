"""Reading CSV records, the record summary used by ``railvib metrics``, and the example script."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.metrics import (acceleration_to_velocity, format_metrics_table, kb_fmax,
                             read_record_csv, record_metrics, velocity_to_acceleration,
                             weighting)

REPO = Path(__file__).resolve().parents[1]


def write(tmp_path, text, name="rec.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def csv_text(fs=100.0, n=200, header="time,z,x", fmt="{:.6f}", delim=",", rows=None):
    lines = [header] if header else []
    for i in range(n):
        t = i / fs
        vals = rows(i, t) if rows else (math.sin(t), math.cos(t))
        lines.append(delim.join([fmt.format(t)] + [repr(float(v)) for v in vals]))
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------- reading
def test_reads_header_names_and_values(tmp_path):
    p = write(tmp_path, "# a comment\n\n" + csv_text())
    t, x, names = read_record_csv(p)
    assert names == ["z", "x"]
    assert x.shape == (200, 2) and t.shape == (200,)
    assert x[10, 0] == pytest.approx(math.sin(0.1))
    assert t[-1] == pytest.approx(1.99)


def test_reads_without_header_and_with_other_delimiters(tmp_path):
    t, x, names = read_record_csv(write(tmp_path, csv_text(header=None)))
    assert names == ["ch1", "ch2"]
    t2, x2, _ = read_record_csv(write(tmp_path, csv_text(delim=";", header="t;z;x"), "b.csv"))
    t3, x3, _ = read_record_csv(write(tmp_path, csv_text(delim="\t", header=None), "c.csv"))
    t4, x4, _ = read_record_csv(write(tmp_path, csv_text(delim="  ", header=None), "d.csv"))
    assert np.array_equal(x, x4)
    assert np.array_equal(x, x2) and np.array_equal(x, x3)


def test_printed_time_rounding_is_not_uneven_sampling(tmp_path):
    # 3 kHz written with 6 decimals: steps alternate 333 and 334 µs, i.e. print rounding
    p = write(tmp_path, csv_text(fs=3000.0, n=3300, fmt="{:.6f}"))
    t, _, _ = read_record_csv(p)
    assert (t.size - 1) / (t[-1] - t[0]) == pytest.approx(3000.0, rel=1e-5)


def expect_error(path, *fragments):
    with pytest.raises(InputError) as e:
        read_record_csv(path)
    msg = str(e.value)
    assert str(path) in msg
    for frag in fragments:
        assert frag in msg, msg
    return msg


def test_missing_and_empty_files(tmp_path):
    expect_error(tmp_path / "nope.csv", "not found")
    expect_error(write(tmp_path, "# only a comment\n\n"), "empty")
    expect_error(write(tmp_path, "time,z\n", "h.csv"), "no data rows")


def test_a_single_column_has_no_time_column(tmp_path):
    expect_error(write(tmp_path, "\n".join(str(i) for i in range(300)) + "\n"),
                 "time column", "1 column")


def test_non_numeric_and_empty_cells_name_line_and_column(tmp_path):
    text = csv_text().splitlines()
    text[5] = "0.040000,0.5,oops"
    expect_error(write(tmp_path, "\n".join(text) + "\n"), "line 6", "column 3", "(x)", "'oops'")
    text[5] = "0.040000,,0.1"
    expect_error(write(tmp_path, "\n".join(text) + "\n", "e.csv"), "line 6", "column 2 (z)",
                 "empty")


def test_nan_and_inf_cells_name_line_and_column(tmp_path):
    for bad in ("nan", "inf", "-Infinity"):
        text = csv_text().splitlines()
        text[7] = f"0.060000,{bad},0.1"
        expect_error(write(tmp_path, "\n".join(text) + "\n", f"{bad}.csv"), "line 8",
                     "column 2 (z)", "NaN or infinite")


def test_ragged_rows(tmp_path):
    text = csv_text().splitlines()
    text[9] = "0.080000,0.1"
    expect_error(write(tmp_path, "\n".join(text) + "\n"), "line 10", "2 cells", "expected 3")


def test_non_increasing_time(tmp_path):
    text = csv_text().splitlines()
    text[21] = text[20]  # a repeated time stamp at line 22
    expect_error(write(tmp_path, "\n".join(text) + "\n"), "time must increase", "line 22")


def test_uneven_sampling_names_the_worst_step(tmp_path):
    text = csv_text(fs=100.0, n=300).splitlines()
    del text[150]  # a dropped sample: the step to the old line 152 (now 151) is doubled
    text[80] = "0.795000," + text[80].split(",", 1)[1]  # and a small jitter at line 81
    msg = expect_error(write(tmp_path, "\n".join(text) + "\n"), "uneven sampling", "line 151")
    assert "0.02 s" in msg and "0.01 s" in msg


def test_too_short_record(tmp_path):
    msg = expect_error(write(tmp_path, csv_text(fs=100.0, n=50)), "at least 1 s", "100 samples")
    assert "0.5 s" in msg


# ------------------------------------------------------------------------------- conversions
def test_spectral_derivative_and_integral_of_periodic_sines():
    fs, n, f = 1000.0, 4000, 7.0  # 28 whole cycles
    t = np.arange(n) / fs
    v = 2e-3 * np.sin(2 * np.pi * f * t + 0.3)
    a = 2e-3 * 2 * np.pi * f * np.cos(2 * np.pi * f * t + 0.3)
    assert np.max(np.abs(acceleration_to_velocity(a, fs) - v)) < 1e-9 * 2e-3
    assert np.max(np.abs(velocity_to_acceleration(v, fs) - a)) < 1e-3 * np.max(np.abs(a))
    both = velocity_to_acceleration(np.column_stack([v, -v]), fs)
    assert both.shape == (n, 2) and np.allclose(both[:, 1], -both[:, 0])


def test_spectral_derivative_of_a_transient_and_of_a_non_periodic_sine():
    fs = 500.0
    t = np.arange(2000) / fs
    s = 0.05
    v = np.exp(-0.5 * ((t - 2.0) / s) ** 2) * np.sin(2 * np.pi * 12 * t)  # quiet at both ends
    dv = np.gradient(v, t)  # only for scale
    exact = np.exp(-0.5 * ((t - 2.0) / s) ** 2) * (
        2 * np.pi * 12 * np.cos(2 * np.pi * 12 * t)
        - (t - 2.0) / s ** 2 * np.sin(2 * np.pi * 12 * t))
    assert np.max(np.abs(velocity_to_acceleration(v, fs) - exact)) < 1e-6 * np.max(np.abs(dv))
    # a sine that does not fit the record: the end correction keeps the ends within 1 %
    w = 2 * np.pi * 7.3
    v = np.sin(w * t + 0.3)
    err = np.abs(velocity_to_acceleration(v, fs) - w * np.cos(w * t + 0.3)) / w
    assert err.max() < 0.01 and err[20:-20].max() < 1e-4


def test_integration_removes_offset_drift():
    fs = 1000.0
    t = np.arange(3000) / fs
    a = np.cos(2 * np.pi * 5 * t) + 0.2  # a 0.2 m/s² offset would integrate to 0.6 m/s drift
    v = acceleration_to_velocity(a, fs)
    assert abs(v.mean()) < 1e-12
    assert np.allclose(v, np.sin(2 * np.pi * 5 * t) / (2 * np.pi * 5), atol=1e-9)


# ------------------------------------------------------------------------------- record_metrics
def ramped(f, fs, duration, amp, ramp=1.0):
    t = np.arange(int(duration * fs)) / fs
    env = 0.5 * (1 - np.cos(np.pi * np.clip(np.minimum(t, duration - t) / ramp, 0, 1)))
    return t, amp * env * np.sin(2 * np.pi * f * t)


def test_record_metrics_of_a_velocity_sine():
    fs, f, amp = 1000.0, 16.0, 1e-3
    t, v = ramped(f, fs, 10.0, amp)
    res = record_metrics(t, np.column_stack([v, 0.5 * v]), "velocity", "Wm", ["z", "x"])
    json.dumps(res, allow_nan=False)  # plain, JSON-valid types only
    z, x = res["channels"]
    assert z["name"] == "z" and res["fs_hz"] == pytest.approx(fs) and res["n_samples"] == 10000
    assert z["ppv_mm_s"] == pytest.approx(1.0, rel=1e-3)  # the sampled peak
    assert z["ppv_mm_s"] == pytest.approx(1e3 * z["ppv_m_s"])
    w = 2 * np.pi * f
    assert z["peak_acceleration_m_s2"] == pytest.approx(amp * w, rel=2e-3)
    # f·τ = 16: the steady linear MTVV is |Wm(f)| ω A / √2
    assert z["mtvv_m_s2"] == pytest.approx(abs(weighting("Wm", f)) * w * amp / math.sqrt(2),
                                           rel=2e-3)
    assert z["kb_fmax"] == pytest.approx(kb_fmax(v, fs), rel=1e-12)
    assert z["vdb"] == pytest.approx(20 * math.log10(amp / math.sqrt(2) / 2.54e-8), abs=0.02)
    k = res["bands"]["nominal"].index("16")
    band = z["velocity_levels_db"][k]
    assert band == pytest.approx(10 * math.log10(np.mean(v ** 2) / 1e-18), abs=0.1)
    assert x["velocity_levels_db"][k] == pytest.approx(band - 20 * math.log10(2), abs=1e-9)
    assert res["pvs_mm_s"] == pytest.approx(math.hypot(1.0, 0.5), rel=1e-3)


def test_record_metrics_of_an_acceleration_record():
    fs, f, amp = 500.0, 8.0, 0.05
    t, a = ramped(f, fs, 6.0, amp)
    res = record_metrics(t, a, "acceleration", "Wk", vdv_weighting="Wd")
    ch = res["channels"][0]
    assert ch["peak_acceleration_m_s2"] == pytest.approx(amp, rel=1e-3)
    assert ch["ppv_m_s"] == pytest.approx(amp / (2 * np.pi * f), rel=3e-3)
    assert res["pvs_m_s"] is None
    assert res["settings"]["vdv_weighting"] == "Wd"
    # the top band is lowered to fit below Nyquist (250 Hz): 80 Hz fits, its edge is 89 Hz
    assert res["bands"]["nominal"][-1] == "80"


def test_record_metrics_short_record_bands_are_none_and_low_fs_clips_bands():
    fs = 150.0  # Nyquist 75 Hz: the 63 Hz band (edge 70.8 Hz) is the last
    t = np.arange(int(4 * fs)) / fs
    res = record_metrics(t, np.sin(2 * np.pi * 10 * t) * 1e-3, fmin_hz=0.5)
    assert res["bands"]["nominal"][-1] == "63"
    assert res["channels"][0]["velocity_levels_db"][res["bands"]["nominal"].index("0.63")] is None
    json.dumps(res, allow_nan=False)


def test_record_metrics_rejects_bad_input():
    t = np.arange(2000) / 1000.0
    x = np.zeros(2000)
    with pytest.raises(InputError, match="quantity"):
        record_metrics(t, x, "displacement")
    with pytest.raises(InputError, match="weighting"):
        record_metrics(t, x, weighting="KB")
    with pytest.raises(InputError, match="uneven"):
        record_metrics(np.r_[t[:1000], t[1001:], 2.0005], x)
    with pytest.raises(InputError, match="at least 1 s"):
        record_metrics(t[:500], x[:500])
    with pytest.raises(InputError, match="names"):
        record_metrics(t, x, names=["a", "b"])
    with pytest.raises(InputError, match="samples"):
        record_metrics(t, x[:1999])


def test_format_metrics_table_shows_every_channel_and_metric(tmp_path):
    fs = 1000.0
    t, v = ramped(10.0, fs, 3.0, 2e-3)
    res = record_metrics(t, np.column_stack([v, v / 4]), names=["vertical", "radial"])
    text = format_metrics_table(res)
    for word in ("vertical", "radial", "PPV [mm/s]", "MTVV(Wm)", "VDV(Wb)", "KB_Fmax", "VdB",
                 "peak vector sum", "dB re 1e-09 m/s", "31.5"):
        assert word in text
    assert f"{res['channels'][0]['ppv_mm_s']:.4g}" in text
    text.encode("ascii")  # prints on any console


# ------------------------------------------------------------------------------- example
def test_example_script_runs_and_writes_its_outputs(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, str(REPO / "examples" / "metrics_of_a_record.py"),
                           str(tmp_path / "out")], capture_output=True, text=True, env=env,
                          timeout=120, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "PPV [mm/s]" in proc.stdout
    res = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert [c["name"] for c in res["channels"]] == ["x", "y", "z"]
    # vertical is the largest component of the synthetic passage, as built
    z = res["channels"][2]
    assert z["ppv_mm_s"] == max(c["ppv_mm_s"] for c in res["channels"])
    t, x, names = read_record_csv(tmp_path / "out" / "record.csv")
    assert names == ["x", "y", "z"] and x.shape[1] == 3
