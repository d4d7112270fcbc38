# A typical slab track (not in the paper's tables; documented typical values):
#   UIC60 rails on resilient fastenings (about 50 kN/mm per rail seat at 0.65 m) on a continuous concrete
#   slab 2.6 m wide and 0.30 m thick (C35/45, E = 34 GPa): EI = 34e9 * 2.6*0.3^3/12 = 1.99e8 N m^2,
#   mass = 2500 * 2.6 * 0.3 = 1950 kg/m.
# Rail data as in ballast.yaml (per rail; doubled in the 2D source model, see there).
kind: track
name: slab
type: slab
description: Typical continuous slab track with UIC60 rails on resilient fastenings (documented values).
gauge: 1.435                    # [m]
rail:
  youngs_modulus: 2.1e11        # [Pa]
  second_moment: 3.09e-5        # [m^4] per rail
  density: 7850                 # [kg/m^3]
  area: 7.69e-3                 # [m^2] per rail (UIC60)
  loss_factor: 0.05             # [-]
  head_radius: 0.3              # [m]
pad:
  stiffness_per_length: 1.54e8  # [N/m^2] both rails: 2 x 50e6 N/m / 0.65 m
  damping_per_length: 1.2e4     # [N s/m^2] both rails
slab:
  bending_stiffness: 1.99e8     # [N m^2]
  mass_per_length: 1950         # [kg/m]
  width: 2.6                    # [m]
  loss_factor: 0.02             # [-]
  support_spacing: 0.65         # [m] fastening spacing
