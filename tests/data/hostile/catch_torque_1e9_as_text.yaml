# expect: 2: 'torque_nm' = '1e9' is not a number (hint: YAML reads 1e9 as text
root: {catch: {kind: FC, torque_nm: 1e9}}
