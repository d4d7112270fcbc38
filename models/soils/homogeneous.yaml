# Homogeneous half-space of the paper's section 4: E = 100 MPa, nu = 0.35, rho = 2000 kg/m^3, xi = 0.05.
# Derived: C_s = 136 m/s, C_p = 283 m/s, C_R = 127 m/s.
kind: soil
name: homogeneous
description: Homogeneous half-space, section 4 of Connolly et al.
halfspace:
  youngs_modulus: 100e6   # [Pa]
  poisson_ratio: 0.35     # [-]
  density: 2000           # [kg/m^3]
  damping_ratio: 0.05     # [-] hysteretic
