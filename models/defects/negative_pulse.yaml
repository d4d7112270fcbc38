# Negative pulse (step-down pulse, the paper's Figure 8, fourth shape): a lowered rectangle of depth h and length l
# in the rail top, starting at `position` (e.g. a joint gap or a local rail-head depression). The wheel path is
# the envelope of the wheel circle: it rolls off the near edge, bridges what it cannot enter and hits the far
# edge like a step up.
# Geometry as railvib reads Figure 8: r(x) = -h for position <= x <= position + l, else 0.
kind: defect
name: negative_pulse
type: negative_pulse
height: 2.0e-3     # [m] h (depth), typical value, the paper does not give it
length: 0.5        # [m] l, typical value, the paper does not give it
position: 0.0      # [m] along-track position of the pulse start
description: Lowered rectangle 2 mm deep and 0.5 m long (typical values; the paper does not give h or l).
