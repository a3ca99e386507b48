# expect: 2: 'duration_s' = -0.1
root: {catch: {kind: FC, duration_s: -0.1}}
