"""Figures and report of a finished study, like the paper's Figures 17–26, per sweep.

:func:`study_figures` reads the results folder that :mod:`railvib.study.pipeline` writes (``cases/<id>/
result.json``, ``freefield.npz``, ``building_<label>.npz``, ``source/``) and draws, for every sweep (a study
without sweeps is one sweep ``all``):

1. the soil response at the reference distance: velocity, 1/3 octaves, W_m running RMS (Figures 17, 19);
2. MTVV and PPV against distance (Figures 18, 20);
3. per building: top-floor acceleration, 1/3 octaves, running RMS (Figures 21, 23) and its spectrum (22, 24);
4. with several buildings, for one case: the buildings' top floors against each other and against the free
   field at the building distance (Figures 25, 26);

then the wheel–rail forces of every case and the buildings' mode shapes (if :mod:`railvib.building` has a
plotting module). A sweep whose cases all appear in an earlier sweep gets no figures 1–3 of its own, and each
building comparison is drawn once (see :func:`figure_plan`). :func:`write_study_report` writes ``report.md``
and ``report.html``. Plotting itself is in :mod:`railvib.plots.study` (matplotlib is not imported here).
"""
from __future__ import annotations

import importlib
import inspect
import math
import pkgutil
import re
import warnings
from pathlib import Path

import numpy as np

from railvib import metrics
from railvib.errors import InputError
from railvib.models._base import model_hash

__all__ = ["study_figures", "write_study_report", "sweep_cases", "figure_plan", "case_label", "reference_distance",
           "soil_series", "building_series", "metrics_table", "format_metric", "METRIC_COLUMNS"]

REFERENCE_DISTANCE_M = 20.0       # the paper's Figures 17 and 19
BUILDING_SPECTRUM_FMAX_HZ = 100.0  # building response lives below ~100 Hz (ISO 2631-2 W_m: 1–80 Hz)
RMS_TAU_S = 1.0                    # ISO 2631-1 MTVV integration time
NEGATIVE_PULSE_SPEED_KMH = 120.0   # the paper's building-type comparison (Figures 25, 26)

#: Metric columns of the report table: (row key, header, format).
METRIC_COLUMNS = [
    ("ppv_mm_s", "PPV [mm/s]", ".3g"),
    ("mtvv_m_s2", "MTVV [m/s²]", ".3g"),
    ("vdv_m_s175", "VDV [m/s^1.75]", ".3g"),
    ("kb_fmax", "KB_Fmax [-]", ".3g"),
    ("vdb", "L_v [VdB re 25.4 nm/s]", ".1f"),
]


# ----------------------------------------------------------------------------------------------- helpers
def case_label(case) -> str:
    """Legend name of a case, e.g. ``negative_pulse, 120 km/h`` (a Case or a result record's ``case``)."""
    if isinstance(case, dict):
        return f"{case['defect']}, {float(case['speed_kmh']):g} km/h"
    return f"{case.defect.name}, {case.speed_kmh:g} km/h"


def reference_distance(receivers) -> float:
    """Soil receiver distance of the single-distance figures [m]: 20 m if a receiver is there, else the
    middle of the sorted distances (the upper middle for an even count)."""
    d = sorted(float(x) for x in receivers.distances)
    for x in d:
        if math.isclose(x, REFERENCE_DISTANCE_M, rel_tol=0, abs_tol=1e-9):
            return x
    return d[len(d) // 2]


def _reference_offset(receivers) -> float:
    """Along-track offset of the plotted soil receivers: the one nearest the defect [m]."""
    return float(min(receivers.offsets, key=abs))


def sweep_cases(study) -> list[tuple]:
    """The sweeps of a study with their cases and buildings.

    Returns
    -------
    list of (Sweep, list of Case, tuple of BuildingSite)
        Cases in the sweep's defect × speed order; a study without sweeps gives one sweep ``all``.
    """
    from railvib.models.study import Sweep
    sweeps = study.sweeps or (Sweep(name="all"),)
    by_key = {(model_hash(c.defect), float(c.speed_kmh)): c for c in study.cases()}
    out = []
    for sw in sweeps:
        defects = sw.defects or study.defects
        speeds = sw.speeds_kmh or study.speeds_kmh
        cases = []
        for d in defects:
            for v in speeds:
                c = by_key.get((model_hash(d), float(v)))
                if c is not None and c not in cases:
                    cases.append(c)
        sites = sw.buildings if sw.buildings is not None else study.buildings
        out.append((sw, cases, tuple(sites)))
    return out


def _slug(text: str) -> str:
    """A file-name-safe form of a label (``apartment_8storey@20m`` → ``apartment_8storey_at_20m``)."""
    s = str(text).replace("@", "_at_")
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s).strip("_.") or "x"


