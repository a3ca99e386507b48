# expect: 2: release: 'kick_torque_nm' = -5 N m is beyond the mission's motor limit
root: {release: {kind: FR, kick_torque_nm: -5.0}}
