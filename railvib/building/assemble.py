"""Assembly of the building's sparse M, K and foundation C; soil–structure springs and dashpots.

Each foundation point carries a spring and a dashpot in z (and, scaled by ``foundation.horizontal_ratio``,
in x and y) to the free-field soil, from the soil module's :func:`railvib.soil.foundation_impedance`
(the paper's K_f = 3.4 G √A_f, D_f = 1.6 √(G ρ A_f) per footing). The soil motion u_g drives a foundation
node through them with the force K_f u_g + D_f u̇_g (not as a rigid base motion).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from railvib.building.elements import frame_global, shell_global
from railvib.building.mesh import BuildingMesh, build_mesh
from railvib.errors import InputError
from railvib.models.building import Building
from railvib.soil import foundation_impedance

__all__ = ["BuildingModel", "assemble"]


@dataclass(frozen=True)
class BuildingModel:
    """Assembled finite element model of a building on its footings.

    Attributes
    ----------
    building : Building
    soil : Soil or None
        None: rigid footings (translations and, if fixed, rotations of the bases removed).
    mesh : BuildingMesh
    K, M : scipy.sparse.csr_matrix (n, n)
        Stiffness [N/m, …] (structure plus foundation springs) and mass [kg, …] over the free DOFs.
    C_f : scipy.sparse.csr_matrix (n, n)
        Foundation dashpots [N s/m] (diagonal). Structural damping is modal (``building.damping_ratio``).
    free : ndarray (n_dof_mesh,) int
        Reduced DOF number of each mesh DOF, −1 where supported.
    foundation_xy : ndarray (n_fp, 2)
        Plan positions of the foundation points [m] (building axes).
    foundation_dofs : ndarray (n_fp, 3) int
        Reduced DOFs (x, y, z) of the foundation points (−1 with rigid footings).
    foundation_stiffness, foundation_damping : ndarray (n_fp, 3)
        K [N/m] and D [N s/m] per point and direction (zero with rigid footings).
    """

    building: Building
    soil: object
    mesh: BuildingMesh = field(repr=False)
    K: sp.csr_matrix = field(repr=False)
    M: sp.csr_matrix = field(repr=False)
    C_f: sp.csr_matrix = field(repr=False)
    free: np.ndarray = field(repr=False)
    foundation_xy: np.ndarray = field(repr=False)
    foundation_dofs: np.ndarray = field(repr=False)
    foundation_stiffness: np.ndarray = field(repr=False)
    foundation_damping: np.ndarray = field(repr=False)
    lumped_shell_mass: bool = True

    @property
    def n_dof(self) -> int:
        """Number of free DOFs."""
        return self.K.shape[0]

    @property
    def rigid(self) -> bool:
        """True for rigid footings (no soil)."""
        return self.soil is None

    @property
    def n_foundation(self) -> int:
        """Number of foundation points."""
        return len(self.foundation_xy)

    def node_dofs(self, nodes) -> np.ndarray:
        """Reduced DOF numbers (x, y, z translations) of mesh nodes, shape (n, 3); −1 where supported."""
        return self.free[self.mesh.dofs[np.asarray(nodes, dtype=int), :3]]

    def influence(self, direction: int) -> np.ndarray:
        """Rigid-translation influence vector r (n,): 1 at every translational DOF along x (0), y (1), z (2)."""
        r = np.zeros(self.n_dof)
        d = self.free[self.mesh.dofs[:, direction]]
        r[d[d >= 0]] = 1.0
        return r

    def total_mass(self, direction: int = 2) -> float:
        """Mass moving with a rigid translation, rᵀ M r [kg] (excludes rigidly supported bases)."""
        r = self.influence(direction)
        return float(r @ (self.M @ r))

    def output_nodes(self, floors=None, points=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mesh nodes of output positions.

        Parameters
        ----------
        floors : sequence of int, optional
            Floors 0 … storeys (0: the foundation point nearest in plan); default the building's output floors.
        points : array (n_p, 2), optional
            Plan positions [m]; default the building's output points (footprint centre). A point off the mesh
            lines uses the nearest slab node.

        Returns
        -------
        nodes (n_out,), floors (n_out,), xyz (n_out, 3): floors vary slowest.
        """
        b = self.building
        floors = tuple(b.output_floors if floors is None else floors)
        pts = b.output_points if points is None else np.asarray(points, float).reshape(-1, 2)
        m = self.mesh
        nodes, fl = [], []
        for f in floors:
            if not 0 <= int(f) <= b.storeys:
                raise InputError(f"allowed floors 0..{b.storeys}", key="floors", value=f)
            for p in pts:
                if f == 0:
                    fx = m.nodes[m.foundation_nodes, :2]
                    nodes.append(int(m.foundation_nodes[np.argmin(np.hypot(*(fx - p).T))]))
                else:
                    i = int(np.argmin(np.abs(m.x_lines - p[0])))
                    j = int(np.argmin(np.abs(m.y_lines - p[1])))
                    nodes.append(int(m.slab_nodes[f, i, j]))
                fl.append(int(f))
        nodes = np.array(nodes, dtype=int)
        return nodes, np.array(fl, dtype=int), m.nodes[nodes]


