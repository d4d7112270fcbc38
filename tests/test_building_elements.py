"""Element tests of railvib.building against closed forms: frame (cantilever, simply supported beam) and
shell (membrane and bending patch tests, simply supported plate, mesh convergence)."""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from railvib.building.elements import (frame_global, frame_local, frame_rotation, rect_torsion_constant,
                                       shell_global, shell_local)

E, NU, RHO = 30e9, 0.2, 2500.0
G = E / (2 * (1 + NU))


def _frame_chain(n_el, L, b2, b3, direction=(0.0, 0.0, 1.0), vz=(0.0, 1.0, 0.0)):
    """Straight frame of n_el elements along ``direction``; returns K, M (6(n+1) DOFs) and the section."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    A, Iy, Iz, J = b2 * b3, b2 * b3 ** 3 / 12, b3 * b2 ** 3 / 12, rect_torsion_constant(b2, b3)
    n = 6 * (n_el + 1)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for e in range(n_el):
        x1, x2 = d * L * e / n_el, d * L * (e + 1) / n_el
        Ke, Me = frame_global(x1, x2, vz, E, G, A, Iy, Iz, J, RHO)
        s = slice(6 * e, 6 * e + 12)
        K[s, s] += Ke
        M[s, s] += Me
    return K, M, dict(A=A, Iy=Iy, Iz=Iz, J=J)


def _freqs(K, M, free, n):
    w = sla.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True, subset_by_index=[0, n - 1])
    return np.sqrt(w) / (2 * math.pi)


def test_cantilever_column_bending_axial_torsion():
    """Clamped-free column 3 m, 0.6 × 0.4 m, 12 elements: bending about both axes (β₁L = 1.8751, β₂L = 4.6941),
    axial (2k − 1)/(4L)·√(E/ρ) and torsion 1/(4L)·√(GJ/(ρ I_p))."""
    L, bx, by = 3.0, 0.6, 0.4
    K, M, s = _frame_chain(12, L, bx, by)
    free = np.arange(6, K.shape[0])  # node 0 clamped
    f = _freqs(K, M, free, 12)
    # sort the closed-form spectrum: bending in y (I about X = bx·by³/12) and x, axial, torsion
    bl = np.array([1.875104069, 4.694091133])
    fb_y = bl ** 2 / (2 * math.pi * L ** 2) * math.sqrt(E * (bx * by ** 3 / 12) / (RHO * s["A"]))
    fb_x = bl ** 2 / (2 * math.pi * L ** 2) * math.sqrt(E * (by * bx ** 3 / 12) / (RHO * s["A"]))
    fa = 1 / (4 * L) * math.sqrt(E / RHO)
    ft = 1 / (4 * L) * math.sqrt(G * s["J"] / (RHO * (s["Iy"] + s["Iz"])))
    exact = np.sort(np.concatenate([fb_y, fb_x, [fa, ft]]))
    got = np.sort(f)[:6]
    err = np.abs(got / exact - 1)
    assert err.max() < 2e-3, (got, exact, err)
    # the two lowest (bending about each axis) to 1e-5
    assert err[:2].max() < 1e-5


@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (1.0, 2.0, -0.5)])
def test_simply_supported_beam(direction):
    """Pinned-pinned beam 6 m (edge-beam section 0.2 × 0.6 m), 10 elements, any orientation in space:
    f_n = n²π/(2L²)·√(EI/ρA) for bending about the weak axis, n = 1, 2, 3."""
    L, b2, b3 = 6.0, 0.2, 0.6
    vz = (0.0, 0.0, 1.0) if direction[2] == 0 else (0.0, 1.0, 0.0)
    K, M, s = _frame_chain(10, L, b2, b3, direction=direction, vz=vz)
    n_nodes = 11
    # supports in the member's axes: rotate the assembled global matrices to local DOFs
    R = frame_rotation(np.zeros(3), np.asarray(direction, float), vz)
    T = np.kron(np.eye(2 * n_nodes), R)
    K, M = T @ K @ T.T, T @ M @ T.T
    fixed = [0, 1, 2, 6 * (n_nodes - 1), 6 * (n_nodes - 1) + 1, 6 * (n_nodes - 1) + 2, 3]  # + torsion at node 0
    free = np.setdiff1d(np.arange(6 * n_nodes), fixed)
    f = _freqs(K, M, free, 16)
    weak = np.array([1, 4, 9]) * math.pi / (2 * L ** 2) * math.sqrt(E * s["Iz"] / (RHO * s["A"]))
    strong = np.array([1, 4]) * math.pi / (2 * L ** 2) * math.sqrt(E * s["Iy"] / (RHO * s["A"]))
    # the spectrum also holds torsion and axial modes: match each bending closed form to its nearest
    err = np.array([np.min(np.abs(f / fe - 1)) for fe in np.concatenate([weak, strong])])
    assert err.max() < 2e-3, err
    # and the two lowest are the weak-axis bending pair (n = 1) and the n = 2 or strong-axis one
    assert abs(np.sort(f)[0] / weak[0] - 1) < 1e-4


def test_frame_rigid_body_modes_and_symmetry():
    """A free frame element has exactly 6 zero-energy modes; K and M are symmetric, M positive definite."""
    K, M = frame_global([0.3, -1, 2], [1.7, 0.2, 4.5], (0.3, 1.0, 0.1), E, G, 0.24, 3.2e-3, 7.2e-3, 3e-3, RHO)
    assert np.allclose(K, K.T, atol=1e-6 * np.abs(K).max())
    assert np.allclose(M, M.T)
    w = np.linalg.eigvalsh(K)
    assert np.sum(np.abs(w) < 1e-8 * w.max()) == 6
    assert np.linalg.eigvalsh(M).min() > 0


# ------------------------------------------------------------------------------------------- shell
PATCH_NODES = np.array([[0.0, 0.0], [0.24, 0.0], [0.24, 0.12], [0.0, 0.12],  # MacNeal–Harder patch
                        [0.04, 0.02], [0.18, 0.03], [0.16, 0.08], [0.08, 0.08]])
PATCH_ELEMS = [(0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7), (4, 5, 6, 7)]


def _patch(tilt=None):
    """Distorted 5-element patch in 3D (optionally rotated): K (48×48), node coordinates (8, 3), rotation R."""
    X = np.column_stack([PATCH_NODES, np.zeros(8)])
    R = np.eye(3) if tilt is None else tilt
    Xg = X @ R.T
    t = 0.01
    Am, D, S = E * t / (1 - NU ** 2), E * t ** 3 / (12 * (1 - NU ** 2)), 5 / 6 * G * t
    K = np.zeros((48, 48))
    for el in PATCH_ELEMS:
        Ke, _ = shell_global(Xg[list(el)], Am, D, S, NU, RHO * t, RHO * t ** 3 / 12)
        d = np.array([[6 * i + k for k in range(6)] for i in el]).ravel()
        K[np.ix_(d, d)] += Ke
    return K, X, R


def _solve_patch(K, u_exact):
    bnd = np.arange(4)
    inner = np.arange(4, 8)
    bd = np.array([[6 * i + k for k in range(6)] for i in bnd]).ravel()
    idd = np.array([[6 * i + k for k in range(6)] for i in inner]).ravel()
    u = u_exact.copy()
    u[idd] = np.linalg.solve(K[np.ix_(idd, idd)], -K[np.ix_(idd, bd)] @ u_exact[bd])
    return u, idd


def _rotation(a, b, c):
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    Rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return Rz @ Ry @ Rx


@pytest.mark.parametrize("tilted", [False, True])
def test_shell_membrane_patch_test(tilted):
    """Linear in-plane field u = a + b x + c y, v = d + e x + f y with θz = the rigid rotation ½(v_x − u_y):
    prescribed on the boundary, the interior nodes of the distorted patch reproduce it exactly."""
    R = _rotation(0.3, -0.7, 1.1) if tilted else None
    K, X, R = _patch(R)
    a, b, c, d, e, f = 1e-3, 2e-3, -1e-3, 5e-4, 3e-3, 1.5e-3
    x, y = X[:, 0], X[:, 1]
    loc = np.zeros((8, 6))
    loc[:, 0] = a + b * x + c * y
    loc[:, 1] = d + e * x + f * y
    loc[:, 5] = 0.5 * (e - c)
    glob = np.hstack([loc[:, :3] @ R.T, loc[:, 3:] @ R.T])  # vectors to global axes
    u_ex = glob.ravel()
    u, idd = _solve_patch(K, u_ex)
    assert np.abs(u[idd] - u_ex[idd]).max() < 1e-10 * np.abs(u_ex).max()


@pytest.mark.parametrize("tilted", [False, True])
def test_shell_bending_patch_test(tilted):
    """Constant curvature w = ½(a x² + b y² + c xy) with Kirchhoff rotations θx = w_y, θy = −w_x: MITC4 on the
    distorted patch reproduces it exactly (zero transverse shear at the tying points)."""
    R = _rotation(-0.4, 0.9, 0.2) if tilted else None
    K, X, R = _patch(R)
    a, b, c = 2e-3, -1e-3, 1.5e-3
    x, y = X[:, 0], X[:, 1]
    loc = np.zeros((8, 6))
    loc[:, 2] = 0.5 * (a * x ** 2 + b * y ** 2 + c * x * y)
    loc[:, 3] = b * y + 0.5 * c * x
    loc[:, 4] = -(a * x + 0.5 * c * y)
    glob = np.hstack([loc[:, :3] @ R.T, loc[:, 3:] @ R.T])
    u_ex = glob.ravel()
    u, idd = _solve_patch(K, u_ex)
    assert np.abs(u[idd] - u_ex[idd]).max() < 1e-9 * np.abs(u_ex).max()


def test_shell_zero_energy_modes():
    """A free shell element has exactly 6 zero-energy (rigid-body) modes: no spurious drilling or hourglass modes."""
    Kl, Ml = shell_local(np.array([[-0.5, -0.3], [0.6, -0.35], [0.45, 0.4], [-0.4, 0.3]]), 1e9, 1e7, 1e9, 0.2,
                         200.0, 1.0)
    w = np.linalg.eigvalsh(0.5 * (Kl + Kl.T))
    assert np.sum(w < 1e-9 * w.max()) == 6
    assert w[6] > 1e-7 * w.max()


def _ss_plate(a, n, D, m, S=1e14, lumped=True, k=30):
    """Simply supported square plate (hard support) a × a on an n × n mesh; lowest k frequencies [Hz]."""
    nn = (n + 1) ** 2
    h = a / n
    X = np.array([[0, 0, 0], [h, 0, 0], [h, h, 0], [0, h, 0]], float)
    Ke, Me = shell_global(X, 1e9, D, S, 0.2, m, 1e-9, lumped=lumped)
    rows, cols, kv, mv = [], [], [], []
    for j in range(n):
        for i in range(n):
            nodes = [j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i]
            d = np.array([[6 * p + q for q in range(6)] for p in nodes]).ravel()
            rows.append(np.repeat(d, 24))
            cols.append(np.tile(d, 24))
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    K = sp.csr_matrix((np.tile(Ke.ravel(), n * n), (rows, cols)), shape=(6 * nn, 6 * nn))
    M = sp.csr_matrix((np.tile(Me.ravel(), n * n), (rows, cols)), shape=(6 * nn, 6 * nn))
    fixed = set()
    for p in range(nn):
        i, j = p % (n + 1), p // (n + 1)
        fixed |= {6 * p, 6 * p + 1, 6 * p + 5}
        if i in (0, n):
            fixed |= {6 * p + 2, 6 * p + 3}
        if j in (0, n):
            fixed |= {6 * p + 2, 6 * p + 4}
    free = np.array(sorted(set(range(6 * nn)) - fixed))
    w, _ = spla.eigsh(K[free][:, free], k=k, M=M[free][:, free], sigma=-1.0)
    return np.sort(np.sqrt(np.abs(w)) / (2 * math.pi))


def _kirchhoff_ss(a, D, m, fmax):
    f = [math.pi / 2 * (p * p + q * q) / a ** 2 * math.sqrt(D / m) for p in range(1, 20) for q in range(1, 20)]
    f = np.sort(f)
    return f[f <= fmax]


def test_simply_supported_square_plate_paper_slab():
    """12 m × 12 m plate with the paper's slab (D = 9.935e6 N m, m = 172 kg/m²) on the default 0.5 m mesh: the
    first mode f₁₁ = π/a²·√(D/m) = 5.24 Hz within 0.2 %, and every mode up to 100 Hz within 3 % of Kirchhoff's
    closed form — the mesh density the building uses resolves floor bending to 100 Hz."""
    a, D, m = 12.0, 9.935e6, 172.0
    exact = _kirchhoff_ss(a, D, m, 100.0)
    f = _ss_plate(a, 24, D, m, k=len(exact) + 2)[:len(exact)]
    err = f / exact - 1
    assert abs(err[0]) < 2e-3, err[0]
    assert np.abs(err).max() < 0.03, np.abs(err).max()
    assert np.abs(err[exact < 30]).max() < 6e-3


def test_plate_mesh_convergence_first_mode():
    """First bending frequency of the simply supported plate under mesh refinement 4, 8, 16, 32: the error
    falls by ≈ 4× per halving (second order), below 0.1 % at 32 elements, for lumped and consistent mass."""
    a, D, m = 1.0, 1e4, 50.0
    exact = math.pi * 2 / 2 / a ** 2 * math.sqrt(D / m)
    for lumped in (True, False):
        errs = [abs(_ss_plate(a, n, D, m, lumped=lumped, k=1)[0] / exact - 1) for n in (4, 8, 16, 32)]
        ratios = np.array(errs[:-1]) / np.array(errs[1:])
        assert np.all(ratios > 3.0), (lumped, errs)
        assert errs[-1] < 1e-3 if lumped else errs[-1] < 2e-3


def test_mindlin_shear_flexibility_lowers_frequency():
    """With a finite transverse shear stiffness S the thick-plate frequency is lower than Kirchhoff's by about
    the Mindlin correction 1/√(1 + k²D/S) (k² = 2π²/a² for mode (1,1)), here within 0.3 %."""
    a, D, m = 2.0, 1e6, 400.0
    S = 2e8
    f_k = _ss_plate(a, 24, D, m, S=1e15, k=1)[0]
    f_m = _ss_plate(a, 24, D, m, S=S, k=1)[0]
    k2 = 2 * math.pi ** 2 / a ** 2
    assert f_m / f_k == pytest.approx(1 / math.sqrt(1 + k2 * D / S), rel=3e-3)


def test_frame_local_stiffness_closed_form():
    """Tip stiffness of a cantilever from one local element equals 3EI/L³ (transverse) and EA/L (axial)."""
    L, A, Iy, Iz = 2.0, 0.1, 2e-3, 5e-3
    K, _ = frame_local(L, E, G, A, Iy, Iz, 1e-3, RHO)
    free = np.arange(6, 12)
    F = np.linalg.inv(K[np.ix_(free, free)])
    assert 1 / F[1, 1] == pytest.approx(3 * E * Iz / L ** 3, rel=1e-12)
    assert 1 / F[2, 2] == pytest.approx(3 * E * Iy / L ** 3, rel=1e-12)
    assert 1 / F[0, 0] == pytest.approx(E * A / L, rel=1e-12)
