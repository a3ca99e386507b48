# expect: 2: 'kick_torque_nm' = .nan
root: {release: {kind: FR, kick_torque_nm: .nan}}