def _octave(row: dict) -> tuple[np.ndarray, np.ndarray, str]:
    """1/3-octave centres [Hz], levels [dB] (NaN where undefined) and reference text of a result row."""
    to = row["third_octave"]
    lv = np.array([np.nan if v is None else float(v) for v in to["levels_db"]], float)
    lv[~np.isfinite(lv)] = np.nan
    return np.asarray(to["freqs_hz"], float), lv, str(to["ref"])


def _fs(t: np.ndarray) -> float:
    t = np.asarray(t, float)
    if t.size < 2 or not t[1] > t[0]:
        raise InputError("time vector needs two increasing samples", key="t", value=t[:2].tolist())
    return 1.0 / float(t[1] - t[0])


def _running_rms(acc: np.ndarray, fs: float) -> np.ndarray:
    """W_m-weighted linear running RMS, τ = 1 s (ISO 2631-1 6.3.1; its maximum is the MTVV) [m/s²]."""
    return metrics.running_rms(metrics.apply_weighting(acc, fs, "Wm"), fs, RMS_TAU_S)


def _close(a, b) -> bool:
    return math.isclose(float(a), float(b), rel_tol=0, abs_tol=1e-6)


def _soil_row(rec: dict, x: float, y: float) -> dict | None:
    for r in rec["rows"]:
        if r["receiver"] == "soil" and _close(r["distance_m"], x) and _close(r["offset_m"], y):
            return r
    return None


def _building_row(rec: dict, site, floor: int) -> dict | None:
    name = f"building:{site.building.name}:{int(floor)}"
    for r in rec["rows"]:
        if r["receiver"] == name and _close(r["distance_m"], site.distance) and _close(r["offset_m"], site.offset):
            return r
    return None


class _Arrays:
    """NPZ files of the cases, each read once."""

    def __init__(self, out: Path):
        self.out = Path(out)
        self._cache: dict = {}

    def get(self, case_id: str, name: str) -> dict | None:
        key = (case_id, name)
        if key not in self._cache:
            p = self.out / "cases" / case_id / name
            if p.is_file():
                with np.load(p, allow_pickle=False) as z:
                    self._cache[key] = {k: z[k] for k in z.files}
            else:
                self._cache[key] = None
        return self._cache[key]


# ------------------------------------------------------------------------------------------ data series
def soil_series(rec: dict, ff: dict, x: float, y: float, octave_of: str = "velocity") -> dict:
    """Plot series of one soil receiver of one case.

    Parameters
    ----------
    rec : dict
        The case's ``result.json``.
    ff : dict
        Arrays of its ``freefield.npz``.
    x, y : float
        Receiver distance from the track and offset along it [m] (the nearest receiver is taken).
    octave_of : {"velocity", "acceleration"}
        Quantity of the 1/3-octave levels: the case's velocity levels re 1e-9 m/s from ``result.json``, or
        acceleration levels re 1e-6 m/s² (for comparison with buildings), computed here with the pipeline's
        band settings.

    Returns
    -------
    dict
        ``label, t (n_t,) [s], x (n_t,) velocity [m/s], acc (n_t,) [m/s²], oct_f [Hz], oct_db [dB], oct_ref,
        rms (n_t,) W_m running RMS [m/s²], mtvv [m/s²] (its maximum), distance, offset [m]``.
    """
    from railvib.study import pipeline
    pts = np.asarray(ff["points"], float).reshape(-1, 2)
    i = int(np.argmin(np.hypot(pts[:, 0] - x, pts[:, 1] - y)))
    t = np.asarray(ff["t"], float)
    fs = _fs(t)
    vel = np.asarray(ff["velocity"], float)[:, i]
    acc = np.asarray(ff["acceleration"], float)[:, i]
    row = _soil_row(rec, pts[i, 0], pts[i, 1]) if octave_of == "velocity" else None
    if row is None:
        row = pipeline.receiver_metrics(vel, acc, fs, octave_of)
    of, odb, oref = _octave(row)
    rms = _running_rms(acc, fs)
    return dict(label=case_label(rec["case"]), t=t, x=vel, acc=acc, oct_f=of, oct_db=odb, oct_ref=oref, rms=rms,
                mtvv=float(rms.max()), distance=float(pts[i, 0]), offset=float(pts[i, 1]))


