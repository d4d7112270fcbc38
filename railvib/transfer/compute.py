"""The 2.5D track–soil transfer function: eq. 6 (track on the soil) and eq. 7 (radiated field).

For each solved frequency ω and wavenumber k_y ≥ 0 the track equation (:mod:`railvib.transfer.trackfe`) is
solved with the soil of the flat interface given by its Galerkin flexibility Û (``railvib.soil.
interface_flexibility``; K_s = a²Û⁻¹ of ``interface_stiffness``, never inverted); the interface forces
t_s = K_s u_s then radiate to the receivers through the soil's 2.5D Green's function (``railvib.soil.green_2p5d``;
T̃_r = 0 on a flat free surface, so eq. 7 is ũ_r = Ũ_r t̃_s).

Load and signs: a unit vertical load (downward, like a wheel) — by default a wheelset's load split equally over
the two rails; H and the receptance are displacements in the load direction (positive down), H_x positive
towards +x (rail 2 and the receivers at x > 0 are on that side).

Cost shortcuts, each checked against the brute-force answer in the tests (and the benchmark):
- the response is even in k_y (K1 = K3 = 0, isotropic soil): only k_y ≥ 0 is solved;
- k_y is sampled non-uniformly per frequency, where the response lives (:mod:`railvib.transfer.grids`),
  interpolated by a cubic spline before the k_y → y transform, with the rail's k_y⁻⁴ tail added analytically;
- the problem is solved on a coarse frequency grid and H·e^{+iωr p(ω)} (p the surface-wave slowness, r the
  distance) is interpolated onto the requested grid;
- receivers that material damping has attenuated by more than e^{−11} at a frequency are skipped (H = 0);
- the number of interface elements grows with frequency (10 per Rayleigh wavelength, at least 8): the
  radiated field of a strip several wavelengths wide needs the traction's variation across it resolved.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from railvib.errors import InputError
from railvib.transfer import grids, trackfe

__all__ = ["SpringBed", "TransferFunction", "compute", "ky_transform", "elements_for"]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)


@dataclass(frozen=True)
class SpringBed:
    """A Winkler spring bed under the track instead of the soil (rigid ground: a very large stiffness).

    It has no radiated field: a :class:`TransferFunction` on a spring bed carries H = 0.

    Parameters
    ----------
    stiffness : float
        Bed stiffness per unit area of interface [N/m³]; K_s = stiffness·(element width)·I.
    """

    stiffness: float

    def __post_init__(self):
        if not (self.stiffness > 0 and math.isfinite(self.stiffness)):
            raise InputError("must be a finite number > 0 [N/m^3]", key="stiffness", value=self.stiffness)


# ------------------------------------------------------------------------------------------- result
@dataclass(frozen=True, eq=False)
class TransferFunction:
    """2.5D track–soil transfer function.

    Attributes
    ----------
    freqs : ndarray (n_f,)
        Requested output frequencies [Hz]; ``at`` and ``receptance`` return values on this grid.
    solved_freqs : ndarray (n_c,)
        Frequencies [Hz] at which eq. 6 was solved (a coarse subset of the span of ``freqs``).
    ky : ndarray (n_c, n_ky)
        Wavenumbers k_y ≥ 0 [rad/m] of each solved frequency (the response is even in k_y; the grid is
        clustered where that frequency's response lives, so it differs per frequency and has its own length:
        rows are padded with NaN, and the matching entries of ``rail``, ``H``, ``Hx`` with 0).
    x : ndarray (n_x,)
        Receiver distances from the track centre line [m] (positive towards rail 2).
    rail : ndarray complex (n_c, n_ky, 2)
        Rail displacements ũ_rail(k_y, ω) of rail 1 (x = −gauge/2) and rail 2 (x = +gauge/2) per unit point
        load at y = 0 [m²/N] (ũ(k_y) = ∫u(y)e^{+ik_y y}dy), positive in the load direction (down).
    H : ndarray complex (n_c, n_ky, n_x)
        Vertical soil-surface displacement H̃(x, k_y, ω) per unit load [m²/N], positive down.
    Hx : ndarray complex (n_c, n_ky, n_x)
        Horizontal (x) soil-surface displacement per unit load [m²/N], positive towards +x; zero where a
        receiver was skipped (attenuated) or beyond the sampled k_y.
    load : str
        "both" (unit wheelset load split equally over the two rails), "near" (rail 2) or "far" (rail 1).
    slowness : ndarray (n_c,)
        Surface-wave slowness p(ω) [s/m] used to demodulate the travel phase when interpolating in frequency.
    rail_tail : ndarray complex (n_c, 2)
        Analytic part of the y = 0 rail receptance beyond the last k_y [m/N].
    info : dict
        Inputs (hash key, options) and diagnostics (timings, grid sizes).
    """

    freqs: np.ndarray
    solved_freqs: np.ndarray
    ky: np.ndarray
    x: np.ndarray
    rail: np.ndarray
    H: np.ndarray
    Hx: np.ndarray
    load: str
    slowness: np.ndarray
    rail_tail: np.ndarray
    info: dict = field(default_factory=dict)

    # -- wavenumber → space ---------------------------------------------------------------------
    def at_solved(self, y: float = 0.0, component: str = "vertical") -> np.ndarray:
        """H(x, y, ω) [m/N] on ``solved_freqs``, shape (n_c, n_x): inverse k_y transform."""
        data = self._component(component)
        return ky_transform(self.ky, data, y)

    def at(self, y: float = 0.0, component: str = "vertical", freqs=None) -> np.ndarray:
        """H(x, y, ω) [m/N]: surface displacement at (x, y) per unit vertical load at y = 0, shape (n_f, n_x).

        Parameters
        ----------
        y : float
            Offset along the track from the load [m].
        component : {"vertical", "horizontal"}
            Displacement component (horizontal: along x, away from the track for x > 0).
        freqs : array_like, optional
            Output frequencies [Hz]; default ``self.freqs``.
        """
        Hc = self.at_solved(y, component)
        r = np.hypot(self.x, y)
        return self._to_freqs(Hc, r, freqs)

    def velocity(self, y: float = 0.0, component: str = "vertical", freqs=None) -> np.ndarray:
        """Surface velocity per unit load, iω·H [m/(N s)], shape (n_f, n_x)."""
        f = self.freqs if freqs is None else np.asarray(freqs, float)
        return 2j * np.pi * f[:, None] * self.at(y, component, f)

    def acceleration(self, y: float = 0.0, component: str = "vertical", freqs=None) -> np.ndarray:
        """Surface acceleration per unit load, −ω²·H [m/(N s²)], shape (n_f, n_x)."""
        f = self.freqs if freqs is None else np.asarray(freqs, float)
        return -(2 * np.pi * f[:, None]) ** 2 * self.at(y, component, f)

    def receptance(self, rail: str = "loaded", y: float = 0.0, freqs=None) -> np.ndarray:
        """Rail displacement at offset y per unit load [m/N], shape (n_f,).

        Parameters
        ----------
        rail : {"loaded", "near", "far"}
            Which rail; "loaded" is rail 2 for loads "both" and "near", rail 1 for "far".
        """
        idx = {"near": 1, "far": 0, "loaded": 0 if self.load == "far" else 1}
        if rail not in idx:
            raise InputError("allowed: 'loaded', 'near', 'far'", key="rail", value=rail)
        i = idx[rail]
        u = ky_transform(self.ky, self.rail[:, :, i:i + 1], y)[:, 0]
        if y == 0:
            u = u + self.rail_tail[:, i]
        return self._to_freqs(u[:, None], np.array([0.0]), freqs)[:, 0]

    def ky_spectrum(self, ky, freqs=None, component: str = "vertical") -> np.ndarray:
        """H̃(x, k_y, ω) at given wavenumbers and output frequencies, shape (n_f, n_k, n_x) [m/N · m].

        For the moving-load formulation (``railvib.freefield.moving_load_spectra`` takes a common k_y grid).
        H̃ is even: |k_y| is used; zero beyond the sampled range (evanescent there). Between solved
        frequencies H̃ is interpolated along lines of constant slowness s = k_y/ω, on which the surface-wave
        singularity k_y = ω/C_R stays put and the travel phase x·ω·Re√(p² − s²) is linear in ω: that phase is
        removed, the four nearest solved frequencies are combined by cubic Lagrange interpolation, and the
        phase is put back (each solved frequency's k_y samples are interpolated by a cubic spline). At f = 0
        the interpolation runs at constant k_y instead. Memory: n_f·n_k·n_x complex values.

        Parameters
        ----------
        ky : array_like (n_k,)
            Wavenumbers [rad/m].
        freqs : array_like, optional
            Output frequencies [Hz]; default ``self.freqs``.
        """
        from scipy.interpolate import CubicSpline
        data = self._component(component)
        k = np.abs(np.atleast_1d(np.asarray(ky, float)))
        f_c = self.solved_freqs
        n_c = len(f_c)
        f_out = self.freqs if freqs is None else np.asarray(freqs, float)
        w_c = 2 * np.pi * f_c
        w_o = 2 * np.pi * f_out
        p_o = np.interp(np.clip(f_out, f_c[0], f_c[-1]), f_c, self.slowness)
        n_nb = min(4, n_c)
        j = np.clip(np.searchsorted(f_c, f_out) - n_nb // 2, 0, n_c - n_nb)       # first of the neighbours
        out = np.zeros((f_out.size, k.size, self.x.size), complex)
        # slowness of each output point; constant k_y (NaN slowness) at f = 0
        with np.errstate(divide="ignore", invalid="ignore"):
            s_o = np.where(w_o[:, None] > 0, k[None, :] / w_o[:, None], np.nan)      # (n_f, n_k)
        xi = self.info.get("demod_damping", 0.0)

        def phase(w, p, s):
            # Re √(p*² − s²) with the damped slowness p* = p(1 − iξ): smooth through s = p
            q = np.sqrt((p * (1 - 1j * xi)) ** 2 - s ** 2 + 0j)
            q = np.where(q.imag > 0, -q, q).real
            return (w * q)[..., None] * self.x

        for c in range(n_c):
            rows = np.flatnonzero((j <= c) & (c < j + n_nb))
            if rows.size == 0:
                continue
            m = int(np.isfinite(self.ky[c]).sum())
            kc = self.ky[c, :m]
            spline = CubicSpline(kc, data[c, :m], axis=0)
            s = s_o[rows]
            kq = np.where(np.isfinite(s), s * w_c[c], k[None, :])                    # (n_r, n_k)
            vals = np.zeros(kq.shape + (self.x.size,), complex)
            inside = kq <= kc[-1]
            vals[inside] = spline(kq[inside])
            ss = np.where(np.isfinite(s), s, 0.0)
            pc = self.slowness[c]
            vals *= np.exp(1j * np.where(np.isfinite(s), 1.0, 0.0)[..., None] * phase(w_c[c], pc, ss))
            # Lagrange weight of node c for each output frequency
            wt = np.ones(rows.size)
            for i in range(n_nb):
                cc = j[rows] + i
                other = cc != c
                wt = np.where(other, wt * (f_out[rows] - f_c[np.minimum(cc, n_c - 1)])
                              / np.where(other, f_c[c] - f_c[np.minimum(cc, n_c - 1)], 1.0), wt)
            out[rows] += wt[:, None, None] * vals
        back = np.where(np.isfinite(s_o), 1.0, 0.0)[..., None] * phase(w_o[:, None], p_o[:, None],
                                                                        np.nan_to_num(s_o))
        return out * np.exp(-1j * back)

    def _component(self, component):
        if component == "vertical":
            return self.H
        if component == "horizontal":
            return self.Hx
        raise InputError("allowed: 'vertical', 'horizontal'", key="component", value=component)

    def _to_freqs(self, Hc, r, freqs):
        f_out = self.freqs if freqs is None else np.asarray(freqs, float)
        return interpolate_frequency(self.solved_freqs, Hc, f_out, r, self.slowness)

    # -- saving ---------------------------------------------------------------------------------
    def to_arrays(self) -> dict:
        """Plain arrays for NPZ storage (inverse: :meth:`from_arrays`)."""
        import json
        return dict(freqs=self.freqs, solved_freqs=self.solved_freqs, ky=self.ky, x=self.x, rail=self.rail,
                    H=self.H, Hx=self.Hx, load=np.array(self.load), slowness=self.slowness,
                    rail_tail=self.rail_tail, info=np.array(json.dumps(self.info, default=str)))

    @classmethod
    def from_arrays(cls, d) -> "TransferFunction":
        """Rebuild from :meth:`to_arrays` output (e.g. an ``np.load`` result)."""
        import json
        return cls(freqs=np.asarray(d["freqs"]), solved_freqs=np.asarray(d["solved_freqs"]),
                   ky=np.asarray(d["ky"]), x=np.asarray(d["x"]), rail=np.asarray(d["rail"]),
                   H=np.asarray(d["H"]), Hx=np.asarray(d["Hx"]), load=str(d["load"]),
                   slowness=np.asarray(d["slowness"]), rail_tail=np.asarray(d["rail_tail"]),
                   info=json.loads(str(d["info"])))


# ------------------------------------------------------------------------------------ transforms
def ky_transform(ky: np.ndarray, data: np.ndarray, y: float) -> np.ndarray:
    """Inverse wavenumber transform of an even function sampled on k_y ≥ 0.

    g(y) = (1/2π)∫ g̃(k_y) e^{−i k_y y} dk_y = (1/π)∫_0^{k_max} g̃(k_y) cos(k_y y) dk_y, with g̃ interpolated by a
    cubic spline (not-a-knot) between the samples and each interval (subdivided where cos(k_y y) oscillates)
    integrated by 4-point Gauss–Legendre.

    Parameters
    ----------
    ky : ndarray (n_c, n_ky)
        Increasing wavenumbers per frequency, starting at 0 [rad/m]; a row may end in NaN padding.
    data : ndarray (n_c, n_ky, m)
        Samples.
    y : float
        Offset [m].

    Returns
    -------
    ndarray (n_c, m)
    """
    from scipy.interpolate import CubicSpline
    ky = np.asarray(ky, float)
    out = np.empty((data.shape[0], data.shape[2]), complex)
    y = abs(float(y))
    for c in range(ky.shape[0]):
        m = int(np.isfinite(ky[c]).sum())
        k = ky[c, :m]
        sp = CubicSpline(k, data[c, :m], axis=0, bc_type="not-a-knot")
        dk = np.diff(k)
        nsub = np.maximum(1, np.ceil(dk * y / (2 * np.pi) * 4)).astype(int)
        if nsub.max() == 1:
            a, h = k[:-1], dk
        else:
            a = np.concatenate([k[i] + dk[i] * np.arange(nsub[i]) / nsub[i] for i in range(len(dk))])
            h = np.repeat(dk / nsub, nsub)
        nodes = (a[:, None] + 0.5 * h[:, None] * (_GL_X + 1)).ravel()
        wts = (0.5 * h[:, None] * _GL_W).ravel()
        vals = sp(nodes)
        out[c] = (wts * np.cos(nodes * y)) @ vals / np.pi
    return out


def interpolate_frequency(f_c, Hc, f_out, r, slowness) -> np.ndarray:
    """Interpolate H from the solved frequencies onto ``f_out`` with the travel phase removed.

    G(f) = H(f)·e^{+2πi f r p(f)} is smooth; it is interpolated by a cubic spline (extrapolated below the first
    solved frequency, e.g. to f = 0, held above the last) and the phase is put back.

    Parameters
    ----------
    f_c : ndarray (n_c,)
        Solved frequencies [Hz].
    Hc : ndarray (n_c, n_x)
        Values there.
    f_out : ndarray (n_f,)
        Output frequencies [Hz].
    r : ndarray (n_x,)
        Source–receiver distance of each column [m].
    slowness : ndarray (n_c,)
        Phase slowness p(f_c) [s/m] (interpolated linearly in between).
    """
    from scipy.interpolate import CubicSpline
    f_c = np.asarray(f_c, float)
    f_out = np.asarray(f_out, float)
    r = np.asarray(r, float)
    if f_c.size == len(f_out) and np.allclose(f_c, f_out, rtol=0, atol=1e-12):
        return np.array(Hc)
    p_c = np.asarray(slowness, float)
    G = Hc * np.exp(2j * np.pi * f_c[:, None] * r[None, :] * p_c[:, None])
    # below the first solved frequency (f = 0) the spline extrapolates (G is smooth down to ω → 0+);
    # above the last one it is held
    fo = np.minimum(f_out, f_c[-1])
    if f_c.size >= 4:
        from scipy.interpolate import PchipInterpolator
        p_o = PchipInterpolator(f_c, p_c)(np.clip(fo, f_c[0], None))     # smooth slowness, no overshoot
        Go = CubicSpline(f_c, G, axis=0, extrapolate=True)(fo)
    elif f_c.size >= 2:
        fo = np.clip(fo, f_c[0], None)
        p_o = np.interp(fo, f_c, p_c)
        Go = np.stack([np.interp(fo, f_c, G[:, j].real) + 1j * np.interp(fo, f_c, G[:, j].imag)
                       for j in range(G.shape[1])], axis=1)
    else:
        p_o = np.full(len(fo), p_c[0])
        Go = np.repeat(G[:1], len(fo), axis=0)
    return Go * np.exp(-2j * np.pi * f_out[:, None] * r[None, :] * p_o[:, None])


# ------------------------------------------------------------------------------------------ soil
def _soil_ops(soil):
    """(interface_stiffness, interface_flexibility or None, green_2p5d or None) for a Soil or a SpringBed."""
    if isinstance(soil, SpringBed):
        def Ks(width, n_el, ky, f):
            return np.broadcast_to(soil.stiffness * width / n_el * np.eye(n_el), (len(ky), n_el, n_el))
        return Ks, None, None
    from railvib import soil as soilmod
    if not hasattr(soilmod, "green_2p5d"):   # exported from railvib.soil.interface
        from railvib.soil import interface as soilmod

    def Ks(width, n_el, ky, f):
        return soilmod.interface_stiffness(soil, width, n_el, ky, f)

    def flex(width, n_el, ky, f):
        return soilmod.interface_flexibility(soil, width, n_el, ky, f)

    def green(x, ky, f, width, n_el):
        return soilmod.green_2p5d(soil, x, ky, f, width, n_el, per="force")
    return Ks, flex, green


def _radiate(U, t):
    """Receiver displacements from the interface forces, eq. 7 with T̃_r = 0.

    ``U`` (n_ky, n_x, N, 3): surface displacement (x, y, z), z up, per unit *upward* force per unit length on
    each element [m²/N] (``railvib.soil.green_2p5d(..., per="force")``); ``t`` (n_ky, N): the interface forces
    per unit length [N/m] in the load direction (downward). Returns (u_z, u_x) (n_ky, n_x): u_z positive in
    the load direction (down), u_x positive towards +x.
    """
    U = np.asarray(U)
    uz = np.einsum("kxj,kj->kx", U[..., 2], t)          # (−1)·(−1): down load, down displacement
    ux = -np.einsum("kxj,kj->kx", U[..., 0], t)         # a downward load is an upward one with its sign
    return uz, ux


N_MIN = 8       # interface elements at low frequency (receptance converged to 0.1 %, H to 1 % at 50 Hz)
N_MAX = 128


def elements_for(track, soil, freq_hz: float, per_wavelength: float = 10.0) -> int:
    """Number of interface elements at one frequency: ``per_wavelength`` constant elements per Rayleigh
    wavelength of the slowest reachable soil material (the radiated field from a strip several wavelengths
    wide depends on how its traction varies across it; constant elements converge like h²: 10 per wavelength
    ≈ 1 % in H), at least N_MIN, at most N_MAX."""
    if soil is None:
        return N_MIN
    lays = grids.reachable_layers(soil, 2 * np.pi * freq_hz)
    lam = min(lay.rayleigh_wave_speed for lay in lays) / freq_hz
    return int(min(N_MAX, max(N_MIN, math.ceil(per_wavelength * track.width / lam))))


def _check_inputs(track, soil, freqs, x):
    freqs = np.atleast_1d(np.asarray(freqs, float))
    if freqs.ndim != 1 or freqs.size == 0:
        raise InputError("needs at least one frequency [Hz]", key="freqs", value=list(freqs.ravel()))
    if not np.all(np.isfinite(freqs)):
        raise InputError("frequencies must be finite [Hz]", key="freqs", value=freqs[~np.isfinite(freqs)][0])
    if np.any(freqs < 0):
        raise InputError("frequencies must be >= 0 [Hz] (one-sided spectrum)", key="freqs",
                         value=float(freqs[freqs < 0][0]))
    if np.any(np.diff(freqs) <= 0):
        raise InputError("frequencies must be strictly increasing [Hz]", key="freqs")
    x = np.atleast_1d(np.asarray(x, float)) if np.size(x) else np.zeros(0)
    half = track.width / 2
    bad = x[~np.isfinite(x) | (np.abs(x) <= half)]
    if bad.size:
        raise InputError(f"receiver inside the track footprint: |x| must exceed half the interface width "
                         f"{half:g} m", key="receivers.distances", value=float(bad[0]))
    if not isinstance(soil, SpringBed):
        for i, lay in enumerate(soil.all_layers):
            if lay.damping_ratio <= 0:
                name = "halfspace" if lay is soil.halfspace else f"layers[{i}]"
                raise InputError(
                    "undamped soil: the Rayleigh pole then lies on the real wavenumber axis, on the integration "
                    "path of the 2.5D Green's functions, and the transfer function is singular; give a small "
                    "damping_ratio > 0 (e.g. 0.01–0.05)", key=f"{name}.damping_ratio", value=lay.damping_ratio)
    return freqs, x


def _receiver_x(receivers):
    if hasattr(receivers, "distances"):
        return np.asarray(receivers.distances, float)
    return np.atleast_1d(np.asarray(receivers, float))


def _rail_tail(fe, ky_last, u_last, load):
    """∫_{K}^{∞} ũ_rail dk/π beyond the last sample K, with ũ ≈ c/(EI* k⁴ + σ) fitted at K (σ from the
    sample; EI* K⁴ ≫ |σ| there): 1/(3 A K³) − σ/(7 A² K⁷), per rail."""
    A = fe.K4[0, 0]
    f = trackfe.load_vector(fe, load)[fe.rails]
    out = np.zeros(2, complex)
    for i in range(2):
        c = f[i]
        if c == 0:
            continue
        sigma = c / u_last[i] - A * ky_last ** 4
        out[i] = c * (1 / (3 * A * ky_last ** 3) - sigma / (7 * A ** 2 * ky_last ** 7)) / np.pi
    return out


def _demod_damping(soil):
    """Damping ratio of the surface material (smooths the demodulation phase at s = p in ky_spectrum)."""
    return 0.0 if isinstance(soil, SpringBed) else float(soil.top.damping_ratio)


def _slowness(soil, f):
    """Phase slowness used for demodulation [s/m]: the fundamental surface-wave mode of a layered soil
    (railvib.soil.rayleigh_dispersion), 1/C_R of a homogeneous one."""
    if isinstance(soil, SpringBed):
        return 0.0
    lays = grids.reachable_layers(soil, 2 * np.pi * f)
    cm = grids.surface_modes(soil, 2 * np.pi * f) if len(lays) > 1 else []
    if cm:
        return 1.0 / cm[0]
    return 1.0 / min(lay.rayleigh_wave_speed for lay in lays)


def compute(track, soil, freqs_hz, receivers, *, load: str = "both", n_elements: int | None = None,
            per_wavelength: float = 10.0, n_ky: int | None = None, ppc: float = 6.0, cluster: float = 16.0,
            df_max: float = 2.0, samples_per_beat: float = 5.0, att: float = 11.0, interpolate: bool = True,
            uniform_ky: int | None = None, ballast_mass: str = "consistent", workers: int | None = None,
            cache: bool = True, cache_dir=None, progress=None) -> TransferFunction:
    """Compute the 2.5D track–soil transfer function.

    Parameters
    ----------
    track : Track
        Ballast or slab track.
    soil : Soil or SpringBed
        Layered soil (``railvib.soil`` Green's functions) or a Winkler bed (no radiation).
    freqs_hz : array_like (n_f,)
        Output frequencies [Hz], ≥ 0, increasing (e.g. the 0 … 500 Hz grid at 0.25 Hz).
    receivers : sequence of float or Receivers
        Receiver distances x from the track centre line [m]; outside the footprint |x| > width/2. Negative x
        lie on the far side (beyond rail 1). Empty: the rail receptance only.
    load : {"both", "near", "far"}
        Unit wheelset load split equally over both rails (default), or a unit load on rail 2 (x = +gauge/2,
        near the receivers at x > 0) or rail 1.
    n_elements : int, optional
        Interface elements N at every frequency; default: :func:`elements_for` (``per_wavelength`` per Rayleigh
        wavelength, at least 8).
    per_wavelength : float
        Interface elements per Rayleigh wavelength when ``n_elements`` is not given.
    n_ky : int, optional
        k_y samples per frequency (default: the largest count the grid density asks for).
    ppc, cluster : float
        k_y grid density: points per phase cycle and clustering factor (:mod:`railvib.transfer.grids`).
    df_max, samples_per_beat : float
        Coarse frequency grid controls (:func:`railvib.transfer.grids.solved_frequencies`).
    att : float
        A receiver is skipped (H = 0) at frequencies where material damping attenuates every surface wave
        reaching it by more than e^{−att} (default 11: 1.7e-5).
    interpolate : bool
        False: solve at every requested frequency (brute force; for checks).
    uniform_ky : int, optional
        Brute force in k_y: this many uniformly spaced k_y over the same range instead of the clustered grid.
    ballast_mass : {"consistent", "lumped"}
        Ballast mass representation.
    workers : int, optional
        Worker processes over the solved frequencies (forked; default: the machine's cores, at most 4, for a
        large job, else 1). The results do not depend on it.
    cache : bool
        Load from / store to the disk cache (``RAILVIB_CACHE``, default ``~/.cache/railvib/transfer``).
    progress : callable, optional
        Called as ``progress(i, n)`` after each solved frequency.

    Returns
    -------
    TransferFunction
    """
    freqs, x = _check_inputs(track, soil, freqs_hz, _receiver_x(receivers))
    if load not in ("both", "near", "far"):
        raise InputError("allowed: 'both', 'near', 'far'", key="load", value=load)
    if n_elements is not None and (int(n_elements) != n_elements or n_elements < 1):
        raise InputError("must be a whole number >= 1", key="n_elements", value=n_elements)
    opts = dict(load=load, n_elements=n_elements, per_wavelength=per_wavelength, n_ky=n_ky, ppc=ppc,
                cluster=cluster, df_max=df_max, att=att, samples_per_beat=samples_per_beat, interpolate=interpolate,
                uniform_ky=uniform_ky, ballast_mass=ballast_mass, version=_VERSION)
    key = None
    if cache:
        from railvib.transfer import cache as cachemod
        soil_id = ["SpringBed", soil.stiffness] if isinstance(soil, SpringBed) else soil
        key = cachemod.key(track, soil_id, freqs, x, opts)
        hit = cachemod.load(key, cache_dir)
        if hit is not None:
            return hit
    t0 = time.perf_counter()
    soil_model = None if isinstance(soil, SpringBed) else soil
    fes = {}

    def fe_for(n):
        if n not in fes:
            fes[n] = trackfe.assemble(track, n, ballast_mass=ballast_mass)
        return fes[n]

    fe = fe_for(N_MIN if n_elements is None else int(n_elements))   # rail data and width (N-independent)
    if interpolate:
        fs = grids.solved_frequencies(freqs, soil_model, float(np.max(np.abs(x), initial=fe.width)),
                                      df_max=df_max, samples_per_beat=samples_per_beat)
    else:
        fs = freqs[freqs > 0].copy()
    if fs.size == 0 or fs[0] <= 0:
        raise InputError("needs at least one frequency > 0 [Hz] (f = 0 is extrapolated from the lowest)",
                         key="freqs", value=list(freqs))
    # the receptance alone is converged with N_MIN elements; the radiated field needs them per wavelength
    n_el = [int(n_elements) if n_elements is not None else
            elements_for(track, soil_model if np.size(x) else None, f, per_wavelength) for f in fs]
    # no receivers: rail receptance only (the k_y grid is then built as for a receiver at the interface edge)
    x_max = float(np.max(np.abs(x))) if x.size else fe.width
    x_near = float(np.min(np.abs(x))) if x.size else fe.width
    clearance = x_near - fe.width / 2
    Ks_fn, flex_fn, green_fn = _soil_ops(soil)

    def kmax(w):
        k = grids.track_wavenumber(fe, w)
        if soil_model is not None:
            k = max(k, grids.free_field_wavenumber(soil_model, w, clearance))
        return k

    n0 = fe.Phi.shape[0]

    def solve_one(c):
        """Everything at solved frequency c: k_y grid, eq. 6, eq. 7 (runs in a worker process if parallel)."""
        f = fs[c]
        w = 2 * np.pi * f
        N = n_el[c]
        fe_c = fe_for(N)
        ta = time.perf_counter()
        if uniform_ky:
            ky = np.linspace(0.0, kmax(w), int(uniform_ky))
        else:
            # the track's free waves on its k_y = 0 soil stiffness (rails in heave and roll, slab bending):
            # the k_y grid clusters there too
            poles = grids.track_poles(fe, w, np.asarray(Ks_fn(fe.width, n0, np.array([0.0]), f))[0])
            ky = grids.ky_grid(soil_model, fe, w, x_max, x_near, n_ky, ppc=ppc, cluster=cluster, k_max=kmax(w),
                               extra_poles=poles)
        if flex_fn is not None:   # soil flexibility: no inverse of it needed (trackfe.solve_flexibility)
            row = flex_fn(fe.width, N, ky, f)
            t_s = time.perf_counter() - ta
            u, _, t = trackfe.solve_flexibility(fe_c, ky, w, row, load)
        else:
            Ks = Ks_fn(fe.width, N, ky, f)
            t_s = time.perf_counter() - ta
            u, _, t = trackfe.solve(fe_c, ky, w, Ks, load)
        rail = u[:, fe_c.rails]
        tail = _rail_tail(fe_c, ky[-1], u[-1, fe_c.rails], load)
        out = dict(ky=ky, rail=rail, tail=tail, t_soil=t_s, t_green=0.0, uz=None)
        if green_fn is not None and x.size:
            # only k_y that still reach the nearest receiver, and only receivers that material damping has
            # not attenuated by more than e^{−att} (their H is set to 0 there)
            sel = np.flatnonzero(ky <= grids.free_field_wavenumber(soil_model, w, clearance))
            live = np.flatnonzero(np.abs(x) <= max(grids.attenuation_distance(soil_model, w, att), x_near))
            ta = time.perf_counter()
            U = green_fn(x[live], ky[sel], f, fe.width, N)
            out["t_green"] = time.perf_counter() - ta
            out["uz"], out["ux"] = _radiate(U, t[sel])
            out["sel"], out["live"] = sel, live
        return out

    n_c = len(fs)
    n_work = _workers(workers, n_c, x.size)
    results = _map(solve_one, n_c, n_work, progress)
    n_max = max(len(r["ky"]) for r in results)
    KY = np.full((n_c, n_max), np.nan)        # per-frequency grids, padded with NaN
    RAIL = np.zeros((n_c, n_max, 2), complex)
    HZ = np.zeros((n_c, n_max, len(x)), complex)
    HX = np.zeros((n_c, n_max, len(x)), complex)
    TAIL = np.empty((n_c, 2), complex)
    P = np.array([_slowness(soil, f) for f in fs])
    counts = []
    for c, r in enumerate(results):
        m = len(r["ky"])
        counts.append(m)
        KY[c, :m] = r["ky"]
        RAIL[c, :m] = r["rail"]
        TAIL[c] = r["tail"]
        if r["uz"] is not None:
            rows, cols = r["sel"][:, None], r["live"][None, :]
            HZ[c, rows, cols] = r["uz"]
            HX[c, rows, cols] = r["ux"]
    t_soil = float(sum(r["t_soil"] for r in results))
    t_green = float(sum(r["t_green"] for r in results))
    info = dict(key=key, n_solved=n_c, n_ky=n_max, demod_damping=_demod_damping(soil), workers=n_work,
                n_ky_mean=float(np.mean(counts)),
                n_elements=int(max(n_el)), n_elements_min=int(min(n_el)), n_elements_per_freq=n_el, load=load,
                seconds=time.perf_counter() - t0, seconds_soil_stiffness=t_soil, seconds_green=t_green,
                options=opts, track=getattr(track, "name", ""), soil=getattr(soil, "name", "spring bed"))
    tf = TransferFunction(freqs=freqs, solved_freqs=fs, ky=KY, x=x, rail=RAIL, H=HZ, Hx=HX, load=load,
                          slowness=P, rail_tail=TAIL, info=info)
    if cache and key is not None:
        cachemod.store(key, tf, cache_dir)
    return tf


_JOB = None


def _run_job(c):
    return _JOB(c)


def _workers(workers, n_c, n_x):
    """Worker processes: ``workers`` if given, else all cores (at most 4) for a large job, 1 for a small one."""
    import os
    if workers is not None:
        return max(1, int(workers))
    if n_c * max(n_x, 1) < 400:
        return 1
    return max(1, min(4, os.cpu_count() or 1))


_BLAS_THREAD_SETTERS = ("openblas_set_num_threads", "openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
                        "scipy_openblas_set_num_threads64_", "MKL_Set_Num_Threads")


def _single_blas_thread():
    """Limit the BLAS libraries loaded in this (worker) process to one thread each.

    Each worker is one of ``n_work`` ≤ cores processes: BLAS threads on top of that oversubscribe the cores, and
    OpenBLAS threads spin while they wait (measured on 2 cores, 2 workers: 6× the wall time of single-threaded
    BLAS). Uses the libraries' own setters through ctypes; does nothing where none is found.
    """
    import ctypes
    try:
        with open("/proc/self/maps") as fh:
            paths = {ln.split()[-1] for ln in fh if "blas" in ln.lower() or "mkl" in ln.lower()}
    except OSError:
        return
    for path in sorted(paths):
        if ".so" not in path:
            continue
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name in _BLAS_THREAD_SETTERS:
            setter = getattr(lib, name, None)
            if setter is not None:
                setter.argtypes = [ctypes.c_int]
                setter.restype = None
                setter(1)
                break


def _map(fn, n, n_work, progress):
    """[fn(0), …, fn(n−1)], in forked worker processes when n_work > 1 (the frequencies are independent)."""
    import multiprocessing as mp
    global _JOB
    if n_work > 1 and "fork" in mp.get_all_start_methods():
        _JOB = fn
        try:
            with mp.get_context("fork").Pool(n_work, initializer=_single_blas_thread) as pool:
                out = []
                for i, r in enumerate(pool.imap(_run_job, range(n), chunksize=2)):
                    out.append(r)
                    if progress is not None:
                        progress(i + 1, n)
                return out
        finally:
            _JOB = None
    out = []
    for i in range(n):
        out.append(fn(i))
        if progress is not None:
            progress(i + 1, n)
    return out


_VERSION = 2   # bump when the numerics change: invalidates cached results
