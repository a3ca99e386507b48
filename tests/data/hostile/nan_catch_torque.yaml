# expect: 2: 'torque_nm' = .inf
root: {catch: {kind: FC, torque_nm: .inf}}
