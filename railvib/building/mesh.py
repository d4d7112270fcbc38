"""Finite element mesh of a :class:`~railvib.models.building.Building`.

Plan mesh lines are the footprint edges, the column grid, the wall ends and the output points, each interval
split into equal parts no longer than ``mesh.element_size``; vertical lines split each storey into
``mesh.storey_divisions`` parts. Columns, walls and edge beams share nodes (rigid joints). With
``slab.support: simply_supported`` a slab node that lies on a column, wall or edge beam is a separate node
that shares only the three translations of the support node, so the slab rotates freely there.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railvib.building.elements import rect_torsion_constant
from railvib.models.building import Building

__all__ = ["BuildingMesh", "build_mesh", "mesh_lines"]

_TOL = 1e-6


@dataclass(frozen=True)
class FrameSection:
    """Frame element section (rectangular b2 × b3 along local e2 × e3)."""

    E: float
    G: float
    A: float
    Iy: float
    Iz: float
    J: float
    rho: float
    vz: tuple[float, float, float]  #: a vector in the local x–z plane


@dataclass(frozen=True)
class ShellSection:
    """Shell element section."""

    A_m: float  #: membrane stiffness [N/m]
    D: float  #: bending stiffness [N m]
    S: float  #: transverse shear stiffness [N/m]
    nu: float
    m: float  #: mass per area [kg/m²]
    I_r: float  #: rotary inertia per area [kg]


@dataclass(frozen=True)
class BuildingMesh:
    """Nodes, DOF numbers and elements of a building model.

    Attributes
    ----------
    nodes : ndarray (n_nodes, 3)
        Node coordinates [m].
    dofs : ndarray (n_nodes, 6) int
        Global DOF numbers (u_x, u_y, u_z, θ_x, θ_y, θ_z); slab nodes on supports share the translations.
    n_dof : int
        Number of DOFs before supports are applied.
    frames : ndarray (n_fr, 2) int
        Frame element nodes; ``frame_sec`` (n_fr,) indexes ``frame_sections``; ``frame_kind`` is
        "column" or "beam".
    shells : ndarray (n_sh, 4) int
        Shell element nodes (counter-clockwise); ``shell_sec`` indexes ``shell_sections``; ``shell_kind`` is
        "slab" or "wall".
    frame_group, shell_group : ndarray int
        Substructure of each element: floor k (its slab and edge beams) → k − 1, wall i → storeys + i,
        columns → −1 (never reduced).
    foundation_nodes : ndarray (n_fp,) int
        Nodes at the footings (column and wall bases), one foundation point each.
    foundation_share : list of list of (area, weight)
        Per foundation point the footings it belongs to: K = Σ weight·K_f(area).
    slab_nodes : ndarray (storeys + 1, n_x, n_y) int
        Slab node at floor k and plan mesh lines (i, j); −1 for floor 0 (no ground slab).
    x_lines, y_lines, z_lines : ndarray
        Mesh lines [m].
    floor_z_index : ndarray (storeys + 1,) int
        Index of each floor level in ``z_lines``.
    """

    nodes: np.ndarray
    dofs: np.ndarray
    n_dof: int
    frames: np.ndarray
    frame_sec: np.ndarray
    frame_kind: np.ndarray
    frame_group: np.ndarray
    frame_sections: tuple[FrameSection, ...]
    shells: np.ndarray
    shell_sec: np.ndarray
    shell_kind: np.ndarray
    shell_group: np.ndarray
    shell_sections: tuple[ShellSection, ...]
    foundation_nodes: np.ndarray
    foundation_share: tuple = field(repr=False)
    slab_nodes: np.ndarray = field(repr=False)
    x_lines: np.ndarray = field(repr=False)
    y_lines: np.ndarray = field(repr=False)
    z_lines: np.ndarray = field(repr=False)
    floor_z_index: np.ndarray = field(repr=False)

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.nodes)


def _subdivide(keys, h: float) -> np.ndarray:
    keys = np.unique(np.round(np.asarray(keys, float), 9))
    merged = [keys[0]]
    for k in keys[1:]:
        if k - merged[-1] > _TOL:
            merged.append(k)
    out = [merged[0]]
    for a, b in zip(merged, merged[1:]):
        n = max(1, int(math.ceil((b - a) / h - 1e-9)))
        out.extend(a + (b - a) * np.arange(1, n + 1) / n)
    return np.array(out)


def mesh_lines(b: Building) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Plan and vertical mesh lines of a building.

    Returns
    -------
    x_lines (n_x,), y_lines (n_y,), z_lines (n_z,) [m], floor_z_index (storeys + 1,)
    """
    lx, ly = b.footprint
    h = b.mesh.element_size
    kx = [0.0, lx, *b.columns.grid_x]
    ky = [0.0, ly, *b.columns.grid_y]
    for w in b.walls:
        kx += [w.start[0], w.end[0]]
        ky += [w.start[1], w.end[1]]
    for p in b.output_points:
        kx.append(p[0])
        ky.append(p[1])
    nz = b.mesh.storey_divisions or b.mesh.divisions(b.storey_height)
    z = np.arange(b.storeys * nz + 1) * (b.storey_height / nz)
    return _subdivide(kx, h), _subdivide(ky, h), z, np.arange(b.storeys + 1) * nz


