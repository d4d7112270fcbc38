# The analyses of the paper's section 4 (Connolly et al.), on the ballast track (Table 2) and the homogeneous
# soil (E = 100 MPa, nu = 0.35, rho = 2000 kg/m^3, xi = 0.05):
#   defect_type    four defects at 120 km/h                      -> Figures 17, 18 (soil), 21, 22 (8-storey)
#   speed          negative pulse at 60, 90, 120, 150 km/h       -> Figures 19, 20 (soil), 23, 24 (8-storey)
#   building_type  negative pulse at 120 km/h, 4- vs 8-storey    -> Figures 25, 26
# Grid: 0-500 Hz like the paper, but df = 0.125 Hz (8 s records) instead of 0.25 Hz: at 60 km/h the 12 axles
# of the AM96 need 4.9 s to pass the defect, which a 4 s record cannot hold (railvib refuses a window that
# would wrap the response around).
kind: study
name: paper
description: Section 4 of Connolly et al. - defect type, train speed and building type.
vehicle: vehicles/am96
track: tracks/ballast
soil: soils/homogeneous
defects: [defects/step_up, defects/step_down, defects/positive_pulse, defects/negative_pulse]
speeds_kmh: [60, 90, 120, 150]   # [km/h]
receivers:
  name: paper
  distances: [5, 10, 15, 20, 30, 40, 50]   # [m]
buildings:
  - building: buildings/apartment_8storey
    distance: 20.0                 # [m]
  - building: buildings/office_4storey
    distance: 20.0                 # [m]
sweeps:
  - name: defect_type
    description: Figures 17, 18, 21, 22
    defects: [defects/step_up, defects/step_down, defects/positive_pulse, defects/negative_pulse]
    speeds_kmh: [120]
  - name: speed
    description: Figures 19, 20, 23, 24
    defects: [defects/negative_pulse]
    speeds_kmh: [60, 90, 120, 150]
  - name: building_type
    description: Figures 25, 26
    defects: [defects/negative_pulse]
    speeds_kmh: [120]
grid:
  fmax_hz: 500.0                   # [Hz]
  df_hz: 0.125                     # [Hz] -> 8 s records (see above)
formulation: fixed_defect
