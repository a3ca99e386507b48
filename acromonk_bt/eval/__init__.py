"""Evaluation of runs: metrics of logs, campaigns over seeds, system identification.

The metric functions themselves sit below the runner, in ``acromonk_bt.metrics``."""
