# Step-down joint (the paper's Figure 8, second shape): the rail top drops by `height` at `position` and stays
# there. At high speed and large h the wheel flies off the edge and lands further on (loss of contact).
# Geometry as railvib reads Figure 8: r(x) = 0 before `position`, r = -h after it. `length` optional for steps
# (null = sharp step, a value = linear ramp). The wheel path is the envelope of the wheel circle over the edge.
kind: defect
name: step_down
type: step_down
height: 2.0e-3     # [m] h, typical value, the paper does not give it
length: null       # [m] sharp step; the paper does not give a ramp length
position: 0.0      # [m] along-track position of the step
description: Step-down joint of 2 mm (typical value; the paper does not give h).
