# Step-up joint (the paper's Figure 8, first shape): the rail top rises by `height` at `position` and stays
# there (e.g. a rail joint with a higher rail beyond it, or the nose of a crossing).
# Geometry as railvib reads Figure 8 (its dimensions are not in the paper's text): r(x) = 0 before `position`,
# r = +h after it. `length` is optional for steps: null = a sharp step; a value = a linear ramp of that length.
# The wheel cannot follow the sharp corner: railvib feeds the Hertz spring the envelope of a wheel circle rolling
# over the profile (the wheel starts to climb sqrt(2 R h) = 43 mm before a 2 mm step for R = 0.46 m).
kind: defect
name: step_up
type: step_up
height: 2.0e-3     # [m] h, typical value, the paper does not give it
length: null       # [m] sharp step (a ramp length would go here); the paper does not give one
position: 0.0      # [m] along-track position of the step (study coordinates; receivers at y = 0)
description: Step-up joint of 2 mm (typical value; the paper does not give h).
