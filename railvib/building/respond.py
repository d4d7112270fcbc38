"""Building response to prescribed free-field soil motion at the foundation points.

The soil motion u_g(t) at foundation point p drives its node through the footing spring and dashpot: the
node feels the force K_p u_g + D_p u̇_g (it is not moved rigidly). Every point has its own history, in x, y
(optional) and z.

Two solutions of the same matrices (reduced if the modes were computed on the reduced model):

- **modal** (main path): frequency-domain modal superposition. The basis is the mass-normalised modes Φ
  (up to ``modes.fmax_hz``) plus residual vectors of the footing loads (pseudo-modes that make the footings'
  quasi-static motion exact); with modal damping ξ on every basis vector and the footing dashpots projected
  on the basis (coupling the modes: non-proportional damping), the modal equations
  [−ω² I + iω (diag(2ξω_i) + Φ_Bᵀ D Φ_B) + diag(ω_i²)] η = Φ_Bᵀ (K + iω D) û_g
  are solved for all frequencies at once through the eigen-decomposition of their state-space form (done
  once per modes and ξ, kept with the cached modes).
- **newmark** (cross-check): average-acceleration Newmark integration from rest of
  M ü + (D + C_ξ) u̇ + K u = K u_g + D u̇_g with C_ξ = (MΦ) diag(2ξω_i) (MΦ)ᵀ (the same modal damping),
  optionally with sub-steps of the record's Δt (band-limited interpolation of the input).

Conventions are the free field's (:mod:`railvib.freefield`): a spectrum is ĝ(ω) = ∫ g(t) e^{−iωt} dt
[unit·s] on f_k = k·Δf; arrays put frequency or time first. Components are ordered (x, y, z).
"""
from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from railvib.building.assemble import BuildingModel
from railvib.building.eigen import factor_symmetric
from railvib.building.modal import Modes, modes as compute_modes
from railvib.errors import InputError

__all__ = ["SupportMotion", "BuildingResponse", "respond", "read_support_motion_csv"]

