"""The stages of a study: shared results, one case, and the summary with figures and report.

A case runs the source model, combines its force densities with the (cached) transfer function into the free
field at the soil receivers and at every building's foundation points, drives the buildings with it and computes
the metrics. It writes its arrays (NPZ) and finally ``result.json``.
"""
from __future__ import annotations

import csv
import io as _io
import json
import math
import time
from pathlib import Path

import numpy as np

from railvib import metrics
from railvib.files import atomic_save_npz, atomic_write_json, atomic_write_text

SOIL_OCTAVE_REF = "velocity"          # 1e-9 m/s (ISO 1683)
BUILDING_OCTAVE_REF = "acceleration"  # 1e-6 m/s² (ISO 1683)
OCTAVE_RANGE_HZ = (2.0, 250.0)        # the 1 Hz band is narrower than 1/T of a 4 s record


# ------------------------------------------------------------------------------------------ geometry
def foundation_points(site, model) -> np.ndarray:
    """Foundation points of a building site in the study frame (x from the track centre line, y from the
    defect) [m], shape (n_fp, 2); see :func:`railvib.building.site_points`."""
    from railvib.building import site_points
    return site_points(model, site.distance, site.offset)


def receiver_distances(study_or_case, building_models: dict) -> np.ndarray:
    """Every distinct x [m] the transfer function is needed at (soil receivers and foundation points)."""
    xs = list(study_or_case.receivers.distances)
    for site in _sites(study_or_case):
        xs += list(foundation_points(site, building_models[site.label])[:, 0])
    return np.unique(np.round(np.asarray(xs, float), 9))


def _sites(s):
    return s.all_buildings if hasattr(s, "all_buildings") else s.buildings


# ------------------------------------------------------------------------------------ shared stages
def building_models(study_or_case) -> dict:
    """Assembled building models per site label (assembly is cheap; modes are cached on disk)."""
    from railvib import building
    return {site.label: building.assemble(site.building, study_or_case.soil) for site in _sites(study_or_case)}


def transfer_for(case_or_study, models: dict):
    """The track–soil transfer function of a study or case (disk-cached; computed once per study)."""
    from railvib import transfer
    return transfer.compute(case_or_study.track, case_or_study.soil, case_or_study.grid.freqs,
                            receiver_distances(case_or_study, models), cache=True)


def building_modes(model, fmax_hz: float):
    """Modes of an assembled building up to ``fmax_hz`` (disk-cached by the building module)."""
    from railvib import building
    return building.modes(model, fmax_hz=fmax_hz)


def prepare(study, out: Path, say) -> None:
    """Compute the transfer function and the building modes once, into the disk cache."""
    t0 = time.perf_counter()
    models = building_models(study)
    tf = transfer_for(study, models)
    say(f"transfer function: {len(tf.freqs)} frequencies, {len(tf.x)} distances "
        f"({time.perf_counter() - t0:.1f} s)")
    for label, m in models.items():
        t0 = time.perf_counter()
        md = building_modes(m, _modes_fmax(study.grid))
        say(f"building {label}: {md.n_modes} modes up to {_modes_fmax(study.grid):g} Hz "
            f"({time.perf_counter() - t0:.1f} s)")


def _modes_fmax(grid) -> float:
    # modes to 100 Hz cover the building range (W_m and KB weightings end at 80-100 Hz); above, the response
    # keeps the quasi-static footing terms (residual vectors)
    return min(100.0, grid.fmax_hz)


