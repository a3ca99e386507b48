"""The limits a mission file must stay within, so that a hostile or broken file is refused
quickly and in one line (docs/trees.md, "Limits")."""

from __future__ import annotations

MAX_FILE_BYTES = 1_000_000  # a tree file or library; checked before parsing
MAX_YAML_DEPTH = 40  # nested mappings/lists in one file (the shipped library nests 16)
MAX_YAML_NODES = 5_000  # scalars, mappings and lists in one file (the shipped library: 340)
MAX_INCLUDED_FILES = 32  # files loaded for one mission, the mission included
MAX_SUBTREE_DEPTH = 16  # subtree calls nested in subtree calls (the shipped missions: 3)
MAX_TREE_DEPTH = 64  # node levels of the expanded tree (the shipped missions: 9)
MAX_TREE_NODES = 500  # nodes of the expanded tree (the shipped missions: 23); the run logs
# every node's status every tick: 500 nodes x 3600 s x 300 Hz is 540 MB
MAX_NAME_CHARS = 200  # a node's or mission's name: it is shown in every log line
MAX_STRING_CHARS = 1_000  # any other string value (paths, descriptions)

MAX_TIME_S = 3600.0  # mission timeout; the TickLog is sized for it up front
MAX_DURATION_S = 3600.0  # any duration parameter of a node
MAX_COUNT = 1_000  # repeat's num_success, retry's num_failures
MAX_BARS = 100
MAX_BAR_POSITION_M = 100.0  # |bar position|
MAX_ANGLE_RAD = 3.1415926  # |q1|, |q2|: the URDF's joint limits
MAX_START_RATE_RAD_S = 20.0  # |dq| of start.x: twice the shipped plans' fastest (10 rad/s);
# at 50 rad/s the scene goes unstable and the EKF's matrices singular
MAX_CHECK_VALUE = 1e9  # |value| of a check node

HARDWARE_MOTOR_LIMIT_NM = 3.5  # configs/*.yaml motor.torque_limit_nm: the robot's limit
DEFAULT_MOTOR_LIMIT_NM = HARDWARE_MOTOR_LIMIT_NM  # a mission's motor_limit_nm by default

MAX_PLAN_BYTES = 20_000_000  # a plan CSV (the shipped ones: 0.1-0.6 MB)
MAX_PLAN_DURATION_S = 60.0
MAX_PLAN_RATE_RAD_S = 40.0  # |dq| of any plan sample: the URDF's velocity limit
