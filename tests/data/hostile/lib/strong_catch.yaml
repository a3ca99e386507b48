version: 1
subtrees:
  push:
    root: {catch: {kind: FC, torque_nm: 1.5}}