# --------------------------------------------------------------------------------------------- metrics
def receiver_metrics(vel: np.ndarray, acc: np.ndarray, fs: float, octave_of: str) -> dict:
    """Metrics of one receiver's vertical velocity [m/s] and acceleration [m/s²] histories, shape (n_t,).

    ``octave_of`` is ``"velocity"`` (soil, re 1e-9 m/s) or ``"acceleration"`` (buildings, re 1e-6 m/s²).
    """
    sig, ref = (vel, SOIL_OCTAVE_REF) if octave_of == "velocity" else (acc, BUILDING_OCTAVE_REF)
    fmin, fmax = OCTAVE_RANGE_HZ
    fmax = min(fmax, fs / 2 / 10 ** 0.05 / 1.001)
    centres, levels = metrics.third_octaves(sig, fs, fmin, fmax, ref=ref)
    return {
        "ppv_mm_s": float(metrics.ppv(vel)) * 1e3,
        "mtvv_m_s2": float(metrics.mtvv(acc, fs, weighting="Wm")),
        "vdv_m_s175": float(metrics.vdv(acc, fs, weighting="Wb")),
        "kb_fmax": float(metrics.kb_fmax(vel, fs)),
        "vdb": float(metrics.vdb(vel, fs)),
        "third_octave": {"freqs_hz": [float(c) for c in centres],
                         "levels_db": [None if not math.isfinite(v) else float(v) for v in levels],
                         "ref": f"{metrics.reference_value(ref):g} {'m/s' if octave_of == 'velocity' else 'm/s2'}"},
    }