def _coo_blocks(mats, dof_rows):
    """COO triplets of K and M from groups of identical elements (structural zeros skipped)."""
    out = {0: ([], [], []), 1: ([], [], [])}
    for mat_pair, d in zip(mats, dof_rows):
        nd = d.shape[1]
        for which, Ae in enumerate(mat_pair):
            ii, jj = np.nonzero(Ae)
            r, c, v = out[which]
            r.append(d[:, ii].ravel())
            c.append(d[:, jj].ravel())
            v.append(np.broadcast_to(Ae[ii, jj], (len(d), len(ii))).ravel())
    (kr, kc, kv), (mr, mc, mv) = out[0], out[1]
    return (np.concatenate(kr), np.concatenate(kc), np.concatenate(kv),
            np.concatenate(mr), np.concatenate(mc), np.concatenate(mv))


def _element_groups(mesh: BuildingMesh, drilling_factor: float, lumped: bool):
    """Element matrices, computed once per distinct geometry (translation-invariant) and section."""
    mats, dofsets = [], []
    X = mesh.nodes
    # frames
    groups: dict = {}
    for e, (a, b_) in enumerate(mesh.frames):
        key = (int(mesh.frame_sec[e]), tuple(np.round(X[b_] - X[a], 9)))
        groups.setdefault(key, []).append(e)
    for (s, rel), els in groups.items():
        sec = mesh.frame_sections[s]
        K, M = frame_global(np.zeros(3), np.array(rel), sec.vz, sec.E, sec.G, sec.A, sec.Iy, sec.Iz, sec.J,
                            sec.rho)
        mats.append((K, M))
        dofsets.append(mesh.dofs[mesh.frames[els]].reshape(len(els), 12))
    groups = {}
    for e, nd in enumerate(mesh.shells):
        key = (int(mesh.shell_sec[e]), tuple(np.round(X[nd] - X[nd[0]], 9).ravel()))
        groups.setdefault(key, []).append(e)
    for (s, rel), els in groups.items():
        sec = mesh.shell_sections[s]
        K, M = shell_global(np.array(rel).reshape(4, 3), sec.A_m, sec.D, sec.S, sec.nu, sec.m, sec.I_r,
                            drilling_factor, lumped)
        mats.append((K, M))
        dofsets.append(mesh.dofs[mesh.shells[els]].reshape(len(els), 24))
    return mats, dofsets


def assemble(building: Building, soil=None, *, lumped_shell_mass: bool = True) -> BuildingModel:
    """Assemble the finite element model of a building on its footings.

    Parameters
    ----------
    building : Building
    soil : Soil, optional
        Soil under the footings (its surface layer sets K_f and D_f). None: rigid footings (fixed base).
    lumped_shell_mass : bool
        Row-sum lumped shell mass (default, more accurate for these elements) or consistent.

    Returns
    -------
    BuildingModel
    """
    if not isinstance(building, Building):
        raise InputError("expected a Building model", key="building", value=type(building).__name__)
    mesh = build_mesh(building)
    mats, dofsets = _element_groups(mesh, building.mesh.drilling_factor, lumped_shell_mass)
    kr, kc, kv, mr, mc, mv = _coo_blocks(mats, dofsets)

    supported = np.zeros(mesh.n_dof, dtype=bool)
    fd = mesh.dofs[mesh.foundation_nodes]
    if building.foundation.base_rotation == "fixed":
        supported[fd[:, 3:].ravel()] = True
    if soil is None:
        supported[fd[:, :3].ravel()] = True
    free = -np.ones(mesh.n_dof, dtype=int)
    free[~supported] = np.arange(int((~supported).sum()))
    n = int((~supported).sum())
    r, c = free[kr], free[kc]
    keep = (r >= 0) & (c >= 0)
    K = sp.csr_matrix((kv[keep], (r[keep], c[keep])), shape=(n, n))
    r, c = free[mr], free[mc]
    keep = (r >= 0) & (c >= 0)
    M = sp.csr_matrix((mv[keep], (r[keep], c[keep])), shape=(n, n))

    n_fp = len(mesh.foundation_nodes)
    kf = np.zeros((n_fp, 3))
    df = np.zeros((n_fp, 3))
    if soil is not None:
        cache = {}
        ratio = building.foundation.horizontal_ratio
        for p, share in enumerate(mesh.foundation_share):
            for area, weight in share:
                if area not in cache:
                    cache[area] = foundation_impedance(soil, area)
                k, d = cache[area]
                kf[p] += weight * k * np.array([ratio, ratio, 1.0])
                df[p] += weight * d * np.array([ratio, ratio, 1.0])
    fdofs = free[fd[:, :3]]
    if soil is not None:
        idx = fdofs.ravel()
        K = K + sp.csr_matrix((kf.ravel(), (idx, idx)), shape=(n, n))
        C_f = sp.csr_matrix((df.ravel(), (idx, idx)), shape=(n, n))
    else:
        C_f = sp.csr_matrix((n, n))
    K.sum_duplicates()
    M.sum_duplicates()
    return BuildingModel(building=building, soil=soil, mesh=mesh, K=K.tocsr(), M=M.tocsr(), C_f=C_f.tocsr(),
                         free=free, foundation_xy=mesh.nodes[mesh.foundation_nodes, :2].copy(),
                         foundation_dofs=fdofs, foundation_stiffness=kf, foundation_damping=df,
                         lumped_shell_mass=lumped_shell_mass)
