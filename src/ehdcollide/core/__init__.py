"""The dimensionless case, the result of a collision and its outcome; no physics, no I/O."""
