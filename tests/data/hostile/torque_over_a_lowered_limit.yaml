# expect: 3: catch: 'torque_nm' = 2.5 N m is beyond the mission's motor limit of 2 N m
motor_limit_nm: 2.0
root: {catch: {kind: FC, torque_nm: 2.5}}
