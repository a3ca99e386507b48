"""Evaluation of runs: the paper's Table IV metrics, campaigns over seeds."""