def building_series(rec: dict, bz: dict, site, floor: int | None = None) -> dict:
    """Plot series of one building floor (default: the highest reported floor) of one case.

    Returns
    -------
    dict
        ``label, floor, t (n_t,) [s], x (n_t,) acceleration [m/s²], oct_f, oct_db, oct_ref (re 1e-6 m/s²), rms
        (n_t,) [m/s²], mtvv [m/s²], f (n_f,) [Hz], a (n_f,) |acceleration spectrum| [m/s² per Hz]``.
    """
    from railvib.study import pipeline
    floors = np.atleast_1d(np.asarray(bz["floors"])).astype(int)
    j = int(np.argmax(floors)) if floor is None else int(np.flatnonzero(floors == floor)[0])
    fl = int(floors[j])
    t = np.asarray(bz["t"], float)
    fs = _fs(t)
    acc = np.asarray(bz["acceleration"], float).reshape(len(t), -1)[:, j]
    vel = np.asarray(bz["velocity"], float).reshape(len(t), -1)[:, j]
    row = _building_row(rec, site, fl)
    if row is None:
        row = pipeline.receiver_metrics(vel, acc, fs, "acceleration")
    of, odb, oref = _octave(row)
    rms = _running_rms(acc, fs)
    spec = np.asarray(bz["acceleration_spectra"]).reshape(len(bz["freqs"]), -1)[:, j]
    return dict(label=case_label(rec["case"]), floor=fl, t=t, x=acc, oct_f=of, oct_db=odb, oct_ref=oref, rms=rms,
                mtvv=float(rms.max()), f=np.asarray(bz["freqs"], float), a=np.abs(spec))


# ------------------------------------------------------------------------------------------------ figures
def study_figures(study, out: Path, recs: list[dict]) -> list[tuple[Path, str]]:
    """Write the study's figures into ``out/figures/``.

    Parameters
    ----------
    study : railvib.models.study.Study
    out : path
        Results folder.
    recs : list of dict
        ``result.json`` of the finished cases.

    Returns
    -------
    list of (Path, str)
        PNG files and their captions, in report order.
    """
    from railvib.plots import study as plots
    out = Path(out)
    figdir = out / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    by_id = {r["case"]["id"]: r for r in recs}
    arr = _Arrays(out)
    figs: list[tuple[Path, str]] = []
    x_ref = reference_distance(study.receivers)
    y_ref = _reference_offset(study.receivers)
    used_names: set[str] = set()

    for plan in figure_plan(study, set(by_id)):
        sw, done, sites = plan["sweep"], plan["cases"], plan["sites"]
        if not done:
            continue
        name = _slug(sw.name)
        while name in used_names:
            name += "_"
        used_names.add(name)
        head = f"Sweep {sw.name}" + (f" ({sw.description})" if sw.description else "")
        if plan["repeats"] is not None:
            if plan["compare"] is not None:
                c = plan["compare"]
                figs += _building_comparison(plots, figdir, by_id[c.id], c, sites, arr, sw.name, name)
            continue

        # 1. soil at the reference distance (Figures 17, 19)
        ser = [soil_series(by_id[c.id], ff, x_ref, y_ref) for c in done
               if (ff := arr.get(c.id, "freefield.npz")) is not None]
        if ser:
            p = plots.response_panels(figdir / f"{name}_soil_{x_ref:g}m.png",
                                      f"{sw.name}: soil surface at {x_ref:g} m from the track", ser, "velocity",
                                      tau=RMS_TAU_S)
            figs.append((p, f"{head}: vertical soil-surface response at {x_ref:g} m from the track centre line "
                            f"(y = {y_ref:g} m from the defect). Left: velocity time history; middle: 1/3-octave "
                            f"velocity levels (dB re {ser[0]['oct_ref']}); right: W_m-weighted running RMS "
                            f"acceleration (τ = {RMS_TAU_S:g} s), MTVV in the legend."))

        # 2. MTVV and PPV against distance (Figures 18, 20)
        dist_ser = []
        for c in done:
            rows = sorted((r for r in by_id[c.id]["rows"] if r["receiver"] == "soil" and _close(r["offset_m"], y_ref)),
                          key=lambda r: r["distance_m"])
            if rows:
                dist_ser.append(dict(label=case_label(c), distance=[r["distance_m"] for r in rows],
                                     mtvv=[r["mtvv_m_s2"] for r in rows], ppv=[r["ppv_mm_s"] for r in rows]))
        if dist_ser:
            p = plots.versus_distance(figdir / f"{name}_soil_distance.png",
                                      f"{sw.name}: soil surface, against distance", dist_ser)
            figs.append((p, f"{head}: MTVV (W_m, τ = {RMS_TAU_S:g} s; left) and PPV of the vertical velocity "
                            f"(right) at the soil surface against the distance from the track centre line "
                            f"(y = {y_ref:g} m)."))

        # 3. buildings, top floor (Figures 21–24)
        for site in sites:
            bser = [building_series(by_id[c.id], bz, site) for c in done
                    if (bz := arr.get(c.id, f"building_{site.label}.npz")) is not None]
            if not bser:
                continue
            fl = bser[0]["floor"]
            stem = f"{name}_{_slug(site.label)}"
            p = plots.response_panels(figdir / f"{stem}_top_floor.png",
                                      f"{sw.name}: {site.label}, floor {fl}", bser, "acceleration", tau=RMS_TAU_S)
            figs.append((p, f"{head}: vertical response of {site.building.name} ({site.building.storeys} storeys, "
                            f"{site.distance:g} m from the track), floor {fl}. Left: acceleration time history; "
                            f"middle: 1/3-octave acceleration levels (dB re {bser[0]['oct_ref']}); right: W_m-"
                            f"weighted running RMS (τ = {RMS_TAU_S:g} s), MTVV in the legend."))
            fmax = min(BUILDING_SPECTRUM_FMAX_HZ, float(bser[0]["f"][-1]))
            p = plots.spectra(figdir / f"{stem}_spectrum.png",
                              f"{sw.name}: {site.label}, floor {fl}, frequency content", bser,
                              "|vertical acceleration spectrum| [m/s² per Hz]", fmax=fmax)
            figs.append((p, f"{head}: frequency content of the vertical acceleration of {site.building.name} "
                            f"at {site.distance:g} m, floor {fl} (magnitude of its Fourier transform, "
                            f"0–{fmax:g} Hz)."))

        # 4. several buildings: one case, buildings against each other and the free field (Figures 25, 26)
        if plan["compare"] is not None:
            c = plan["compare"]
            figs += _building_comparison(plots, figdir, by_id[c.id], c, sites, arr, sw.name, name)

    # 5. wheel–rail forces of every case
    for rec in recs:
        fig = _source_figure(plots, figdir, out, rec)
        if fig:
            figs.append(fig)

    # 6. mode shapes, if the building package can draw them
    figs += _mode_figures(study, figdir)
    return figs


