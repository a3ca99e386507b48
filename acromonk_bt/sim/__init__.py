"""MuJoCo simulation: the robot from its URDF with passive hooks on a ladder of bars, and
perturbations (late readings, pushes) as backend wrappers."""
