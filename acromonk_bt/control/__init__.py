"""Controllers for swings: one contract, ``reset(trajectory)`` then ``torque(t, x)``."""