def figure_plan(study, finished: set[str]) -> list[dict]:
    """Which figures each sweep gets.

    A sweep whose finished cases and buildings all appear in an earlier sweep would repeat that sweep's curves,
    so it gets no per-case figures (``repeats`` names the earlier sweep). The building comparison of a
    (case, buildings) pair is drawn once, with the sweep of the fewest cases that holds it (the paper's
    building_type sweep, not defect_type).

    Returns
    -------
    list of dict
        One per sweep: ``sweep``, ``cases`` (finished, in sweep order), ``sites``, ``repeats`` (str or None),
        ``compare`` (the Case of the building comparison, or None).
    """
    plan = [dict(sweep=sw, cases=[c for c in cases if c.id in finished], sites=sites, repeats=None, compare=None)
            for sw, cases, sites in sweep_cases(study)]
    for i, p in enumerate(plan):
        ids, labels = {c.id for c in p["cases"]}, {s.label for s in p["sites"]}
        for q in plan[:i]:
            if (p["cases"] and q["repeats"] is None and q["cases"] and ids <= {c.id for c in q["cases"]}
                    and labels <= {s.label for s in q["sites"]}):
                p["repeats"] = q["sweep"].name
                break
    best: dict = {}
    for i, p in enumerate(plan):
        if len(p["sites"]) >= 2 and p["cases"]:
            c = _comparison_case(p["cases"])
            key = (c.id, tuple(s.label for s in p["sites"]))
            if key not in best or len(p["cases"]) < len(plan[best[key][0]]["cases"]):
                best[key] = (i, c)
    for i, c in best.values():
        plan[i]["compare"] = c
    return plan


def _comparison_case(cases):
    """The paper's case for the building comparison (negative pulse at 120 km/h), else the first."""
    for c in cases:
        if c.defect.type == "negative_pulse" and _close(c.speed_kmh, NEGATIVE_PULSE_SPEED_KMH):
            return c
    return cases[0]


def _building_comparison(plots, figdir: Path, rec: dict, case, sites, arr: _Arrays, sweep_name: str,
                         prefix: str) -> list:
    bser, soil = [], []
    for site in sites:
        bz = arr.get(case.id, f"building_{site.label}.npz")
        if bz is None:
            continue
        s = building_series(rec, bz, site)
        s["label"] = f"{site.label}, floor {s['floor']}"
        bser.append((site, s))
    if len(bser) < 2:
        return []
    ff = arr.get(case.id, "freefield.npz")
    if ff is not None:
        pts = np.asarray(ff["points"], float).reshape(-1, 2)
        seen = set()
        for site, _ in bser:
            i = int(np.argmin(np.abs(pts[:, 0] - site.distance) * 1e6 + np.abs(pts[:, 1] - site.offset)))
            if i in seen:
                continue
            seen.add(i)
            s = soil_series(rec, ff, pts[i, 0], pts[i, 1], octave_of="acceleration")
            s["label"] = f"free field, {pts[i, 0]:g} m"
            soil.append(s)
    lab = case_label(case)
    stem = f"{prefix}_buildings"
    p1 = plots.spectra(figdir / f"{stem}_spectrum.png", f"{lab}: top floors, frequency content", [s for _, s in bser],
                       "|vertical acceleration spectrum| [m/s² per Hz]",
                       fmax=min(BUILDING_SPECTRUM_FMAX_HZ, float(bser[0][1]["f"][-1])))
    names = ", ".join(f"{site.building.name} ({site.building.storeys} storeys, {site.distance:g} m)"
                      for site, _ in bser)
    p2 = plots.octave_comparison(figdir / f"{stem}_octaves_rms.png", f"{lab}: buildings and free field",
                                 [s for _, s in bser] + soil)
    where = f"{lab} (sweep {sweep_name}, case {case.id})"
    return [(p1, f"Buildings compared, {where}: frequency content of the vertical acceleration at the top "
                 f"floor of {names}."),
            (p2, f"Buildings and free field, {where}: 1/3-octave vertical acceleration levels (left, dB re "
                 f"{bser[0][1]['oct_ref']}) and W_m-weighted running RMS (right, τ = {RMS_TAU_S:g} s) at the top "
                 f"floors and at the soil surface at the building distance without the building.")]


