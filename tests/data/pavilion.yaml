# A small one-storey pavilion for fast end-to-end tests (not a built-in model).
kind: building
name: pavilion
description: 6 m x 6 m one-storey frame on four columns (test model).
storeys: 1                    # [-]
storey_height: 3.0            # [m]
footprint: [6.0, 6.0]         # [m]
material: {youngs_modulus: 30.0e9, poisson_ratio: 0.2, density: 2500.0}   # [Pa], [-], [kg/m^3]
columns: {grid_x: [0.0, 6.0], grid_y: [0.0, 6.0], size_x: 0.4, size_y: 0.4}  # [m]
edge_beams: {width: 0.2, depth: 0.5}   # [m]
slab: {thickness: 0.2, mass_per_area: 500.0}   # [m], [kg/m^2]
foundation: {column_area: 1.0, wall_area: 1.0} # [m^2]
mesh: {element_size: 1.0}     # [m]