# ------------------------------------------------------------------------------------------------ case
def run_case(case, d: Path) -> dict:
    """Run one case into folder ``d``; ``result.json`` is written last. Returns stage times [s]."""
    from railvib import freefield, source
    from railvib.models._base import to_dict
    times = {}
    t0 = time.perf_counter()
    s = case.source
    src = source.simulate(case.vehicle, case.track, case.soil, case.defect, case.speed_kmh,
                          n_per_bay=s.elements_per_bay, dt=s.time_step, dt_impact=s.impact_time_step,
                          output_rate_hz=s.output_rate, run_in=s.run_in, contact_mode=s.contact,
                          out_dir=d / "source", hook_base=None)
    src.save(d / "source")
    times["source_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    models = building_models(case)
    tf = transfer_for(case, models)
    times["transfer_load_s"] = time.perf_counter() - t0

    grid = case.grid
    freqs = grid.freqs
    t_hit = np.asarray(src.t_hit, float)
    rmax = max(case.receivers.distances)
    for site in case.buildings:
        rmax = max(rmax, float(foundation_points(site, models[site.label])[:, 0].max()))
    c_slow = 0.9 * case.soil.min_shear_wave_speed  # below the slowest Rayleigh wave
    freefield.check_window(grid.duration, float(t_hit.min()), float(t_hit.max()), rmax, c_slow)

    t0 = time.perf_counter()
    soil_pts = case.receivers.points
    ff = field_at(case, src, tf, soil_pts)
    fs = ff.fs
    vel, acc = ff.time_history("velocity"), ff.time_history("acceleration")
    atomic_save_npz(d / "freefield.npz", t=ff.times, points=soil_pts, freqs=freqs,
                    displacement_spectra=ff.displacement, velocity=vel, acceleration=acc)
    times["freefield_s"] = time.perf_counter() - t0

    base = {"id": case.id, "vehicle": case.vehicle.name, "track": case.track.name, "soil": case.soil.name,
            "defect": case.defect.name, "speed_kmh": case.speed_kmh}
    rows = []
    for i, (x, y) in enumerate(soil_pts):
        rows.append({**base, "receiver": "soil", "distance_m": float(x), "offset_m": float(y),
                     **receiver_metrics(vel[:, i], acc[:, i], fs, "velocity")})

    t0 = time.perf_counter()
    for site in case.buildings:
        rows += _building_case(case, site, models[site.label], src, tf, d, base, fs)
    times["building_s"] = time.perf_counter() - t0

    atomic_write_json(d / "result.json", {
        "case": {**base, "formulation": case.formulation, "defect_model": to_dict(case.defect)},
        "source": {**src.summary(), "wall_time_s": times["source_s"]},
        "rows": rows, "stages_s": times})
    return times


def field_at(case, src, tf, points: np.ndarray):
    """Free field of a case at points (x, y) [m] (y from the defect)."""
    from railvib import freefield
    freqs = case.grid.freqs
    xi = np.searchsorted(tf.x, np.round(points[:, 0], 9))
    if case.formulation == "fixed_defect":
        fd = src.force_density(freqs, reference="t0")
        disp = np.empty((len(freqs), len(points)), complex)
        for y in np.unique(points[:, 1]):
            sel = points[:, 1] == y
            h = tf.at(float(y), freqs=freqs)  # (n_f, n_x)
            disp[:, sel] = freefield.fixed_defect_spectra(fd, h[:, xi[sel]])
    else:
        y0 = np.asarray(src.x0, float) - case.defect.position
        k_max = np.array([float(np.nanmax(tf.ky))])
        # the ω̃ sum periodises the loads along the track with v/Δf_g: make that period exceed the train,
        # the receivers' distances and offsets, with room to spare
        span = (np.ptp(y0) + np.abs(points).max()) * 4
        dfg = freefield.force_grid_step(case.grid.df_hz, src.speed, span)
        gfreqs = np.arange(int(round(freqs[-1] / dfg)) + 1) * dfg
        fd = src.force_density(gfreqs, reference="t0")

        def h_of(j, k):  # H̃ at exactly the wavenumbers frequency j needs (interpolated at constant slowness)
            return tf.ky_spectrum(k, freqs=freqs[j:j + 1])[0]

        disp = freefield.moving_load_spectra(freqs, fd, y0, src.speed, k_max, h_of, xi, points[:, 1],
                                             force_freqs=gfreqs)
        if case.quasi_static:
            disp = disp + freefield.quasi_static_spectra(freqs, src.static_load, y0, src.speed, k_max, h_of, xi,
                                                         points[:, 1])
    return freefield.FreeField(freqs, points, disp, case.formulation)


def _building_case(case, site, model, src, tf, d: Path, base: dict, fs: float) -> list[dict]:
    from railvib import building
    pts = foundation_points(site, model)
    ff = field_at(case, src, tf, pts)
    md = building_modes(model, _modes_fmax(case.grid))
    floors = site.floors if site.floors is not None else (site.building.storeys,)
    resp = building.respond(model, ff.freqs, ff.displacement, floors=floors, modes=md)
    atomic_save_npz(d / f"building_{site.label}.npz", t=resp.times, floors=np.asarray(floors),
                    velocity=resp.velocity, acceleration=resp.acceleration, freqs=resp.freqs,
                    acceleration_spectra=resp.acceleration_spectra, foundation_points=pts)
    rows = []
    for j, fl in enumerate(floors):
        rows.append({**base, "receiver": f"building:{site.building.name}:{fl}", "distance_m": site.distance,
                     "offset_m": site.offset,
                     **receiver_metrics(resp.velocity[:, j], resp.acceleration[:, j], fs, "acceleration")})
    return rows


# ---------------------------------------------------------------------------------------------- finish
CSV_COLUMNS = ["id", "vehicle", "track", "soil", "defect", "speed_kmh", "receiver", "distance_m", "offset_m",
               "ppv_mm_s", "mtvv_m_s2", "vdv_m_s175", "kb_fmax", "vdb"]


def collect(study, out: Path) -> list[dict]:
    """The result records of the study's finished cases, in case order."""
    recs = []
    for c in study.cases():
        p = out / "cases" / c.id / "result.json"
        if p.exists():
            recs.append(json.loads(p.read_text()))
    return recs


def finish(study, out: Path, say) -> dict:
    """Write summary.json, metrics.csv, the figures and the report; return the summary."""
    recs = collect(study, out)
    rows = [r for rec in recs for r in rec["rows"]]
    summary = {"study": study.name, "cases": rows}
    atomic_write_json(out / "summary.json", summary)
    buf = _io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(out / "metrics.csv", buf.getvalue())
    if recs:
        from railvib.study import figures
        figs = figures.study_figures(study, out, recs)
        figures.write_study_report(study, out, recs, figs)
        say(f"wrote {len(figs)} figures and {out / 'report.md'}")
    return summary