def _source_figure(plots, figdir: Path, out: Path, rec: dict):
    """Wheel–rail forces of one case, if its source arrays can be read."""
    try:
        from railvib.source.result import SourceResult
        src = SourceResult.load(out / "cases" / rec["case"]["id"] / "source")
    except (ImportError, InputError, OSError, KeyError, ValueError):
        return None
    cid = rec["case"]["id"]
    th = src.t_hit if np.size(src.t_hit) == src.n_wheels else None
    p = plots.wheel_forces(figdir / f"source_{_slug(cid)}.png", f"{case_label(rec['case'])}: wheel–rail forces",
                           src.t, src.force, src.static_load, t_hit=th)
    pk = float(np.max(src.force)) / 1e3
    mn = float(np.min(src.force)) / 1e3
    lost = int(np.sum(src.contact_lost))
    return (p, f"Wheel–rail contact force of each wheelset (both wheels), {case_label(rec['case'])} (case {cid}): "
               f"largest {pk:.1f} kN, smallest {mn:.1f} kN" + (f", contact lost at {lost} wheelset(s)" if lost else "")
            + "." + (" Right: against the time since each wheelset reached the defect; dashed: static load."
                     if th is not None else ""))


def _building_plotter():
    """A mode-shape plotting function of :mod:`railvib.building` (``plot*.py``), or None."""
    try:
        import railvib.building as b
    except ImportError:
        return None
    for m in pkgutil.iter_modules(b.__path__):
        if not m.name.startswith("plot"):
            continue
        try:
            mod = importlib.import_module(f"railvib.building.{m.name}")
        except ImportError as e:
            warnings.warn(f"railvib.building.{m.name} cannot be imported ({e}); no mode-shape figures", stacklevel=2)
            continue
        for fname in ("plot_mode_shapes", "plot_modes", "plot_mode_shape"):
            fn = getattr(mod, fname, None)
            if callable(fn):
                return fn
    return None


def _mode_figures(study, figdir: Path) -> list:
    """Mode-shape figures of each building by the building package's own plotting function (if any).

    The function's parameters are matched by name (model, modes, path, title); one it cannot serve is skipped.
    """
    fn = _building_plotter()
    if fn is None or not study.all_buildings:
        return []
    from railvib.study import pipeline
    sig = inspect.signature(fn)
    figs = []
    models = pipeline.building_models(study)
    for site in study.all_buildings:
        if any(site.building == s.building for s in study.all_buildings[:study.all_buildings.index(site)]):
            continue  # same building at another distance: same modes
        model = models[site.label]
        modes = pipeline.building_modes(model, pipeline._modes_fmax(study.grid))
        path = figdir / f"modes_{_slug(site.building.name)}.png"
        offer = {"model": model, "building_model": model, "bm": model, "modes": modes, "path": path, "out": path,
                 "filename": path, "file": path, "title": f"{site.building.name}: mode shapes"}
        kw, ok = {}, True
        for name, par in sig.parameters.items():
            if name in offer:
                kw[name] = offer[name]
            elif par.default is inspect.Parameter.empty and par.kind not in (par.VAR_POSITIONAL, par.VAR_KEYWORD):
                ok = False
        if not ok:
            warnings.warn(f"{fn.__module__}.{fn.__name__}{sig} takes arguments the study figures cannot give; "
                          f"no mode-shape figures", stacklevel=2)
            return figs
        try:
            res = fn(**kw)
        except Exception as e:  # noqa: BLE001 - a failed extra figure must not lose the study's report
            warnings.warn(f"mode-shape figure of {site.building.name} not drawn: {type(e).__name__}: {e}",
                          stacklevel=2)
            continue
        paths = [Path(x) for x in (res if isinstance(res, (list, tuple)) else [res]) if isinstance(x, (str, Path))]
        paths = [q for q in paths if q.suffix == ".png" and q.is_file()] or ([path] if path.is_file() else [])
        for q in paths:
            figs.append((q, f"Mode shapes of {site.building.name} ({site.building.storeys} storeys) on the study's "
                            f"soil, modes up to {pipeline._modes_fmax(study.grid):g} Hz."))
    return figs


