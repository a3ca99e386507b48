# expect: 2: catch: 'torque_nm' = 1e+09 N m is beyond the mission's motor limit of 3.5 N m
root: {catch: {kind: FC, torque_nm: 1.0e+9}}
