# Ballasted track of the paper's Table 2 (Connolly et al.).
# CORRECTION: Table 2 prints the rail second moment of area as 3.09x10^5 m^4; that is evidently 3.09x10^-5 m^4,
#   about one UIC60-class rail (UIC60: 3.055e-5 m^4). railvib uses 3.09e-5 m^4 PER RAIL.
# How each model uses it:
#   - 2.5D transfer model: two rails, each with this EI and mass, at +-gauge/2 (the paper's eq. 6 model).
#   - 2D time-domain source model: one beam standing for both rails, so EI and mass are DOUBLED, because the
#     vertical-plane vehicle is the whole vehicle and both wheels of each wheelset load the track (symmetric).
# Pad, sleeper and ballast values are per unit length of track for both rails, as Table 2 gives them.
kind: track
name: ballast
type: ballast
description: Ballasted track, Table 2 of Connolly et al. (rail I corrected to 3.09e-5 m^4 per rail).
gauge: 1.435                    # [m]
rail:
  youngs_modulus: 2.1e11        # [Pa]
  second_moment: 3.09e-5        # [m^4] per rail (corrected, see above)
  density: 7850                 # [kg/m^3]
  area: 7.69e-3                 # [m^2] per rail, UIC60 (not in Table 2): 60.3 kg/m
  loss_factor: 0.05             # [-] 2.5D model (paper section 2.2.2)
  head_radius: 0.3              # [m] transverse rail head radius, UIC60 crown (not in the paper)
pad:
  stiffness_per_length: 6.15e8  # [N/m^2] both rails
  damping_per_length: 1.2e4     # [N s/m^2] both rails
sleepers:
  spacing: 0.65                 # [m]
  mass_per_length: 461.5        # [kg/m] (300 kg per sleeper)
  length: 2.5                   # [m] typical monobloc sleeper (not in the paper)
ballast:
  stiffness_per_length: 1.3e8   # [N/m^2]
  damping_per_length: 1.3e5     # [N s/m^2]
  density: 1700                 # [kg/m^3]
  height: 0.3                   # [m] below the sleeper
  area: 0.59                    # [m^2] cross-section
  poisson_ratio: 0.3            # [-]
# track-soil interface width: not in the paper; the ballast mean width area/height = 1.97 m is used.
interface_width: null           # [m]