# ------------------------------------------------------------------------------------------------- report
def format_metric(value, spec: str) -> str:
    """A metric for the report table; missing or non-finite values as ``–``."""
    if value is None or not math.isfinite(float(value)):
        return "–"
    return format(float(value), spec)


def metrics_table(recs: list[dict]) -> tuple[list[str], list[list[str]]]:
    """Header and rows of the metrics table: one row per case and receiver."""
    header = ["case", "receiver", "x [m]", "y [m]"] + [h for _, h, _ in METRIC_COLUMNS]
    rows = []
    for rec in recs:
        for r in rec["rows"]:
            rows.append([rec["case"]["id"], r["receiver"], f"{float(r['distance_m']):g}", f"{float(r['offset_m']):g}"]
                        + [format_metric(r.get(k), spec) for k, _, spec in METRIC_COLUMNS])
    return header, rows


def _g(v, digits: int = 4) -> str:
    return f"{float(v):.{digits}g}"


def _track_rows(tr) -> list[list[str]]:
    rows = [["type", tr.type, ""], ["gauge", _g(tr.gauge), "m"],
            ["rail Young's modulus", _g(tr.rail.youngs_modulus), "Pa"],
            ["rail second moment of area (per rail)", _g(tr.rail.second_moment), "m^4"],
            ["rail density", _g(tr.rail.density), "kg/m³"], ["rail area (per rail)", _g(tr.rail.area), "m²"],
            ["rail loss factor", _g(tr.rail.loss_factor), "-"],
            ["railpad stiffness per length (both rails)", _g(tr.pad.stiffness_per_length), "N/m²"],
            ["railpad damping per length (both rails)", _g(tr.pad.damping_per_length), "N s/m²"]]
    if tr.sleepers is not None:
        rows += [["sleeper spacing", _g(tr.sleepers.spacing), "m"],
                 ["sleeper mass per length", _g(tr.sleepers.mass_per_length), "kg/m"],
                 ["sleeper length", _g(tr.sleepers.length), "m"]]
    if tr.ballast is not None:
        b = tr.ballast
        rows += [["ballast stiffness per length", _g(b.stiffness_per_length), "N/m²"],
                 ["ballast damping per length", _g(b.damping_per_length), "N s/m²"],
                 ["ballast density", _g(b.density), "kg/m³"], ["ballast height", _g(b.height), "m"],
                 ["ballast area", _g(b.area), "m²"], ["ballast Poisson's ratio", _g(b.poisson_ratio), "-"]]
    if tr.slab is not None:
        s = tr.slab
        rows += [["slab bending stiffness", _g(s.bending_stiffness), "N m²"],
                 ["slab mass per length", _g(s.mass_per_length), "kg/m"], ["slab width", _g(s.width), "m"],
                 ["slab loss factor", _g(s.loss_factor), "-"], ["fastening spacing", _g(s.support_spacing), "m"]]
    rows.append(["track–soil interface width", _g(tr.width), "m"])
    return rows


def _soil_rows(soil) -> list[list[str]]:
    rows = []
    depth = 0.0
    for i, lay in enumerate(soil.all_layers):
        half = lay.thickness is None
        rows.append(["half-space" if half else f"layer {i + 1}",
                     f"from {depth:g} m" if half else f"{lay.thickness:g}",
                     _g(lay.youngs_modulus / 1e6), _g(lay.poisson_ratio), _g(lay.density),
                     f"{lay.shear_wave_speed:.1f}", f"{lay.compression_wave_speed:.1f}",
                     f"{lay.rayleigh_wave_speed:.1f}", _g(lay.damping_ratio)])
        depth += 0.0 if half else float(lay.thickness)
    return rows


def _defect_rows(cases) -> list[list[str]]:
    rows, seen = [], set()
    for c in cases:
        d = c.defect
        h = model_hash(d)
        if h in seen:
            continue
        seen.add(h)
        if d.type == "measured":
            hh = f"measured profile ({len(d.profile_x)} points, {1e3 * (max(d.profile_z) - min(d.profile_z)):.3g} mm " \
                 f"peak to peak)"
            ll = _g(d.extent)
        else:
            hh = _g(d.height * 1e3)
            ll = "sharp" if d.length is None else _g(d.length)
        rows.append([d.name, d.type, hh, ll, _g(d.position)])
    return rows


def _building_rows(study) -> list[list[str]]:
    rows = []
    for s in study.all_buildings:
        b = s.building
        floors = s.floors if s.floors is not None else (b.storeys,)
        rows.append([s.label, b.name, str(b.storeys), _g(b.storey_height), _g(b.height),
                     f"{b.footprint[0]:g} × {b.footprint[1]:g}", _g(s.distance), _g(s.offset),
                     ", ".join(str(f) for f in floors), _g(b.damping_ratio)])
    return rows


