"""Element matrices: 3D Euler–Bernoulli frame (12 DOF) and flat four-node shell (24 DOF).

Node DOF order everywhere: (u_x, u_y, u_z, θ_x, θ_y, θ_z) in the frame the matrix is written in.
All functions return ``(K, M)`` in *global* coordinates unless named ``*_local``.

Shell = membrane QM6 (bilinear plus Wilson's incompatible modes with Taylor's constant-Jacobian fix, so the
patch test passes on any parallelogram) + Hughes–Brezzi drilling penalty γ∫(θ_z − ω)² dA (ω the in-plane
rotation, incompatible modes included before condensation) + Mindlin plate MITC4 (Bathe & Dvorkin 1985:
transverse shear strains tied at the edge mid-points, free of shear locking). Consistent mass matrices.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["frame_local", "frame_global", "frame_rotation", "rect_torsion_constant", "shell_local",
           "shell_global", "shell_frame"]

_G = 1.0 / math.sqrt(3.0)
_GAUSS2 = [(-_G, -_G), (_G, -_G), (_G, _G), (-_G, _G)]  # 2×2 Gauss points, unit weights
_XI = np.array([-1.0, 1.0, 1.0, -1.0])
_ETA = np.array([-1.0, -1.0, 1.0, 1.0])


# ------------------------------------------------------------------------------------------------- frame
def rect_torsion_constant(b: float, h: float) -> float:
    """Saint-Venant torsion constant of a solid b × h rectangle [m⁴] (Roark: within 4 % of the series)."""
    a, c = max(b, h), min(b, h)
    r = c / a
    return a * c ** 3 * (1.0 / 3.0 - 0.21 * r * (1 - r ** 4 / 12))


def frame_local(L: float, E: float, G: float, A: float, Iy: float, Iz: float, J: float, rho: float):
    """Stiffness and consistent mass of a 3D Euler–Bernoulli beam in its local axes.

    Parameters
    ----------
    L : float
        Length [m].
    E, G : float
        Young's and shear moduli [Pa].
    A : float
        Area [m²].
    Iy, Iz : float
        Second moments about local y and z [m⁴] (Iz: bending in the local x–y plane).
    J : float
        Torsion constant [m⁴].
    rho : float
        Density [kg/m³]; torsional inertia uses the polar moment Iy + Iz.

    Returns
    -------
    K, M : ndarray (12, 12)
    """
    K = np.zeros((12, 12))
    M = np.zeros((12, 12))
    ax = np.array([0, 6])
    K[np.ix_(ax, ax)] = E * A / L * np.array([[1, -1], [-1, 1]])
    tor = np.array([3, 9])
    K[np.ix_(tor, tor)] = G * J / L * np.array([[1, -1], [-1, 1]])
    kb = np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                   [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]]) / L ** 3
    mb = np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                   [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]]) * (rho * A * L / 420)
    v = np.array([1, 5, 7, 11])  # v, θz: dv/dx = θz
    K[np.ix_(v, v)] = E * Iz * kb
    M[np.ix_(v, v)] = mb
    w = np.array([2, 4, 8, 10])  # w, θy: dw/dx = −θy
    s = np.diag([1.0, -1.0, 1.0, -1.0])
    K[np.ix_(w, w)] = E * Iy * (s @ kb @ s)
    M[np.ix_(w, w)] = s @ mb @ s
    M[np.ix_(ax, ax)] = rho * A * L / 6 * np.array([[2, 1], [1, 2]])
    M[np.ix_(tor, tor)] = rho * (Iy + Iz) * L / 6 * np.array([[2, 1], [1, 2]])
    return K, M


def frame_rotation(x1, x2, vz) -> np.ndarray:
    """Rows are the local axes (e1 along the member, e2 = vz × e1 normalised, e3 = e1 × e2), shape (3, 3)."""
    e1 = np.asarray(x2, float) - np.asarray(x1, float)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(np.asarray(vz, float), e1)
    n = np.linalg.norm(e2)
    if n < 1e-9:
        raise ValueError("frame orientation vector is parallel to the member")
    e2 /= n
    return np.vstack([e1, e2, np.cross(e1, e2)])


def _transform(R: np.ndarray, n_nodes: int) -> np.ndarray:
    T = np.zeros((6 * n_nodes, 6 * n_nodes))
    for i in range(2 * n_nodes):
        T[3 * i:3 * i + 3, 3 * i:3 * i + 3] = R
    return T


def frame_global(x1, x2, vz, E, G, A, Iy, Iz, J, rho):
    """Frame element matrices in global axes; ``vz`` is any vector in the local x–z plane (not along the member).

    Returns
    -------
    K, M : ndarray (12, 12)
    """
    R = frame_rotation(x1, x2, vz)
    L = float(np.linalg.norm(np.asarray(x2, float) - np.asarray(x1, float)))
    Kl, Ml = frame_local(L, E, G, A, Iy, Iz, J, rho)
    T = _transform(R, 2)
    return T.T @ Kl @ T, T.T @ Ml @ T


# ------------------------------------------------------------------------------------------------- shell
def _shape(xi, eta):
    N = 0.25 * (1 + _XI * xi) * (1 + _ETA * eta)
    dxi = 0.25 * _XI * (1 + _ETA * eta)
    deta = 0.25 * _ETA * (1 + _XI * xi)
    return N, dxi, deta


def _jac(xy, dxi, deta):
    return np.array([[dxi @ xy[:, 0], dxi @ xy[:, 1]], [deta @ xy[:, 0], deta @ xy[:, 1]]])


def _membrane_drill(xy, A_m, nu, gamma):
    """QM6 membrane + drilling penalty on local (u, v, θz) of 4 nodes → 12×12 (order per node u, v, θz)."""
    Dm = A_m / 1.0 * np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]])
    J0 = _jac(xy, 0.25 * _XI, 0.25 * _ETA)
    det0 = np.linalg.det(J0)
    inv0 = np.linalg.inv(J0)
    n = 16  # 12 nodal + 4 incompatible (u·P1, u·P2, v·P1, v·P2)
    K = np.zeros((n, n))
    for xi, eta in _GAUSS2:
        N, dxi, deta = _shape(xi, eta)
        Jm = _jac(xy, dxi, deta)
        det = np.linalg.det(Jm)
        d = np.linalg.solve(Jm, np.vstack([dxi, deta]))  # (2, 4): d/dx, d/dy
        # incompatible modes P1 = 1 − ξ², P2 = 1 − η²: derivatives with J0, scaled det0/det (∫B dA = 0)
        dp = inv0 @ np.array([[-2 * xi, 0.0], [0.0, -2 * eta]]) * (det0 / det)  # columns: P1, P2
        B = np.zeros((3, n))
        b = np.zeros(n)  # θz − ω, ω = ½(∂v/∂x − ∂u/∂y)
        for i in range(4):
            B[0, 3 * i] = d[0, i]
            B[1, 3 * i + 1] = d[1, i]
            B[2, 3 * i] = d[1, i]
            B[2, 3 * i + 1] = d[0, i]
            b[3 * i] = 0.5 * d[1, i]
            b[3 * i + 1] = -0.5 * d[0, i]
            b[3 * i + 2] = N[i]
        for j in range(2):
            cu, cv = 12 + j, 14 + j
            B[0, cu] = dp[0, j]
            B[1, cv] = dp[1, j]
            B[2, cu] = dp[1, j]
            B[2, cv] = dp[0, j]
            b[cu] = 0.5 * dp[1, j]
            b[cv] = -0.5 * dp[0, j]
        K += (B.T @ Dm @ B + gamma * np.outer(b, b)) * det
    c, i = slice(0, 12), slice(12, 16)
    return K[c, c] - K[c, i] @ np.linalg.solve(K[i, i], K[i, c])


def _plate_mitc4(xy, D, S, nu):
    """MITC4 Mindlin plate on local (w, θx, θy) of 4 nodes → 12×12 (order per node w, θx, θy).

    β_x = θ_y, β_y = −θ_x (u = z β_x, v = z β_y); γ_xz = w_x + β_x, γ_yz = w_y + β_y.
    """
    Db = D * np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]])

    def cov_shear(xi, eta):
        # covariant strains γ_ξ, γ_η at (ξ, η) as rows over the 12 DOFs
        N, dxi, deta = _shape(xi, eta)
        Jm = _jac(xy, dxi, deta)
        rows = np.zeros((2, 12))
        for r, dn in enumerate((dxi, deta)):
            xr, yr = Jm[r]
            for k in range(4):
                rows[r, 3 * k] = dn[k]
                rows[r, 3 * k + 1] = -yr * N[k]  # β_y = −θx
                rows[r, 3 * k + 2] = xr * N[k]  # β_x = θy
        return rows

    gA = cov_shear(0.0, -1.0)[0]
    gC = cov_shear(0.0, 1.0)[0]
    gD = cov_shear(-1.0, 0.0)[1]
    gB = cov_shear(1.0, 0.0)[1]
    K = np.zeros((12, 12))
    for xi, eta in _GAUSS2:
        N, dxi, deta = _shape(xi, eta)
        Jm = _jac(xy, dxi, deta)
        det = np.linalg.det(Jm)
        d = np.linalg.solve(Jm, np.vstack([dxi, deta]))
        Bb = np.zeros((3, 12))
        for k in range(4):
            Bb[0, 3 * k + 2] = d[0, k]  # ∂β_x/∂x
            Bb[1, 3 * k + 1] = -d[1, k]  # ∂β_y/∂y
            Bb[2, 3 * k + 2] = d[1, k]
            Bb[2, 3 * k + 1] = -d[0, k]
        g_xi = 0.5 * (1 - eta) * gA + 0.5 * (1 + eta) * gC
        g_eta = 0.5 * (1 - xi) * gD + 0.5 * (1 + xi) * gB
        Bs = np.linalg.solve(Jm, np.vstack([g_xi, g_eta]))
        K += (Bb.T @ Db @ Bb + S * Bs.T @ Bs) * det
    return K


def _mass_nn(xy):
    """∫ N Nᵀ dA (4×4), 2×2 Gauss (exact for a parallelogram)."""
    Mn = np.zeros((4, 4))
    for xi, eta in _GAUSS2:
        N, dxi, deta = _shape(xi, eta)
        Mn += np.outer(N, N) * np.linalg.det(_jac(xy, dxi, deta))
    return Mn


def shell_local(xy, A_m, D, S, nu, m, I_r, drilling_factor=0.01, lumped=True):
    """Flat shell element matrices in its local frame.

    Parameters
    ----------
    xy : array (4, 2)
        Local in-plane node coordinates [m], counter-clockwise.
    A_m : float
        Membrane stiffness E t/(1 − ν²) [N/m].
    D : float
        Bending stiffness E t³/(12(1 − ν²)) [N m].
    S : float
        Transverse shear stiffness κ G t [N/m].
    nu : float
        Poisson's ratio [-].
    m : float
        Mass per unit area [kg/m²].
    I_r : float
        Rotary inertia per unit area (also used for the drilling rotation) [kg].
    drilling_factor : float
        γ = factor · G t with G t = A_m (1 − ν)/2.
    lumped : bool
        Row-sum lumped mass (default). For these bilinear elements it is the more accurate choice: it offsets
        the stiffening of the coarse mesh (simply supported plate, 24 × 24 mesh: all modes within 2.4 % up to
        m² + n² = 38, against 8 % with the consistent mass).

    Returns
    -------
    K, M : ndarray (24, 24), local DOFs (u, v, w, θx, θy, θz) per node.
    """
    xy = np.asarray(xy, float)
    gamma = drilling_factor * A_m * (1 - nu) / 2
    Kmd = _membrane_drill(xy, A_m, nu, gamma)
    Kp = _plate_mitc4(xy, D, S, nu)
    K = np.zeros((24, 24))
    md = np.array([[6 * i, 6 * i + 1, 6 * i + 5] for i in range(4)]).ravel()
    pl = np.array([[6 * i + 2, 6 * i + 3, 6 * i + 4] for i in range(4)]).ravel()
    K[np.ix_(md, md)] = Kmd
    K[np.ix_(pl, pl)] = Kp
    Mn = _mass_nn(xy)
    M = np.zeros((24, 24))
    for comp, rho in ((0, m), (1, m), (2, m), (3, I_r), (4, I_r), (5, I_r)):
        idx = np.arange(4) * 6 + comp
        M[np.ix_(idx, idx)] = rho * Mn
    if lumped:
        M = np.diag(M.sum(axis=1))
    return K, M


def shell_frame(X) -> tuple[np.ndarray, np.ndarray]:
    """Local frame of a flat quadrilateral: rotation R (rows e1, e2, e3) and local coordinates (4, 2).

    e1 along the ξ mid-line, e3 normal (from the diagonals), e2 = e3 × e1.
    """
    X = np.asarray(X, float)
    e1 = (X[1] + X[2] - X[0] - X[3])
    e1 /= np.linalg.norm(e1)
    e3 = np.cross(X[2] - X[0], X[3] - X[1])
    e3 /= np.linalg.norm(e3)
    e2 = np.cross(e3, e1)
    e1 = np.cross(e2, e3)
    R = np.vstack([e1, e2, e3])
    xy = (X - X.mean(axis=0)) @ R[:2].T
    return R, xy


def shell_global(X, A_m, D, S, nu, m, I_r, drilling_factor=0.01, lumped=True):
    """Shell element matrices in global axes; ``X`` (4, 3) node coordinates, counter-clockwise about e3.

    Returns
    -------
    K, M : ndarray (24, 24)
    """
    R, xy = shell_frame(X)
    Kl, Ml = shell_local(xy, A_m, D, S, nu, m, I_r, drilling_factor, lumped)
    T = _transform(R, 4)
    return T.T @ Kl @ T, T.T @ Ml @ T
