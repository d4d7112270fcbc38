# 4-storey office building of Connolly et al., section 2.2.3 (Figure 11, Table 3).
# Paper values: 12 m x 12 m footprint, 3 m storeys, concrete columns 0.6 x 0.4 m, four edge beams
# 0.6 x 0.2 m, two framed concrete walls 2.4 m x 0.15 m, simply supported floor slabs 0.2 m thick with
# axial stiffness 1.433e9 N/m, bending stiffness 9.935e6 N m and mass 172 kg/m^2 (per unit length/area).
# ASSUMED where the paper is silent (marked "assumed" below):
#   - column grid: 4 x 4 columns on a 4 m grid (x, y = 0, 4, 8, 12 m); 0.6 m side along x;
#   - walls: in the two facades parallel to y (x = 0 and x = 12 m), centred in the middle bay
#     (y = 4.8 ... 7.2 m) between the columns at y = 4 and 8 m, framed by the edge beams at every floor;
#   - edge beams 0.6 m deep x 0.2 m wide, axis at the slab mid-plane (no offset);
#   - concrete E = 30 GPa, nu = 0.2, rho = 2500 kg/m^3 (columns, beams, walls);
#   - footings: 1.5 m x 1.5 m pads under the columns, a 2.4 m x 1.0 m strip under each wall; footings do
#     not rock (base rotations fixed); horizontal springs equal to the vertical ones;
#   - no ground-floor slab (floor 0 is the foundation level).
kind: building
name: office_4storey
description: >-
  4-storey office building, Connolly et al. section 2.2.3; assumed layout: 4 x 4 columns on a 4 m grid,
  walls in the middle bays of the x = 0 and x = 12 m facades, 1.5 m square column pads, 2.4 m2 wall strips.
storeys: 4                    # [-] paper
storey_height: 3.0            # [m] paper
footprint: [12.0, 12.0]       # [m] Lx, Ly; paper
material:
  youngs_modulus: 30.0e9      # [Pa] assumed (C30/37-type concrete)
  poisson_ratio: 0.2          # [-] assumed
  density: 2500.0             # [kg/m^3] assumed
columns:
  grid_x: [0.0, 4.0, 8.0, 12.0]   # [m] assumed 4 m grid
  grid_y: [0.0, 4.0, 8.0, 12.0]   # [m] assumed 4 m grid
  size_x: 0.6                 # [m] paper (0.6 x 0.4 m); orientation assumed
  size_y: 0.4                 # [m] paper
  omit: []                    # [m] no grid point without a column
edge_beams:
  width: 0.2                  # [m] paper (0.6 x 0.2 m): 0.2 m wide (assumed)
  depth: 0.6                  # [m] paper: 0.6 m deep (assumed)
walls:
  - name: west
    start: [0.0, 4.8]         # [m] assumed: centred in the middle bay of the x = 0 facade
    direction: y              # runs along y
    length: 2.4               # [m] paper
    thickness: 0.15           # [m] paper
  - name: east
    start: [12.0, 4.8]        # [m] assumed: centred in the middle bay of the x = 12 m facade
    direction: y
    length: 2.4               # [m] paper
    thickness: 0.15           # [m] paper
slab:
  thickness: 0.2                      # [m] paper (nominal; shear stiffness and rotary inertia)
  axial_stiffness_per_length: 1.433e9 # [N/m] paper, read as E t/(1 - nu^2)
  bending_stiffness_per_length: 9.935e6  # [N m] paper, read as E t^3/(12 (1 - nu^2))
  mass_per_area: 172.0                # [kg/m^2] paper
  poisson_ratio: 0.2                  # [-] assumed
  support: simply_supported           # paper: "simply supported slabs" (rotations free on beams/columns/walls)
  transverse_shear: kirchhoff         # thin-plate limit (columns are point supports of the slab)
foundation:
  column_area: 2.25           # [m^2] assumed 1.5 m x 1.5 m pad per column
  wall_area: 2.4              # [m^2] assumed 2.4 m x 1.0 m strip per wall
  horizontal_ratio: 1.0       # [-] horizontal K_f, D_f = vertical ones (as the issue specifies)
  base_rotation: fixed        # assumed: footings do not rock
damping_ratio: 0.02           # [-] modal damping of the structure (assumed, typical of concrete)
output:
  points: []                  # [m] empty: the footprint centre (6, 6), mid-bay of the central bay
  floors: []                  # [-] empty: the top floor
mesh:
  element_size: 0.5           # [m] shell elements <= 0.5 m: floor modes to 100 Hz within ~2.5 %
  storey_divisions: 6         # [-] 0.5 m wall elements over a storey
  column_divisions: 2         # [-] 1.5 m column elements (first column bending mode > 150 Hz)
  drilling_factor: 0.01       # [-] Hughes-Brezzi drilling penalty factor