def _source_rows(recs) -> list[list[str]]:
    rows = []
    for rec in recs:
        ws = rec.get("source", {}).get("wheelsets") or []
        if not ws:
            rows.append([rec["case"]["id"], "0", "–", "–", "–", "–", "–"])
            continue
        static = [w["static_load_n"] for w in ws]
        kp = int(np.argmax([w["peak_force_n"] for w in ws]))
        km = int(np.argmin([w["min_force_n"] for w in ws]))
        lost = [str(w.get("index", k) + 1) for k, w in enumerate(ws) if w.get("contact_lost")]
        st = f"{min(static) / 1e3:.1f}" if _close(min(static), max(static)) else \
            f"{min(static) / 1e3:.1f}–{max(static) / 1e3:.1f}"
        amp = max(w["peak_force_n"] / w["static_load_n"] for w in ws)
        rows.append([rec["case"]["id"], str(len(ws)), st, f"{ws[kp]['peak_force_n'] / 1e3:.1f} ({kp + 1})",
                     f"{ws[km]['min_force_n'] / 1e3:.1f} ({km + 1})", f"{amp:.3f}",
                     "no" if not lost else "yes: wheelset " + ", ".join(lost)])
    return rows


def _formulation_text(study) -> str:
    if study.formulation == "fixed_defect":
        return ("Free-field formulation: fixed defect (the paper's). The dynamic wheel–rail force of every "
                "wheelset is applied at the defect position with its own arrival time; the travel of the wheelsets "
                "during the force pulses is neglected, and the quasi-static contribution of the axle loads is not "
                "included.")
    qs = "included" if study.quasi_static else "not included"
    return ("Free-field formulation: moving loads (Lombaert & Degrande 2009). The dynamic force of every wheelset "
            f"is applied at its moving position along the track; the quasi-static contribution of the axle loads "
            f"is {qs}.")


