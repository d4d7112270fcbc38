# Three layers over a half-space (for the path benchmark and parameter studies; typical values):
# made ground over soft clay over sand, on a stiff half-space.
kind: soil
name: three_layer
description: 1.5 m fill, 3 m clay, 6 m sand over a stiff half-space; typical values.
layers:
  - thickness: 1.5               # [m] fill
    shear_wave_speed: 150        # [m/s]
    poisson_ratio: 0.33          # [-]
    density: 1900                # [kg/m^3]
    damping_ratio: 0.05          # [-]
  - thickness: 3.0               # [m] soft clay
    shear_wave_speed: 110        # [m/s]
    poisson_ratio: 0.45          # [-]
    density: 1750                # [kg/m^3]
    damping_ratio: 0.05          # [-]
  - thickness: 6.0               # [m] sand
    shear_wave_speed: 220        # [m/s]
    poisson_ratio: 0.33          # [-]
    density: 1950                # [kg/m^3]
    damping_ratio: 0.04          # [-]
halfspace:
  shear_wave_speed: 400          # [m/s]
  poisson_ratio: 0.30            # [-]
  density: 2100                  # [kg/m^3]
  damping_ratio: 0.03            # [-]
