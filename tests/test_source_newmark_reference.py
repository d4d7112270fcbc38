"""Independent integration of the coupled vehicle–track equations (a helper of the source-model tests; no tests).

Written without Exudyn: the car's 10 linear equations of motion (small pitch angles) are derived here from the
geometry; the track uses the same FE matrices and the same wheel path; the Hertz contact couples them through
the Hermite shape functions at x_c = x0 + v t. Newmark's average-acceleration rule (trapezoidal, no numerical
damping) is solved with a full Newton iteration, the linear part factorised once and the contact added by the
Woodbury identity.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

G = 9.81


def vehicle_matrices(vehicle):
    """M, K, D (n_v, n_v) and gravity load of the cars; per car q = [y_c, phi_c, y_b1, phi_b1, y_b2, phi_b2,
    y_w1..y_w4] (front first, pitch positive front up)."""
    n = 10 * vehicle.n_cars
    M, K, D = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    fg = np.zeros(n)
    for i, c in enumerate(vehicle.cars):
        o = 10 * i
        b, a = c.bogie_centre_distance / 2, c.wheelbase / 2
        M[o + np.arange(10), o + np.arange(10)] = [c.body_mass, c.body_pitch_inertia, c.bogie_mass,
                                                    c.bogie_pitch_inertia, c.bogie_mass, c.bogie_pitch_inertia] \
            + [c.wheelset_mass] * 4
        fg[o + np.array([0, 2, 4, 6, 7, 8, 9])] = -G * np.array([c.body_mass, c.bogie_mass, c.bogie_mass]
                                                                + [c.wheelset_mass] * 4)

        def spring(k, d, upper, lower):
            cvec = np.zeros(n)
            for idx, w in upper:
                cvec[o + idx] += w
            for idx, w in lower:
                cvec[o + idx] -= w
            K[:] += k * np.outer(cvec, cvec)
            D[:] += d * np.outer(cvec, cvec)

        for kb, sgn in ((0, 1.0), (1, -1.0)):
            spring(c.secondary_stiffness, c.secondary_damping, [(0, 1.0), (1, sgn * b)], [(2 + 2 * kb, 1.0)])
            for kw, s2 in ((0, 1.0), (1, -1.0)):
                spring(c.primary_stiffness, c.primary_damping, [(2 + 2 * kb, 1.0), (3 + 2 * kb, s2 * a)],
                       [(6 + 2 * kb + kw, 1.0)])
    return M, K, D, fg


def integrate(vehicle, fe, path, x0, speed, k_axle, u_track0, q_vehicle0, t_end, dt, tol=1e-9):
    """Newmark average acceleration; returns t (n,), contact force (n, n_w)."""
    Mv, Kv, Dv, fg = vehicle_matrices(vehicle)
    nt, nv = fe.n_dof, Mv.shape[0]
    n = nt + nv
    M = sp.block_diag([fe.M, sp.csr_matrix(Mv)]).tocsc()
    K = sp.block_diag([fe.K, sp.csr_matrix(Kv)]).tocsc()
    D = sp.block_diag([fe.D, sp.csr_matrix(Dv)]).tocsc()
    f_ext = np.concatenate([np.zeros(nt), fg])
    wheel = nt + np.concatenate([10 * i + np.arange(6, 10) for i in range(vehicle.n_cars)])
    n_w = len(wheel)
    h = dt
    A0 = (4 / h ** 2) * M + (2 / h) * D + K
    lu = spla.splu(A0.tocsc())
    u = np.concatenate([u_track0, q_vehicle0])
    v = np.zeros(n)

    def contact(u, t):
        xc = x0 + speed * t
        dofs, N = fe.interpolation(xc)
        delta = np.sum(N * u[dofs], axis=1) + path(xc) - u[wheel]
        dp = np.maximum(delta, 0.0)
        F = k_axle * dp * np.sqrt(dp)
        kt = 1.5 * k_axle * np.sqrt(dp)
        B = np.zeros((n, n_w))
        for j in range(n_w):
            B[dofs[j], j] -= N[j]
            B[wheel[j], j] += 1.0
        return F, kt, B

    F0, _, B0 = contact(u, 0.0)
    # initial accelerations from the equations of motion (zero in static equilibrium)
    rhs0 = f_ext + B0 @ F0 - K @ u - D @ v
    a = spla.spsolve(M.tocsc(), rhs0) if np.max(np.abs(rhs0)) > 0 else np.zeros(n)
    steps = int(round(t_end / h))
    T = np.arange(steps + 1) * h
    Fout = np.empty((steps + 1, n_w))
    Fout[0] = F0
    for k in range(1, steps + 1):
        t = T[k]
        un = u.copy()
        for it in range(30):
            an = (4 / h ** 2) * (un - u) - (4 / h) * v - a
            vn = v + 0.5 * h * (a + an)
            F, kt, B = contact(un, t)
            r = M @ an + D @ vn + K @ un - f_ext - B @ F
            if it == 0:
                Y = lu.solve(B)
                r0 = max(np.linalg.norm(r), 1.0)
            x = lu.solve(-r)
            S = np.eye(n_w) + (B.T @ Y) * kt[None, :]
            du = x - Y @ (kt * np.linalg.solve(S, B.T @ x))
            un = un + du
            if np.linalg.norm(r) < tol * r0 and it > 0:
                break
        an = (4 / h ** 2) * (un - u) - (4 / h) * v - a
        v = v + 0.5 * h * (a + an)
        a, u = an, un
        Fout[k] = contact(u, t)[0]
    return T, Fout