def _index(lines: np.ndarray, v: float) -> int:
    i = int(np.argmin(np.abs(lines - v)))
    if abs(lines[i] - v) > 1e-5:
        raise AssertionError(f"{v} is not a mesh line")  # mesh_lines includes every key coordinate
    return i


def build_mesh(b: Building) -> BuildingMesh:
    """Generate the finite element mesh of ``b``.

    Parameters
    ----------
    b : Building

    Returns
    -------
    BuildingMesh
    """
    xl, yl, zl, fz = mesh_lines(b)
    nx, ny, nzl = len(xl), len(yl), len(zl)
    coords: list[tuple[float, float, float]] = []
    dofs: list[list[int]] = []
    registry: dict[tuple[int, int, int], int] = {}
    n_dof = 0

    def new_node(x, y, z, trans=None):
        nonlocal n_dof
        if trans is None:
            d = list(range(n_dof, n_dof + 6))
            n_dof += 6
        else:
            d = list(trans) + list(range(n_dof, n_dof + 3))
            n_dof += 3
        coords.append((x, y, z))
        dofs.append(d)
        return len(coords) - 1

    def node(i, j, k):
        key = (i, j, k)
        if key not in registry:
            registry[key] = new_node(xl[i], yl[j], zl[k])
        return registry[key]

    mat = b.material
    E, G, rho = mat.youngs_modulus, mat.shear_modulus, mat.density
    frame_secs: list[FrameSection] = []
    frames, frame_sec, frame_kind, frame_group = [], [], [], []
    shell_secs: list[ShellSection] = []
    shells, shell_sec, shell_kind, shell_group = [], [], [], []
    # substructure groups: floor f (slab + its edge beams) -> f − 1; wall i -> storeys + i; columns -> −1

    # columns: local e2 = X, e3 = Y (vz = Y): size_x along e2, size_y along e3
    c = b.columns
    bx, by = c.size_x, c.size_y
    frame_secs.append(FrameSection(E, G, bx * by, Iy=bx * by ** 3 / 12, Iz=by * bx ** 3 / 12,
                                   J=rect_torsion_constant(bx, by), rho=rho, vz=(0.0, 1.0, 0.0)))
    col_ij = [(_index(xl, p[0]), _index(yl, p[1])) for p in c.positions]
    nz = fz[1] - fz[0]
    cd = b.mesh.column_divisions
    wall_pts = set()
    for w in b.walls:
        i0, j0 = _index(xl, w.start[0]), _index(yl, w.start[1])
        i1, j1 = _index(xl, w.end[0]), _index(yl, w.end[1])
        wall_pts.update((i, j) for i in range(i0, i1 + 1) for j in range(j0, j1 + 1))
    for i, j in col_ij:
        # columns meeting a wall share all its nodes; others need only a few elements per storey
        step = nz // cd if (nz % cd == 0 and (i, j) not in wall_pts) else 1
        ks = list(range(0, nzl, step))
        for k0, k1 in zip(ks, ks[1:]):
            frames.append((node(i, j, k0), node(i, j, k1)))
            frame_sec.append(0)
            frame_kind.append("column")
            frame_group.append(-1)

    # walls: shells on the wall's line from the foundation to the roof
    wall_lines = []  # list of lists of (i, j) plan indices along each wall
    for iw, w in enumerate(b.walls):
        t = w.thickness
        sec = ShellSection(A_m=E * t / (1 - mat.poisson_ratio ** 2),
                           D=E * t ** 3 / (12 * (1 - mat.poisson_ratio ** 2)), S=5.0 / 6.0 * G * t,
                           nu=mat.poisson_ratio, m=rho * t, I_r=rho * t ** 3 / 12)
        shell_secs.append(sec)
        s_id = len(shell_secs) - 1
        i0, j0 = _index(xl, w.start[0]), _index(yl, w.start[1])
        i1, j1 = _index(xl, w.end[0]), _index(yl, w.end[1])
        line = [(i, j0) for i in range(i0, i1 + 1)] if w.direction == "x" else [(i0, j) for j in range(j0, j1 + 1)]
        wall_lines.append(line)
        for (ia, ja), (ib, jb) in zip(line, line[1:]):
            for k in range(nzl - 1):
                shells.append((node(ia, ja, k), node(ib, jb, k), node(ib, jb, k + 1), node(ia, ja, k + 1)))
                shell_sec.append(s_id)
                shell_kind.append("wall")
                shell_group.append(b.storeys + iw)

    # edge beams along the perimeter at every floor: local e3 = Z
    beam_nodes = set()
    if b.edge_beams is not None:
        bw, bd = b.edge_beams.width, b.edge_beams.depth
        frame_secs.append(FrameSection(E, G, bw * bd, Iy=bw * bd ** 3 / 12, Iz=bd * bw ** 3 / 12,
                                       J=rect_torsion_constant(bw, bd), rho=rho, vz=(0.0, 0.0, 1.0)))
        f_id = len(frame_secs) - 1
        perimeter = ([(i, 0) for i in range(nx)] + [(nx - 1, j) for j in range(1, ny)]
                     + [(i, ny - 1) for i in range(nx - 2, -1, -1)] + [(0, j) for j in range(ny - 2, 0, -1)])
        for f, kf in enumerate(fz[1:], start=1):
            ring = perimeter + [perimeter[0]]
            for (ia, ja), (ib, jb) in zip(ring, ring[1:]):
                frames.append((node(ia, ja, kf), node(ib, jb, kf)))
                frame_sec.append(f_id)
                frame_kind.append("beam")
                frame_group.append(f - 1)
            beam_nodes.update((i, j, kf) for i, j in perimeter)

    # slabs at floors 1..storeys
    sl = b.slab_section
    shell_secs.append(ShellSection(A_m=sl.membrane_stiffness, D=sl.bending_stiffness, S=sl.shear_stiffness,
                                   nu=sl.poisson_ratio, m=sl.mass_per_area, I_r=sl.rotary_inertia_per_area))
    slab_id = len(shell_secs) - 1
    released = b.slab.support == "simply_supported"
    slab_nodes = -np.ones((b.storeys + 1, nx, ny), dtype=int)
    for f, kf in enumerate(fz):
        if f == 0:
            continue
        for i in range(nx):
            for j in range(ny):
                key = (i, j, kf)
                if released and key in registry:
                    s = registry[key]
                    slab_nodes[f, i, j] = new_node(xl[i], yl[j], zl[kf], trans=dofs[s][:3])
                else:
                    slab_nodes[f, i, j] = node(i, j, kf)
        sn = slab_nodes[f]
        for i in range(nx - 1):
            for j in range(ny - 1):
                shells.append((sn[i, j], sn[i + 1, j], sn[i + 1, j + 1], sn[i, j + 1]))
                shell_sec.append(slab_id)
                shell_kind.append("slab")
                shell_group.append(f - 1)

    # foundation points: column bases (one footing each), wall bases (footing spread by tributary length)
    share: dict[int, list[tuple[float, float]]] = {}
    for i, j in col_ij:
        share.setdefault(node(i, j, 0), []).append((b.foundation.column_area, 1.0))
    for w, line in zip(b.walls, wall_lines):
        pos = np.array([xl[i] if w.direction == "x" else yl[j] for i, j in line])
        trib = np.zeros(len(pos))
        seg = np.diff(pos)
        trib[:-1] += seg / 2
        trib[1:] += seg / 2
        for (i, j), tw in zip(line, trib / trib.sum()):
            share.setdefault(node(i, j, 0), []).append((b.foundation.wall_area, float(tw)))
    fnodes = np.array(sorted(share), dtype=int)

    return BuildingMesh(
        nodes=np.array(coords, float), dofs=np.array(dofs, dtype=int), n_dof=n_dof,
        frames=np.array(frames, dtype=int).reshape(-1, 2), frame_sec=np.array(frame_sec, dtype=int),
        frame_kind=np.array(frame_kind), frame_group=np.array(frame_group, dtype=int),
        frame_sections=tuple(frame_secs),
        shells=np.array(shells, dtype=int).reshape(-1, 4), shell_sec=np.array(shell_sec, dtype=int),
        shell_kind=np.array(shell_kind), shell_group=np.array(shell_group, dtype=int),
        shell_sections=tuple(shell_secs),
        foundation_nodes=fnodes, foundation_share=tuple(tuple(share[n]) for n in fnodes),
        slab_nodes=slab_nodes, x_lines=xl, y_lines=yl, z_lines=zl, floor_z_index=np.asarray(fz))
