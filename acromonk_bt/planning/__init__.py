"""Swing planning: Hermite–Simpson direct collocation (CasADi + IPOPT) on adam's dynamics.

``planner.plan_swing(config, support)`` solves and checks one swing; ``store`` writes and
reads the plan files under ``trajectories/``; ``acromonk trajopt`` drives it all.
"""
