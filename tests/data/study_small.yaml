# A small study for the end-to-end tests: one car, a 2 s record to 100 Hz, two defects, two receivers and
# a one-storey pavilion.
kind: study
name: small
vehicle: vehicles/single_car
track: tracks/ballast
soil: soils/homogeneous
defects: [defects/negative_pulse, defects/step_up]
speeds_kmh: [120]          # [km/h]
receivers: {name: two, distances: [8.0, 20.0]}   # [m]
buildings:
  - building: pavilion.yaml
    distance: 10.0         # [m]
grid: {fmax_hz: 100.0, df_hz: 0.5}   # [Hz] -> 2 s records at 200 Hz
source: {elements_per_bay: 2, time_step: 2.0e-4, output_rate: 5000.0}
