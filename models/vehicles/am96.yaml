# AM96 intercity train (SNCB/NMBS), 3 cars, vertical-plane model with 10 DOF per car (30 in all).
# Masses, inertias, stiffnesses and damping: the paper's Table 1 (Connolly et al.).
# Interpretation (the paper does not say): the 2D model is the WHOLE vehicle on both rails, so
#   masses and inertias are those of the whole body; k1, d1 are per wheelset (both axle boxes) and
#   k2, d2 per bogie (both sides). With these values car-body bounce is at about 1.2 Hz.
# GEOMETRY IS PROVISIONAL: 26.4 m cars, 19.0 m between bogie centres, 2.56 m wheelbase and a 0.46 m
#   wheel radius are typical AM96 values, not given in the paper; replace them when drawings are at hand.
kind: vehicle
name: AM96
description: AM96 3-car EMU, Table 1 of Connolly et al.; geometry provisional (see comments).
wheel_radius: 0.46          # [m] PROVISIONAL
contact:
  youngs_modulus: 2.1e11    # [Pa] wheel and rail steel (Table 2 rail value)
  poisson_ratio: 0.3        # [-]
  hertz_coefficient: 1.0    # [-] n of eq. 4; about 1 for wheel/rail radius ratios near 1.5 (Johnson 1985, Table 4.1)
  wheels_per_axle: 2        # [-] both wheels of a wheelset in parallel (2D whole-vehicle model)
cars:                       # running order, front first
  -
    name: HVB
    body_mass: 25200             # [kg]
    body_pitch_inertia: 1.26e6   # [kg m^2]
    bogie_mass: 6900             # [kg] each bogie
    bogie_pitch_inertia: 1.52e3  # [kg m^2]
    wheelset_mass: 1700          # [kg]
    primary_stiffness: 1.3e6     # [N/m] k1, per wheelset
    primary_damping: 3.7e3       # [N s/m] d1, per wheelset
    secondary_stiffness: 0.69e6  # [N/m] k2, per bogie
    secondary_damping: 22.6e3    # [N s/m] d2, per bogie
    length: 26.4                 # [m] PROVISIONAL
    bogie_centre_distance: 19.0  # [m] PROVISIONAL
    wheelbase: 2.56              # [m] PROVISIONAL
  - name: HVADX
    body_mass: 28900             # [kg]
    body_pitch_inertia: 1.45e6   # [kg m^2]
    bogie_mass: 7050             # [kg]
    bogie_pitch_inertia: 1.58e3  # [kg m^2]
    wheelset_mass: 1700          # [kg]
    primary_stiffness: 1.3e6     # [N/m]
    primary_damping: 3.7e3       # [N s/m]
    secondary_stiffness: 0.69e6  # [N/m]
    secondary_damping: 22.6e3    # [N s/m]
    length: 26.4                 # [m] PROVISIONAL
    bogie_centre_distance: 19.0  # [m] PROVISIONAL
    wheelbase: 2.56              # [m] PROVISIONAL
  - name: HVBX
    body_mass: 25930             # [kg]
    body_pitch_inertia: 1.3e6    # [kg m^2]
    bogie_mass: 11800            # [kg] (motor bogie)
    bogie_pitch_inertia: 2.6e3   # [kg m^2]
    wheelset_mass: 1700          # [kg]
    primary_stiffness: 1.81e6    # [N/m]
    primary_damping: 1.14e3      # [N s/m]
    secondary_stiffness: 0.69e6  # [N/m]
    secondary_damping: 14e3      # [N s/m]
    length: 26.4                 # [m] PROVISIONAL
    bogie_centre_distance: 19.0  # [m] PROVISIONAL
    wheelbase: 2.56              # [m] PROVISIONAL