_QUANT = ("displacement", "velocity", "acceleration")
_COMP = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class SupportMotion:
    """Free-field soil displacement at the foundation points, as spectra.

    Build with :meth:`from_time` (time histories, e.g. a record or an inverse FFT) or :meth:`from_spectra`
    (the free field's grid, e.g. 0–500 Hz at 0.25 Hz).

    Attributes
    ----------
    freqs : ndarray (n_f,)
        Grid f_k = k·Δf [Hz].
    displacement : ndarray (n_f, n_p, 3) complex
        Displacement spectra û_g [m s] of each foundation point, components (x, y, z).
    n_t : int
        Number of time samples of the (possibly padded) records the grid stands for, 2(n_f − 1).
    n_record : int
        Samples of the original record (outputs are cut to it).
    """

    freqs: np.ndarray
    displacement: np.ndarray
    n_t: int
    n_record: int

    @property
    def n_points(self) -> int:
        """Number of foundation points."""
        return self.displacement.shape[1]

    @property
    def df(self) -> float:
        """Frequency step [Hz]."""
        return float(self.freqs[1] - self.freqs[0])

    @property
    def dt(self) -> float:
        """Time step of the records 1/(n_t Δf) [s]."""
        return 1.0 / (self.n_t * self.df)

    @classmethod
    def from_time(cls, dt: float, z, x=None, y=None, *, quantity: str = "displacement", pad: float = 2.0):
        """Support motion from time histories sampled at ``dt``.

        Parameters
        ----------
        dt : float
            Time step [s].
        z : array (n_t, n_p)
            Vertical motion of each foundation point [m, m/s or m/s²]; (n_t,) for one history at every point.
        x, y : array (n_t, n_p), optional
            Horizontal motion (default zero).
        quantity : {"displacement", "velocity", "acceleration"}
            What the histories are; velocity and acceleration are integrated in the frequency domain
            (zero mean displacement).
        pad : float
            Zero-padding factor of the records (≥ 1) so that the frequency-domain solution, periodic in the
            padded length, does not wrap the building's ring-down onto the record's start.
        """
        if not (isinstance(dt, (int, float)) and dt > 0 and math.isfinite(dt)):
            raise InputError("must be > 0 [s]", key="dt", value=dt)
        if quantity not in _QUANT:
            raise InputError(f"allowed: {', '.join(_QUANT)}", key="quantity", value=quantity)
        if not pad >= 1:
            raise InputError("must be >= 1", key="pad", value=pad)
        zz = _as_2d(z, "z")
        n_rec, n_p = zz.shape
        if n_rec < 4:
            raise InputError("a record needs at least 4 samples", key="z", value=n_rec)
        comps = []
        for key, arr in (("x", x), ("y", y), ("z", zz)):
            if arr is None:
                comps.append(np.zeros((n_rec, n_p)))
                continue
            a = _as_2d(arr, key)
            if a.shape[0] != n_rec:
                raise InputError(f"needs {n_rec} samples like z", key=key, value=a.shape[0])
            if a.shape[1] == 1 and n_p > 1:
                a = np.repeat(a, n_p, axis=1)
            if a.shape[1] != n_p:
                raise InputError(f"needs {n_p} foundation points like z", key=key, value=a.shape[1])
            comps.append(a)
        n_t = int(2 * math.ceil(pad * n_rec / 2))
        g = np.stack(comps, axis=-1)  # (n_rec, n_p, 3)
        spec = np.fft.rfft(g, n=n_t, axis=0) * dt
        freqs = np.fft.rfftfreq(n_t, dt)
        spec = _to_displacement(spec, freqs, quantity)
        return cls(freqs=freqs, displacement=spec, n_t=n_t, n_record=n_rec)

    @classmethod
    def from_spectra(cls, freqs, z, x=None, y=None, *, quantity: str = "displacement"):
        """Support motion from spectra on the grid f_k = k·Δf, k = 0 … N (the free field's).

        Parameters
        ----------
        freqs : array (n_f,)
            Frequencies [Hz], starting at 0.
        z : array (n_f, n_p) complex
            Vertical spectra ĝ = ∫ g e^{−iωt} dt [m s, m or m/s] of each foundation point.
        x, y : array (n_f, n_p) complex, optional
            Horizontal spectra (default zero).
        quantity : {"displacement", "velocity", "acceleration"}
        """
        freqs = np.asarray(freqs, dtype=float)
        if freqs.ndim != 1 or len(freqs) < 3 or freqs[0] != 0 or not np.allclose(
                np.diff(freqs), freqs[1], rtol=1e-9, atol=0):
            raise InputError("the grid must be f_k = k·Δf from 0 Hz with at least 3 points", key="freqs")
        if quantity not in _QUANT:
            raise InputError(f"allowed: {', '.join(_QUANT)}", key="quantity", value=quantity)
        zz = _as_2d(z, "z", complex)
        if zz.shape[0] != len(freqs):
            raise InputError(f"needs {len(freqs)} frequencies", key="z", value=zz.shape[0])
        comps = []
        for key, arr in (("x", x), ("y", y), ("z", zz)):
            if arr is None:
                comps.append(np.zeros(zz.shape, dtype=complex))
                continue
            a = _as_2d(arr, key, complex)
            if a.shape != zz.shape:
                raise InputError(f"needs shape {zz.shape} like z", key=key, value=a.shape)
            comps.append(a)
        spec = _to_displacement(np.stack(comps, axis=-1), freqs, quantity)
        n_t = 2 * (len(freqs) - 1)
        return cls(freqs=freqs, displacement=spec, n_t=n_t, n_record=n_t)

    def time_history(self, quantity: str = "displacement") -> np.ndarray:
        """Records (n_record, n_p, 3) [m, m/s or m/s²]."""
        return _irfft(_derive(self.displacement, self.freqs, quantity), self.n_t, self.dt)[:self.n_record]


