# expect: 2: release: 'torque_nm' = 4 N m is beyond
root: {release: {kind: BR, torque_nm: 4.0}}
