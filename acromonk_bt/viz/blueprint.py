"""The viewer layout for a run recording, kept apart from the logging calls: the robot and
the tree on the left, joint and torque series on the right."""

from __future__ import annotations

import rerun.blueprint as rrb


def run_blueprint(timeline: str = "sim_time", with_truth: bool = True) -> rrb.Blueprint:
    """Views over the ``Recorder``'s entities; ``with_truth`` adds the estimator error."""
    series = [
        rrb.TimeSeriesView(origin=f"/joints/{name}", name=name) for name in ("q1", "q2", "dq1")
    ]
    series += [
        rrb.TimeSeriesView(origin="/joints/dq2", name="dq2"),
        rrb.TimeSeriesView(origin="/joints/torque", name="elbow torque (N m)"),
        rrb.TimeSeriesView(origin="/joints/energy", name="energy (J)"),
    ]
    if with_truth:
        series.append(rrb.TimeSeriesView(origin="/joints/estimator_error", name="estimate - truth"))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial2DView(origin="/world", name="robot (y forward, z up)"),
                rrb.GraphView(origin="/tree", contents="/tree", name="tree"),
                rrb.Tabs(
                    rrb.TextLogView(origin="/tree", name="active path"),
                    rrb.TimeSeriesView(origin="/blackboard", name="blackboard"),
                ),
                row_shares=[3, 3, 1],
            ),
            rrb.Vertical(*series),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=timeline),
    )
