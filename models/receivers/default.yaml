# Soil-surface receivers opposite the defect (y = 0) at the distances of the paper's section 4.
kind: receivers
name: default
distances: [5, 10, 20, 50]   # [m] from the track centre line
offsets: [0.0]               # [m] along the track, from the defect
components: [vertical]
