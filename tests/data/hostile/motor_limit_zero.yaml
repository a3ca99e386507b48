# expect: 2: 'motor_limit_nm' = 0
motor_limit_nm: 0
root: {idle: {duration_s: 1.0}}
