"""Physical constants used throughout railvib (SI)."""
GRAVITY = 9.81
"""Gravitational acceleration [m/s^2] (the value used by the paper's source model)."""