def _as_2d(a, key, dtype=float):
    try:
        arr = np.asarray(a, dtype=dtype)
    except (TypeError, ValueError):
        raise InputError("expected an array of numbers", key=key) from None
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2:
        raise InputError("expected shape (n_samples, n_points)", key=key, value=arr.shape)
    if not np.all(np.isfinite(arr)):
        raise InputError("contains non-finite values", key=key)
    return arr


def _to_displacement(spec, freqs, quantity):
    w = 2 * np.pi * np.asarray(freqs)
    shape = (-1,) + (1,) * (spec.ndim - 1)
    if quantity == "displacement":
        return spec.astype(complex)
    iw = (1j * w).reshape(shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = spec / iw if quantity == "velocity" else spec / iw ** 2
    out[0] = 0.0
    return out


def _derive(U, freqs, quantity):
    w = 2 * np.pi * np.asarray(freqs)
    iw = (1j * w).reshape((-1,) + (1,) * (U.ndim - 1))
    return {"displacement": U, "velocity": iw * U, "acceleration": iw ** 2 * U}[quantity]


def _irfft(spec, n_t, dt):
    return np.fft.irfft(spec, n=n_t, axis=0) / dt


@dataclass(frozen=True)
class BuildingResponse:
    """Response at output nodes.

    Attributes
    ----------
    t : ndarray (n_t,)
        Times [s] (``times`` is an alias).
    freqs : ndarray (n_f,)
        Frequencies of the spectra [Hz] (rfft grid of the histories).
    nodes : ndarray (n_out,) int
        Mesh nodes; ``floors`` (n_out,) their floors; ``xyz`` (n_out, 3) their positions [m].
    displacement_xyz, velocity_xyz, acceleration_xyz : ndarray (n_t, n_out, 3)
        Time histories [m, m/s, m/s²], components (x, y, z). ``displacement``, ``velocity`` and
        ``acceleration`` are their vertical components (n_t, n_out).
    method : str
        "modal" or "newmark".
    n_modes : int
        Modes used (and, for Newmark, damped by ξ).
    """

    t: np.ndarray
    freqs: np.ndarray
    nodes: np.ndarray
    floors: np.ndarray
    xyz: np.ndarray
    displacement_xyz: np.ndarray = field(repr=False)
    velocity_xyz: np.ndarray = field(repr=False)
    acceleration_xyz: np.ndarray = field(repr=False)
    method: str = "modal"
    n_modes: int = 0

    @property
    def times(self) -> np.ndarray:
        """Alias of ``t`` [s]."""
        return self.t

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return float(self.t[1] - self.t[0])

    @property
    def displacement(self) -> np.ndarray:
        """Vertical displacement (n_t, n_out) [m]."""
        return self.displacement_xyz[:, :, 2]

    @property
    def velocity(self) -> np.ndarray:
        """Vertical velocity (n_t, n_out) [m/s]."""
        return self.velocity_xyz[:, :, 2]

    @property
    def acceleration(self) -> np.ndarray:
        """Vertical acceleration (n_t, n_out) [m/s²]."""
        return self.acceleration_xyz[:, :, 2]

    @property
    def acceleration_spectra(self) -> np.ndarray:
        """Vertical acceleration spectra (n_f, n_out) [m/s]."""
        return self.spectrum("acceleration", "z")

    def time_history(self, quantity: str = "acceleration", component: str = "z") -> np.ndarray:
        """(n_t, n_out) history of one quantity and component (x, y or z)."""
        if quantity not in _QUANT:
            raise InputError(f"allowed: {', '.join(_QUANT)}", key="quantity", value=quantity)
        if component not in _COMP:
            raise InputError("allowed: x, y, z", key="component", value=component)
        return getattr(self, quantity + "_xyz")[:, :, _COMP[component]]

    def spectrum(self, quantity: str = "acceleration", component: str = "z") -> np.ndarray:
        """(n_f, n_out) complex spectrum ĝ = ∫ g e^{−iωt} dt of one history [unit·s]."""
        return np.fft.rfft(self.time_history(quantity, component), axis=0) * self.dt

    def labels(self) -> list[str]:
        """Readable output names, e.g. ``floor8@(6,6)``."""
        return [f"floor{f}@({x:g},{y:g})" for f, (x, y, _) in zip(self.floors, self.xyz)]


# ------------------------------------------------------------------------------------------------ system
def _system(m: Modes):
    """Matrices and DOF maps in the solver's coordinates."""
    model = m.model
    red = m.reduction
    if red is None:
        K, M, C = model.K, model.M, model.C_f
        to_solver = np.arange(model.n_dof)
    else:
        K, M, C = red.K, red.M, red.C_f
        to_solver = red.pos
    fd = model.foundation_dofs  # (n_p, 3) model DOFs
    return K, M, C, to_solver[fd]


def _output_rows(m: Modes, nodes):
    d = m.model.node_dofs(nodes)  # (n_out, 3)
    flat = d.ravel()
    if np.any(flat < 0):
        raise InputError("an output node is rigidly supported (floor 0 of a rigid-footing model)", key="floors")
    if m.reduction is None:
        import scipy.sparse as sp
        T = sp.csr_matrix((np.ones(len(flat)), (np.arange(len(flat)), flat)), shape=(len(flat), m.model.n_dof))
        return T
    return m.reduction.rows(flat)


def _resolve_outputs(model: BuildingModel, outputs):
    if outputs is None:
        return model.output_nodes()
    if isinstance(outputs, dict):
        unknown = set(outputs) - {"floors", "points"}
        if unknown:
            raise InputError("allowed keys: floors, points", key="outputs", value=sorted(unknown))
        return model.output_nodes(floors=outputs.get("floors"), points=outputs.get("points"))
    try:
        floors = [int(f) for f in outputs]
    except (TypeError, ValueError):
        raise InputError("expected None, a list of floors or {floors:, points:}", key="outputs",
                         value=outputs) from None
    return model.output_nodes(floors=floors)


def respond(model, support_motion: SupportMotion, outputs=None, *, floors=None, points=None,
            modes: Modes | None = None, damping_ratio: float | None = None, method: str = "modal",
            substeps: int = 1, residual_vectors: bool = True, fmax_hz: float = 100.0) -> BuildingResponse:
    """Response of building nodes to free-field soil motion at the foundation points.

    Parameters
    ----------
    model : Modes or BuildingModel
        Modes (from :func:`railvib.building.modes`), or an assembled model whose modes up to ``fmax_hz``
        are computed here. The model needs soil (spring) footings.
    support_motion : SupportMotion, FreeField, or array
        Soil motion at ``model.foundation_xy`` (same order), ``n_points`` = ``model.n_foundation``. Also
        accepted: an object with ``freqs`` (n_f,) and vertical ``displacement`` spectra (n_f, n_p) such as
        :class:`railvib.freefield.FreeField`; a tuple ``(freqs, z[, x, y])`` of spectra; or the array form
        ``respond(model, freqs, z, ...)`` with freqs (n_f,) on f_k = k·Δf and z (n_f, n_p) complex
        displacement spectra [m s] (ĝ = ∫ g e^{−iωt} dt).
    outputs : None, list of int, or dict
        None: the building's output nodes (default: the centre of the top floor); a list of floors
        (0 … storeys) at the default plan points; or ``{"floors": [...], "points": [[x, y], ...]}``.
    floors, points : optional
        Shorthand for ``outputs={"floors": floors, "points": points}``.
    modes : Modes, optional
        Modes of ``model`` already computed.
    damping_ratio : float, optional
        Modal damping ratio ξ of the structure (default: the building's, 2 %).
    method : {"modal", "newmark"}
    substeps : int
        Newmark steps per record step.
    residual_vectors : bool
        Augment the modes with residual vectors of the footing loads (see :func:`residual_basis`): the
        quasi-static response of the modes above ``modes.fmax_hz`` and the footings' own motion, on which the
        dashpots act, are then exact (without them a truncated basis errs by several % here). Newmark uses
        the same basis for its modal damping C_ξ.
    fmax_hz : float
        Modes computed up to this frequency when ``model`` is a BuildingModel [Hz].

    Returns
    -------
    BuildingResponse
        Histories cut to the record length; spectra via :meth:`BuildingResponse.spectrum`.
    """
    support_motion, outputs = _coerce_motion(support_motion, outputs)
    if isinstance(model, Modes):
        m = model
    elif modes is not None:
        if modes.model is not model:
            raise InputError("these modes belong to another model", key="modes")
        m = modes
    else:
        m = compute_modes(model, fmax_hz=fmax_hz)
    bm = m.model
    if floors is not None or points is not None:
        if outputs is not None:
            raise InputError("give outputs or floors/points, not both", key="outputs")
        outputs = {k: v for k, v in (("floors", floors), ("points", points)) if v is not None}
    if bm.rigid:
        raise InputError("the soil motion acts through the footing springs: assemble the model with a soil",
                         key="soil")
    if support_motion.n_points != bm.n_foundation:
        raise InputError(f"the building has {bm.n_foundation} foundation points (model.foundation_xy)",
                         key="support_motion", value=support_motion.n_points)
    xi = bm.building.damping_ratio if damping_ratio is None else float(damping_ratio)
    if not 0 <= xi < 1:
        raise InputError("allowed: 0 <= ξ < 1", key="damping_ratio", value=xi)
    if method not in ("modal", "newmark"):
        raise InputError("allowed: modal, newmark", key="method", value=method)
    if not (isinstance(substeps, int) and substeps >= 1):
        raise InputError("must be a whole number >= 1", key="substeps", value=substeps)
    nodes, out_floors, xyz = _resolve_outputs(bm, outputs)
    T_out = _output_rows(m, nodes)  # (3 n_out, n_solver)
    sm = support_motion
    if method == "modal":
        U = _modal_spectra(m, sm, T_out, xi, residual_vectors)  # (n_f, 3 n_out)
        u = _irfft(U, sm.n_t, sm.dt)[:sm.n_record]
        v = _irfft(_derive(U, sm.freqs, "velocity"), sm.n_t, sm.dt)[:sm.n_record]
        a = _irfft(_derive(U, sm.freqs, "acceleration"), sm.n_t, sm.dt)[:sm.n_record]
    else:
        u, v, a = _newmark(m, sm, T_out, xi, substeps, residual_vectors)
    n_out = len(nodes)
    shp = (u.shape[0], n_out, 3)
    t = np.arange(u.shape[0]) * sm.dt
    return BuildingResponse(t=t, freqs=np.fft.rfftfreq(len(t), sm.dt), nodes=nodes, floors=out_floors, xyz=xyz,
                            displacement_xyz=u.reshape(shp), velocity_xyz=v.reshape(shp),
                            acceleration_xyz=a.reshape(shp), method=method, n_modes=m.n_modes)


def residual_basis(m: Modes):
    """Modes plus residual vectors of the footing loads: (ω (n_m + n_ψ,), Φ̃ (n_solver, n_m + n_ψ)).

    The static responses K⁻¹ e_j to unit loads at the footing DOFs, made M-orthogonal to the modes, are
    diagonalised in their span (Rayleigh–Ritz) into pseudo-modes above the modes. With them the basis
    reproduces the footings' quasi-static motion exactly, which the dashpots act on.
    """
    cache = m.extras
    if "basis" in cache:
        return cache["basis"]
    K, M, _, fdofs = _system(m)
    fd = fdofs.ravel()
    lu = factor_symmetric(K)
    E = np.zeros((K.shape[0], len(fd)))
    E[fd, np.arange(len(fd))] = 1.0
    X = lu.solve(E)
    phi = m.vectors
    X -= phi @ (phi.T @ (M @ X))
    X -= phi @ (phi.T @ (M @ X))  # twice: Gram–Schmidt against the modes
    Mx = X.T @ (M @ X)
    s, Q = np.linalg.eigh(0.5 * (Mx + Mx.T))
    keep = s > 1e-10 * s.max()
    Y = X @ (Q[:, keep] / np.sqrt(s[keep]))  # M-orthonormal
    Kx = Y.T @ (K @ Y)
    lam, V = np.linalg.eigh(0.5 * (Kx + Kx.T))
    psi = Y @ V
    basis = (np.concatenate([m.omega, np.sqrt(np.maximum(lam, 0.0))]), np.hstack([phi, psi]))
    cache["basis"] = basis
    return basis


def prepare(m: Modes, damping_ratio: float | None = None, residual_vectors: bool = True) -> None:
    """Decompose the damped modal system once (stored in ``m.extras``); later responses reuse it."""
    xi = m.model.building.damping_ratio if damping_ratio is None else float(damping_ratio)
    _state_space(m, xi, residual_vectors)


def _coerce_motion(sm, outputs):
    """SupportMotion from the accepted input forms; returns (motion, outputs)."""
    if isinstance(sm, SupportMotion):
        return sm, outputs
    if hasattr(sm, "freqs") and hasattr(sm, "displacement"):
        return SupportMotion.from_spectra(sm.freqs, sm.displacement), outputs
    if isinstance(sm, tuple) and 2 <= len(sm) <= 4:
        f, z, *xy = sm
        x, y = (list(xy) + [None, None])[:2]
        return SupportMotion.from_spectra(f, z, x=x, y=y), outputs
    arr = np.asarray(sm) if isinstance(sm, (list, np.ndarray)) else None
    if arr is not None and arr.ndim == 1 and outputs is not None and np.ndim(outputs) == 2:
        return SupportMotion.from_spectra(arr, outputs), None
    raise InputError("expected a SupportMotion, a FreeField, (freqs, z) or freqs, z arrays",
                     key="support_motion", value=type(sm).__name__)


def _foundation_modal(m: Modes, phi):
    bm = m.model
    _, _, _, fdofs = _system(m)
    fd = fdofs.ravel()  # (3 n_p,) in solver coordinates, order (p, comp)
    k = bm.foundation_stiffness.ravel()
    c = bm.foundation_damping.ravel()
    return phi[fd], k, c


def _state_space(m: Modes, xi: float, residual_vectors: bool):
    """Damped modal decomposition: (basis ω, Φ̃), eigenvalues μ (2N,), V[:N] (N, 2N), V⁻¹[0; Φ̃_Bᵀ] (2N, 3 n_p)."""
    if residual_vectors:
        wn, phi = residual_basis(m)
    else:
        wn, phi = m.omega, m.vectors
    cache = m.extras
    ck = ("state", float(xi), bool(residual_vectors))
    if ck not in cache:
        phiB, k, c = _foundation_modal(m, phi)
        n_m = len(wn)
        Cm = np.diag(2 * xi * wn) + phiB.T @ (c[:, None] * phiB)
        A = np.zeros((2 * n_m, 2 * n_m))
        A[:n_m, n_m:] = np.eye(n_m)
        A[n_m:, :n_m] = -np.diag(wn ** 2)
        A[n_m:, n_m:] = -Cm
        mu, V = sla.eig(A, overwrite_a=True, check_finite=False)
        # z' = A z + [0; Φ_Bᵀ] f  →  z(ω) = V diag(1/(iω − μ)) V⁻¹ [0; Φ_Bᵀ] f
        Bm = np.vstack([np.zeros((n_m, phiB.shape[0])), phiB.T])
        Gin = sla.lu_solve(sla.lu_factor(V, check_finite=False), Bm.astype(complex), check_finite=False)
        cache[ck] = (mu, V[:n_m].copy(), Gin)
        from railvib.building.modal import update_cache
        update_cache(m)  # later processes of a study find the decomposition on disk
    return (wn, phi) + cache[ck]


def _modal_spectra(m: Modes, sm: SupportMotion, T_out, xi: float, residual_vectors: bool) -> np.ndarray:
    """Displacement spectra at the output DOFs, (n_f, n_out_dofs)."""
    wn, phi, mu, V, Gin = _state_space(m, xi, residual_vectors)
    k = m.model.foundation_stiffness.ravel()
    c = m.model.foundation_damping.ravel()
    phi_out = np.asarray(T_out @ phi)  # (n_out_dofs, N)
    Gout = phi_out @ V  # (n_out_dofs, 2N)
    w = 2 * np.pi * sm.freqs
    ug = sm.displacement.reshape(len(w), -1)  # (n_f, 3 n_p) order (p, comp)
    F = (k[None, :] + 1j * w[:, None] * c[None, :]) * ug  # footing forces (n_f, 3 n_p)
    Z = Gin @ F.T  # (2N, n_f)
    Z /= (1j * w[None, :] - mu[:, None])
    return (Gout @ Z).T  # (n_f, n_out_dofs)


def _newmark(m: Modes, sm: SupportMotion, T_out, xi: float, substeps: int, residual: bool):
    """Average-acceleration Newmark from rest on the solver's matrices; returns u, v, a (n_rec, n_out_dofs)."""
    import scipy.sparse as sp
    K, M, C, fdofs = _system(m)
    bm = m.model
    K = sp.csr_matrix(K)
    M = sp.csr_matrix(M)
    C = sp.csr_matrix(C)
    n = K.shape[0]
    fd = fdofs.ravel()
    k = bm.foundation_stiffness.ravel()
    c = bm.foundation_damping.ravel()
    # input on the sub-step grid: band-limited interpolation of the records (zero-padded spectra)
    n_sub = sm.n_t * substeps
    dt = sm.dt / substeps
    ug_spec = sm.displacement.reshape(len(sm.freqs), -1)
    pad = np.zeros((n_sub // 2 + 1, ug_spec.shape[1]), dtype=complex)
    pad[:len(sm.freqs)] = ug_spec
    n_steps = sm.n_record * substeps
    ug = _irfft(pad, n_sub, dt)[:n_steps]
    vg = _irfft(_derive(pad, np.fft.rfftfreq(n_sub, dt), "velocity"), n_sub, dt)[:n_steps]
    force_scale = (k, c)
    gamma, beta = 0.5, 0.25
    a0, a1 = 1 / (beta * dt ** 2), gamma / (beta * dt)
    a2, a3 = 1 / (beta * dt), 1 / (2 * beta) - 1
    a4, a5 = gamma / beta - 1, dt / 2 * (gamma / beta - 2)
    S0 = (K + a1 * C + a0 * M).tocsc()
    lu = factor_symmetric(S0)
    wn, phi = residual_basis(m) if residual else (m.omega, m.vectors)
    U = np.asarray(M @ phi)  # (n, n_m): C_ξ = U E Uᵀ
    E = 2 * xi * wn
    Z = lu.solve(U)  # S0⁻¹ U
    cap = np.eye(len(E)) + a1 * E[:, None] * (U.T @ Z)
    cap_lu = sla.lu_factor(cap)

    def solve(b):
        x = lu.solve(b)
        return x - Z @ sla.lu_solve(cap_lu, a1 * E * (U.T @ x))

    def cmul(x):
        return C @ x + U @ (E * (U.T @ x))

    def force(i):
        f = np.zeros(n)
        np.add.at(f, fd, force_scale[0] * ug[i] + force_scale[1] * vg[i])
        return f

    u = np.zeros(n)
    v = np.zeros(n)
    f0 = force(0)
    if np.any(f0):
        a = factor_symmetric(M.tocsc()).solve(f0)
    else:
        a = np.zeros(n)
    T = T_out
    n_o = T.shape[0]
    out_u = np.zeros((sm.n_record, n_o))
    out_v = np.zeros((sm.n_record, n_o))
    out_a = np.zeros((sm.n_record, n_o))
    out_u[0], out_v[0], out_a[0] = T @ u, T @ v, T @ a
    for i in range(1, n_steps):
        rhs = force(i) + M @ (a0 * u + a2 * v + a3 * a) + cmul(a1 * u + a4 * v + a5 * a)
        un = solve(rhs)
        an = a0 * (un - u) - a2 * v - a3 * a
        v = v + dt * ((1 - gamma) * a + gamma * an)
        u, a = un, an
        if i % substeps == 0:
            j = i // substeps
            out_u[j], out_v[j], out_a[j] = T @ u, T @ v, T @ a
    return out_u, out_v, out_a


# ------------------------------------------------------------------------------------------------ CSV
_COL = re.compile(r"^([uva])([xyz])(?:_(\d+))?$")


def read_support_motion_csv(path, n_points: int, *, pad: float = 2.0) -> SupportMotion:
    """Read free-field motion at the foundation points from a CSV file.

    Format: a header row, then one row per sample. Column ``t`` [s] (uniform steps) and columns named
    ``<q><c>_<i>``: q = u (displacement [m]), v (velocity [m/s]) or a (acceleration [m/s²]) — one q per
    file —, c = x, y or z, i = the foundation point (0-based, the order of ``model.foundation_xy``; see
    ``railvib building points``). A column without ``_<i>`` (e.g. ``vz``) applies to every point. Missing
    points or components are zero. Lines starting with ``#`` are comments.

    Parameters
    ----------
    path : str or Path
    n_points : int
        Foundation points of the building.
    pad : float
        Zero-padding factor (see :meth:`SupportMotion.from_time`).
    """
    p = Path(path)
    try:
        with open(p, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"cannot read ({e.strerror})", file=str(p)) from None
    if len(rows) < 5:
        raise InputError("needs a header row and at least 4 samples", file=str(p))
    head = [h.strip() for h in rows[0]]
    if "t" not in head:
        raise InputError("needs a column 't' [s]", file=str(p), key="header", value=head)
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:]])
    except ValueError:
        raise InputError("every value after the header must be a number", file=str(p)) from None
    if data.shape[1] != len(head):
        raise InputError("rows and header have different lengths", file=str(p))
    t = data[:, head.index("t")]
    dts = np.diff(t)
    if not (np.all(dts > 0) and np.allclose(dts, dts[0], rtol=1e-6, atol=0)):
        raise InputError("the time column must increase in uniform steps", file=str(p), key="t")
    n_rec = len(t)
    comps = np.zeros((3, n_rec, n_points))
    quant = set()
    for j, h in enumerate(head):
        if h == "t":
            continue
        mt = _COL.match(h)
        if not mt:
            raise InputError("column names: t, then <u|v|a><x|y|z>[_<point>], e.g. vz_3", file=str(p),
                             key="header", value=h)
        q, cmp_, idx = mt.groups()
        quant.add(q)
        ci = _COMP[cmp_]
        if idx is None:
            comps[ci] += data[:, j][:, None]
        else:
            i = int(idx)
            if i >= n_points:
                raise InputError(f"the building has foundation points 0..{n_points - 1}", file=str(p),
                                 key="header", value=h)
            comps[ci, :, i] += data[:, j]
    if len(quant) != 1:
        raise InputError("use one quantity (u, v or a) for all columns", file=str(p), key="header",
                         value=sorted(quant))
    quantity = {"u": "displacement", "v": "velocity", "a": "acceleration"}[quant.pop()]
    return SupportMotion.from_time(float(dts[0]), comps[2], comps[0], comps[1], quantity=quantity, pad=pad)
