"""Figures. matplotlib is imported here and in the other ``plot`` modules only, lazily."""
