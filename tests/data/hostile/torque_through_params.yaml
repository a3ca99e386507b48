# expect: 2: catch: 'torque_nm' = 9 N m is beyond
params: {push_nm: 9.0}
root: {catch: {kind: FC, torque_nm: $push_nm}}
