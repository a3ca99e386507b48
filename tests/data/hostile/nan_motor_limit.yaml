# expect: 2: 'motor_limit_nm' = .nan
motor_limit_nm: .nan
root: {idle: {duration_s: 1.0}}
