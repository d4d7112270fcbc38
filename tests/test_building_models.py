"""The Building model: the paper's two YAML buildings, the equivalent slab section, mesh generation and clear
errors for bad input."""
from __future__ import annotations

import copy

import numpy as np
import pytest

import railvib
from railvib.building.mesh import build_mesh
from railvib.errors import InputError
from railvib.models.building import Building


@pytest.mark.parametrize("name,storeys", [("office_4storey", 4), ("apartment_8storey", 8)])
def test_paper_buildings_load(name, storeys):
    """The YAML models hold the paper's values (§2.2.3)."""
    b = railvib.load(f"buildings/{name}")
    assert isinstance(b, Building)
    assert b.storeys == storeys and b.storey_height == 3.0 and tuple(b.footprint) == (12.0, 12.0)
    assert (b.columns.size_x, b.columns.size_y) == (0.6, 0.4)
    assert (b.edge_beams.depth, b.edge_beams.width) == (0.6, 0.2)
    assert len(b.walls) == 2 and all((w.length, w.thickness) == (2.4, 0.15) for w in b.walls)
    s = b.slab
    assert (s.thickness, s.axial_stiffness_per_length, s.bending_stiffness_per_length, s.mass_per_area) == \
        (0.2, 1.433e9, 9.935e6, 172.0)
    assert s.support == "simply_supported"
    assert b.height == 3.0 * storeys
    assert b.output_floors == (storeys,)
    assert np.allclose(b.output_points, [[6.0, 6.0]])


def test_equivalent_slab_reproduces_the_papers_section():
    """t_eq = √(12D/A) = 0.2884 m, E_eq = A(1 − ν²)/t_eq, ρ_eq = m/t_eq: the shell's own A, D and m are the
    paper's effective values."""
    b = railvib.load("buildings/apartment_8storey")
    sec = b.slab_section
    nu = sec.poisson_ratio
    assert sec.thickness == pytest.approx(0.28844, rel=1e-4)
    assert sec.youngs_modulus * sec.thickness / (1 - nu ** 2) == pytest.approx(1.433e9, rel=1e-12)
    assert sec.youngs_modulus * sec.thickness ** 3 / (12 * (1 - nu ** 2)) == pytest.approx(9.935e6, rel=1e-12)
    assert sec.density * sec.thickness == pytest.approx(172.0, rel=1e-12)


def test_slab_values_default_to_concrete():
    b = railvib.load("buildings/office_4storey")
    s = b.slab.replace(axial_stiffness_per_length=None, bending_stiffness_per_length=None, mass_per_area=None)
    sec = s.equivalent(b.material)
    assert sec.thickness == pytest.approx(0.2)
    assert sec.youngs_modulus == pytest.approx(30e9)
    assert sec.mass_per_area == pytest.approx(500.0)


def test_mesh_of_the_paper_building():
    """Mesh lines hold the grid, the wall ends and the output point; slab nodes on supports share translations
    only (simply supported); 16 column and 14 wall-base foundation points."""
    b = railvib.load("buildings/office_4storey")
    m = build_mesh(b)
    for v in (0, 4, 4.8, 6, 7.2, 8, 12):
        assert np.min(np.abs(m.y_lines - v)) < 1e-9
    assert np.diff(m.x_lines).max() <= 0.5 + 1e-9 and np.diff(m.y_lines).max() <= 0.5 + 1e-9
    assert len(m.foundation_nodes) == 16 + 2 * 7
    # a slab node above a column: own rotations, the column's translations
    f = b.storeys
    i, j = int(np.argmin(np.abs(m.x_lines - 4))), int(np.argmin(np.abs(m.y_lines - 4)))
    sn = m.slab_nodes[f, i, j]
    col = [n for n in range(m.n_nodes) if np.allclose(m.nodes[n], [4, 4, 12]) and n != sn]
    assert len(col) == 1
    assert np.array_equal(m.dofs[sn, :3], m.dofs[col[0], :3])
    assert not np.intersect1d(m.dofs[sn, 3:], m.dofs[col[0], 3:]).size
    # footing shares: a wall's weights add up to one footing
    wall_w = sum(w for share in m.foundation_share for a, w in share if a == b.foundation.wall_area)
    assert wall_w == pytest.approx(2.0)


def _base():
    b = railvib.load("buildings/office_4storey")
    from railvib.models._base import to_dict
    return to_dict(b)


@pytest.mark.parametrize("change,key,msg", [
    (lambda d: d["columns"].update(grid_x=[0.0, 4.0, 13.0]), "columns.grid_x", "does not fit the footprint"),
    (lambda d: d.update(storeys=0), "storeys", ">= 1"),
    (lambda d: d["foundation"].update(column_area=0.0), "foundation.column_area", "> 0"),
    (lambda d: d["foundation"].update(wall_area=-1.0), "foundation.wall_area", "> 0"),
    (lambda d: (d["columns"].update(grid_x=[6.0], grid_y=[6.0]), d.update(walls=[])), "columns", "no support"),
    (lambda d: (d["columns"].update(grid_x=[0.0, 12.0], grid_y=[0.0]), d.update(walls=[])), "columns",
     "no support"),
    (lambda d: d["walls"][0].update(start=[0.0, 3.0]), "walls[0].start", r"column at \[0, 4\]"),
    (lambda d: d["walls"][0].update(length=20.0), "walls[0]", "does not fit"),
    (lambda d: d["output"].update(floors=[9]), "output.floors", "floors 0..4"),
    (lambda d: d["columns"].update(grid_x=[4.0, 0.0]), "columns.grid_x", "increasing"),
    (lambda d: d["columns"].update(omit=[[1.0, 4.0]]), "columns.omit[0]", "not a grid point"),
    (lambda d: d["slab"].update(support="glued"), "slab.support", "allowed"),
])
def test_bad_input_is_a_clear_error(change, key, msg):
    d = copy.deepcopy(_base())
    change(d)
    with pytest.raises(InputError, match=msg) as e:
        Building.from_dict(d, file="b.yaml")
    assert e.value.key == key
    assert str(e.value).startswith("b.yaml: " + key)


def test_omitted_column_makes_room_for_a_wall():
    d = copy.deepcopy(_base())
    d["walls"][0].update(start=[0.0, 3.0])
    d["columns"]["omit"] = [[0.0, 4.0]]
    b = Building.from_dict(d)
    assert len(b.columns.positions) == 15
