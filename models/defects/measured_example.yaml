# A measured defect profile: rail-top height z [m] (up positive) against x [m] from the defect start, read from a
# CSV file with columns x, z (optional header; '#' comment lines are skipped). Between the points the profile is
# linear; before the first and after the last point their values hold. The wheel path is the envelope of the
# wheel circle rolling over it.
# The example CSV is SYNTHETIC (a 1.2 m dipped weld: 0.8 mm cosine dip, a 0.3 mm weld ridge, 20 um roughness),
# standing in for a trolley or axle-box measurement; replace it by a real record.
kind: defect
name: measured_example
type: measured
profile_file: measured_example.csv   # [m, m] relative to this file; synthetic example, not a measurement
position: 0.0                        # [m] along-track position of the first profile point
description: Synthetic dipped-weld profile standing in for a measured record (see comments).