def write_study_report(study, out: Path, recs: list[dict], figs: list[tuple[Path, str]]) -> tuple[Path, Path]:
    """Write ``out/report.md`` and ``out/report.html``: models, metrics, source summary, figures, method.

    Parameters
    ----------
    study : railvib.models.study.Study
    out : path
        Results folder.
    recs : list of dict
        ``result.json`` of the finished cases.
    figs : list of (Path, str)
        Figures and captions from :func:`study_figures`.

    Returns
    -------
    (Path, Path)
        The Markdown and HTML files.
    """
    from railvib.study.report import write_report
    out = Path(out)
    cases = study.cases()
    done = {r["case"]["id"] for r in recs}
    v = study.vehicle
    g = study.grid
    title = f"railvib study: {study.name}"
    B = [("h", 1, title)]
    if study.description:
        B.append(("p", study.description))
    missing = [c.id for c in cases if c.id not in done]
    B.append(("p", f"{len(done & {c.id for c in cases})} of {len(cases)} cases finished."
                   + (f" Not finished (no result): {', '.join(missing)}." if missing else "")))

    B.append(("h", 2, "Models"))
    speeds = sorted({c.speed_kmh for c in cases})
    B.append(("p", f"Vehicle: {v.name}, {v.n_cars} car(s), {v.n_axles} wheelsets, total mass "
                   f"{v.total_mass / 1e3:.1f} t, length {v.train_length:g} m, wheel radius {v.wheel_radius:g} m. "
                   f"Speeds: {', '.join(f'{s:g}' for s in speeds)} km/h."))
    B.append(("p", f"Track: {study.track.name} ({study.track.type})."))
    B.append(("table", ["track parameter", "value", "unit"], _track_rows(study.track)))
    B.append(("p", f"Soil: {study.soil.name}" + (" (homogeneous half-space)." if study.soil.is_homogeneous
                                                  else f" ({len(study.soil.layers)} layer(s) over a half-space).")))
    B.append(("table", ["soil", "thickness [m]", "E [MPa]", "ν [-]", "ρ [kg/m³]", "C_s [m/s]", "C_p [m/s]",
                        "C_R [m/s]", "ξ [-]"], _soil_rows(study.soil)))
    B.append(("p", "Defects:"))
    B.append(("table", ["defect", "type", "h [mm]", "l [m]", "position [m]"], _defect_rows(cases)))
    if study.all_buildings:
        B.append(("p", "Buildings (distance: track centre line to the near facade; offset: building centre along "
                       "the track from the defect):"))
        B.append(("table", ["site", "building", "storeys", "storey height [m]", "height [m]", "footprint [m]",
                            "distance [m]", "offset [m]", "floors reported", "ξ [-]"], _building_rows(study)))
    r = study.receivers
    B.append(("p", f"Soil receivers ({r.name}): distances {', '.join(f'{x:g}' for x in r.distances)} m from the "
                   f"track centre line, offsets {', '.join(f'{y:g}' for y in r.offsets)} m along the track from "
                   f"the defect; vertical component."))
    B.append(("p", f"Frequency grid: 0 to {g.fmax_hz:g} Hz in steps of {g.df_hz:g} Hz; time histories of "
                   f"{g.duration:g} s at {g.dt:g} s steps ({1 / g.dt:g} Hz)."))
    B.append(("p", _formulation_text(study)))

    B.append(("h", 2, "Sweeps"))
    sw_rows = []
    for (sw, scases, sites), plan in zip(sweep_cases(study), figure_plan(study, done)):
        note = []
        if plan["repeats"]:
            note.append(f"its curves are in the figures of sweep {plan['repeats']}")
        if plan["compare"] is not None:
            note.append(f"building comparison: {case_label(plan['compare'])}")
        sw_rows.append([sw.name, sw.description or "–", "; ".join(case_label(c) for c in scases),
                        ", ".join(s.label for s in sites) or "–",
                        f"{sum(c.id in done for c in scases)}/{len(scases)}", "; ".join(note) or "–"])
    B.append(("table", ["sweep", "description", "cases", "buildings", "finished", "figures"], sw_rows))

    B.append(("h", 2, "Metrics per case and receiver"))
    B.append(("p", "PPV: peak vertical particle velocity. MTVV: maximum of the 1 s running RMS of the W_m-weighted "
                   "vertical acceleration. VDV: vibration dose value of the W_b-weighted vertical acceleration over "
                   "the record. KB_Fmax: maximum KB_F(t), the KB-weighted velocity over 1 mm/s with "
                   "the 0.125 s exponential RMS (DIN 4150-2). L_v: velocity level of the maximum 1 s running RMS "
                   "velocity (FTA). Receiver 'soil': free field at the soil surface; 'building:NAME:FLOOR': the "
                   "building's output node on that floor."))
    header, rows = metrics_table(recs)
    B.append(("table", header, rows))

    B.append(("h", 2, "Source: wheel–rail forces"))
    B.append(("p", "Per case: static wheelset load, largest and smallest contact force (wheelset number, front "
                   "to rear), largest dynamic amplification (peak / static load), and whether a wheel left the rail."))
    B.append(("table", ["case", "wheelsets", "static load [kN]", "peak force [kN] (wheelset)",
                        "min force [kN] (wheelset)", "max peak/static [-]", "contact lost"], _source_rows(recs)))

    B.append(("h", 2, "Figures"))
    if not figs:
        B.append(("p", "No figures."))
    for path, caption in figs:
        p = Path(path)
        try:
            rel = p.resolve().relative_to(out.resolve()).as_posix()
        except ValueError:
            rel = p.as_posix()
        B.append(("img", rel, caption))

    B.append(("h", 2, "How these results were computed"))
    B.append(("p", "Each case follows the hybrid chain of Connolly, Galvín, Olivier, Romero and Kouroussis. "
                   "(1) Source: the train passing the defect is simulated in the time domain in Exudyn: a multibody "
                   "vehicle in the vertical plane on a 2D track (Euler–Bernoulli rail on discrete railpads, sleepers "
                   "and ballast) over a coupled lumped-mass (CLM) model of the soil, with Hertz wheel–rail contact "
                   "along the defect geometry; the result is the contact force of every wheelset. (2) Path: the "
                   "track–soil transfer functions are computed once per study with a 2.5D finite element–boundary "
                   "element model of the track on the soil; combined with the spectra of the dynamic "
                   "contact forces they give the free-field vertical response at the soil surface. (3) Buildings: "
                   "each building is a 3D finite element model (beam columns and edge beams, shell floors and "
                   "walls) on spring–dashpot footings; its modes are computed once per study and the free field at "
                   "its foundation points drives the modal model. Time histories come from the inverse FFT on the "
                   "frequency grid above."))
    from railvib.study.pipeline import OCTAVE_RANGE_HZ
    B.append(("p", "Metrics: frequency weightings W_m and W_b of ISO 8041-1:2017 (ISO 2631-2, BS 6472-1) and "
                   "KB of DIN 45669-1, applied as exact analogue responses; MTVV, linear running RMS with τ = 1 s "
                   "(ISO 2631-1:1997 6.3.1); VDV (ISO 2631-1:1997 6.3.2, BS 6472-1); KB_Fmax (DIN 4150-2, "
                   "τ = 0.125 s); L_v in VdB re 1 µin/s = 2.54e-8 m/s (FTA Transit Noise and Vibration Impact "
                   "Assessment Manual, 2018); "
                   f"one-third-octave levels in IEC 61260-1 base-10 bands ({OCTAVE_RANGE_HZ[0]:g} to "
                   f"{OCTAVE_RANGE_HZ[1]:g} Hz centres, below the Nyquist limit) as the band RMS over the record, "
                   "soil velocity re 1e-9 m/s and building acceleration re 1e-6 m/s² (ISO 1683)."))
    return write_report(out, B, title)
