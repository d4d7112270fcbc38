"""A small building and the paper soil shared by the building tests (a helper module, not a test file)."""
from __future__ import annotations

from railvib.models.building import Building
from railvib.models.soil import Layer, Soil

SOIL = Soil(name="paper", halfspace=Layer(youngs_modulus=100e6, poisson_ratio=0.35, density=2000.0,
                                          damping_ratio=0.05))


def small_building(**over):
    """Two storeys, 6 × 6 m, four columns, edge beams, one wall, coarse 1 m mesh (≈ 1000 DOFs)."""
    d = dict(name="small", storeys=2, storey_height=3.0, footprint=[6.0, 6.0],
             material=dict(youngs_modulus=30e9, poisson_ratio=0.2, density=2500.0),
             columns=dict(grid_x=[0.0, 6.0], grid_y=[0.0, 6.0], size_x=0.4, size_y=0.4),
             edge_beams=dict(width=0.2, depth=0.6),
             walls=[dict(start=[0.0, 2.0], direction="y", length=2.0, thickness=0.15)],
             slab=dict(thickness=0.2, axial_stiffness_per_length=1.433e9, bending_stiffness_per_length=9.935e6,
                       mass_per_area=172.0),
             foundation=dict(column_area=2.25, wall_area=2.4), mesh=dict(element_size=1.0, storey_divisions=3))
    d.update(over)
    return Building.from_dict(d)
