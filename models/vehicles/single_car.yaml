# One HVB car of the AM96 (Table 1), for quick tests and examples. Geometry provisional as in am96.yaml.
kind: vehicle
name: AM96-HVB
description: the HVB car of the AM96 alone (Table 1 of Connolly et al.); geometry provisional.
wheel_radius: 0.46          # [m] PROVISIONAL
cars:
  - name: HVB
    body_mass: 25200             # [kg]
    body_pitch_inertia: 1.26e6   # [kg m^2]
    bogie_mass: 6900             # [kg]
    bogie_pitch_inertia: 1.52e3  # [kg m^2]
    wheelset_mass: 1700          # [kg]
    primary_stiffness: 1.3e6     # [N/m] per wheelset
    primary_damping: 3.7e3       # [N s/m] per wheelset
    secondary_stiffness: 0.69e6  # [N/m] per bogie
    secondary_damping: 22.6e3    # [N s/m] per bogie
    length: 26.4                 # [m] PROVISIONAL
    bogie_centre_distance: 19.0  # [m] PROVISIONAL
    wheelbase: 2.56              # [m] PROVISIONAL
