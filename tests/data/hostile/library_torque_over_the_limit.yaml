# expect: lib/strong_catch.yaml:4: catch: 'torque_nm' = 1.5 N m is beyond
motor_limit_nm: 1.0
include: [lib/strong_catch.yaml]
root: {push: {}}
