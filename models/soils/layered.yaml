# A soft layer over a stiffer half-space (documented typical values, not from the paper):
# 3 m of soft silty clay (C_s = 100 m/s) over medium-dense sand (C_s = 250 m/s).
# The layer resonance f = C_s/(4h) is about 8 Hz; below it the half-space governs the response.
kind: soil
name: layered
description: 3 m soft layer (Cs 100 m/s) over a stiffer half-space (Cs 250 m/s); typical values.
layers:
  - thickness: 3.0               # [m]
    shear_wave_speed: 100        # [m/s]
    compression_wave_speed: 250  # [m/s] (nu = 0.40)
    density: 1800                # [kg/m^3]
    damping_ratio: 0.05          # [-]
halfspace:
  shear_wave_speed: 250          # [m/s]
  poisson_ratio: 0.33            # [-]
  density: 2000                  # [kg/m^3]
  damping_ratio: 0.03            # [-]
